import math

import pytest

from dexmo.posture import QUADRUPED_TILT, VERTICAL_TILT, pushup_controller, run_kinematic_pushup
from dexmo.ubot import arm_angles_for


def start():
    return arm_angles_for(1.40, 1.75)


@pytest.mark.parametrize("target", [QUADRUPED_TILT, VERTICAL_TILT])
def test_pushup_reaches_the_body_tilt_reference_with_a_vertical_forelimb(target):
    samples = run_kinematic_pushup(*start(), target, iterations=300)
    assert abs(samples[-1].theta1 - target) < 2e-3
    assert abs(samples[-1].theta4 - math.pi / 2) < 2e-3


def test_forelimb_superior_never_lets_forelimb_error_grow():
    samples = run_kinematic_pushup(*start(), QUADRUPED_TILT, iterations=300)
    errors = [abs(s.theta4 - math.pi / 2) for s in samples]
    assert all(b <= a + 1e-9 for a, b in zip(errors, errors[1:], strict=False))


def test_reversed_priority_violates_the_forelimb_constraint_more():
    paper = run_kinematic_pushup(*start(), QUADRUPED_TILT, iterations=300)
    reverse = run_kinematic_pushup(*start(), QUADRUPED_TILT, iterations=300, reversed_priority=True)
    initial = abs(paper[0].theta4 - math.pi / 2)
    worst_paper = max(abs(s.theta4 - math.pi / 2) for s in paper)
    worst_reverse = max(abs(s.theta4 - math.pi / 2) for s in reverse)
    assert worst_paper <= initial + 1e-12
    assert worst_reverse > initial + 0.03


def test_the_stack_reads_like_the_paper():
    assert str(pushup_controller()) == "shoulder_elevation ◁ forelimb_attitude"
    assert (
        str(pushup_controller(reversed_priority=True)) == "forelimb_attitude ◁ shoulder_elevation"
    )
