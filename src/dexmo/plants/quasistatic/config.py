"""The quasi-static plant's parameters and its configuration: the robot relative to its own base
frame (:mod:`dexmo.plants.quasistatic.plant` explains the model)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from dexmo.controllers import DEFAULT_CONTROL, STABILIZERS, runs_moment_residual
from dexmo.knuckle.transitions import DEFAULT_RULES, TransitionRules
from dexmo.knuckle.vocabulary import LEFT, SIDE_SIGN, STANCE_OF, STANCE_SIDES
from dexmo.ubot.params import DEFAULT_PARAMETERS
from dexmo.ubot.terrain import FLAT, Terrain

SNAP = 1e-4
"""Grid (m, rad) to which configurations are snapped after a transition: 0.1 mm, a tenth of
the stabilizer tolerance, so equivalent configurations coincide and transitions are memoised."""

STABILIZER_ROUNDS = 5
"""Times a stabilizer may measure its ZMP afresh when knuckles that slid while it converged left
the COM less than ``minimum_margin`` inside its stance's support polygon."""

SUPPORT_OF: Mapping[int, tuple[int, ...]] = MappingProxyType(
    {k: tuple(SIDE_SIGN[s] for s in STANCE_SIDES[stance]) for k, stance in STANCE_OF.items()}
)
"""Per stabilizer id, the signs of the knuckles that support its stance (the geometry's sides,
:data:`dexmo.knuckle.vocabulary.SIDE_SIGN`), derived from the vocabulary."""

Point = tuple[float, float]


@dataclass(frozen=True)
class QuasiStaticConfig:
    """Named parameters of the quasi-static plant."""

    allowable_distance: float = DEFAULT_CONTROL.allowable_distance
    """Sec. IV-B: motions stop when the COM projection is this far from the ZMP (3 cm)."""
    stabilizer_tolerance: float = 1e-3
    """A stabilizer has converged when |COM - ZMP| is below this (m): exact geometry converges
    exactly, so ten times the snap grid (the MuJoCo plant, measuring a compliant body, takes
    1.5 cm)."""
    wheel_step: float = 0.002
    """Forward/reverse reference velocity times the control period (m per control step)."""
    turn_step: float = 0.01
    """Rotation reference velocity times the control period (rad per control step)."""
    stabilizer_gain: float = 1.0
    """Descent gain of the stabilizers: geometry takes whole Newton steps (the MuJoCo plant half
    a step per control period, so that its wheels and arms keep in step)."""
    max_base_step: float = 0.02
    """Largest base translation per stabilizer iteration (m)."""
    max_turn_step: float = 0.05
    """Largest base rotation per stabilizer iteration (rad)."""
    raised_height: float = DEFAULT_CONTROL.raised_height
    """Height of a raised endpoint above the floor (m)."""
    minimum_margin: float = 0.01
    """Motions also stop before the COM comes this close to the edge of the active stance's
    support polygon (m), so that the stance's free endpoint can always be lifted."""
    place_lateral: float = DEFAULT_PARAMETERS.shoulder_offset
    """Lateral distance of a placed knuckle from the mid-plane (m): on the shoulder line, where
    the quadruped's knuckles are. The MuJoCo plant places them
    :attr:`~dexmo.plants.mujoco.MuJoCoConfig.place_lateral` (0.08 m) out, inside
    the wheel track, because a real body tips from the thin tripods the shoulder line makes.
    Here, on exact geometry, 0.08 m left the paper's Q-learning as it was (forward 10/10, rotate
    9/10 converged policies succeed on seeds 0-9, rotating 2.2 rad instead of 1.1) but made the
    model-based learners fix arcing gaits (Dyna: forward 6/10, rotate 2/10, against 10/10), so
    this plant keeps the shoulder line and its recorded numbers."""
    max_iterations: int = 2000
    zmp_margin: float | None = 0.02
    """A stance's ZMP is the nearest point to the COM this far inside its support polygon (m);
    twice :attr:`minimum_margin`, so a stabilized stance leaves its motions room. 1.5 cm and 3 cm
    give the same outcome (every converged policy of seeds 0-9 succeeds, in all four learning
    configurations); the deeper stance makes the forward gait shorter (0.45 m in 50 actions
    instead of 0.50). ``None``: the equal-load centroid of the contacts (module docstring): its
    tripod stabilizers swing the heading about 0.46 rad each way, and then 5/10 forward and 0/10
    rotate policies succeed."""
    rules: TransitionRules = DEFAULT_RULES
    """The transition rules this plant implements physically (module docstring and
    :mod:`dexmo.knuckle.transitions`): the MDP that learns on it must use the same ones."""
    terrain: Terrain = FLAT
    """The ground (:mod:`dexmo.plants.quasistatic.ground`): the flat floor of Fig. 4, a block,
    a platform or a ramp. A wall is refused: this plant has no brace, so it would change
    nothing."""
    stabilizer: str = "auto"
    """Which stance stabilizer runs (:data:`dexmo.controllers.STABILIZERS`, as on the MuJoCo
    plant): ``zmp``, ``moment_residual``, or ``auto``, the ZMP one on the flat floor and the
    moment-residual one on any other terrain."""

    @property
    def moment_residual(self) -> bool:
        """Does this plant run the moment-residual stabilizer (:attr:`stabilizer`)?"""
        return runs_moment_residual(self.stabilizer, self.terrain.flat)

    def __post_init__(self) -> None:
        if self.stabilizer not in STABILIZERS:
            raise ValueError(
                f"QuasiStaticConfig.stabilizer {self.stabilizer!r}: choose one of "
                f"{', '.join(STABILIZERS)}"
            )
        if self.moment_residual and self.zmp_margin is None:
            raise ValueError(
                "QuasiStaticConfig: the moment-residual stabilizer registers its balance point "
                "zmp_margin inside its region of balance, so zmp_margin cannot be None"
            )
        if self.terrain.kind == "wall":
            raise ValueError(
                f"QuasiStaticConfig: terrain {self.terrain.spec}: the quasi-static plant has no "
                "brace, so a wall changes none of its stances (use the MuJoCo plant)"
            )
        if self.terrain.kind in ("block", "platform") and self.terrain.value >= self.raised_height:
            raise ValueError(
                f"QuasiStaticConfig: terrain {self.terrain.spec}: a raised knuckle is "
                f"{self.raised_height} m up, so it cannot step onto a surface "
                f"{self.terrain.value:g} m high"
            )
        if self.zmp_margin is not None and self.zmp_margin < self.minimum_margin:
            raise ValueError(
                f"QuasiStaticConfig: zmp_margin ({self.zmp_margin} m) must be at least "
                f"minimum_margin ({self.minimum_margin} m), or a stabilized stance could not move"
            )


@dataclass(frozen=True)
class Configuration:
    """The robot relative to its own base frame: invariant to where it stands in the world."""

    left: Point | None
    right: Point | None
    stance: int
    motions: frozenset[int] = frozenset()
    placed: tuple[bool, bool] = (False, False)
    zmps: tuple[tuple[int, Point], ...] = ()
    """The registered ZMP of each stance that has one, ``(stance, point)`` sorted by stance (base
    frame): held world-fixed until an endpoint of that stance's support set is raised or placed."""

    def endpoint(self, side: int) -> Point | None:
        return self.left if side == LEFT else self.right

    def snapped(self) -> Configuration:
        def snap(p: Point) -> Point:
            return (round(p[0] / SNAP) * SNAP, round(p[1] / SNAP) * SNAP)

        def maybe(p: Point | None) -> Point | None:
            return None if p is None else snap(p)

        zmps = tuple((k, snap(z)) for k, z in self.zmps)
        return replace(self, left=maybe(self.left), right=maybe(self.right), zmps=zmps)


def support_zmp(contacts: list[np.ndarray]) -> np.ndarray:
    """ZMP of a support set with the load shared equally by its contacts (module docstring)."""
    result: np.ndarray = np.mean(contacts, axis=0)
    return result
