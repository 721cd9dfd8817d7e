"""Linear test plants: sigma = A tau + b, with the context being tau itself."""

from __future__ import annotations

import numpy as np

from dexmo.basis import Controller, ControlResource, QuadraticPotential, SensorResource


def linear_sensor(
    name: str, a: np.ndarray, b: np.ndarray, control: ControlResource
) -> SensorResource:
    return SensorResource(name, a.shape[0], lambda tau: a @ tau + b, {control.name: lambda _tau: a})


def linear_controller(
    name: str,
    a: np.ndarray,
    b: np.ndarray,
    ref: np.ndarray,
    control: ControlResource,
    gain: float = 1.0,
) -> Controller:
    return Controller(
        name, QuadraticPotential(), linear_sensor(name, a, b, control), control, ref, gain=gain
    )


def control(n: int) -> ControlResource:
    return ControlResource("q", tuple(f"q{i}" for i in range(n)))
