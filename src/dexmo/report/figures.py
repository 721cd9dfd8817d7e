"""Write the Fig. 6, 7 and 8 reproductions and return their end values."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dexmo.learn.experiment import Trace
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
    forward, rotation, end_values = fig8_curves(learned, randoms)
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


def fig8_curves(
    learned: dict[tuple[str, bool], Summary], randoms: list[Trace]
) -> tuple[dict[str, list[float]], dict[str, list[float]], dict[str, dict[str, float]]]:
    """Fig. 8's curves, forward and rotation: the learned greedy policies with and without
    concurrency (mean over the runs) beside a random policy, and their end values."""
    runs = {key: [r.greedy_trace for r in summary.results] for key, summary in learned.items()}
    curves: tuple[dict[str, list[float]], dict[str, list[float]]] = ({}, {})
    for (task, which), panel in zip(
        (("forward", "forward"), ("rotate", "rotation")), curves, strict=True
    ):
        for concurrency, kind in ((True, "concurrent"), (False, "single controllers")):
            traces = runs[(task, concurrency)]
            panel[f"Q-learning, {kind} (mean of {len(traces)})"] = list(mean_curve(traces, which))
        panel[f"random (mean of {len(randoms)})"] = list(mean_curve(randoms, which))
    forward, rotation = curves
    end_values = {
        "forward_m": {k: float(v[-1]) for k, v in forward.items()},
        "rotation_rad": {k: float(v[-1]) for k, v in rotation.items()},
    }
    return forward, rotation, end_values


def write_physics_fig8(
    out: Path, learned: dict[tuple[str, bool], Summary], randoms: list[Trace]
) -> dict[str, Any]:
    """Fig. 8 in physics: the policies learned on the MuJoCo plant and a random policy run
    there (``fig8_gait_comparison_mujoco.png``)."""
    forward, rotation, end_values = fig8_curves(learned, randoms)
    path = draw_gait_comparison(forward, rotation, out / "fig8_gait_comparison_mujoco.png")
    return {"file": path.name, "fig8_end_values": end_values}


def write_figures_for_seed(out: Path, seed: int = 0) -> dict[str, Any]:
    """Learn each configuration once with ``seed`` and draw the figures."""
    return write_figures(out, learn_all(1, seed), seed)
