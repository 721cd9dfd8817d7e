import math

import pytest

from dexmo.basis import ConvergencePredicate, InvalidParameterError, PredicateValue, state_bits


def test_four_values():
    p = ConvergencePredicate(phi_tolerance=1e-3, rate_tolerance=1e-6, min_samples=3)
    assert p.value is PredicateValue.UNKNOWN and str(p.value) == "X"
    assert p.observe(1.0) is PredicateValue.UNCONVERGED
    assert p.observe(0.5) is PredicateValue.UNCONVERGED
    assert p.observe(1e-4) is PredicateValue.CONVERGED
    assert p.observe(None) is PredicateValue.UNDEFINED and str(p.value) == "-"
    assert p.observe(math.nan) is PredicateValue.UNDEFINED
    p.reset()
    assert p.value is PredicateValue.UNKNOWN


def test_stall_above_tolerance_counts_as_converged_after_min_samples():
    p = ConvergencePredicate(
        phi_tolerance=1e-6, rate_tolerance=1e-4, min_samples=4, filter_coefficient=0.5
    )
    values = [p.observe(0.2) for _ in range(3)]
    assert values == [PredicateValue.UNCONVERGED] * 3
    assert p.observe(0.2) is PredicateValue.CONVERGED


def test_filtered_rate_smooths_a_single_flat_step():
    p = ConvergencePredicate(
        phi_tolerance=0.0, rate_tolerance=1e-3, min_samples=2, filter_coefficient=0.2
    )
    for phi in (1.0, 0.8, 0.6, 0.4):
        p.observe(phi)
    assert p.observe(0.4) is PredicateValue.UNCONVERGED  # one flat step is not enough
    assert abs(p.filtered_rate) > 1e-3


@pytest.mark.parametrize(
    "kwargs",
    [
        {"phi_tolerance": -1},
        {"rate_tolerance": -1},
        {"filter_coefficient": 0.0},
        {"filter_coefficient": 1.5},
        {"min_samples": 0},
    ],
)
def test_bad_parameters(kwargs):
    with pytest.raises(InvalidParameterError):
        ConvergencePredicate(**kwargs)


def test_state_bits():
    values = [
        PredicateValue.CONVERGED,
        PredicateValue.UNCONVERGED,
        PredicateValue.UNKNOWN,
        PredicateValue.UNDEFINED,
        PredicateValue.CONVERGED,
    ]
    assert state_bits(values) == (1, 0, 0, 0, 1)
