"""Put the MuJoCo uBot-5 into a named static posture of Fig. 2 / Fig. 5, resting on the floor.

* ``prone``: lying face down on the wheels, trunk and head, arms alongside the trunk (the start
  of the push-up, which first brings the knuckles to the floor);
* ``quadruped``: body tilt pi/6 on wheels and both knuckles, forelimbs vertical (Sec. III-C);
* ``upright``: body vertical on the wheels, arms raised clear of the floor (balancing posture).

The root height is set so that the lowest contact just touches the floor (no interpenetration).
"""

from __future__ import annotations

import math
from functools import lru_cache

import mujoco
import numpy as np

from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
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
    if posture == "quadruped" and not physics.terrain.flat:
        _knuckles_onto_ground(physics)
    _settle_height(physics)


def _knuckles_onto_ground(physics: UBotPhysics) -> None:
    """Bend each arm whose knuckle's floor point lies on a raised surface of the terrain (a
    block, a platform) so that the knuckle rests on it, at the same floor point: Gauss-Newton on
    its shoulder pitch and elbow (the joints' angles and servo targets)."""
    contacts = first_contacts(physics.params)
    m, d = physics.model, physics.data
    for side in ("left", "right"):
        site = m.site(f"{side}_knuckle").id
        start = d.site_xpos[site].copy()
        rise = physics.terrain.surface_height(float(start[0]), float(start[1]), contacts)
        if rise <= 0.0:
            continue
        goal = start + np.array([0.0, 0.0, rise])
        joints = [f"{side}_shoulder_pitch", f"{side}_elbow"]
        dofs = [int(m.jnt_dofadr[m.joint(j).id]) for j in joints]
        jac = np.zeros((3, m.nv))
        for _ in range(50):
            error = goal - d.site_xpos[site]
            if float(np.linalg.norm(error)) < 1e-9:
                break
            mujoco.mj_jacSite(m, d, jac, None, site)
            rows = jac[[0, 2]][:, dofs]  # forward and up: the arm's sagittal plane
            step = np.linalg.lstsq(rows, error[[0, 2]], rcond=None)[0]
            for j, dq in zip(joints, step, strict=True):
                physics.set_joint_angle(j, physics.joint_angle(j) + float(dq))
            physics.forward()
        for j in joints:
            physics.set_control(j, physics.joint_angle(j))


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
        for g in range(m.ngeom):
            if m.geom_bodyid[g] == 0 or m.geom_conaffinity[g] == 0:  # the ground, or no contact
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


@lru_cache(maxsize=4)
def _first_contacts(params: UBotParameters | None) -> tuple[tuple[str, float, float], ...]:

    physics = UBotPhysics(params or DEFAULT_PARAMETERS)
    pose(physics, "quadruped")
    rows = []
    for side in ("left", "right"):
        k = np.asarray(physics.knuckle_position(side), dtype=float)
        rows.append((side, float(k[0]), float(k[1])))
    return tuple(rows)


def first_contacts(params: UBotParameters | None = None) -> dict[str, tuple[float, float]]:
    """World ``(x, y)`` of each knuckle in the nominal posed quadruped (flat floor, axle at the
    origin, heading +x): where the knuckles first touch the ground."""
    return {side: (x, y) for side, x, y in _first_contacts(params)}
