"""The regions of static balance of Sec. V-B's moment-residual stabilizer, drawn beside the
flat-floor support polygon the ZMP stabilizer assumes (issue 32)."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.controllers.moment_residual import SurfaceContact, equilibrium_polygon  # noqa: E402
from dexmo.report.style import save_figure  # noqa: E402
from dexmo.ubot.support import convex_hull  # noqa: E402

UP = np.array([0.0, 0.0, 1.0])
WHEELS = [(0.15, 0.0), (-0.15, 0.0)]
"""Wheel contacts in the base frame of Fig. 4 (x to the right, y forward; m)."""


def scenes() -> dict[str, list[SurfaceContact]]:
    """Four stances, base frame: a tripod on the flat floor; the same tripod with its knuckle on
    a 5 cm block; a tripod whose left knuckle presses a wall 0.35 m to the left (at most 0.3
    of the robot's weight, friction 0.9); and a quadruped on a 5 degree ramp at friction 0.06,
    under tan 5 deg = 0.087."""

    def on_floor(points: list[tuple[float, float]], z: float = 0.0) -> list[SurfaceContact]:
        return [
            SurfaceContact(f"c{i}", np.array([x, y, z if i >= 2 else 0.0]), UP, 0.9)
            for i, (x, y) in enumerate(points)
        ]

    tripod = [*WHEELS, (0.08, 0.38)]
    slope = math.radians(5.0)
    normal = np.array([0.0, -math.sin(slope), math.cos(slope)])
    quadruped = [*WHEELS, (0.19, 0.38), (-0.19, 0.38)]
    wall = SurfaceContact("wall", np.array([-0.35, 0.3, 0.2]), np.array([1.0, 0.0, 0.0]), 0.9, 0.3)
    return {
        "tripod, flat floor": on_floor(tripod),
        "tripod, knuckle on a 5 cm block": on_floor(tripod, 0.05),
        "tripod, left knuckle on a wall": [*on_floor(tripod), wall],
        "quadruped, 5 deg ramp, friction 0.06": [
            SurfaceContact(f"c{i}", np.array([x, y, y * math.tan(slope)]), normal, 0.06)
            for i, (x, y) in enumerate(quadruped)
        ],
    }


def draw_balance_regions(path: Path) -> Path:
    """One panel per scene of :func:`scenes`: the contacts' floor projections, their convex
    hull (what the flat-floor ZMP stabilizer balances over) and the region of static balance
    (:func:`~dexmo.controllers.moment_residual.equilibrium_polygon`)."""
    items = list(scenes().items())
    fig, axes = plt.subplots(1, len(items), figsize=(12.0, 3.4), sharey=True)
    for ax, (title, contacts) in zip(axes, items, strict=True):
        points = [c.position[:2] for c in contacts]
        hull = convex_hull(points)
        ax.fill(*np.array(hull).T, color="0.85", label="hull of the contacts (ZMP)")
        region = equilibrium_polygon(contacts)
        if len(region) >= 3:
            closed = np.array([*region, region[0]])
            ax.plot(*closed.T, color="tab:blue", lw=2, label="static balance (moment residual)")
        else:
            ax.text(
                0.0, 0.15, "no balance anywhere:\nthe contacts slide", ha="center", color="tab:red"
            )
        xs, ys = np.array(points).T
        ax.plot(xs, ys, "ko", ms=4)
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(-0.45, 0.45)
        ax.set_ylim(-0.15, 0.45)
        ax.set_xlabel("x (m), to the robot's right")
    axes[0].set_ylabel("y (m), forward")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0.0, 0.08, 1.0, 1.0))
    return save_figure(fig, path)
