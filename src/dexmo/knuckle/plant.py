"""The plant interface the learner talks to. The quasi-static plant
(:mod:`dexmo.plants.quasistatic`) and the MuJoCo plant (:mod:`dexmo.plants.mujoco`) both
implement it, so the learner never knows which one it drives."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.tables import N_CONTROLLERS
from dexmo.knuckle.transitions import TransitionRules

PEAK_TORQUE_KEY = "peak_nm."
"""Prefix of the :attr:`StepResult.info` keys in which a plant that measures torques reports an
action's peak |torque| per actuator (N m): ``peak_nm.<actuator>``."""

PLACE_MISS_KEY = "place_miss_m."
"""Prefix of the :attr:`StepResult.info` keys in which a plant reports, for each place an action
ran, how far (m) the placed knuckle ended from its place target: ``place_miss_m.<side>``."""

PLACE_OFFSET_KEY = "place_offset_m."
"""Prefix of the :attr:`StepResult.info` keys in which a plant reports, after every action, how
far (m) each knuckle its place controller put down now lies from that place's target:
``place_offset_m.<side>`` (the place predicate's error, read with the state)."""

SATURATED_KEY = "saturated_s."
"""Prefix of the :attr:`StepResult.info` keys in which a plant that measures torques reports,
per actuator, the simulated time (s) the action spent at its force limit:
``saturated_s.<actuator>``."""

SLIP_KEY = "slip_m"
"""The :attr:`StepResult.info` key of the largest slide (m) of a loaded knuckle over its
contact in any phase of the action, from a plant that measures it."""

FALLEN: State = (0,) * N_CONTROLLERS
"""The state a learner is shown after a fall: no controller converged, so no action is valid
(a dead end, :func:`dexmo.knuckle.validity.is_stable`); the episode ends and the plant is reset."""


@dataclass(frozen=True)
class StepResult:
    """What executing one action to convergence did."""

    state: State
    """The next state bits, read from the controllers' convergence predicates."""
    forward: float
    """Body translation along the heading it had when the action started (m)."""
    translation: float
    """Length of the body's ground-plane displacement (m)."""
    rotation_cw: float
    """Clockwise rotation of the body seen from above (rad)."""
    info: dict[str, float] = field(default_factory=dict)


class Plant(Protocol):
    """A knuckle-walking robot that runs Table I controllers to convergence."""

    def reset(self) -> State:
        """Put the robot in the stable quadruped state and return its bits."""

    def execute(self, action: Action) -> StepResult:
        """Run ``action``'s controllers concurrently until they converge."""

    @property
    def pose(self) -> tuple[float, float, float]:
        """World ground-plane pose ``(x, y, heading)`` of the axle midpoint."""


def plant_name(plant: Plant) -> str:
    """What reports call ``plant``: its ``name`` (``quasistatic``, ``mujoco``), else its class."""
    return str(getattr(plant, "name", type(plant).__name__))


class PlantFactory(Protocol):
    """Builds a fresh plant per experiment from its seed; picklable, so process pools and Ray
    can build plants on their workers (the learner never imports a plant's simulator)."""

    @property
    def name(self) -> str:
        """``quasistatic`` or ``mujoco``: what reports call the plant."""

    @property
    def rules(self) -> TransitionRules:
        """The transition rules the plant implements (the MDP must use the same)."""

    def __call__(self, seed: int) -> Plant:
        """A plant whose randomized initial conditions (if any) come from ``seed``."""
