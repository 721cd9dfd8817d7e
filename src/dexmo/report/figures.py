"""Write the Fig. 6, 7 and 8 reproductions and return their end values."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dexmo.learn.runner import Summary, learn_all, random_policy_traces
from dexmo.report.gait_comparison import draw_gait_comparison, mean_curve
from dexmo.report.policy_graph import draw_policy_graph


def write_figures(
    out: Path,
    learned: dict[tuple[str, bool], Summary],
    seed: int = 0,
    also: tuple[str, dict[tuple[str, bool], Summary]] | None = None,
) -> dict[str, Any]:
    """Draw Fig. 6 and 7 from the first run of each concurrent summary, and Fig. 8 from the
    learned policies with and without concurrency (mean over the runs) beside a random policy
    (mean of 10 trials, concurrent actions allowed, as in the paper). ``also`` adds another
    learner's concurrent and single-controller curves to Fig. 8, dashed: ``(name, summaries)``."""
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
        f"Q-learning, concurrent (mean of {n})": list(
            mean_curve(runs[("forward", True)], "forward")
        ),
        f"Q-learning, single controllers (mean of {n})": list(
            mean_curve(runs[("forward", False)], "forward")
        ),
        "random (mean of 10)": list(mean_curve(randoms, "forward")),
    }
    rotation = {
        f"Q-learning, concurrent (mean of {n})": list(
            mean_curve(runs[("rotate", True)], "rotation")
        ),
        f"Q-learning, single controllers (mean of {n})": list(
            mean_curve(runs[("rotate", False)], "rotation")
        ),
        "random (mean of 10)": list(mean_curve(randoms, "rotation")),
    }
    end_values = {
        "forward_m": {k: float(v[-1]) for k, v in forward.items()},
        "rotation_rad": {k: float(v[-1]) for k, v in rotation.items()},
    }
    if also is not None:
        name, other = also
        for task, curves, which in (
            ("forward", forward, "forward"),
            ("rotate", rotation, "rotation"),
        ):
            for concurrency, kind in ((True, "concurrent"), (False, "single controllers")):
                traces = [r.greedy_trace for r in other[(task, concurrency)].results]
                curves[f"{name}, {kind} (mean of {len(traces)})"] = list(mean_curve(traces, which))
    files["fig8"] = draw_gait_comparison(forward, rotation, out / "fig8_gait_comparison.png")
    return {
        "files": {k: v.name for k, v in files.items()},
        "fig8_end_values": end_values,
    }


def write_figures_for_seed(out: Path, seed: int = 0) -> dict[str, Any]:
    """Learn each configuration once with ``seed`` and draw the figures."""
    return write_figures(out, learn_all(1, seed), seed)
