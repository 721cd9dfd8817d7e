"""The plant interface the learner talks to. The quasi-static plant
(:mod:`dexmo.plants.quasistatic`) and the MuJoCo plant (:mod:`dexmo.plants.mujoco`) both
implement it, so the learner never knows which one it drives."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from dexmo.knuckle.actions import Action, State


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
