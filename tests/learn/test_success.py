"""When a greedy gait does its task (dexmo.learn.success): the same criterion on both plants."""

import pytest

from dexmo.learn.success import (
    TURN_MAX_DISPLACEMENT_M,
    TURN_MIN_RAD,
    WALK_MAX_TURN_RAD,
    WALK_MIN_FORWARD_M,
    criterion,
    shortfall,
    succeeded,
)


def test_a_forward_gait_that_turns_is_no_forward_gait():
    assert WALK_MAX_TURN_RAD == 0.3
    assert succeeded("forward", 0.42, 0.29, 0.42)
    # issue 27's held-out seeds: 0.80 rad over 0.42 m counted as a success under the old 1.0 rad
    assert not succeeded("forward", 0.42, 0.80, 0.42)
    assert not succeeded("forward", 0.42, -0.31, 0.42)  # either way
    assert not succeeded("forward", WALK_MIN_FORWARD_M - 0.01, 0.0, 0.3)


@pytest.mark.parametrize(("task", "sign"), [("forward", 1.0), ("reverse", -1.0)])
def test_walks_are_judged_along_their_own_direction(task, sign):
    assert succeeded(task, sign * 0.5, 0.0, 0.5)
    assert not succeeded(task, -sign * 0.5, 0.0, 0.5)


@pytest.mark.parametrize(("task", "sign"), [("rotate", 1.0), ("ccw", -1.0)])
def test_rotations_must_turn_in_place(task, sign):
    assert succeeded(task, 0.0, sign * TURN_MIN_RAD, TURN_MAX_DISPLACEMENT_M)
    assert not succeeded(task, 0.0, sign * TURN_MIN_RAD, TURN_MAX_DISPLACEMENT_M + 0.01)
    assert not succeeded(task, 0.0, -sign * 1.0, 0.0)


def test_the_criteria_are_stated_in_words_with_their_numbers():
    assert (
        criterion("forward")
        == "at least 0.3 m forward turning at most 0.3 rad in 50 greedy actions"
    )
    with pytest.raises(ValueError, match="unknown task 'sideways'"):
        succeeded("sideways", 0.0, 0.0, 0.0)


def test_a_shortfall_names_the_part_of_the_criterion_missed_with_its_number():
    assert shortfall("forward", 0.41, 0.04, 0.41) == ""
    assert shortfall("forward", 0.281, -0.089, 0.28) == "0.28 m forward (< 0.3)"
    assert shortfall("forward", 0.281, -0.089, 0.28, numbers=False) == "forward < 0.3 m"
    assert shortfall("forward", 0.39, -0.813, 0.39) == "0.81 rad turned (> 0.3)"
    assert shortfall("reverse", 0.1, 0.0, 0.1) == "-0.10 m reverse (< 0.3)"
    assert shortfall("rotate", -0.19, 2.419, 0.147) == "0.15 m drift (> 0.1)"
    assert shortfall("ccw", 0.0, 0.4, 0.0) == "-0.40 rad ccw (< 0.5)"
    both = shortfall("rotate", 0.0, 0.4, 0.2, numbers=False)
    assert both == "rotate < 0.5 rad; drift > 0.1 m"
    for args in [("forward", 0.3, 0.3, 0.3), ("rotate", 0.0, 0.5, 0.1), ("ccw", 0.0, -0.9, 0.05)]:
        assert (shortfall(*args) == "") == succeeded(*args)
    with pytest.raises(ValueError, match="unknown task 'fly'"):
        shortfall("fly", 0.0, 0.0, 0.0)


def test_a_non_finite_trace_never_succeeds():
    nan = float("nan")
    assert not succeeded("forward", nan, 0.0, 0.4)
    assert not succeeded("forward", 0.4, nan, 0.4)
    assert not succeeded("rotate", 0.0, nan, 0.0)
    assert not succeeded("ccw", 0.0, -1.0, nan)
    assert shortfall("rotate", 0.0, 1.0, nan, numbers=False) == "drift > 0.1 m"
