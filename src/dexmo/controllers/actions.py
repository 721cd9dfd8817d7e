r"""An action's controllers in the order a plant runs them, written once for both plants.

An action of Sec. IV-B is a set of up to three Table I controllers (Table II). Every plant runs
it the same way:

1. its stance stabilizer (there is at most one), which registers and converges the stance;
2. its raise controllers, subject to the active stance (the remaining support must hold);
3. its base motions, concurrently and subject to the active stance: the stance's knuckles stay
   where they are while the base rolls or turns, until the motions' stopping condition;
4. its place controllers, subject to the active stance; under the default rules a place forms
   its side's tripod, which becomes the active stance.

:func:`action_plan` builds that order once per action (:class:`ActionPlan`), and the
quasi-static plant (:meth:`dexmo.plants.quasistatic.QuasiStaticPlant.transition`) and the MuJoCo
plant (:meth:`dexmo.plants.mujoco.plant.MuJoCoPlant.execute`) both iterate its stages; neither
writes the order again. ``str(plan)`` prints it with the paper's operator, e.g.
``"stabilize_left_tripod; (forward, rotate_clockwise) ◁ stance; place_right ◁ stance"``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Literal, cast

from dexmo.basis.composition import SUBJECT_TO
from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.tables import (
    KINDS,
    MOTION,
    PLACE_LEFT,
    PLACE_RIGHT,
    RAISE_LEFT,
    RAISE_RIGHT,
    KnuckleTables,
)
from dexmo.knuckle.tables import STABILITY as STABILIZERS

StageKind = Literal["stabilize", "raise", "move", "place"]

STAGE_ORDER: tuple[tuple[StageKind, tuple[int, ...]], ...] = (
    ("stabilize", STABILIZERS),
    ("raise", (RAISE_LEFT, RAISE_RIGHT)),
    ("move", MOTION),
    ("place", (PLACE_LEFT, PLACE_RIGHT)),
)
"""The kinds of stage, in the order they run, and the Table I controllers of each kind (extended
tables add controllers of these kinds: :meth:`~dexmo.knuckle.tables.KnuckleTables.extended`)."""

_PAPER = KnuckleTables.paper()


@dataclass(frozen=True)
class Stage:
    """Controllers of one kind that run together: one stabilizer, raise or place, or every
    motion of the action (concurrently)."""

    kind: StageKind
    controllers: tuple[int, ...]
    """Table I ids, ascending."""
    names: tuple[str, ...]
    """Their names, in the same order."""

    def __str__(self) -> str:
        if self.kind == "stabilize":
            return self.names[0]
        what = self.names[0] if len(self.names) == 1 else f"({', '.join(self.names)})"
        return f"{what} {SUBJECT_TO} stance"


@dataclass(frozen=True)
class ActionPlan:
    """An action's stages in the order a plant runs them (module docstring)."""

    action: Action
    stages: tuple[Stage, ...]

    def __str__(self) -> str:
        return "; ".join(str(stage) for stage in self.stages)

    def converged(self, state: State) -> bool:
        """The composition's predicate, read on the state the action ended in: every one of
        its controllers converged. A motion that timed out, a place that missed its target, or
        a place of a knuckle that is down already (it cannot move it) leaves it False."""
        return all(state[c - 1] for c in self.action.controllers)

    def composition(self, stance: str) -> str:
        """The action as one composition subject to ``stance`` (the stabilizer it runs, or the
        active stance's), as the paper writes it: e.g. ``(forward, raise_left) ◁
        stabilize_left_tripod``."""
        stabilizer = next((st.names[0] for st in self.stages if st.kind == "stabilize"), None)
        others = [name for st in self.stages if st.kind != "stabilize" for name in st.names]
        superior = stabilizer or f"stabilize_{stance}"
        if not others:
            return superior
        inferior = others[0] if len(others) == 1 else f"({', '.join(others)})"
        return f"{inferior} {SUBJECT_TO} {superior}"


def action_plan(action: Action, tables: KnuckleTables | None = None) -> ActionPlan:
    """The :class:`ActionPlan` of ``action`` under ``tables`` (Table I's by default; each
    controller's stage is its kind there). Built once per action and tables: actions and tables
    are values."""
    return _plan(action, tables or _PAPER)


@functools.lru_cache(maxsize=4096)
def _plan(action: Action, tables: KnuckleTables) -> ActionPlan:
    for c in action.controllers:
        tables.index(c)  # an id the tables do not have is named
    stages: list[Stage] = []
    for kind in cast(tuple[StageKind, ...], KINDS):
        chosen = tuple(c for c in action.controllers if tables.kinds[c - 1] == kind)
        if not chosen:
            continue
        if kind == "move":  # the motions run concurrently
            stages.append(Stage(kind, chosen, tuple(tables.names[c - 1] for c in chosen)))
        else:
            stages.extend(Stage(kind, (c,), (tables.names[c - 1],)) for c in chosen)
    return ActionPlan(action, tuple(stages))
