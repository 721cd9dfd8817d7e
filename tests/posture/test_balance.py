import numpy as np
import pytest

from dexmo.posture.balance import DOCUMENTED_PUSH_N, balance, lqr_gain, pendulum_from_physics
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose


def test_the_lqr_closed_loop_of_the_linear_model_is_stable():
    model = pendulum_from_physics(UBotPhysics())
    assert 15.0 < model.body_mass < 19.0 and 0.1 < model.com_height < 0.4
    a, b = model.linear_system()
    assert np.max(np.linalg.eigvals(a).real) > 0  # the open loop falls
    k = lqr_gain(model, 10.0)
    assert np.max(np.linalg.eigvals(a - b @ k).real) < 0


def test_the_pendulum_is_read_once_per_robot_and_each_gain_is_a_new_array():
    physics = UBotPhysics()
    physics.data.qpos[2] += 0.3  # the pendulum is read off an upright copy, not this state
    model = pendulum_from_physics(physics)
    assert pendulum_from_physics(UBotPhysics()) is model  # same parameters: not recompiled
    heavier = physics.params.with_changes(trunk_mass=physics.params.trunk_mass + 2.0)
    heavy = pendulum_from_physics(UBotPhysics(heavier))
    assert heavy.body_mass == pytest.approx(model.body_mass + 2.0)
    k = lqr_gain(model, 10.0)
    k[:] = 0.0
    assert np.abs(lqr_gain(model, 10.0)).min() > 0.0
    assert not np.array_equal(lqr_gain(model, 5.0), lqr_gain(model, 10.0))


def test_balances_five_seconds_and_survives_the_documented_push():
    still = balance(UBotPhysics(), 5.0)
    assert not still["fell"] and still["worst_tilt_rad"] < 0.01
    pushed = balance(UBotPhysics(), 5.0, push_newton=DOCUMENTED_PUSH_N)
    assert not pushed["fell"]
    assert pushed["worst_tilt_rad"] > 0.02  # the push was felt
    assert abs(pushed["final_tilt_rad"]) < 0.02


def test_a_fall_is_detected_without_balance_control():
    physics = UBotPhysics()
    pose(physics, "upright")
    physics.data.qvel[4] = 0.5  # a nudge in pitch, no controller
    fell = False
    for _ in range(2000):
        physics.step()
        if set(physics.support_forces()) - {"left_wheel", "right_wheel"}:
            fell = True
            break
    assert fell


def test_too_big_a_push_is_reported_as_a_fall():
    result = balance(UBotPhysics(), 3.0, push_newton=400.0)
    assert result["fell"]
