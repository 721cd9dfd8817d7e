"""The simulated uBot-5: parameters, sagittal kinematics (pure NumPy) and the MuJoCo model."""

from dexmo.ubot.params import DEFAULT_PARAMETERS, TorqueLimits, UBotParameters
from dexmo.ubot.sagittal import (
    ClosedChainError,
    SagittalPose,
    arm_angles_for,
    closed_chain,
    forelimb_attitude,
    open_chain,
)

__all__ = [
    "DEFAULT_PARAMETERS",
    "ClosedChainError",
    "SagittalPose",
    "TorqueLimits",
    "UBotParameters",
    "arm_angles_for",
    "closed_chain",
    "forelimb_attitude",
    "open_chain",
]
