"""Fig. 8: cumulative translation (a) and rotation (b) against number of actions for the learned
concurrent policy, the learned single-controller policy and a random policy (mean of 10)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

from dexmo.atomic import atomic_path

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.learn.experiment import Trace  # noqa: E402


def mean_curve(traces: list[Trace], which: str) -> np.ndarray:
    curve: np.ndarray = np.mean([getattr(t, which) for t in traces], axis=0)
    return curve


def draw_gait_comparison(
    forward: dict[str, list[float]], rotation: dict[str, list[float]], path: Path
) -> Path:
    """``forward``/``rotation`` map a curve name to its cumulative values per action."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 5.0))
    for ax, curves, ylabel, title in (
        (axes[0], forward, "cumulative forward translation [m]", "(a) forward task"),
        (axes[1], rotation, "cumulative clockwise rotation [rad]", "(b) rotate task"),
    ):
        for k, (name, values) in enumerate(curves.items()):
            # curves after the first three (the paper's) are another learner's: dashed
            style = "-" if k < 3 else "--"
            ax.plot(np.arange(1, len(values) + 1), values, style, label=name)
        ax.set_xlabel("number of actions")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    # one legend below both panels, where it covers no curve
    handles, labels = axes[0].get_legend_handles_labels()
    columns = min(len(labels), 3)
    rows = -(-len(labels) // columns)
    fig.legend(handles, labels, loc="lower center", ncol=columns, frameon=False)
    fig.tight_layout(rect=(0.0, 0.06 * rows + 0.02, 1.0, 1.0))
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
    return path
