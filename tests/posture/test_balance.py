import math

import numpy as np
import pytest

from dexmo.posture.balance import (
    BALANCE_POINT_TAU_S,
    DELAY_PHASE_BUDGET,
    DOCUMENTED_PUSH_N,
    BalanceController,
    balance,
    balance_point_tilt,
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


class _StandingStill:
    """The few readings :func:`balance_point_tilt` takes, set by hand."""

    def __init__(self, com, axle, heading, tilt):
        self._com, self._axle, self._heading, self._tilt = com, axle, heading, tilt
        self.sensors = self

    def com_ground(self):
        return np.array(self._com[:2])

    def com(self):
        return np.array(self._com)

    def axle_position(self):
        return np.array(self._axle)

    def heading(self):
        return self._heading

    def body_tilt(self):
        return self._tilt


def test_the_balance_point_is_the_tilt_that_puts_the_com_over_the_axle():
    # COM 3 cm ahead of the axle along the heading, 0.3 m above it: lean back atan(0.1)
    for heading in (0.0, math.pi / 2, -2.5):
        ahead = 0.03 * np.array([math.cos(heading), math.sin(heading)])
        com = (*(np.array([1.0, 2.0]) + ahead), 0.4)
        robot = _StandingStill(com, (1.0, 2.0, 0.1), heading, 0.05)
        assert balance_point_tilt(robot) == pytest.approx(0.05 - math.atan(0.1))
    over = _StandingStill((1.0, 2.0, 0.4), (1.0, 2.0, 0.1), 0.3, -0.02)
    assert balance_point_tilt(over) == pytest.approx(-0.02)  # already over the axle


def test_arms_reaching_forward_move_the_balance_point_back_and_the_lqr_follows_it():
    physics = UBotPhysics()
    pose(physics, "upright")
    controller = BalanceController(physics)
    assert controller.tilt_ref == 0.0  # balances about the upright until told otherwise
    upright = balance_point_tilt(physics)
    assert abs(upright) < 0.005  # the upright posture's COM is over its axle
    controller.track_balance_point(0.02)
    assert controller.tilt_ref == upright  # the first call starts at the balance point
    for side in ("left", "right"):  # the brace's reach: forearms forward, knuckles low
        physics.set_joint_angle(f"{side}_shoulder_pitch", 0.87)
        physics.set_joint_angle(f"{side}_elbow", 0.87)
    physics.forward()
    forward = balance_point_tilt(physics)
    assert forward < -0.05  # the body must lean back to carry its arms
    controller.track_balance_point(0.02)
    step = 0.02 / BALANCE_POINT_TAU_S
    assert controller.tilt_ref == pytest.approx(upright + step * (forward - upright))
    theta = controller.state()[1]
    assert theta == pytest.approx(physics.body_tilt() - controller.tilt_ref)
