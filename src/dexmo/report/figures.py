"""Write the Fig. 6, 7 and 8 reproductions and return their end values."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dexmo.learn.runner import Summary, learn_all, random_policy_traces
from dexmo.report.gait_comparison import draw_gait_comparison, mean_curve
from dexmo.report.policy_graph import draw_policy_graph


def write_figures(
    out: Path, learned: dict[tuple[str, bool], Summary], seed: int = 0
) -> dict[str, Any]:
    """Draw Fig. 6 and 7 from the first run of each concurrent summary, and Fig. 8 from the
    learned policies with and without concurrency (mean over the runs) beside a random policy
    (mean of 10 trials, concurrent actions allowed, as in the paper)."""
    first = {key: summary.results[0].greedy_trace for key, summary in learned.items()}
    runs = {key: [r.greedy_trace for r in summary.results] for key, summary in learned.items()}
    n = len(runs[("forward", True)])
    files = {
        "fig6": draw_policy_graph(
            first[("forward", True)],
            "Fig. 6 reproduction: learned forward policy",
            out / "fig6_forward_policy.svg",
        ),
        "fig7": draw_policy_graph(
            first[("rotate", True)],
            "Fig. 7 reproduction: learned rotate policy",
            out / "fig7_rotate_policy.svg",
        ),
    }
    randoms = random_policy_traces(10, seed)
    forward = {
        f"learned, concurrent (mean of {n})": list(mean_curve(runs[("forward", True)], "forward")),
        f"learned, single controllers (mean of {n})": list(
            mean_curve(runs[("forward", False)], "forward")
        ),
        "random (mean of 10)": list(mean_curve(randoms, "forward")),
    }
    rotation = {
        f"learned, concurrent (mean of {n})": list(mean_curve(runs[("rotate", True)], "rotation")),
        f"learned, single controllers (mean of {n})": list(
            mean_curve(runs[("rotate", False)], "rotation")
        ),
        "random (mean of 10)": list(mean_curve(randoms, "rotation")),
    }
    files["fig8"] = draw_gait_comparison(forward, rotation, out / "fig8_gait_comparison.png")
    return {
        "files": {k: v.name for k, v in files.items()},
        "fig8_end_values": {
            "forward_m": {k: float(v[-1]) for k, v in forward.items()},
            "rotation_rad": {k: float(v[-1]) for k, v in rotation.items()},
        },
    }


def write_figures_for_seed(out: Path, seed: int = 0) -> dict[str, Any]:
    """Learn each configuration once with ``seed`` and draw the figures."""
    return write_figures(out, learn_all(1, seed), seed)
