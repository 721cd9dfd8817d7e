"""Support polygons on the floor: convex hull of contact points and the stability margin of a
point (the COM projection) inside it. Pure NumPy; used by the quasi-static plant and by the
postural controllers in physics."""

from __future__ import annotations

import math

import numpy as np


def convex_hull(points: list[np.ndarray]) -> list[np.ndarray]:
    """Counter-clockwise convex hull of a few 2-D points (monotone chain)."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(pts) < 3:
        return [np.array(p) for p in pts]

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return [np.array(p) for p in lower[:-1] + upper[:-1]]


def stability_margin(point: np.ndarray, support: list[np.ndarray]) -> float:
    """Signed distance from ``point`` to the edge of the support polygon (positive inside)."""
    hull = convex_hull(support)
    if len(hull) < 3:
        return -math.inf
    margin = math.inf
    for a, b in zip(hull, hull[1:] + hull[:1], strict=True):
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / math.hypot(edge[0], edge[1])
        margin = min(margin, float(normal @ (point - a)))
    return margin
