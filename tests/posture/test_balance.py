import numpy as np
import pytest

from dexmo.posture.balance import (
    DELAY_PHASE_BUDGET,
    DOCUMENTED_PUSH_N,
    BalanceController,
    balance,
    delay_margin_gain,
    fastest_pole,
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


def test_a_delay_gets_a_gain_whose_fastest_pole_it_costs_45_degrees_at_most():
    model = pendulum_from_physics(UBotPhysics())
    assert fastest_pole(model, 10.0) > 250.0  # the full design: the wheels' own pole
    for delay_s in (0.01, 0.02, 0.04):
        gain = delay_margin_gain(model, 10.0, delay_s)
        a, b = model.linear_system()
        poles = np.linalg.eigvals(a - b @ gain)
        assert np.max(poles.real) < 0.0
        assert np.max(np.abs(poles)) * delay_s <= DELAY_PHASE_BUDGET
    with pytest.raises(ValueError, match="delay_s"):
        delay_margin_gain(model, 10.0, 0.0)


@pytest.mark.parametrize("delay_steps", [10, 20])
def test_a_late_robot_balances_and_takes_the_push_without_chattering(delay_steps):
    """20 and 40 ms of delay (a level-1 robot has 20): with the full-gain LQR the torques
    chatter at the drive's limit 84-90 % of the time (measured), with its delay-margin design
    never, and the push tilts it about as much as the prompt robot."""
    prompt = balance(UBotPhysics(), 4.0, push_newton=DOCUMENTED_PUSH_N)
    late = UBotPhysics()
    late.delay_steps = delay_steps
    controller = BalanceController(late)
    pose(late, "upright")
    trunk = late.model.body("upper_body").id
    saturated, worst = 0, 0.0
    for _ in range(2000):
        late.data.xfrc_applied[trunk, 0] = DOCUMENTED_PUSH_N if 1.0 <= late.time < 1.1 else 0.0
        saturated += abs(controller.apply()) >= 2 * controller.torque_limit - 1e-9
        late.step()
        worst = max(worst, abs(late.body_tilt()))
    assert saturated == 0
    assert worst < 1.3 * prompt["worst_tilt_rad"]
    assert abs(late.body_tilt()) < 0.02
