"""The base motions, controllers 4-7 of Table I (Sec. IV-B).

A motion is a wheel-velocity reference: roll forward or in reverse, turn clockwise or
counter-clockwise. It runs subject to the active stance's stabilizer (the stance's knuckles stay
where they are, the arms absorb the base motion) and its predicate converges when the COM
projection has strayed :attr:`ControlParameters.allowable_distance` (3 cm) from the stance's
ZMP: the stance's allowance is spent. Concurrent motions (forward + rotate) add their references.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from dexmo.basis import ConvergencePredicate, PredicateValue
from dexmo.controllers.parameters import DEFAULT_CONTROL
from dexmo.knuckle.tables import N_CONTROLLERS, KnuckleTables

MOTIONS = ("forward", "reverse", "rotate_clockwise", "rotate_counterclockwise")
"""Controllers 4-7 in Table I's order."""

DIRECTION = {
    "forward": (1, 0),
    "reverse": (-1, 0),
    "rotate_clockwise": (0, -1),
    "rotate_counterclockwise": (0, 1),
}
"""Each motion's (forward, counter-clockwise) reference sign."""


@dataclass(frozen=True)
class BaseMotion:
    """A base-motion controller: its name and its ``(forward, ccw)`` reference signs. Table I's
    four are :data:`TABLE_I_MOTIONS`; a new one is one of these in its own module, with a
    :class:`~dexmo.knuckle.tables.TableRow` of kind ``"move"`` (both plants run it)."""

    name: str
    forward: int
    turn: int


TABLE_I_MOTIONS = tuple(BaseMotion(name, *DIRECTION[name]) for name in MOTIONS)


def motion_direction(
    motions: Iterable[str], definitions: Sequence[BaseMotion] = ()
) -> tuple[int, int]:
    """The summed ``(forward, ccw)`` reference signs of concurrently running motions: Table I's
    and those of ``definitions``."""
    known = dict(DIRECTION)
    known.update((d.name, (d.forward, d.turn)) for d in definitions)
    forward = turn = 0
    for name in motions:
        if name not in known:
            raise ValueError(f"unknown motion {name!r}: expected one of {', '.join(known)}")
        f, t = known[name]
        forward, turn = forward + f, turn + t
    return forward, turn


def check_definitions(tables: KnuckleTables, definitions: Sequence[BaseMotion]) -> None:
    """Every controller the tables add beyond Table I must be a motion with a definition
    (what a plant can run today); raises ``ValueError`` naming the first that is not."""
    defined = {d.name for d in definitions}
    for name, kind in zip(tables.names[N_CONTROLLERS:], tables.kinds[N_CONTROLLERS:], strict=True):
        if kind != "move":
            raise ValueError(
                f"controller {name!r} of kind {kind!r}: the plants run new controllers of kind "
                "'move' only (a BaseMotion); a new stance or endpoint needs its own plant code"
            )
        if name not in defined:
            raise ValueError(
                f"controller {name!r}: the tables have its row but no BaseMotion defines it"
            )


class MotionPredicate:
    """A motion's four-valued predicate (Sec. IV-B): ``1`` once |COM - ZMP| reaches the
    allowable distance, ``0`` while it is below, ``-`` while the stance has no ZMP."""

    def __init__(self, allowable_distance: float = DEFAULT_CONTROL.allowable_distance) -> None:
        if not allowable_distance > 0.0:
            raise ValueError(f"allowable_distance must be positive, got {allowable_distance}")
        self.limit = allowable_distance
        self._predicate = ConvergencePredicate(phi_tolerance=0.0, rate_tolerance=0.0)

    def observe(self, com_zmp_distance: float | None) -> PredicateValue:
        if com_zmp_distance is None:
            return self._predicate.observe(None)
        # phi = remaining allowance: 0 (converged) once the COM is 3 cm from the ZMP
        return self._predicate.observe(max(0.0, self.limit - com_zmp_distance))

    @property
    def converged(self) -> bool:
        return self._predicate.converged

    def would_converge(self, com_zmp_distance: float) -> bool:
        """Would one more step that puts the COM ``com_zmp_distance`` from the ZMP overrun the
        allowance? (A plant stops the motion at the last step that does not.)"""
        return com_zmp_distance > self.limit
