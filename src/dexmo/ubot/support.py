"""Support polygons on the floor: convex hull of contact points and the stability margin of a
point (the COM projection) inside it. Pure NumPy; used by the quasi-static plant and by the
postural controllers in physics."""

from __future__ import annotations

import math

import numpy as np

Point = tuple[float, float]


def _hull(points: list[np.ndarray]) -> list[Point]:
    """Counter-clockwise convex hull of a few 2-D points (monotone chain), as float pairs."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(pts) < 3:
        return pts

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def convex_hull(points: list[np.ndarray]) -> list[np.ndarray]:
    """Counter-clockwise convex hull of a few 2-D points (monotone chain)."""
    return [np.array(p) for p in _hull(points)]


def _inward_half_planes(hull: list[Point]) -> list[tuple[float, float, float]]:
    """Each edge of a counter-clockwise hull as ``(nx, ny, c)``: the unit inward normal and the
    offset with which a point's distance inside that edge is ``nx * x + ny * y - c``."""
    planes = []
    for (ax, ay), (bx, by) in zip(hull, hull[1:] + hull[:1], strict=True):
        ex, ey = bx - ax, by - ay
        norm = math.hypot(ex, ey)
        nx, ny = -ey / norm, ex / norm
        planes.append((nx, ny, nx * ax + ny * ay))
    return planes


def stability_margin(point: np.ndarray, support: list[np.ndarray]) -> float:
    """Signed distance from ``point`` to the edge of the support polygon (positive inside)."""
    hull = _hull(support)
    if len(hull) < 3:
        return -math.inf
    px, py = float(point[0]), float(point[1])
    return min(nx * px + ny * py - c for nx, ny, c in _inward_half_planes(hull))


def nearest_safe_point(point: np.ndarray, support: list[np.ndarray], margin: float) -> np.ndarray:
    """The point nearest ``point`` whose stability margin in ``support`` is at least ``margin``.

    The polygon shrunk by ``margin`` is the intersection of its edges' inward half-planes moved
    in by ``margin``; the nearest point of it is ``point`` itself, its projection on one moved
    edge, or a vertex where two moved edges meet. Raises ``ValueError`` if the polygon is too
    small to hold any point ``margin`` from its edges."""
    hull = _hull(support)
    if len(hull) < 3:
        raise ValueError(f"nearest_safe_point: the support has {len(hull)} distinct points")
    # the moved edges: a point is safe when nx * x + ny * y >= c for every one
    planes = [(nx, ny, c + margin) for nx, ny, c in _inward_half_planes(hull)]

    def feasible(x: float, y: float) -> bool:
        return all(nx * x + ny * y >= c - 1e-12 for nx, ny, c in planes)

    px, py = float(point[0]), float(point[1])
    if feasible(px, py):
        return np.array([px, py])
    candidates = []
    for nx, ny, c in planes:
        d = c - (nx * px + ny * py)
        candidates.append((px + d * nx, py + d * ny))
    for i, (n1x, n1y, c1) in enumerate(planes):
        for n2x, n2y, c2 in planes[i + 1 :]:
            det = n1x * n2y - n1y * n2x
            if abs(det) > 1e-12:
                candidates.append(((c1 * n2y - c2 * n1y) / det, (n1x * c2 - n2x * c1) / det))
    best = min(
        (q for q in candidates if feasible(*q)),
        key=lambda q: (q[0] - px) ** 2 + (q[1] - py) ** 2,
        default=None,
    )
    if best is None:
        raise ValueError(
            f"nearest_safe_point: no point of the support is {margin} m from its edges"
        )
    return np.array(best)


def gravity_frame(up: np.ndarray) -> np.ndarray:
    """The rotation from a floor frame to a frame whose z is ``up`` (the unit vector against
    gravity, in the floor frame), its x as near the floor's x as it can be: identity under
    level gravity."""
    u = np.asarray(up, dtype=float).reshape(3)
    u = u / float(np.linalg.norm(u))
    x = np.array([1.0, 0.0, 0.0]) - u[0] * u
    x /= float(np.linalg.norm(x))
    return np.vstack([x, np.cross(u, x), u])


def to_floor(point: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Where the weight's line through the gravity-frame horizontal ``point`` meets the floor
    (z = 0 of the floor frame that ``rotation``, :func:`gravity_frame`, maps from): the floor
    point of a balance point."""
    back = np.asarray(rotation, dtype=float).T
    p = np.asarray(point, dtype=float)[:2]
    t = -float(back[2, :2] @ p) / float(back[2, 2])
    floor = back[:, :2] @ p + t * back[:, 2]
    return np.asarray(floor[:2], dtype=float)
