import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dexmo.controllers.frames import forward_axis
from dexmo.ubot import ClosedChainError, arm_angles_for, closed_chain
from dexmo.ubot.mjcf import ACTUATED_JOINTS, ROBOT_XML, SCENE, SCENE_XML, robot_xml
from dexmo.ubot.params import DEFAULT_PARAMETERS
from dexmo.ubot.physics import (
    LEFT_TRIPOD_SUPPORT,
    PARTS,
    QUADRUPED_SUPPORT,
    RIGHT_TRIPOD_SUPPORT,
    UBotPhysics,
    load_model,
)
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


def _mjb(model: mujoco.MjModel) -> bytes:
    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return buffer.tobytes()


@pytest.mark.parametrize("reel_kg", [0.0, 5.0])
def test_load_model_gives_a_fresh_compile_of_its_own(reel_kg):
    """The compiled model is cached and copied: each copy is the whole model, byte for byte a
    fresh compile of the XML, and changing one (as the wheel mode does) changes no other."""
    fresh = mujoco.MjModel.from_xml_string(
        SCENE, assets={"ubot5.xml": robot_xml(DEFAULT_PARAMETERS, reel_kg).encode()}
    )
    first = load_model(DEFAULT_PARAMETERS, reel_kg)
    assert _mjb(first) == _mjb(fresh)
    first.actuator_gainprm[0, 0] = 123.0
    first.opt.timestep = 0.01
    second = load_model(DEFAULT_PARAMETERS, reel_kg)
    assert second is not first
    assert _mjb(second) == _mjb(fresh)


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
    # at rest the sensor ZMP is the per-contact formula to a few micrometres
    np.testing.assert_allclose(zmp, _reference_zmp(physics, QUADRUPED_SUPPORT), atol=1e-5)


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


def _perturbed_states(seed: int, n: int = 6):
    """Physics stepped under random controls from the quadruped: unequal contact loads, a
    tilting body, knuckles sometimes in the air, the body sometimes on the floor."""
    physics = UBotPhysics()
    pose(physics, "quadruped")
    rng = np.random.default_rng(seed)
    lo, hi = physics.control_ranges().T
    for _ in range(n):
        physics.data.ctrl[:] = rng.uniform(lo, hi)
        physics.step(40)
        yield physics


def _reference_zmp(physics: UBotPhysics, support: tuple[str, ...]) -> np.ndarray | None:
    """Sec. III-B from the per-contact arrays (mj_contactForce-checked), not the sensors."""
    parts, positions, forces = physics.contact_arrays()
    mask = np.array([PARTS[k] in support for k in parts], dtype=bool)
    total = forces[mask].sum() if mask.size else 0.0
    if total <= 1e-9:
        return None
    return (forces[mask, None] * positions[mask, :2]).sum(axis=0) / total


def _masked_contact_arrays(physics: UBotPhysics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:meth:`UBotPhysics.contact_arrays` by NumPy masks and fancy indexing."""
    d, m = physics.data, physics.model
    floor = m.geom("floor").id
    geoms = d.contact.geom
    rows = np.flatnonzero((geoms[:, 0] == floor) | (geoms[:, 1] == floor))
    codes = physics._geom_part[geoms[rows, 0] + geoms[rows, 1] - floor]
    address, efc = d.contact.efc_address[rows], d.efc_force
    if efc.shape[0] == 0:
        return codes, d.contact.pos[rows], np.zeros(rows.shape[0])
    forces = np.abs(efc[np.clip(address, 0, efc.shape[0] - 1)]) * (address >= 0)
    return codes, d.contact.pos[rows], forces


@pytest.mark.parametrize("seed", [0, 1])
def test_contact_arrays_equal_their_masked_numpy_form_exactly(seed):
    for physics in _perturbed_states(seed):
        fast, masked = physics.contact_arrays(), _masked_contact_arrays(physics)
        for got, want in zip(fast, masked, strict=True):
            assert got.dtype == want.dtype and got.shape == want.shape
            assert got.tobytes() == want.tobytes()
    assert physics.data.ncon > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sensor_zmp_and_forces_equal_the_per_contact_computation(seed):
    checked = 0
    for physics in _perturbed_states(seed):
        for support in (QUADRUPED_SUPPORT, LEFT_TRIPOD_SUPPORT, RIGHT_TRIPOD_SUPPORT, PARTS):
            fast, slow = physics.zmp(support), _reference_zmp(physics, support)
            assert (fast is None) == (slow is None)
            if fast is not None:
                # equal up to contact depth x friction ratio (UBotPhysics._wrenches)
                np.testing.assert_allclose(fast, slow, atol=2e-3)
                checked += 1
        parts, _, forces = physics.contact_arrays()
        reference = {PARTS[k]: float(forces[parts == k].sum()) for k in np.unique(parts)}
        sensed = physics.support_forces()
        assert sensed.keys() == reference.keys()
        for part, force in reference.items():
            assert sensed[part] == pytest.approx(force, abs=1e-6)
        assert physics.body_on_floor() == ("body" in reference)
    assert checked >= 6


def test_sensor_accessors_equal_their_definitions_on_mujoco_state():
    for physics in _perturbed_states(3):
        physics.forward()  # sensors and qpos describe the same state
        d = physics.data
        r = d.xmat[physics.model.body("lower_body").id]
        h = math.atan2(r[3], r[0]) if abs(r[8]) > 0.5 else math.atan2(r[5], r[2])
        tilt = math.atan2(r[2] * math.cos(h) + r[5] * math.sin(h), r[8])
        assert physics.heading() == pytest.approx(h, abs=1e-12)
        assert physics.body_tilt() == pytest.approx(tilt, abs=1e-12)
        for side in ("left", "right"):
            theta2 = math.remainder(
                math.pi - physics.joint_angle(f"{side}_shoulder_pitch"), math.tau
            )
            theta3 = physics.joint_angle(f"{side}_elbow")
            assert physics.shoulder_angle(side) == pytest.approx(theta2, abs=1e-12)
            assert physics.elbow_angle(side) == pytest.approx(theta3, abs=1e-12)
            assert physics.forelimb_attitude(side) == pytest.approx(
                1.5 * math.pi - tilt - theta2 - theta3, abs=1e-12
            )
            site = d.site_xpos[physics.model.site(f"{side}_knuckle").id]
            np.testing.assert_allclose(physics.knuckle_position(side), site, atol=1e-12)
        np.testing.assert_allclose(physics.com(), d.subtree_com[1], atol=1e-12)


def test_paper_variables_snapshot_equals_the_individual_accessors():
    for physics in _perturbed_states(4):
        v = physics.paper_variables()
        assert v.theta1 == physics.body_tilt()
        for i, side in enumerate(("left", "right")):
            assert v.theta2[i] == pytest.approx(physics.shoulder_angle(side), abs=1e-15)
            assert v.theta3[i] == physics.elbow_angle(side)
            assert v.theta4[i] == pytest.approx(physics.forelimb_attitude(side), abs=1e-12)
            assert v.l4[i] == pytest.approx(physics.endpoint_axle_distance(side), abs=1e-12)
        np.testing.assert_array_equal(v.com, physics.com())
        forces = physics.support_forces()
        for part, force in zip(QUADRUPED_SUPPORT, v.support_forces, strict=True):
            assert force == pytest.approx(forces.get(part, 0.0), abs=1e-9)
        for got, support in (
            (v.zmp_quadruped, QUADRUPED_SUPPORT),
            (v.zmp_left_tripod, LEFT_TRIPOD_SUPPORT),
            (v.zmp_right_tripod, RIGHT_TRIPOD_SUPPORT),
        ):
            want = physics.zmp(support)
            assert (got is None) == (want is None)
            if want is not None:
                np.testing.assert_allclose(got, want, atol=1e-12)


def test_accessors_follow_a_changed_state(physics):
    pose(physics, "quadruped")
    before = physics.body_tilt()
    set_sagittal(physics, 0.4, math.pi - 2.0, 1.2)
    assert physics.body_tilt() == pytest.approx(0.4, abs=1e-9) != before


def test_the_base_frame_is_the_axle_and_heading_of_each_state():
    for physics in _perturbed_states(3):
        for _ in range(2):
            origin, forward = physics.base_frame()
            assert origin == tuple(physics.axle_position()[:2].tolist())
            assert forward == forward_axis(physics.heading())
            assert physics.base_frame() is physics.base_frame()  # one per state
            before = physics.base_frame()
            physics.step(5)
            assert physics.base_frame() is not before


@pytest.mark.parametrize("field", ["qpos", "qvel"])
def test_a_nan_state_is_a_reported_physics_fault(field, tmp_path, monkeypatch):
    from dexmo.ubot.physics import PhysicsError

    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working directory

    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.step(10)
    getattr(physics.data, field)[3] = float("nan")
    with pytest.raises(PhysicsError, match="MuJoCo warning at t=.*BADQ"):
        physics.step()
    pose(physics, "quadruped")  # a reset clears MuJoCo's counters: the next fault is reported too
    physics.data.qvel[0] = float("inf")
    with pytest.raises(PhysicsError, match="BADQ"):
        physics.step(5)


def test_a_fault_inside_a_batch_of_steps_with_peaks_is_reported(tmp_path, monkeypatch):
    from dexmo.ubot.physics import PhysicsError

    monkeypatch.chdir(tmp_path)
    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.data.qvel[2] = float("nan")
    with pytest.raises(PhysicsError, match="BADQ"):
        physics.step(20, np.zeros(physics.model.nu))


def test_held_wheels_are_a_torque_limited_pd_servo_and_driven_wheels_take_torque():
    from dexmo.ubot.mjcf import WHEEL_SERVO_GAINS

    kp, kd = WHEEL_SERVO_GAINS
    physics = UBotPhysics()
    pose(physics, "quadruped")
    m, d = physics.model, physics.data
    acts = [m.actuator(w).id for w in ("left_wheel", "right_wheel")]
    q = [physics.joint_angle(w) for w in ("left_wheel", "right_wheel")]
    dofs = [int(m.jnt_dofadr[m.joint(w).id]) for w in ("left_wheel", "right_wheel")]
    physics.hold_wheels(q[0] + 0.01, q[1] - 0.02)
    assert physics.wheels_held
    physics.forward()
    for act, qa, dof, ref in zip(acts, q, dofs, (q[0] + 0.01, q[1] - 0.02), strict=True):
        expected = kp * (ref - qa) - kd * d.qvel[dof]
        assert d.actuator_force[act] == pytest.approx(expected, abs=1e-9)
    physics.hold_wheels(q[0] + 5.0, q[1])  # far off: the servo saturates at the drive's limit
    physics.forward()
    assert d.actuator_force[acts[0]] == pytest.approx(physics.params.torques.wheel)
    physics.drive_wheels(1.5, -30.0)
    assert not physics.wheels_held
    physics.forward()
    assert d.actuator_force[acts[0]] == pytest.approx(1.5)
    assert d.actuator_force[acts[1]] == pytest.approx(-physics.params.torques.wheel)


def test_held_wheels_track_their_references():
    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.model.opt.gravity[:] = 0.0
    physics.data.qpos[2] += 0.3  # in the air: nothing but the servo acts on the wheels
    physics.forward()
    start = physics.joint_angle("left_wheel")
    physics.hold_wheels(start + 0.05, physics.joint_angle("right_wheel") + 0.05)
    physics.step(500)
    assert physics.joint_angle("left_wheel") == pytest.approx(start + 0.05, abs=0.01)


def test_stepping_with_peaks_folds_every_step_and_the_hook_sees_every_step():
    a, b = UBotPhysics(), UBotPhysics()
    for physics in (a, b):
        pose(physics, "quadruped")
        physics.hold_wheels(0.3, -0.3)
    peaks = np.zeros(a.model.nu)
    a.step(50, peaks)
    manual = np.zeros(b.model.nu)
    seen = []
    b.on_step = lambda p: seen.append(p.time)
    for _ in range(50):
        b.step()
        np.maximum(manual, np.abs(b.data.actuator_force), out=manual)
    assert len(seen) == 50
    np.testing.assert_array_equal(peaks, manual)
    np.testing.assert_array_equal(a.data.qpos, b.data.qpos)
    assert peaks.max() > 0.0
    # the hook also runs inside a batch with peaks, once per step
    seen.clear()
    again = np.zeros(b.model.nu)
    b.step(7, again)
    assert len(seen) == 7 and again.max() > 0.0


@pytest.mark.parametrize("hooked", [False, True])
def test_recorded_steps_are_each_steps_actuator_forces_and_the_same_trajectory(hooked):
    recorded, stepwise = UBotPhysics(), UBotPhysics()
    for physics in (recorded, stepwise):
        pose(physics, "quadruped")
        physics.hold_wheels(0.3, -0.3)
    seen = []
    if hooked:
        recorded.on_step = lambda p: seen.append(p.time)
    rows = np.full((12, recorded.model.nu), np.nan)
    recorded.record_steps(rows)
    expected = []
    for _ in range(12):
        stepwise.step()
        expected.append(stepwise.data.actuator_force.copy())
    assert rows.tobytes() == np.array(expected).tobytes()
    assert recorded.data.qpos.tobytes() == stepwise.data.qpos.tobytes()
    assert recorded.data.sensordata.tobytes() == stepwise.data.sensordata.tobytes()
    assert len(seen) == (12 if hooked else 0)
    with pytest.raises(ValueError, match="record_steps: forces must be n x"):
        recorded.record_steps(np.zeros((3, recorded.model.nu + 1)))


@pytest.mark.parametrize("with_peaks", [False, True])
def test_a_batch_skips_the_sensor_stage_but_its_last_step_bit_for_bit(with_peaks, monkeypatch):
    # the sensors feed nothing back, so a batch computes them only in its last step: the
    # state, the peaks and every sensor value after the batch equal a step-by-step run's
    batched, stepwise = UBotPhysics(), UBotPhysics()
    for physics in (batched, stepwise):
        pose(physics, "quadruped")
        physics.hold_wheels(0.3, -0.3)
    peaks = np.zeros(batched.model.nu) if with_peaks else None
    manual = np.zeros(stepwise.model.nu) if with_peaks else None
    flags = batched.model.opt.disableflags
    sensor_bit = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    original = mujoco.mj_step
    calls: list[tuple[int, bool]] = []  # (steps, sensor stage on) per mj_step call

    def recording(m, d, nstep=1):
        calls.append((nstep, not m.opt.disableflags & sensor_bit))
        original(m, d, nstep=nstep)

    for _ in range(3):
        calls.clear()
        monkeypatch.setattr(mujoco, "mj_step", recording)
        batched.step(10, peaks)
        monkeypatch.setattr(mujoco, "mj_step", original)
        steps = [on for n, on in calls for _ in range(n)]
        assert steps == [False] * 9 + [True]
        for _ in range(10):
            stepwise.step(1, manual)
        np.testing.assert_array_equal(batched.data.qpos, stepwise.data.qpos)
        np.testing.assert_array_equal(batched.data.qvel, stepwise.data.qvel)
        np.testing.assert_array_equal(batched.data.sensordata, stepwise.data.sensordata)
        assert batched.paper_variables() == stepwise.paper_variables()
    assert batched.model.opt.disableflags == flags  # the sensor stage is enabled again
    if with_peaks:
        np.testing.assert_array_equal(peaks, manual)
