"""The brace endpoint (Sec. V-B's "leaning on a wall"): where the knuckle meets the wall, and
the press's force objective."""

import numpy as np
import pytest

from dexmo.controllers.brace_endpoint import (
    BRACE_HEIGHT,
    BRACE_LOAD,
    LOAD_TOLERANCE,
    PRESS_STIFFNESS,
    brace_point,
    press_controller,
    pressed_reference,
)

WALL = np.array([0.0, 0.35, 0.0]), np.array([0.0, -1.0, 0.0])


def test_the_brace_point_touches_the_wall_level_with_the_com():
    point, normal = WALL
    for beside in (np.array([0.13, 0.0]), np.array([-0.2, 0.5])):
        touch = brace_point(beside, point, normal, 0.025)
        assert touch[0] == pytest.approx(beside[0])  # level with the COM along the wall
        assert float((touch - point) @ normal) == pytest.approx(0.025)  # the ball touches
        assert touch[2] == pytest.approx(BRACE_HEIGHT)
    # a wall at an angle: the touch point's offset from the plane is the radius along its normal
    slanted = np.array([-1.0, -1.0, 0.0])
    touch = brace_point(np.zeros(2), np.array([0.3, 0.3, 0.0]), slanted, 0.025)
    assert float((touch - [0.3, 0.3, 0.0]) @ slanted) / np.sqrt(2) == pytest.approx(0.025)
    with pytest.raises(ValueError, match="normal is zero"):
        brace_point(np.zeros(2), point, np.zeros(3), 0.025)


def test_the_pressed_reference_lies_inside_the_wall():
    point, normal = WALL
    touch = brace_point(np.zeros(2), point, normal, 0.025)
    reference = pressed_reference(touch, normal, 0.04)
    assert reference[1] == pytest.approx(touch[1] + 0.04)  # into the wall, which is at +y
    assert reference[[0, 2]] == pytest.approx(touch[[0, 2]])


def test_the_press_presses_deeper_when_too_light_and_eases_when_too_hard():
    press = press_controller("left")
    light = press.step(BRACE_LOAD - 20.0)
    assert float(light.delta_tau[0]) > 0.0  # deeper
    assert not press.predicate.converged
    # one Newton step of the estimated spring, times the gain, for a quadratic potential
    assert float(light.delta_tau[0]) == pytest.approx(0.5 * 20.0 / (2 * PRESS_STIFFNESS))
    press.predicate.reset()
    hard = press.step(BRACE_LOAD + 20.0)
    assert float(hard.delta_tau[0]) < 0.0
    press.predicate.reset()
    press.step(BRACE_LOAD + 0.5 * LOAD_TOLERANCE)
    assert press.predicate.converged


def test_the_press_on_a_simulated_spring_reaches_its_load():
    press = press_controller("right", load=30.0)
    depth, stiffness = 0.0, 250.0  # a spring softer than the estimate
    for _ in range(60):
        out = press.step(stiffness * depth)
        if press.predicate.converged:
            break
        depth += float(out.delta_tau[0])
    assert press.predicate.converged
    assert abs(stiffness * depth - 30.0) < LOAD_TOLERANCE


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"load": 0.0}, "press_left: load must be positive"),
        ({"tolerance": -1.0}, "press_left: tolerance must be positive"),
        ({"load": 4.0, "tolerance": 5.0}, "tolerance 5.0 N must be below the load 4.0 N"),
        ({"stiffness": 0.0}, "press_left: stiffness must be positive"),
    ],
)
def test_bad_press_settings_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        press_controller("left", **kwargs)
