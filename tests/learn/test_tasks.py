"""The tasks' rewards (dexmo.learn.tasks): what each task pays for and what it charges."""

import pytest

from dexmo.knuckle.plant import StepResult
from dexmo.learn.tasks import (
    ACTION_COST,
    FOOTPRINT_GAIN,
    ROTATION_GAIN,
    TRANSLATION_GAIN,
    TURN_ALLOWANCE,
    TURN_GAIN,
    get_task,
)

STATE = (1,) + (0,) * 10


def step(forward: float = 0.0, rotation_cw: float = 0.0, translation: float | None = None):
    moved = abs(forward) if translation is None else translation
    return StepResult(STATE, forward, moved, rotation_cw)


@pytest.mark.parametrize(("task", "sign"), [("forward", 1.0), ("reverse", -1.0)])
def test_a_walk_is_paid_for_its_distance_along_its_direction(task, sign):
    reward = get_task(task).reward
    assert reward(step(sign * 0.03)) == pytest.approx(-ACTION_COST + TRANSLATION_GAIN * 0.03)
    assert reward(step(-sign * 0.03)) == pytest.approx(-ACTION_COST - TRANSLATION_GAIN * 0.03)


@pytest.mark.parametrize("task", ["forward", "reverse"])
def test_a_walk_is_charged_for_turning_beyond_the_allowance(task):
    reward = get_task(task).reward
    sign = 1.0 if task == "forward" else -1.0
    straight = reward(step(sign * 0.03))
    # a straight step's contact give (up to 0.04 rad in physics) costs nothing
    assert reward(step(sign * 0.03, 0.04)) == straight
    assert reward(step(sign * 0.03, -TURN_ALLOWANCE)) == straight
    # the forward + counter-clockwise step of the turning gaits (0.11 rad) costs, either way
    turned = reward(step(sign * 0.03, -0.114))
    assert turned == pytest.approx(straight - TURN_GAIN * (0.114 - TURN_ALLOWANCE))
    assert reward(step(sign * 0.03, 0.114)) == pytest.approx(turned)
    assert turned < straight


def test_turning_costs_a_walk_what_it_earns_a_rotation():
    assert TURN_GAIN == ROTATION_GAIN


@pytest.mark.parametrize(("task", "sign"), [("rotate", 1.0), ("ccw", -1.0)])
def test_a_rotation_is_paid_for_its_turn_and_charged_for_its_footprint(task, sign):
    reward = get_task(task).reward
    in_place = reward(step(0.0, sign * 0.1, translation=0.0))
    assert in_place == pytest.approx(-ACTION_COST + ROTATION_GAIN * 0.1)
    rolled = reward(step(0.02, sign * 0.1))
    assert rolled == pytest.approx(in_place - FOOTPRINT_GAIN * 0.02)
    # a rotation task does not pay for distance, nor a walk's turn allowance apply to it
    assert reward(step(0.0, -sign * 0.1, translation=0.0)) < -ACTION_COST


def test_an_unknown_task_is_named():
    with pytest.raises(ValueError, match="unknown task 'fly'"):
        get_task("fly")
