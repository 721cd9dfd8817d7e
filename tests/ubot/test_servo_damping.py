"""The arm servos' velocity feedback (issue 31): every arm joint damped to a ratio >= 0.5."""

import math

import mujoco
import numpy as np
import pytest

from dexmo.ubot.mjcf import ARM_JOINTS, POSITION_GAINS, SERVO_DAMPING_RATIO, VELOCITY_GAINS
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose


def _damping_ratios():
    physics = UBotPhysics()
    pose(physics, "quadruped")
    m = physics.model
    inertia = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, physics.data, inertia)
    ratios = {}
    for side in ("left", "right"):
        for joint in ARM_JOINTS:
            k = m.actuator(f"{side}_{joint}").id
            dof = int(m.jnt_dofadr[m.joint(f"{side}_{joint}").id])
            kp, kv = m.actuator_gainprm[k, 0], -m.actuator_biasprm[k, 2]
            damping = m.dof_damping[dof] + kv
            ratios[f"{side}_{joint}"] = damping / (2.0 * math.sqrt(kp * inertia[dof, dof]))
    return ratios


@pytest.mark.parametrize("joint", ARM_JOINTS)
def test_each_arm_servo_is_damped_to_at_least_half_critical(joint):
    ratios = _damping_ratios()
    for side in ("left", "right"):
        ratio = ratios[f"{side}_{joint}"]
        assert ratio >= 0.5, f"{side}_{joint}: damping ratio {ratio:.2f}"
        # sized for the design ratio, not far past it (a velocity gain rounded to 0.1)
        if VELOCITY_GAINS[joint] > 0.0:
            assert abs(ratio - SERVO_DAMPING_RATIO) < 0.03


def test_the_velocity_gains_are_the_compiled_models():
    m = UBotPhysics().model
    for joint in ARM_JOINTS:
        k = m.actuator(f"left_{joint}").id
        assert m.actuator_gainprm[k, 0] == POSITION_GAINS[joint]
        assert -m.actuator_biasprm[k, 2] == VELOCITY_GAINS[joint]
