"""The arm drives' static torques along a learned gait cycle, with and without the inertial reel
(Sec. IV, Fig. 9), beside each drive's continuous rating."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.analysis.gait import GaitAnalysis  # noqa: E402
from dexmo.report.style import save_figure  # noqa: E402
from dexmo.ubot.mjcf import ARM_JOINTS  # noqa: E402


def torque_figure(analyses: list[GaitAnalysis], path: Path, side: str = "left") -> Path:
    """One panel per arm joint of ``side``: |static torque| held over each action of the cycle
    (a step plot, the action's time on the axis), one line per analysis (reel weight), and the
    drive's continuous rating dashed."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for ax, joint in zip(axes.flat, ARM_JOINTS, strict=True):
        name = f"{side}_{joint}"
        for analysis in analyses:
            seconds = [c["seconds"] for c in analysis.configurations]
            torque = [abs(c["torques_nm"][name]) for c in analysis.configurations]
            edges = np.concatenate([[0.0], np.cumsum(seconds)])
            ax.stairs(torque, edges, label=f"reel {analysis.reel_kg:g} kg", linewidth=1.8)
        rating = next(j for j in analyses[0].joints if j.name == name).continuous_rating_nm
        ax.axhline(rating, linestyle="--", color="0.4", label="continuous rating")
        ax.set_title(name.replace("_", " "))
        ax.set_ylabel("|static torque| [N m]")
        ax.grid(alpha=0.3)
    labels = [c["action"] for c in analyses[0].configurations]
    for ax in axes[1]:
        ax.set_xlabel(f"time in one gait cycle [s] (actions {' '.join(labels)})")
    handles, names = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=len(names), frameon=False)
    fig.suptitle(f"{analyses[0].task} gait: static arm torques per action")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 0.97))
    return save_figure(fig, path, dpi=110)
