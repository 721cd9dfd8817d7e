"""The paper's numbers beside dexmo's, one row per quantity, from a reproduction's results
(``results.json``): the report's table (:mod:`dexmo.report.html`) and the results page
(:mod:`dexmo.report.results_page`) both render these rows."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class ComparisonRow:
    """One quantity: the paper's value, dexmo's, whether that reproduces it (None: not a claim
    of the paper), and what to know about it."""

    quantity: str
    paper: str
    ours: str
    reproduced: bool | None
    note: str = ""


def _strictly_decreasing(values: list[float]) -> bool:
    return all(a > b for a, b in zip(values, values[1:], strict=False))


def successes(d: dict[str, Any]) -> str:
    return f"{sum(d['succeeded'])}/{len(d['succeeded'])}"


def mean_optimality(d: dict[str, Any]) -> float | None:
    """The mean optimality of a summary's runs (dexmo.learn.optimum), None where it has none."""
    values = [v for v in d.get("optimality") or () if v is not None]
    return sum(values) / len(values) if values else None


def _optimality_note(conc: dict[str, Any], single: dict[str, Any]) -> str:
    """``; optimality 0.51 (single controllers 0.99)``: each against its own action set's best."""
    a, b = mean_optimality(conc), mean_optimality(single)
    if a is None or b is None:
        return ""
    return f"; optimality {a:.2f} (single controllers {b:.2f}), each against its own best gait"


def _optimum_rows(results: dict[str, Any]) -> list[ComparisonRow]:
    """The best 50-action gait found on the quasi-static plant (dexmo optimal), per task."""
    optima = results.get("optimum")
    if not optima:
        return []
    rows = []
    for task, unit in (("forward", "m"), ("rotate", "rad")):
        conc, single = optima[f"{task}_concurrent"], optima[f"{task}_single"]
        rows.append(
            ComparisonRow(
                f"{task}: the best 50-action gait found (dexmo optimal), concurrent vs single",
                "not given",
                f"{conc['optimal_gain']:+.2f} / {single['optimal_gain']:+.2f} {unit}",
                None,
                f"returns {conc['optimal_return']:.2f} / {single['optimal_return']:.2f}, the "
                "yardstick of every optimality (each action set against its own); gaits "
                f"{' '.join(conc['cycle'])} / {' '.join(single['cycle'])}; beam width "
                f"{conc['width']}, a lower bound (no upper bound proven)",
            )
        )
    return rows


def _continuing_rows(results: dict[str, Any]) -> list[ComparisonRow]:
    """The other reading of the protocol: one continuing episode (dexmo.learn.experiment)."""
    continuing = results.get("knuckle_learning_continuing")
    if not continuing:
        return []
    rows = []
    for task in ("forward", "rotate"):
        conc, single = continuing[f"{task}_concurrent"], continuing[f"{task}_single"]
        rows.append(
            ComparisonRow(
                f"{task}: the same in one continuing episode",
                "",
                f"{conc['mean']:.1f} ± {conc['std']:.1f} steps",
                None,
                f"the other reading of the paper's 'single trial': the robot is never put back "
                f"in the quadruped; policies that succeed: concurrent {successes(conc)}, "
                f"single {successes(single)}",
            )
        )
    return rows


def _learning_rows(results: dict[str, Any]) -> list[ComparisonRow]:
    rows = []
    for key in ("forward_concurrent", "rotate_concurrent"):
        d = results["knuckle_learning"][key]
        single = results["knuckle_learning"][key.replace("concurrent", "single")]
        n = len(d["succeeded"])
        if key.startswith("forward"):
            verb, mean = "walk", f"{sum(d['greedy_translation_m']) / n:+.2f} m"
        else:
            verb, mean = "turn in place", f"{sum(d['greedy_rotation_rad']) / n:+.2f} rad"
        ratio = d["mean"] / d["paper_mean"]
        rows.append(
            ComparisonRow(
                f"{d['task']}: steps to a fixed greedy policy (Sec. IV-C, {d['protocol']})",
                f"{d['paper_mean']}",
                f"{d['mean']:.1f} ± {d['std']:.1f} ({n} runs)",
                0.5 <= ratio <= 2.0,
                f"{ratio:.1f} times the paper's (within a factor of 2 counts as reproduced); "
                f"single controllers only: "
                f"{single['mean']:.0f} steps",
            )
        )
        figure = "Fig. 6" if key.startswith("forward") else "Fig. 7"
        rows.append(
            ComparisonRow(
                f"{d['task']}: the converged greedy policy does the task ({figure})",
                "yes",
                f"{successes(d)} {verb}, {mean} in 50 actions",
                sum(d["succeeded"]) == n,
                f"success = {d['success_criterion']}; single controllers only: {successes(single)}"
                + _optimality_note(d, single),
            )
        )
    return rows


def _learner_rows(results: dict[str, Any]) -> list[ComparisonRow]:
    """Learners beyond the paper (dexmo.learn.model_based): steps against the paper's."""
    learners = results.get("knuckle_learners")
    if not learners:
        return []
    rows = []
    for task in ("forward", "rotate"):
        runs = {k.removesuffix(f"_{task}"): d for k, d in learners.items() if d["task"] == task}
        best = min(runs, key=lambda k: runs[k]["mean"])
        d = runs[best]
        quality = mean_optimality(d)
        ratio = d["mean"] / d["paper_mean"]
        others = ", ".join(
            f"{name} {r['mean']:.0f} ({successes(r)})" for name, r in runs.items() if name != best
        )
        rows.append(
            ComparisonRow(
                f"{task}: steps to a fixed policy, best model-based learner ({best})",
                f"{d['paper_mean']} (Q-learning)",
                f"{d['mean']:.1f} ± {d['std']:.1f}, {successes(d)} succeed"
                + ("" if quality is None else f", optimality {quality:.2f}"),
                None,
                f"{ratio:.2f} times the paper's steps, learning its model on-line in the same "
                f"single trial (target 0.5); others: {others}",
            )
        )
    fig8 = results.get("fig8_best_learner")
    if fig8:
        name, ends, quality = fig8["learner"], fig8["end_values"], fig8["optimality"]
        for task, unit in (("forward", "m"), ("rotate", "rad")):
            conc, single = ends[f"{task}_concurrent"], ends[f"{task}_single"]
            rows.append(
                ComparisonRow(
                    f"Fig. 8 with the {name} learner: {task}, concurrent vs single after 50 "
                    "actions",
                    "concurrent > single",
                    f"{conc:+.2f} / {single:+.2f} {unit}",
                    conc > single,
                    f"optimality {quality[f'{task}_concurrent']:.2f} / "
                    f"{quality[f'{task}_single']:.2f}; it plans on the paper's transition model "
                    "and predicts an untried action's reward from its controllers "
                    "(dexmo.learn.structured)",
                )
            )
    return rows


def comparison_rows(results: dict[str, Any]) -> list[ComparisonRow]:
    """Every row of the paper-vs-dexmo table, in the report's order."""
    states = results["knuckle_states"]
    fig8 = results["figures"]["fig8_end_values"]
    return [
        ComparisonRow(
            "allowable actions (Sec. IV-B)",
            str(states["paper_allowable_actions"]),
            str(states["allowable_actions"]),
            states["allowable_actions"] == states["paper_allowable_actions"],
        ),
        ComparisonRow(
            "reachable states",
            str(states["paper_reachable_states"]),
            str(states["reachable_states"]),
            states["reachable_states"] == states["paper_reachable_states"],
            "dexmo's default rules, under which a gait walks (dexmo.knuckle.transitions); "
            f"{states.get('reachable_states_base_relative_rules', '?')} under dexmo's earlier "
            "base-relative rules",
        ),
        ComparisonRow("valid state-action pairs", "not given", str(states["transitions"]), None),
        *_optimum_rows(results),
        *_learning_rows(results),
        *_learner_rows(results),
        *_continuing_rows(results),
        *(
            ComparisonRow(
                f"Fig. 8{panel}: {what} after 50 actions, concurrent vs single vs random",
                "concurrent > single > random",
                " / ".join(f"{v:+.2f} {unit}" for v in fig8[key].values()),
                _strictly_decreasing(list(fig8[key].values())),
                ", ".join(fig8[key]),
            )
            for panel, what, key, unit in (
                ("a", "forward", "forward_m", "m"),
                ("b", "rotation", "rotation_rad", "rad"),
            )
        ),
    ]


PLANT_COLUMNS = (
    "task, actions",
    "paper steps",
    "quasi-static: steps",
    "succeed",
    "greedy, 50 actions (optimality)",
    "MuJoCo: steps",
    "succeed",
    "greedy, 50 actions (optimality)",
    "MuJoCo falls: learning / greedy",
)
"""The columns of :func:`plant_rows`."""


def plant_rows(results: dict[str, Any]) -> list[tuple[str, ...]]:
    """Sec. IV on both plants, one row per learning configuration (:data:`PLANT_COLUMNS`):
    steps to a fixed policy, successes and the greedy gait on each plant, and the falls in
    physics; ``–`` where the quasi-static plant has no such configuration."""
    physics = results["knuckle_physics"]
    pairs = [
        (key.replace("_", ", "), results["knuckle_learning"].get(key), mj)
        for key, mj in physics["learning"].items()
    ]
    for key, mj in physics.get("best_learner", {}).items():
        qs = results.get("knuckle_learners", {}).get(f"{mj['learner']}_{mj['task']}")
        pairs.append((f"{key.replace('_', ', ')} ({mj['learner']} learner)", qs, mj))
    rows = []
    for label, qs, mj in pairs:
        unit, values = (
            ("m", "greedy_translation_m")
            if mj["task"] == "forward"
            else ("rad", "greedy_rotation_rad")
        )
        cells = [label, str(mj["paper_mean"] or "–")]
        for d in (qs, mj):
            if d is None:
                cells += ["–", "–", "–"]
                continue
            mean_value = sum(d[values]) / len(d[values])
            quality = mean_optimality(d)
            cells += [
                f"{d['mean']:.1f} ± {d['std']:.1f} ({len(d['seeds'])} runs)",
                successes(d),
                f"{mean_value:+.2f} {unit}" + ("" if quality is None else f" ({quality:.2f})"),
            ]
        cells.append(f"{sum(mj['falls'])} / {sum(mj['greedy_falls'])}")
        rows.append(tuple(cells))
    return rows


def physics_fig8_text(results: dict[str, Any]) -> str:
    """Fig. 8 in physics in words: concurrent / single / random after 50 actions, per task."""
    ends = results["knuckle_physics"]["fig8"]["fig8_end_values"]
    return "; ".join(
        " / ".join(f"{v:+.2f}" for v in ends[k].values()) + f" {unit}"
        for k, unit in (("forward_m", "m"), ("rotation_rad", "rad"))
    )
