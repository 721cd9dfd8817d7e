"""Each terrain demonstration of issue 32 beside the flat-floor ZMP stabilizer on the same
ground: stances held, forward walks in physics, and the gaits learned on the quasi-static plant
(:func:`dexmo.analysis.terrain.terrain_summary` and
:func:`~dexmo.analysis.terrain.quasistatic_terrain_learning`, as ``results.json`` holds them)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.report.style import save_figure  # noqa: E402

COLOURS = {"zmp": "tab:orange", "moment_residual": "tab:blue"}
NAMES = {"zmp": "ZMP (the paper's)", "moment_residual": "moment residual"}


def _panels(data: dict[str, Any]) -> list[tuple[str, list[str], dict[str, list[float]]]]:
    """``(title, terrains, {stabilizer: fractions})`` per panel."""
    terrains = list(data["terrains"])
    n_stance, n_walk = len(data["stance_seeds"]), len(data["walk_seeds"])
    stances: dict[str, list[float]] = {}
    walks: dict[str, list[float]] = {}
    for stabilizer in NAMES:
        stances[stabilizer] = [
            sum(data["terrains"][t][stabilizer]["stances_held"].values())
            / (n_stance * len(data["terrains"][t][stabilizer]["stances_held"]))
            for t in terrains
        ]
        walks[stabilizer] = [
            data["terrains"][t][stabilizer]["walks_succeeded"] / n_walk for t in terrains
        ]
    panels = [
        (f"stances held 5 s ({n_stance} seeds each)", terrains, stances),
        (f"forward walks in physics ({n_walk} seeds)", terrains, walks),
    ]
    learning = data.get("quasistatic_learning")
    if learning:
        learned = list(learning["terrains"])
        n = len(learning["seeds"])
        rotate = {
            st: [learning["terrains"][t][st]["rotate"]["succeeded"] / n for t in learned]
            for st in NAMES
        }
        panels.append((f"rotate learned, quasi-static plant ({n} runs)", learned, rotate))
    return panels


def draw_terrain_outcomes(data: dict[str, Any], path: Path) -> Path:
    """Grouped bars, the ZMP stabilizer beside the moment-residual one on every terrain: the
    fraction of stances held, of forward walks that succeed, and of rotate gaits learned on the
    quasi-static plant that succeed (``data``: ``results.json``'s terrain section)."""
    panels = _panels(data)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), sharey=True)
    for ax, (title, terrains, values) in zip(np.atleast_1d(axes), panels, strict=True):
        x = np.arange(len(terrains))
        for i, (stabilizer, fractions) in enumerate(values.items()):
            offset = (i - 0.5) * 0.38
            bars = ax.bar(
                x + offset, fractions, 0.36, color=COLOURS[stabilizer], label=NAMES[stabilizer]
            )
            for bar, f in zip(bars, fractions, strict=True):
                ax.text(
                    bar.get_x() + bar.get_width() / 2,
                    f + 0.02,
                    f"{100 * f:.0f}",
                    ha="center",
                    fontsize=7,
                )
        ax.set_xticks(x, terrains, rotation=30, ha="right", fontsize=9)
        ax.set_ylim(0.0, 1.15)
        ax.set_title(title, fontsize=10)
    np.atleast_1d(axes)[0].set_ylabel("fraction that succeed (bars: %)")
    handles, labels = np.atleast_1d(axes)[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return save_figure(fig, path)
