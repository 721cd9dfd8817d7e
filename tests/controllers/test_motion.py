"""The base motions of Sec. IV-B, on their own."""

import pytest

from dexmo.basis import PredicateValue
from dexmo.controllers import DEFAULT_CONTROL, MOTIONS, MotionPredicate, motion_direction


def test_each_motion_and_their_sums():
    assert [motion_direction([m]) for m in MOTIONS] == [(1, 0), (-1, 0), (0, -1), (0, 1)]
    assert motion_direction(["forward", "rotate_clockwise"]) == (1, -1)
    assert motion_direction(["forward", "reverse"]) == (0, 0)
    with pytest.raises(ValueError, match="unknown motion 'sideways'"):
        motion_direction(["sideways"])


def test_the_predicate_converges_at_the_one_configured_3_cm():
    predicate = MotionPredicate()
    assert predicate.limit == DEFAULT_CONTROL.allowable_distance == 0.03
    assert predicate.observe(0.01) is PredicateValue.UNCONVERGED
    assert predicate.observe(0.029) is PredicateValue.UNCONVERGED
    assert predicate.observe(0.030) is PredicateValue.CONVERGED
    assert predicate.would_converge(0.0301) and not predicate.would_converge(0.03)
    assert predicate.observe(None) is PredicateValue.UNDEFINED


def test_a_bad_allowance_is_refused():
    with pytest.raises(ValueError, match="allowable_distance must be positive"):
        MotionPredicate(0.0)
