import numpy as np
import pytest

from dexmo.posture.balance import (
    DOCUMENTED_PUSH_N,
    balance,
    delay_predictor,
    lqr_gain,
    pendulum_from_physics,
)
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


def test_the_delay_predictor_is_the_linear_model_run_through_the_delay():
    model = pendulum_from_physics(UBotPhysics())
    dt, delay = 0.002, 10
    phi_d, inputs = delay_predictor(model, dt, delay)
    phi, gamma = delay_predictor(model, dt, 1)
    rng = np.random.default_rng(3)
    state, sent = rng.normal(size=4) * 0.01, rng.normal(size=delay)
    rolled = state.copy()
    for u in sent:  # the commands in flight act one step each, oldest first
        rolled = phi @ rolled + gamma[:, 0] * u
    assert phi_d @ state + inputs @ sent == pytest.approx(rolled, abs=1e-12)
    with pytest.raises(ValueError, match="delay_steps"):
        delay_predictor(model, dt, 0)


def test_the_predictor_balances_a_late_robot_as_well_as_a_prompt_one():
    prompt = balance(UBotPhysics(), 4.0, push_newton=DOCUMENTED_PUSH_N)
    late = UBotPhysics()
    late.delay_steps = 20  # 40 ms, twice a level-1 robot's delay
    delayed = balance(late, 4.0, push_newton=DOCUMENTED_PUSH_N)
    assert not delayed["fell"]
    # without the predictor the same push tilts it 0.21 rad against 0.075 (measured)
    assert delayed["worst_tilt_rad"] < 1.25 * prompt["worst_tilt_rad"]
    assert abs(delayed["final_tilt_rad"]) < 0.02
