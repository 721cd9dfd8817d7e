"""The push-up of Sec. III-A on the kinematic closed chain of Fig. 3 (no dynamics).

The controller itself, ``shoulder ◁ forelimb``, is defined once in
:mod:`dexmo.controllers.pushup` (re-exported here); :class:`KinematicArm` is a context for it
that integrates arm references exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexmo.controllers.pushup import (
    ARM,
    BODY_ATTITUDE,
    FORELIMB_ATTITUDE,
    FORELIMB_ATTITUDE_REF,
    QUADRUPED_TILT,
    SET_DOWN_TILT,
    VERTICAL_TILT,
    PushupContext,
    pushup_controller,
)
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
from dexmo.ubot.sagittal import SagittalPose, closed_chain

__all__ = [
    "ARM",
    "BODY_ATTITUDE",
    "FORELIMB_ATTITUDE",
    "FORELIMB_ATTITUDE_REF",
    "QUADRUPED_TILT",
    "SET_DOWN_TILT",
    "VERTICAL_TILT",
    "KinematicArm",
    "PushupContext",
    "PushupSample",
    "pushup_controller",
    "run_kinematic_pushup",
]


@dataclass
class KinematicArm:
    """The closed chain alone, integrating arm references exactly (no dynamics)."""

    theta2: float
    theta3: float
    params: UBotParameters = DEFAULT_PARAMETERS
    pose: SagittalPose = field(init=False)

    def __post_init__(self) -> None:
        self.pose = closed_chain(self.theta2, self.theta3, self.params)

    def apply(self, delta: np.ndarray, max_step: float = 0.05) -> None:
        """Move the arm joints by ``delta``, scaled down uniformly so no joint moves more than
        ``max_step`` rad (per-joint clipping would bend the update out of the nullspace)."""
        largest = float(np.abs(delta).max())
        d = delta * (max_step / largest) if largest > max_step else delta
        self.theta2 += float(d[0])
        self.theta3 += float(d[1])
        self.pose = closed_chain(self.theta2, self.theta3, self.params)


@dataclass(frozen=True)
class PushupSample:
    iteration: int
    theta1: float
    theta4: float
    l4: float
    phi_forelimb: float
    phi_shoulder: float


def run_kinematic_pushup(
    start_theta2: float,
    start_theta3: float,
    theta1_ref: float = QUADRUPED_TILT,
    *,
    iterations: int = 60,
    reversed_priority: bool = False,
    gain: float = 0.5,
    params: UBotParameters = DEFAULT_PARAMETERS,
) -> list[PushupSample]:
    """Run the push-up on the kinematic closed chain and record phi of both objectives."""
    arm = KinematicArm(start_theta2, start_theta3, params)
    stack = pushup_controller(theta1_ref, gain=gain, reversed_priority=reversed_priority)
    samples = []
    by_name = {c.name: c for c in stack.levels}
    for i in range(iterations):
        plan = stack.plan(arm, observe=True)
        phis = {lvl.output.name: lvl.output.phi for lvl in plan.levels}
        samples.append(
            PushupSample(
                i,
                arm.pose.theta1,
                arm.pose.theta4,
                arm.pose.l4,
                phis["forelimb_attitude"],
                phis["shoulder_elevation"],
            )
        )
        if all(c.predicate.converged for c in by_name.values()):
            break
        arm.apply(plan.delta_tau)
    return samples
