"""A tripod braced on a wall (Sec. V-B's "leaning on a wall", issue 32), drawn from one physics
run (:func:`dexmo.analysis.terrain.braced_run`): the robot at the end of its 5 s hold, the
floor tripod's support polygon beside the region of static balance the brace adds, and the
brace's force and slide over the hold."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.analysis.terrain import BracedRun  # noqa: E402
from dexmo.controllers.brace_endpoint import BRACE_LOAD  # noqa: E402
from dexmo.plants.mujoco.checks import SLIP_LIMIT  # noqa: E402
from dexmo.report.style import save_figure  # noqa: E402
from dexmo.ubot.support import convex_hull  # noqa: E402


def draw_braced_tripod(run: BracedRun, path: Path, title: str = "") -> Path:
    """Three panels of ``run`` (module docstring); the first only if it has an image."""
    panels = 3 if run.image is not None else 2
    fig, axes = plt.subplots(1, panels, figsize=(4.2 * panels, 4.4))
    axes = list(np.atleast_1d(axes))
    if run.image is not None:
        image_ax = axes.pop(0)
        image_ax.imshow(run.image)
        image_ax.set_axis_off()
        image_ax.set_title("the end of the hold (front camera)", fontsize=10)
    region_ax, trace_ax = axes
    floor = np.array(convex_hull(run.floor_polygon))
    region_ax.fill(*floor.T, color="0.85", label="floor tripod (wheels, right knuckle)")
    if len(run.braced_region) >= 3:
        closed = np.array([*run.braced_region, run.braced_region[0]])
        region_ax.plot(*closed.T, color="tab:blue", lw=2, label="static balance with the brace")
    region_ax.plot(*run.com[:2], "k+", ms=10, mew=2, label="COM")
    region_ax.plot(run.touch[0], run.touch[1], "o", color="tab:orange", label="brace (on the wall)")
    wall_y = run.touch[1] + 0.025
    region_ax.axhline(wall_y, color="0.3", lw=3)
    region_ax.text(0.3, wall_y - 0.035, "wall", fontsize=9)
    region_ax.set_aspect("equal")
    region_ax.set_xlabel("x (m), forward")
    region_ax.set_ylabel("y (m), left")
    region_ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    region_ax.set_title("where the robot can balance", fontsize=10)
    t, force, slide = (np.array(v) for v in zip(*run.trace, strict=True))
    trace_ax.plot(t, force, color="tab:orange", label="brace force (N)")
    trace_ax.axhline(BRACE_LOAD, color="tab:orange", ls=":", lw=1)
    trace_ax.set_xlabel("time in the hold (s)")
    trace_ax.set_ylabel("normal force on the wall (N)")
    slide_ax = trace_ax.twinx()
    slide_ax.plot(t, slide * 100, color="tab:purple", label="brace slide (cm)")
    slide_ax.axhline(SLIP_LIMIT * 100, color="tab:purple", ls=":", lw=1)
    slide_ax.set_ylabel("slide on the wall (cm)")
    slide_ax.set_ylim(0.0, SLIP_LIMIT * 100 * 1.3)
    trace_ax.set_ylim(0.0, BRACE_LOAD * 1.6)
    lines = trace_ax.get_lines()[:1] + slide_ax.get_lines()[:1]
    trace_ax.legend(lines, [str(line.get_label()) for line in lines], fontsize=8, loc="lower right")
    trace_ax.set_title("held" if run.success else f"failed: {run.note[:40]}", fontsize=10)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return save_figure(fig, path)
