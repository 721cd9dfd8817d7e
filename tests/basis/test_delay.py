import numpy as np
import pytest

from dexmo.basis import InvalidParameterError, delay_compensated_gain


def test_no_delay_keeps_the_gain_and_one_period_halves_it():
    assert delay_compensated_gain(0.5, 0.0) == 0.5
    assert delay_compensated_gain(0.5, 1.0) == pytest.approx(0.25)
    assert delay_compensated_gain(0.5, 1.5) == pytest.approx(0.2)


def test_one_period_of_delay_keeps_the_undelayed_pole():
    # e[k+1] = e[k] - g e[k-1]: at g = 0.25 a double pole at 0.5, where the undelayed loop
    # e[k+1] = (1 - g) e[k] has its pole at g = 0.5; g = 0.5 itself rings at sqrt(0.5)
    g = delay_compensated_gain(0.5, 1.0)
    assert np.abs(np.roots([1.0, -1.0, g])) == pytest.approx([0.5, 0.5])
    assert np.abs(np.roots([1.0, -1.0, 0.5])) == pytest.approx([0.5**0.5] * 2)


def test_a_delayed_loop_converges_faster_with_the_compensated_gain():
    def settle(gain: float) -> int:
        e, history = 1.0, [1.0]  # the error the controller read one period ago
        for k in range(200):
            e, history = e - gain * history[-1], [e]
            if k > 2 and abs(e) < 1e-3 and abs(history[-1]) < 1e-3:
                return k
        return 200

    assert settle(delay_compensated_gain(0.9, 1.0)) < settle(0.9) / 2


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_a_bad_delay_is_named(bad):
    with pytest.raises(InvalidParameterError, match="delay_periods"):
        delay_compensated_gain(0.5, bad)
