import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dexmo.ubot import ClosedChainError, arm_angles_for, closed_chain
from dexmo.ubot.mjcf import ACTUATED_JOINTS, ROBOT_XML, SCENE, SCENE_XML, robot_xml
from dexmo.ubot.physics import QUADRUPED_SUPPORT, UBotPhysics
from dexmo.ubot.posing import POSTURES, pose, set_sagittal
from dexmo.ubot.smoke import random_control_rollout


@pytest.fixture(scope="module")
def physics():
    return UBotPhysics()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_second_of_random_control_has_no_warning_and_no_nan(seed):
    result = random_control_rollout(1.0, seed)
    assert result["finite"]
    assert result["warnings"] == 0, result["warning_kinds"]


def test_checked_in_assets_match_the_parameter_set():
    assert ROBOT_XML.read_text() == robot_xml()
    assert SCENE_XML.read_text() == SCENE


def test_scene_file_loads_from_disk():
    model = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    assert model.nu == 11


def test_names_code_relies_on(physics):
    m = physics.model
    for joint in ACTUATED_JOINTS:
        assert m.joint(joint).id >= 0 and m.actuator(joint).id >= 0
        assert m.sensor(f"{joint}_pos").id >= 0
    for body in ("lower_body", "upper_body", "left_wheel", "right_forearm"):
        assert m.body(body).id >= 0
    for site in ("imu", "axle", "left_knuckle", "right_knuckle"):
        assert m.site(site).id >= 0
    assert m.nu == 11 and len(ACTUATED_JOINTS) == 11
    assert physics.total_mass() == pytest.approx(19.0)
    assert physics.params.total_mass - physics.params.reel_offload > 0.5 * physics.params.total_mass


@settings(max_examples=25, deadline=None)
@given(st.floats(0.2, 1.3), st.floats(1.3, 1.9))
def test_sagittal_kinematics_match_the_mujoco_model(tilt, theta4):
    try:
        theta2, theta3 = arm_angles_for(tilt, theta4)
    except ClosedChainError:
        return
    physics = UBotPhysics()
    set_sagittal(physics, tilt, math.pi - theta2, theta3)
    chain = closed_chain(theta2, theta3)
    assert physics.body_tilt() == pytest.approx(tilt, abs=1e-9)
    assert physics.shoulder_angle() == pytest.approx(theta2, abs=1e-9)
    assert physics.forelimb_attitude() == pytest.approx(theta4, abs=1e-9)
    assert physics.endpoint_axle_distance() == pytest.approx(chain.l4, abs=1e-9)
    # the closed chain's premise: the knuckle touches the floor
    assert physics.knuckle_position()[2] == pytest.approx(physics.params.knuckle_radius, abs=1e-9)


@pytest.mark.parametrize("posture", POSTURES)
def test_postures_rest_on_the_floor_without_interpenetration(physics, posture):
    pose(physics, posture)
    assert physics.min_floor_distance() > -1e-4
    physics.step(100)
    assert physics.min_floor_distance() > -5e-3


def test_posture_angles(physics):
    pose(physics, "quadruped")
    assert physics.body_tilt() == pytest.approx(math.pi / 6, abs=1e-9)
    assert physics.forelimb_attitude("right") == pytest.approx(math.pi / 2, abs=1e-9)
    pose(physics, "upright")
    assert 0.60 <= physics.head_top_height() <= 0.75
    with pytest.raises(ValueError, match="unknown posture 'sitting'"):
        pose(physics, "sitting")


def test_zmp_of_a_symmetric_quadruped_lies_between_the_contacts(physics):
    pose(physics, "quadruped")
    physics.step(500)  # 1 s: the servos have taken the load and the robot is at rest
    zmp = physics.zmp(QUADRUPED_SUPPORT)
    assert zmp is not None
    axle, knuckle = physics.axle_position(), physics.knuckle_position()
    assert axle[0] < zmp[0] < knuckle[0]
    assert abs(zmp[1]) < 1e-3
    # at rest the ZMP of every contact is the COM projection
    assert np.linalg.norm(zmp - physics.com_ground()) < 0.01
    assert physics.zmp(("left_knuckle",)) is not None and physics.zmp(("nothing",)) is None


def test_com_accessor_agrees_with_body_masses(physics):
    pose(physics, "quadruped")
    m, d = physics.model, physics.data
    manual = (m.body_mass[1:, None] * d.xipos[1:]).sum(axis=0) / m.body_mass[1:].sum()
    np.testing.assert_allclose(physics.com(), manual, atol=1e-12)


def test_vectorised_contact_forces_equal_mj_contact_force(physics):
    pose(physics, "quadruped")
    physics.step(200)
    assert len(physics.contacts()) >= 4
    assert physics.contact_force_check() < 1e-9
    forces = physics.support_forces()
    weight = physics.total_mass() * 9.81
    assert sum(forces.values()) == pytest.approx(weight, rel=0.05)
