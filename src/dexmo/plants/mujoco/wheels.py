"""Wheel position servo used while the knuckles are on the floor (push-up, tripods).

The wheel actuators are torque motors (the LQR needs torque); when the robot stands on its
knuckles the wheels instead track position references that the postural controllers move in step
with the arms, so that wheels and arms do not fight through ground friction (Sec. III-A). The
servo is the actuators' position mode (:meth:`dexmo.ubot.physics.UBotPhysics.hold_wheels`):
MuJoCo computes its PD torque at every step, so a controller only sends references when it moves
them, once per control period.
"""

from __future__ import annotations

from dexmo.knuckle.vocabulary import SIDES
from dexmo.ubot.physics import UBotPhysics


class WheelServo:
    """Per-wheel angle references, tracked by the wheel actuators' position mode (torque-limited
    by the parameter set). It starts at the measured wheel angles."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.ref = {w: physics.joint_angle(f"{w}_wheel") for w in SIDES}

    def apply(self) -> None:
        """Send the references (position mode from now on). Call after moving them, before the
        physics steps that should track them."""
        ref = self.ref
        self.physics.hold_wheels(ref["left"], ref["right"])
