"""Static joint torques (Sec. IV's analysis) against independent calculations."""

import math

import pytest

from dexmo.analysis.torques import applied_torques, static_torques
from dexmo.plants.mujoco.wheels import WheelServo
from dexmo.ubot.params import DEFAULT_PARAMETERS as P
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose, set_sagittal

G = 9.81


def test_a_horizontal_arm_needs_its_weight_times_its_moment_arms():
    physics = UBotPhysics()
    pose(physics, "upright")
    # body vertical, both arms straight out in front, knuckles in the air
    # (shoulder pitch pi/2 on the branch the joint range allows: -3 pi/2)
    set_sagittal(physics, 0.0, math.pi / 2 - 2 * math.pi, 0.0)
    torques = static_torques(physics)
    forearm, knuckle = 0.8 * P.forearm_mass, 0.2 * P.forearm_mass
    forearm_arm = (P.l3 - P.knuckle_radius) / 2
    elbow = G * (forearm * forearm_arm + knuckle * P.l3)
    shoulder = G * (
        P.upper_arm_mass * P.l2 / 2 + forearm * (P.l2 + forearm_arm) + knuckle * (P.l2 + P.l3)
    )
    for side in ("left", "right"):
        assert abs(torques[f"{side}_shoulder_pitch"]) == pytest.approx(shoulder, rel=0.02)
        assert abs(torques[f"{side}_elbow"]) == pytest.approx(elbow, rel=0.02)
        assert abs(torques[f"{side}_shoulder_roll"]) < 0.02 * shoulder


def settled_quadruped(reel_kg=0.0, seconds=3.0):
    physics = UBotPhysics(reel_kg=reel_kg)
    pose(physics, "quadruped")
    WheelServo(physics).apply()
    physics.step(int(seconds / physics.timestep))
    return physics


def test_at_rest_the_static_torques_are_what_the_actuators_apply():
    physics = settled_quadruped()
    static, applied = static_torques(physics), applied_torques(physics)
    for joint in ("left_shoulder_pitch", "right_shoulder_pitch", "left_elbow", "right_elbow"):
        assert abs(static[joint]) > 0.5  # the arms carry the body
        assert static[joint] == pytest.approx(applied[joint], rel=0.02, abs=0.02)


def test_the_reel_carries_its_weight_off_the_floor():
    without = sum(settled_quadruped().support_forces().values())
    with_reel = sum(settled_quadruped(P.reel_offload).support_forces().values())
    assert without == pytest.approx(P.total_mass * G, rel=0.01)
    assert without - with_reel == pytest.approx(P.reel_offload * G, rel=0.02)


def test_the_reel_lowers_the_quadrupeds_arm_loads():
    plain = static_torques(settled_quadruped())
    reel = static_torques(settled_quadruped(P.reel_offload))
    for joint in ("left_shoulder_pitch", "left_elbow"):
        assert abs(reel[joint]) < abs(plain[joint])


def test_a_reel_heavier_than_the_robot_is_refused():
    with pytest.raises(ValueError, match="below the robot's"):
        UBotPhysics(reel_kg=P.total_mass)
