"""Raise (manipulability) and place (COM = ZMP) of Sec. IV-B, on their own."""

import math

import numpy as np
import pytest

from dexmo.controllers import (
    height_controller,
    manipulability,
    manipulability_gradient,
    place_target,
    remaining_support_margin,
)


def _planar_arm_jacobian(q, lengths=(0.24, 0.26)):
    """Position Jacobian of a planar 2-link arm (2 x 2)."""
    a, b = q
    l1, l2 = lengths
    return np.array(
        [
            [-l1 * math.sin(a) - l2 * math.sin(a + b), -l2 * math.sin(a + b)],
            [l1 * math.cos(a) + l2 * math.cos(a + b), l2 * math.cos(a + b)],
        ]
    )


def test_yoshikawa_measure_of_a_two_link_arm():
    # w = l1 l2 |sin(theta2)|: zero when stretched out, largest at a right-angled elbow
    for elbow in (0.0, 0.3, math.pi / 2, 2.0):
        j = _planar_arm_jacobian((0.4, elbow))
        assert manipulability(j) == pytest.approx(0.24 * 0.26 * abs(math.sin(elbow)), abs=1e-8)


@pytest.mark.parametrize("seed", range(10))
def test_gradient_ascent_on_manipulability_reaches_the_right_angled_elbow(seed):
    rng = np.random.default_rng(seed)
    q = np.array([rng.uniform(-1, 1), rng.uniform(0.2, 1.2)])
    for _ in range(3000):
        q = q + 20.0 * manipulability_gradient(_planar_arm_jacobian, q)
    assert abs(q[1]) == pytest.approx(math.pi / 2, abs=1e-3)


@pytest.mark.parametrize("seed", range(5))
def test_the_batched_gradient_is_the_central_difference_of_manipulability_exactly(seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(3, 4, 4))  # a smooth 3 x 4 Jacobian field over 4 joints

    def jacobian_of(q):
        return np.sin(a @ q)

    q, step = rng.normal(size=4), 1e-4
    expected = np.zeros(4)
    for i in range(4):
        dq = np.zeros(4)
        dq[i] = step
        expected[i] = manipulability(jacobian_of(q + dq)) - manipulability(jacobian_of(q - dq))
    expected /= 2 * step
    assert manipulability_gradient(jacobian_of, q, step).tobytes() == expected.tobytes()
    assert np.abs(expected).max() > 1e-3


def test_the_height_objective_lifts_to_the_raised_height():
    controller = height_controller("left", 0.08)
    z = np.zeros(1)
    for _ in range(10):
        out = controller.step(z)
        if controller.predicate.converged:
            break
        z = z + out.delta_tau
    assert controller.predicate.converged
    assert z[0] == pytest.approx(0.08, abs=0.005)


@pytest.mark.parametrize("seed", range(10))
def test_the_place_target_puts_the_tripod_centroid_at_the_com_forward(seed):
    rng = np.random.default_rng(seed)
    com = rng.uniform([-0.02, 0.1], [0.02, 0.18])
    wheels = [np.array([-0.15, rng.uniform(-0.01, 0.01)]), np.array([0.15, 0.0])]
    for sign in (-1, 1):
        target = place_target(sign, com, wheels, 0.19)
        assert target[0] == pytest.approx(sign * 0.19)
        centroid = np.mean([*wheels, target], axis=0)
        assert centroid[1] == pytest.approx(com[1])


def test_raising_is_refused_when_the_remaining_support_misses_the_com():
    wheels = [np.array([-0.15, 0.0]), np.array([0.15, 0.0])]
    left = np.array([-0.19, 0.38])
    com = np.array([0.0, 0.135])
    # left tripod: the COM is on the right of the left-wheel/left-knuckle line -> inside
    assert remaining_support_margin(com, [*wheels, left]) > 0.0
    assert remaining_support_margin(np.array([0.1, 0.3]), [*wheels, left]) < 0.0
