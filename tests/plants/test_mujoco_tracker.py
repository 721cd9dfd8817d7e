"""The stance tracker's bookkeeping: what its trackers share, and the scalar forms of its checks."""

import mujoco
import numpy as np
import pytest

from dexmo.plants.mujoco.phase import PhaseMonitor
from dexmo.plants.mujoco.stance import contact_points
from dexmo.plants.mujoco.tracker import StanceHold
from dexmo.ubot.mjcf import ARM_JOINTS
from dexmo.ubot.physics import PARTS, UBotPhysics
from dexmo.ubot.posing import pose


def _quadruped() -> UBotPhysics:
    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.step(100)  # settle onto the knuckles
    return physics


@pytest.fixture(scope="module")
def physics() -> UBotPhysics:
    return _quadruped()


def test_trackers_of_one_robot_share_a_scratch_and_another_robot_has_its_own(physics):
    hold = StanceHold(physics)
    first, second = hold.tracker(), hold.tracker()
    assert first.scratch is second.scratch
    other = _quadruped()
    assert StanceHold(other).tracker().scratch is not first.scratch


def test_a_tracker_takes_over_the_references_of_the_one_before_it_and_only_then():
    physics = _quadruped()
    hold = StanceHold(physics)
    first = hold.tracker()
    first.move_base(0.01, 0.0)
    first.run(0.02)
    second = hold.tracker()  # nothing else stepped the robot: it continues the first
    assert second.desired.tobytes() == first.desired.tobytes()
    assert second.wheels.ref == first.wheels.ref
    physics.step()  # something else stepped it: the next starts from the measurement
    third = hold.tracker()
    assert third.desired[0] == physics.data.qpos[0]
    # another hold of the same robot knows nothing of these references
    assert StanceHold(physics).references is None


def test_plants_keep_no_module_level_mutable_state():
    import importlib
    import pkgutil
    import weakref

    import dexmo.plants

    mutable = (dict, list, set, bytearray, weakref.WeakKeyDictionary, weakref.WeakValueDictionary)
    found = []
    for info in pkgutil.walk_packages(dexmo.plants.__path__, "dexmo.plants."):
        module = importlib.import_module(info.name)
        for name, value in vars(module).items():
            if isinstance(value, mutable) and not name.startswith("__"):
                found.append(f"{info.name}.{name}")
    assert found == []


def test_the_ik_does_not_depend_on_what_the_shared_scratch_held():
    fresh, dirtied = _quadruped(), _quadruped()
    a = StanceHold(fresh).tracker()
    b = StanceHold(dirtied).tracker()
    assert set(a.targets) == {"left", "right"}  # both knuckles loaded: both arms solved
    scratch = b.scratch
    rng = np.random.default_rng(0)
    scratch.qpos[:] = rng.normal(size=scratch.qpos.shape)
    scratch.qvel[:] = rng.normal(size=scratch.qvel.shape)
    mujoco.mj_forward(dirtied.model, scratch)  # every derived field now belongs to that pose
    for tracker in (a, b):
        tracker.move_base(0.004, 0.01)
        tracker.move_base(0.004, -0.02)
    for side in ("left", "right"):
        assert a.arm_q[side].tobytes() == b.arm_q[side].tobytes()
        assert not np.array_equal(a.arm_q[side], fresh.data.qpos[a._layout.qpos_index[side]])


def test_joint_limit_distance_is_the_closest_held_joint_to_its_range(physics):
    tracker = StanceHold(physics).tracker()
    tracker.arm_q["left"] = np.array([0.1, -0.2, 0.3, -0.4])
    expected = float("inf")
    for side in tracker.targets:
        ids = [physics.model.joint(f"{side}_{j}").id for j in ARM_JOINTS]
        r = physics.model.jnt_range[ids]
        q = tracker.arm_q[side]
        expected = min(expected, float(np.min(q - r[:, 0])), float(np.min(r[:, 1] - q)))
    assert tracker.joint_limit_distance() == expected
    tracker.targets.clear()
    assert tracker.joint_limit_distance() == float("inf")


def test_contact_points_are_each_parts_mean_contact_point_exactly(physics):
    codes, positions, forces = physics.contact_arrays()
    parts = tuple(PARTS)
    expected: dict[str, list[np.ndarray]] = {}
    for k, pos, f in zip(codes, positions, forces, strict=True):
        if f > 1e-6:
            expected.setdefault(PARTS[k], []).append(pos[:2])
    assert any(len(p) > 1 for p in expected.values())  # a part with several contacts
    got = contact_points(physics, parts)
    assert len(got) == len(expected) >= 4
    for point, rows in zip(got, expected.values(), strict=True):
        assert point.tobytes() == np.mean(rows, axis=0).tobytes()
    assert len(contact_points(physics, ("left_wheel",))) == 1


def test_a_monitors_peaks_are_every_steps_largest_force_in_any_grouping_of_steps():
    stepped, monitored = _quadruped(), _quadruped()
    rng = np.random.default_rng(3)
    monitor = PhaseMonitor(monitored)
    expected = np.zeros(stepped.model.nu)
    # single steps across several buffer fills, a batch between them, the peaks read now and
    # then; a small random change of control at every single step (unsaturated servos), so
    # each step's forces differ
    rows = PhaseMonitor.ROWS
    base = stepped.data.ctrl.copy()
    schedule = ([1] * 5, [1] * (rows + 7), [10], [30, 30], [rows + 36], [1] * (2 * rows + 1), [3])
    for group in schedule:
        for steps in group:
            ctrl = base + rng.normal(0.0, 0.02, size=stepped.model.nu)
            for physics in (stepped, monitored):
                physics.data.ctrl[:] = ctrl
            for _ in range(steps):
                stepped.step()
                np.maximum(expected, np.abs(stepped.data.actuator_force), out=expected)
            monitor.advance(steps)
        assert monitor.peaks.tobytes() == expected.tobytes()
    assert monitored.data.qpos.tobytes() == stepped.data.qpos.tobytes()
    assert monitor.peak_dict()["left_elbow"] == expected[stepped.model.actuator("left_elbow").id]
    with pytest.raises(ValueError, match="PhaseMonitor.advance: steps must be >= 0"):
        monitor.advance(-1)


def test_a_monitor_counts_the_time_each_actuator_spends_at_its_force_limit():
    stepped, monitored = _quadruped(), _quadruped()
    monitor = PhaseMonitor(monitored)
    elbow = stepped.model.actuator("left_elbow").id
    limit = stepped.model.actuator_forcerange[elbow, 1]
    at_limit = 0
    # the left elbow's set-point far off its angle: its servo pushes at the force limit; the
    # grouping crosses a buffer fill and a batch longer than the buffer
    for physics in (stepped, monitored):
        physics.data.ctrl[elbow] = physics.data.ctrl[elbow] - 1.0
    for steps in (5, PhaseMonitor.ROWS + 3, 2 * PhaseMonitor.ROWS + 1, 7):
        for _ in range(steps):
            stepped.step()
            at_limit += abs(stepped.data.actuator_force[elbow]) >= limit * PhaseMonitor.SATURATION
        monitor.advance(steps)
    saturated = monitor.saturated_s
    assert at_limit > 0
    assert saturated["left_elbow"] == pytest.approx(at_limit * stepped.timestep)
    assert saturated["right_elbow"] == 0.0  # its servo holds, under its limit
