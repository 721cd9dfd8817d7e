r"""The joint torques that hold the robot where it is (Sec. IV's "static analysis"), read
from MuJoCo (:mod:`dexmo.analysis` builds the gait analysis on it).

For a robot at rest (:math:`\dot q = \ddot q = 0`) the equations of motion
:math:`M\ddot q + c(q, \dot q) = \tau + \tau_{passive} + J_c^T f_c` give the actuator torques
that hold it:

.. math:: \tau = g(q) - \tau_{passive} - J_c^T f_c

with :math:`g` from MuJoCo's recursive Newton-Euler (``mj_rne`` with zero velocity and
acceleration), the passive forces (joint damping is zero at rest; the inertial reel's gravity
compensation is passive) and the measured contact forces :math:`J_c^T f_c`
(``qfrc_constraint``). :func:`static_torques` computes it per actuated joint; at rest it equals
the actuator forces the simulation applies (tested), and away from rest the difference is the
dynamic part.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexmo.ubot.mjcf import ACTUATED_JOINTS
from dexmo.ubot.physics import UBotPhysics


def static_torques(physics: UBotPhysics) -> dict[str, float]:
    """Per actuated joint, the torque (N m) that holds the current configuration still against
    gravity, the reel and the current contact forces (module docstring)."""
    m, d = physics.model, physics.data
    scratch = mujoco.MjData(m)
    scratch.qpos[:] = d.qpos
    scratch.qvel[:] = 0.0
    mujoco.mj_forward(m, scratch)  # positions, passive forces at rest (damping 0, reel on)
    gravity = np.zeros(m.nv)
    mujoco.mj_rne(m, scratch, 0, gravity)  # g(q): zero velocity, zero acceleration
    tau = gravity - scratch.qfrc_passive - d.qfrc_constraint
    result = {}
    for joint in ACTUATED_JOINTS:
        dof = int(m.jnt_dofadr[m.joint(joint).id])
        result[joint] = float(tau[dof])
    return result


def applied_torques(physics: UBotPhysics) -> dict[str, float]:
    """Per actuated joint, the torque (N m) its actuator applies now."""
    m, d = physics.model, physics.data
    return {j: float(d.actuator_force[m.actuator(j).id]) for j in ACTUATED_JOINTS}
