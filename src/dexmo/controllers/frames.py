"""The base frame of Fig. 4, defined once: origin at the axle midpoint, ``x`` to the robot's
right, ``y`` forward. A frame is given by its origin and its forward unit vector on the floor,
so either plant's heading convention works."""

from __future__ import annotations

import math

import numpy as np


def forward_axis(heading: float) -> tuple[float, float]:
    """Forward unit vector of a heading measured counter-clockwise from the world ``x`` axis."""
    return (math.cos(heading), math.sin(heading))


def to_base(
    point: np.ndarray, origin: np.ndarray | tuple[float, float], forward: tuple[float, float]
) -> np.ndarray:
    """World floor point -> base frame ``(right, forward)``."""
    dx, dy = float(point[0]) - float(origin[0]), float(point[1]) - float(origin[1])
    fx, fy = forward
    return np.array([dx * fy - dy * fx, dx * fx + dy * fy])


def to_world(
    point: np.ndarray, origin: np.ndarray | tuple[float, float], forward: tuple[float, float]
) -> np.ndarray:
    """Base-frame point ``(right, forward)`` -> world floor point (inverse of :func:`to_base`)."""
    r, f = float(point[0]), float(point[1])
    fx, fy = forward
    return np.array([float(origin[0]) + r * fy + f * fx, float(origin[1]) - r * fx + f * fy])
