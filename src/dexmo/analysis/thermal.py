r"""A first-order thermal model of a drive's winding (Sec. IV: "two of the upper arm motors ...
approach their thermal limits").

The winding heats with its copper loss :math:`I^2R`, and :math:`I \propto \tau`; it cools
toward ambient with time constant :math:`T_{th}`:

.. math:: T_{th}\,\dot T = \Delta T_{max}\,(\tau/\tau_c)^2 - (T - T_{amb})

where :math:`\tau_c` is the drive's continuous rating, the torque at which the winding settles
exactly at its limit :math:`T_{amb} + \Delta T_{max}`. Over an interval of constant torque the
solution is exact, :math:`T(t) = T_{ss} + (T_0 - T_{ss})e^{-t/T_{th}}`. A torque history held
for its durations therefore settles, cycle after cycle, where the mean of
:math:`(\tau/\tau_c)^2` puts it: the thermal fraction :math:`\tau_{rms}/\tau_c` is 1 exactly at
the limit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from dexmo.ubot.params import MotorModel, MotorRating

NEAR_LIMIT = 0.8
"""A drive is near its thermal limit when its steady winding temperature rise over the gait is
at least this fraction of the allowed rise: ``thermal_fraction >= sqrt(0.8) = 0.89``."""

CYCLES_CAP = 10_000
"""How many gait cycles :func:`simulate_cycles` integrates at most looking for the limit."""


@dataclass(frozen=True)
class ThermalResult:
    rms_nm: float
    thermal_fraction: float
    """tau_rms / tau_continuous: 1 puts the winding exactly at its limit in steady state."""
    final_winding_c: float
    """Winding temperature after the cycles simulated (deg C), from ambient."""
    steady_winding_c: float
    """Where the winding settles after many cycles (deg C)."""
    cycles_to_near_limit: int | None
    """Gait cycles from ambient until the rise reaches :data:`NEAR_LIMIT` of the allowed one
    (None: never)."""

    @property
    def near_limit(self) -> bool:
        return self.thermal_fraction**2 >= NEAR_LIMIT


def rms(history: Sequence[tuple[float, float]]) -> float:
    """Time-weighted RMS of a ``(duration_s, torque_nm)`` history."""
    total = sum(t for t, _ in history)
    if total <= 0.0:
        raise ValueError("a torque history needs a positive total duration")
    return math.sqrt(sum(t * tau * tau for t, tau in history) / total)


def step_temperature(
    start_c: float, torque_nm: float, seconds: float, rating: MotorRating, motors: MotorModel
) -> float:
    """The winding temperature after ``seconds`` at constant ``torque_nm`` (module docstring)."""
    rise = motors.winding_limit_c - motors.ambient_c
    steady = motors.ambient_c + rise * (torque_nm / rating.continuous_nm) ** 2
    return steady + (start_c - steady) * math.exp(-seconds / rating.thermal_time_constant_s)


def simulate_cycles(
    cycle: Sequence[tuple[float, float]], cycles: int, rating: MotorRating, motors: MotorModel
) -> ThermalResult:
    """Run the ``(duration_s, torque_nm)`` gait ``cycle`` ``cycles`` times from ambient."""
    if cycles < 1:
        raise ValueError(f"cycles must be at least 1, got {cycles}")
    tau_rms = rms(cycle)
    fraction = tau_rms / rating.continuous_nm
    rise = motors.winding_limit_c - motors.ambient_c
    near = motors.ambient_c + NEAR_LIMIT * rise
    temperature = motors.ambient_c
    final = temperature
    reached: int | None = None
    for k in range(1, max(cycles, CYCLES_CAP if fraction**2 >= NEAR_LIMIT else cycles) + 1):
        for seconds, tau in cycle:
            temperature = step_temperature(temperature, tau, seconds, rating, motors)
        if k == cycles:
            final = temperature
        if reached is None and temperature >= near:
            reached = k
        if k >= cycles and (reached is not None or fraction**2 < NEAR_LIMIT):
            break
    return ThermalResult(
        rms_nm=tau_rms,
        thermal_fraction=fraction,
        final_winding_c=final,
        steady_winding_c=motors.ambient_c + rise * fraction**2,
        cycles_to_near_limit=reached,
    )
