"""The first-order winding model of dexmo.analysis.thermal."""

import math

import pytest

from dexmo.analysis.thermal import NEAR_LIMIT, rms, simulate_cycles, step_temperature
from dexmo.ubot.params import DEFAULT_PARAMETERS as P

RATING = P.motor_rating("left_shoulder_pitch")
MOTORS = P.motors


def test_the_continuous_rating_settles_exactly_at_the_winding_limit():
    t = step_temperature(MOTORS.ambient_c, RATING.continuous_nm, 1e6, RATING, MOTORS)
    assert t == pytest.approx(MOTORS.winding_limit_c)


def test_one_time_constant_covers_63_percent_of_the_rise():
    t = step_temperature(
        MOTORS.ambient_c, RATING.continuous_nm, RATING.thermal_time_constant_s, RATING, MOTORS
    )
    rise = MOTORS.winding_limit_c - MOTORS.ambient_c
    assert t - MOTORS.ambient_c == pytest.approx(rise * (1 - math.exp(-1)))


def test_rms_is_time_weighted():
    assert rms([(1.0, 3.0), (3.0, 1.0)]) == pytest.approx(math.sqrt((9 + 3) / 4))
    with pytest.raises(ValueError, match="positive total duration"):
        rms([(0.0, 1.0)])


def test_a_cycle_at_the_rating_reaches_the_near_limit_and_one_below_never_does():
    at = simulate_cycles([(2.0, RATING.continuous_nm)], 10, RATING, MOTORS)
    assert at.thermal_fraction == pytest.approx(1.0)
    assert at.near_limit and at.cycles_to_near_limit is not None
    # about T_th ln(1 / (1 - 0.8)) = 48 s of 2 s cycles
    assert at.cycles_to_near_limit == pytest.approx(
        RATING.thermal_time_constant_s * math.log(1 / (1 - NEAR_LIMIT)) / 2.0, abs=1
    )
    below = simulate_cycles([(2.0, 0.5 * RATING.continuous_nm)], 10, RATING, MOTORS)
    assert not below.near_limit and below.cycles_to_near_limit is None
    assert below.steady_winding_c == pytest.approx(MOTORS.ambient_c + 0.25 * 100.0)
