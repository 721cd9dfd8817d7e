"""Fig. 8: cumulative translation (a) and rotation (b) against number of actions for the learned
concurrent policy, the learned single-controller policy and a random policy (mean of 10)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.learn.experiment import Trace  # noqa: E402
from dexmo.report.style import save_figure  # noqa: E402


def mean_curve(traces: list[Trace], which: str) -> np.ndarray:
    curve: np.ndarray = np.mean([getattr(t, which) for t in traces], axis=0)
    return curve


LINE_STYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D", "v", "P")


def coinciding(curves: dict[str, list[float]]) -> dict[str, str]:
    """For each curve equal to an earlier one (to 1e-9 at every action), that earlier curve's
    name: drawn one over the other, they would look like one."""
    same: dict[str, str] = {}
    names = list(curves)
    for k, name in enumerate(names):
        for earlier in names[:k]:
            a, b = np.asarray(curves[earlier]), np.asarray(curves[name])
            if a.shape == b.shape and np.allclose(a, b, rtol=0.0, atol=1e-9):
                same[name] = earlier
                break
    return same


def draw_gait_comparison(
    forward: dict[str, list[float]], rotation: dict[str, list[float]], path: Path
) -> Path:
    """``forward``/``rotation`` map a curve name to its cumulative values per action. Every curve
    has its own dashes and markers (offset along the curve), so that two curves that coincide
    both show, and a note in the panel names the curves that coincide."""
    with plt.rc_context({"font.size": 12}):
        fig, axes = plt.subplots(1, 2, figsize=(10, 5.6))
        for ax, curves, ylabel, title in (
            (axes[0], forward, "cumulative forward translation [m]", "(a) forward task"),
            (axes[1], rotation, "cumulative clockwise rotation [rad]", "(b) rotate task"),
        ):
            for k, (name, values) in enumerate(curves.items()):
                ax.plot(
                    np.arange(1, len(values) + 1),
                    values,
                    LINE_STYLES[k % len(LINE_STYLES)],
                    marker=MARKERS[k % len(MARKERS)],
                    markevery=(2 * k, 10),
                    markersize=6,
                    linewidth=2.4 - 0.3 * min(k, 4),
                    label=name,
                )
            notes = [f"{_short(a)} = {_short(b)}" for a, b in coinciding(curves).items()]
            if notes:
                ax.text(  # upper left: the curves rise from the lower left to the upper right
                    0.02,
                    0.97,
                    "coincide:\n" + "\n".join(notes),
                    transform=ax.transAxes,
                    ha="left",
                    va="top",
                    fontsize=10,
                    bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.9},
                )
            ax.set_xlabel("number of actions")
            ax.set_ylabel(ylabel)
            ax.set_title(title)
            ax.grid(alpha=0.3)
        # one legend below both panels, where it covers no curve
        handles, labels = axes[0].get_legend_handles_labels()
        columns = min(len(labels), 2)
        rows = -(-len(labels) // columns)
        fig.legend(handles, labels, loc="lower center", ncol=columns, frameon=False, fontsize=11)
        fig.tight_layout(rect=(0.0, 0.055 * rows + 0.02, 1.0, 1.0))
    return save_figure(fig, path)


def _short(name: str) -> str:
    """A curve's name without its "(mean of N)"."""
    return name.split(" (")[0]
