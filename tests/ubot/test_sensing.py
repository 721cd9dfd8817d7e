"""The estimates the controllers read (dexmo.ubot.sensing) and the actuation delay (issue 31):
exact on a nominal robot, noisy with the documented sizes on a randomized one, the same noise
for the same seed, and commands that reach the actuators one control period late."""

import numpy as np
import pytest

from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose
from dexmo.ubot.sensing import EstimateNoise, NoisySensors
from dexmo.ubot.variation import DEFAULT_RANGES, PhysicsVariation


@pytest.fixture(scope="module")
def model():
    return UBotPhysics().model


def _standing(level: float | None, seed: int = 4) -> UBotPhysics:
    physics = UBotPhysics()
    if level is not None:
        physics.vary(PhysicsVariation.sample(physics.model, seed, level))
    pose(physics, "quadruped")
    physics.step(50)
    return physics


def test_a_variation_sizes_the_noise_and_the_delay_by_its_level(model):
    r = DEFAULT_RANGES
    for level in (0.5, 1.0, 1.5):
        v = PhysicsVariation.sample(model, 3, level)
        assert v.estimate_noise == EstimateNoise(
            level * r.com_noise_m, level * r.zmp_noise_m, level * r.force_noise, r.com_noise_tau_s
        )
        assert v.delay_s == pytest.approx(level * r.delay_s)
    assert r.delay_s == pytest.approx(0.02)  # one control period of the MuJoCo plant
    nominal = PhysicsVariation.sample(model, 3, 0.0)
    assert nominal.estimate_noise.exact and nominal.delay_s == 0.0
    assert {"com_noise_m", "zmp_noise_m", "force_noise", "delay_s"} <= set(v.to_dict())


def test_a_nominal_robot_reads_itself_exactly():
    for physics in (UBotPhysics(), _standing(0.0)):
        assert physics.sensors is physics and physics.delay_steps == 0
        assert physics.sensors.com_sigma_m == 0.0


def test_a_noisy_estimate_states_its_com_deviation():
    for level in (0.5, 1.0):
        sensors = _standing(level).sensors
        assert sensors.com_sigma_m == pytest.approx(level * DEFAULT_RANGES.com_noise_m)


def test_the_noise_has_its_documented_size_and_is_drawn_once_per_state():
    physics = _standing(1.0)
    sensors = physics.sensors
    assert isinstance(sensors, NoisySensors)
    assert physics.delay_steps == 10  # 20 ms at the 2 ms timestep
    com, zmp, force = [], [], []
    for _ in range(400):
        # the same state read twice: one estimate
        first = sensors.com_ground()
        assert np.array_equal(first, sensors.com_ground())
        com.append(first - physics.com_ground())
        zmp.append(sensors.zmp() - physics.zmp())
        true = physics.support_forces()
        force += [sensors.support_forces()[p] / f - 1.0 for p, f in true.items() if f > 5.0]
        assert sensors.support_force("left_wheel") == pytest.approx(
            sensors.support_forces()["left_wheel"]
        )
        physics.step(50)  # a correlation time of the COM's error (0.1 s)
    r = DEFAULT_RANGES
    assert np.std(com, axis=0) == pytest.approx([r.com_noise_m] * 2, rel=0.2)
    assert np.std(zmp, axis=0) == pytest.approx([r.zmp_noise_m] * 2, rel=0.2)
    assert np.std(force) == pytest.approx(r.force_noise, rel=0.2)
    assert abs(np.mean(com)) < r.com_noise_m / 5  # zero-mean


def test_the_com_error_drifts_and_the_force_noise_does_not():
    """Read every 2 ms, the COM's error keeps 98 % of itself from one read to the next
    (exp(-0.002 / 0.1)); a force's noise is drawn afresh."""
    physics = _standing(1.0)
    com, force = [], []
    for _ in range(300):
        com.append((physics.sensors.com_ground() - physics.com_ground())[0])
        force.append(
            physics.sensors.support_force("left_wheel") / physics.support_force("left_wheel")
        )
        physics.step(1)

    def lag_one(x):
        x = np.asarray(x) - np.mean(x)
        return float(np.dot(x[:-1], x[1:]) / np.dot(x, x))

    assert lag_one(com) > 0.9
    assert abs(lag_one(force)) < 0.2
    assert DEFAULT_RANGES.com_noise_tau_s == pytest.approx(0.1)


def test_the_same_seed_gives_the_same_noise_and_another_seed_other_noise():
    a, b, c = _standing(1.0, 4), _standing(1.0, 4), _standing(1.0, 5)
    reads = []
    for physics in (a, b, c):
        series = []
        for _ in range(5):
            series.append(physics.sensors.com_ground() - physics.com_ground())
            physics.step(1)
        reads.append(np.array(series))
    assert np.array_equal(reads[0], reads[1])
    assert not np.allclose(reads[0], reads[2])


def test_a_command_reaches_the_actuators_one_delay_late():
    """A step in one arm servo's reference moves its actuator force ``delay_steps`` steps later,
    and at once on the nominal robot; ``data.ctrl`` keeps the command as written."""

    def response(physics: UBotPhysics) -> int:
        k = physics.model.actuator("left_elbow").id
        before = float(physics.data.actuator_force[k])
        physics.data.ctrl[k] += 0.2
        command = float(physics.data.ctrl[k])
        for step in range(1, 40):
            physics.step(1)
            assert physics.data.ctrl[k] == command
            if abs(physics.data.actuator_force[k] - before) > 1.0:
                return step
        raise AssertionError("the servo never responded")

    nominal, delayed = _standing(None), _standing(1.0)
    assert response(nominal) == 1
    assert response(delayed) == delayed.delay_steps + 1


def test_a_reset_restarts_the_delayed_actuation_from_the_command_in_ctrl():
    physics = _standing(1.0)
    k = physics.model.actuator("left_elbow").id
    before = float(physics.data.actuator_force[k])
    physics.data.ctrl[k] += 0.05
    physics.forward()  # a state set from outside: the pipeline holds the command now
    physics.step(1)
    assert abs(physics.data.actuator_force[k] - before) > 1.0


def test_a_switch_of_wheel_mode_reaches_the_wheels_with_its_commands():
    """Torques, then angles to hold: for ``delay_steps`` steps the wheels still apply the last
    torque (not that torque read as an angle), then they servo the angles."""
    physics = _standing(1.0)
    k = physics.model.actuator("left_wheel").id
    physics.drive_wheels(0.5, 0.5)
    physics.step(physics.delay_steps + 1)
    assert physics.data.actuator_force[k] == pytest.approx(0.5)
    hold = physics.joint_angle("left_wheel"), physics.joint_angle("right_wheel")
    physics.hold_wheels(*hold)
    assert physics.wheels_held
    for _ in range(physics.delay_steps):
        physics.step(1)
        assert physics.data.actuator_force[k] == pytest.approx(0.5)  # torque mode, as sent
    physics.step(5)
    assert physics.data.actuator_force[k] != pytest.approx(0.5)  # now the servo's force
    drift = abs(physics.joint_angle("left_wheel") - hold[0])
    assert drift < 0.05


def test_negative_noise_is_refused_by_name():
    with pytest.raises(ValueError, match="EstimateNoise.zmp_m"):
        EstimateNoise(zmp_m=-0.01)
