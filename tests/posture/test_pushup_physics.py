import math

import pytest

from dexmo.posture.endpoints import PostureFault, raise_endpoints, support_margin_without
from dexmo.posture.pushup import QUADRUPED_TILT, SET_DOWN_TILT, VERTICAL_TILT
from dexmo.posture.pushup_physics import (
    CONTROL_PERIOD_STEPS,
    arms_to_pushup,
    run_pushup,
)
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose

FORELIMB_BOUND = 0.05
"""Documented bound on |theta4 - pi/2| during the physics push-up from prone (rad, ~3 deg)."""


def from_prone() -> UBotPhysics:
    physics = UBotPhysics()
    pose(physics, "prone")
    physics.step(200)
    arms_to_pushup(physics)
    return physics


@pytest.fixture(scope="module")
def pushed_up():
    physics = from_prone()
    return physics, run_pushup(physics, QUADRUPED_TILT)


def test_pushup_from_prone_reaches_the_quadruped_with_a_vertical_forelimb(pushed_up):
    physics, run = pushed_up
    assert run.success and not run.fell
    assert run.final_theta1_error_rad < 0.02
    assert run.worst_forelimb_deviation_rad < FORELIMB_BOUND
    limits = physics.params.torques
    assert run.peak_torques_nm["left_elbow"] <= limits.elbow + 1e-6
    assert set(physics.support_forces()) >= {"left_knuckle", "right_knuckle", "left_wheel"}


def test_reversing_the_priorities_violates_the_forelimb_attitude(pushed_up):
    _, paper = pushed_up
    reverse = run_pushup(from_prone(), QUADRUPED_TILT, reversed_priority=True)
    assert reverse.worst_forelimb_deviation_rad > 3 * paper.worst_forelimb_deviation_rad


def test_vertical_and_set_down_from_the_quadruped():
    physics = UBotPhysics()
    pose(physics, "quadruped")
    up = run_pushup(physics, VERTICAL_TILT)
    assert up.success and abs(physics.body_tilt()) < 0.02
    down = run_pushup(physics, SET_DOWN_TILT)
    assert down.success and abs(physics.body_tilt() - math.pi / 2) < 0.02


def test_raising_both_endpoints_from_the_quadruped_is_refused_with_the_cause():
    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.step(300)
    assert support_margin_without(physics, ("left", "right")) < 0
    with pytest.raises(PostureFault, match="COM lies .* cm outside the support polygon"):
        raise_endpoints(physics, ("left", "right"))


def test_forcing_the_raise_is_detected_as_a_fall():
    physics = UBotPhysics()
    pose(physics, "quadruped")
    physics.step(300)
    result = raise_endpoints(physics, ("left", "right"), check=False)
    assert result.fell
    assert "fell after raising the left endpoint and right endpoint" in result.cause


def test_a_late_robot_pushes_up_to_the_quadruped():
    # the nominal robot converges under the delay at either gain; the randomized ones whose
    # squaring push-up timed out at 0.5 are measured in docs/robustness.md (seeds 7000-7029)
    physics = from_prone()
    physics.delay_steps = CONTROL_PERIOD_STEPS  # a level-1 robot's 20 ms
    run = run_pushup(physics, QUADRUPED_TILT)
    assert run.success and not run.fell
    assert run.final_theta1_error_rad < 0.02
    assert run.worst_forelimb_deviation_rad < FORELIMB_BOUND
