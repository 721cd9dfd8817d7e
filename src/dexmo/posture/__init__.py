"""Postural stability controllers of Sec. III (push-up so far)."""

from dexmo.posture.pushup import (
    QUADRUPED_TILT,
    SET_DOWN_TILT,
    VERTICAL_TILT,
    KinematicArm,
    PushupSample,
    pushup_controller,
    run_kinematic_pushup,
)

__all__ = [
    "QUADRUPED_TILT",
    "SET_DOWN_TILT",
    "VERTICAL_TILT",
    "KinematicArm",
    "PushupSample",
    "pushup_controller",
    "run_kinematic_pushup",
]
