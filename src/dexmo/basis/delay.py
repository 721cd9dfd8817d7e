"""A controller's step size when its commands act late (an actuation delay).

A basis controller (Sec. II) descends its potential by a fraction ``g`` of the error it reads
each control period. If its commands act ``d`` periods late, it reads the error from before its
last ``d`` corrections, and a gain that converges promptly rings or diverges: with ``d = 1`` the
error obeys ``e[k+1] = e[k] - g e[k-1]``, whose poles (the roots of ``z^2 - z + g``) have
modulus ``sqrt(g)`` for ``g > 1/4``. :func:`delay_compensated_gain` scales the gain by
``1 / (1 + d)``: for ``d = 1`` it turns the undelayed loop's pole ``1 - g`` at ``g = 1/2`` into
a double pole at the same place.
"""

from __future__ import annotations

import math

from dexmo.basis.exceptions import InvalidParameterError


def delay_compensated_gain(gain: float, delay_periods: float) -> float:
    """``gain / (1 + delay_periods)``: the step size of a controller whose commands act
    ``delay_periods`` control periods late (module docstring); ``gain`` itself without a delay."""
    if not (math.isfinite(delay_periods) and delay_periods >= 0.0):
        raise InvalidParameterError(
            f"delay_compensated_gain: delay_periods must be finite and >= 0, got {delay_periods}"
        )
    return gain / (1.0 + delay_periods)
