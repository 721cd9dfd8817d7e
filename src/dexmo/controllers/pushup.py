r"""The push-up controller of Sec. III-A, built from :mod:`dexmo.basis`.

:math:`\sigma = \tau = [\theta_2\ \theta_3]^T`. Two objectives on the closed chain of Fig. 3:

* forelimb attitude: :math:`\epsilon_1 = \theta_{4,ref} - \theta_4
  = \theta_1+\theta_2+\theta_3-\pi`, potential :math:`\epsilon_1^2` with
  :math:`J_1 = 2\epsilon_1[\partial\theta_1/\partial\theta_2 + 1,\
  \partial\theta_1/\partial\theta_3 + 1]`;
* shoulder elevation: :math:`\epsilon_2 = \theta_{1,ref} - \theta_1`, potential
  :math:`\epsilon_2^2` with :math:`J_2 = 2\theta_1[\partial\theta_1/\partial\theta_2,\
  \partial\theta_1/\partial\theta_3]` (for :math:`\theta_{1,ref}=0`);

composed as :math:`c(\epsilon_2^2) \triangleleft c(\epsilon_1^2)`: forelimb attitude superior.
``reversed_priority=True`` builds :math:`c(\epsilon_1^2) \triangleleft c(\epsilon_2^2)`, the
variant the paper warns violates the forelimb constraint. Footnote 1: :math:`\theta_{1,ref}` =
:math:`\pi/6` reaches the quadruped, 0 the near-vertical posture, :math:`\pi/2` sets down.

The controllers read a :class:`PushupContext`: anything with a ``pose`` attribute holding the
current :class:`~dexmo.ubot.sagittal.SagittalPose` (the kinematic model in
:mod:`dexmo.posture.pushup`, the MuJoCo robot in :mod:`dexmo.posture.pushup_physics`).
"""

from __future__ import annotations

import math
from typing import Protocol

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    PriorityStack,
    QuadraticPotential,
    SensorResource,
)
from dexmo.controllers.parameters import DEFAULT_CONTROL
from dexmo.ubot.sagittal import SagittalPose

FORELIMB_ATTITUDE_REF = math.pi / 2
"""theta_4,ref of Sec. III-A: keep the forelimb vertical to protect the elbow."""

QUADRUPED_TILT = DEFAULT_CONTROL.stance_tilt
"""Sec. III-C: push-up from prone with theta_1,ref = pi/6 reaches the quadruped posture."""

VERTICAL_TILT = 0.0
"""Sec. III-C: theta_1,ref = 0 pushes up to the near-vertical posture before balancing."""

SET_DOWN_TILT = math.pi / 2
"""Sec. III-C: theta_1,ref = pi/2 from the quadruped sets the robot down to prone."""

ARM = ControlResource("arm", ("theta2", "theta3"))
"""tau = [theta2 theta3] (Sec. III-A)."""


class PushupContext(Protocol):
    @property
    def pose(self) -> SagittalPose: ...


def _theta4(ctx: PushupContext) -> list[float]:
    return [ctx.pose.theta4]


def _dtheta4(ctx: PushupContext) -> list[list[float]]:
    p = ctx.pose
    return [[-(p.dtheta1_dtheta2 + 1.0), -(p.dtheta1_dtheta3 + 1.0)]]


def _theta1(ctx: PushupContext) -> list[float]:
    return [ctx.pose.theta1]


def _dtheta1(ctx: PushupContext) -> list[list[float]]:
    p = ctx.pose
    return [[p.dtheta1_dtheta2, p.dtheta1_dtheta3]]


FORELIMB_ATTITUDE = SensorResource("theta4", 1, _theta4, {ARM.name: _dtheta4})
BODY_ATTITUDE = SensorResource("theta1", 1, _theta1, {ARM.name: _dtheta1})


def pushup_controller(
    theta1_ref: float = QUADRUPED_TILT,
    *,
    gain: float = 0.5,
    reversed_priority: bool = False,
    phi_tolerance: float = 1e-6,
) -> PriorityStack:
    """Build ``shoulder ◁ forelimb`` (or the reversed stack) for a body tilt reference."""

    def predicate() -> ConvergencePredicate:
        return ConvergencePredicate(phi_tolerance=phi_tolerance, rate_tolerance=1e-10)

    forelimb = Controller(
        "forelimb_attitude",
        QuadraticPotential(),
        FORELIMB_ATTITUDE,
        ARM,
        [FORELIMB_ATTITUDE_REF],
        gain=gain,
        predicate=predicate(),
    )
    shoulder = Controller(
        "shoulder_elevation",
        QuadraticPotential(),
        BODY_ATTITUDE,
        ARM,
        [theta1_ref],
        gain=gain,
        predicate=predicate(),
    )
    return forelimb << shoulder if reversed_priority else shoulder << forelimb
