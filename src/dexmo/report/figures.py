"""Write the Fig. 6, 7 and 8 reproductions and return their end values."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dexmo.learn.runner import random_policy_traces, run_experiments
from dexmo.report.gait_comparison import draw_gait_comparison, mean_curve
from dexmo.report.policy_graph import draw_policy_graph


def write_figures(out: Path, seed: int = 0, runs: int = 1) -> dict[str, Any]:
    """Learn each task with and without concurrency (``runs`` seeds, the first is drawn)."""
    learned = {}
    for task in ("forward", "rotate"):
        for concurrency in (True, False):
            summary = run_experiments(task, runs, seed, concurrency=concurrency)
            learned[(task, concurrency)] = summary.results[0]
    files = {
        "fig6": draw_policy_graph(
            learned[("forward", True)].greedy_trace,  # type: ignore[arg-type]
            "Fig. 6 reproduction: learned forward policy",
            out / "fig6_forward_policy.svg",
        ),
        "fig7": draw_policy_graph(
            learned[("rotate", True)].greedy_trace,  # type: ignore[arg-type]
            "Fig. 7 reproduction: learned rotate policy",
            out / "fig7_rotate_policy.svg",
        ),
    }
    randoms = random_policy_traces(10, seed)
    forward = {
        "learned, concurrent": learned[("forward", True)].greedy_trace.forward,  # type: ignore[union-attr]
        "learned, single controllers": learned[("forward", False)].greedy_trace.forward,  # type: ignore[union-attr]
        "random (mean of 10)": mean_curve(randoms, "forward"),
    }
    rotation = {
        "learned, concurrent": learned[("rotate", True)].greedy_trace.rotation,  # type: ignore[union-attr]
        "learned, single controllers": learned[("rotate", False)].greedy_trace.rotation,  # type: ignore[union-attr]
        "random (mean of 10)": mean_curve(randoms, "rotation"),
    }
    files["fig8"] = draw_gait_comparison(forward, rotation, out / "fig8_gait_comparison.png")  # type: ignore[arg-type]
    return {
        "files": {k: v.name for k, v in files.items()},
        "fig8_end_values": {
            "forward_m": {k: float(v[-1]) for k, v in forward.items()},
            "rotation_rad": {k: float(v[-1]) for k, v in rotation.items()},
        },
    }
