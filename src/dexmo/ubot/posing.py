"""Put the MuJoCo uBot-5 into a named static posture of Fig. 2 / Fig. 5, resting on the floor.

* ``prone``: lying face down on the wheels, trunk and head, arms alongside the trunk (the start
  of the push-up, which first brings the knuckles to the floor);
* ``quadruped``: body tilt pi/6 on wheels and both knuckles, forelimbs vertical (Sec. III-C);
* ``upright``: body vertical on the wheels, arms raised clear of the floor (balancing posture).

The root height is set so that the lowest contact just touches the floor (no interpenetration).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.sagittal import arm_angles_for

POSTURES = ("prone", "quadruped", "upright")

PRONE_ARMS = (0.0, 0.0)
"""Shoulder pitch and elbow (rad) of the prone posture: arms straight along the trunk."""

UPRIGHT_ARMS = (0.35, 1.6)
"""Shoulder pitch and elbow (rad) of the upright posture: forearms raised, knuckles in the air."""


def prone_tilt(physics: UBotPhysics) -> float:
    """Body tilt at which the head rests on the floor with the wheels down."""
    p = physics.params
    reach = p.trunk_height + p.head_radius
    return math.pi / 2 + math.asin((p.wheel_radius - p.head_radius) / reach)


def pose(
    physics: UBotPhysics,
    posture: str,
    *,
    heading: float = 0.0,
    xy: tuple[float, float] = (0.0, 0.0),
) -> None:
    """Set ``qpos`` for ``posture`` with zero velocity and settle the root height."""
    if posture not in POSTURES:
        raise ValueError(f"unknown posture {posture!r}; choose one of {', '.join(POSTURES)}")
    mujoco.mj_resetData(physics.model, physics.data)
    if posture == "quadruped":
        tilt = math.pi / 6
        theta2, theta3 = arm_angles_for(tilt, math.pi / 2, physics.params)
        # the branch the push-up from prone reaches (the arms swung backwards over the top)
        shoulder, elbow = math.pi - theta2 - 2.0 * math.pi, theta3
    elif posture == "prone":
        tilt = prone_tilt(physics)
        shoulder, elbow = PRONE_ARMS
    else:
        tilt = 0.0
        shoulder, elbow = UPRIGHT_ARMS
    set_sagittal(physics, tilt, shoulder, elbow, heading=heading, xy=xy)
    _settle_height(physics)


def set_sagittal(
    physics: UBotPhysics,
    tilt: float,
    shoulder_pitch: float,
    elbow: float,
    *,
    heading: float = 0.0,
    xy: tuple[float, float] = (0.0, 0.0),
) -> None:
    """Body tilt theta_1 and both arms' shoulder pitch and elbow (joint angles, servo targets
    too), with the axle at wheel-radius height; other joints at zero."""
    for side in ("left", "right"):
        physics.set_joint_angle(f"{side}_shoulder_pitch", shoulder_pitch)
        physics.set_joint_angle(f"{side}_elbow", elbow)
        physics.set_control(f"{side}_shoulder_pitch", shoulder_pitch)
        physics.set_control(f"{side}_elbow", elbow)
    yaw = np.array([math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)])
    pitch = np.array([math.cos(tilt / 2), 0.0, math.sin(tilt / 2), 0.0])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, yaw, pitch)
    d = physics.data
    d.qpos[0:3] = [xy[0], xy[1], physics.params.wheel_radius]
    d.qpos[3:7] = quat
    d.qvel[:] = 0.0
    physics.forward()


def _settle_height(physics: UBotPhysics) -> None:
    """Raise or lower the root until the deepest robot-floor contact is at zero distance."""
    for _ in range(4):
        physics.forward()
        lowest = math.inf
        m, d = physics.model, physics.data
        floor = m.geom("floor").id
        for g in range(m.ngeom):
            if g == floor or m.geom_conaffinity[g] == 0:
                continue
            lowest = min(lowest, _geom_bottom(m, d, g))
        d.qpos[2] -= lowest
    physics.forward()


def _geom_bottom(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> float:
    """Lowest z of a sphere, capsule, box or (y-axis) cylinder geom."""
    pos = d.geom_xpos[g]
    rot = d.geom_xmat[g].reshape(3, 3)
    size = m.geom_size[g]
    kind = m.geom_type[g]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return float(pos[2] - size[0])
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return float(pos[2] - abs(rot[2, 2]) * size[1] - size[0])
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return float(pos[2] - np.abs(rot[2, :]) @ size[:3])
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        axis_z = abs(rot[2, 2])
        return float(pos[2] - axis_z * size[1] - math.sqrt(max(0.0, 1 - axis_z**2)) * size[0])
    return float(pos[2] - m.geom_rbound[g])
