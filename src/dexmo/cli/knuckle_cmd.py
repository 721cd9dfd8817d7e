"""``dexmo states``, ``dexmo learn`` and ``dexmo figures``: the knuckle-walking MDP (Sec. IV)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from dexmo.cli.choices import EPISODE_LENGTH, LEARNERS, RULES, TASKS
from dexmo.cli.limits import MAX_RUNS
from dexmo.cli.paths import check_output_dir, check_output_file, fail

if TYPE_CHECKING:
    from collections.abc import Callable

    from dexmo.knuckle.transitions import TransitionRules
    from dexmo.learn.runner import Summary


def _rules(name: str) -> TransitionRules:
    """The named transition rules, or exit 2 naming the choices."""
    from dexmo.knuckle.transitions import get_rules

    try:
        return get_rules(name)
    except ValueError as exc:
        raise fail(str(exc)) from None


def states(
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    no_concurrency: bool = typer.Option(False, "--no-concurrency", help="Single controllers only."),
    rules: str = typer.Option(
        "stepping", help=f"Transition rules: {', '.join(RULES)} (dexmo.knuckle.transitions)."
    ),
) -> None:
    """Allowable actions, reachable states and valid transitions (Sec. IV-B)."""
    from dexmo.knuckle.reachability import (
        PAPER_ALLOWABLE_ACTIONS,
        PAPER_REACHABLE_STATES,
        KnuckleMDP,
    )
    from dexmo.knuckle.transitions import PAPER_COUNT_RULES

    chosen = _rules(rules)
    mdp = KnuckleMDP(rules=chosen, concurrency=not no_concurrency)
    paper_variant = KnuckleMDP(rules=PAPER_COUNT_RULES, concurrency=not no_concurrency)
    data = {
        "rules": rules,
        **mdp.summary(),
        "valid_pairs": len(mdp.transitions),
        "paper": {
            "allowable_actions": PAPER_ALLOWABLE_ACTIONS,
            "reachable_states": PAPER_REACHABLE_STATES,
        },
        "forward_cycle": mdp.has_cycle_with(4),
        "clockwise_cycle": mdp.has_cycle_with(6),
        "paper_count_rules": {
            **paper_variant.summary(),
            "forward_cycle": paper_variant.has_cycle_with(4),
        },
        "actions": [a.label for a in mdp.actions],
    }
    if as_json:
        typer.echo(json.dumps(data))
        return
    for key in ("rules", "allowable_actions", "reachable_states", "valid_pairs"):
        typer.echo(f"{key:<18} {data[key]}")
    typer.echo(f"actions: {' '.join(data['actions'])}")  # type: ignore[arg-type]


def learn_cmd(
    task: str = typer.Option("forward", help=f"One of: {', '.join(TASKS)}."),
    runs: int = typer.Option(10, min=1, max=MAX_RUNS, help="Independent experiments."),
    seed: int = typer.Option(0, min=0, help="Seed of the first experiment (then seed+1, ...)."),
    no_concurrency: bool = typer.Option(False, "--no-concurrency", help="Single controllers only."),
    steps: int = typer.Option(0, min=0, help="Learn exactly N steps (0: stop at convergence)."),
    episode_length: int = typer.Option(
        EPISODE_LENGTH,
        min=0,
        help="Restart from the stable quadruped every N steps (0: one continuing episode).",
    ),
    learner: str = typer.Option(
        "q", help=f"Learner: {', '.join(LEARNERS)} (q: the paper's Q-learning)."
    ),
    rules: str = typer.Option(
        "stepping", help=f"Transition rules: {', '.join(RULES)} (dexmo.knuckle.transitions)."
    ),
    plant: str = typer.Option(
        "quasistatic", help="quasistatic (geometric, fast) or mujoco (physics, Sec. IV's robot)."
    ),
    reel_kg: float = typer.Option(
        0.0, "--reel-kg", min=0.0, help="Weight (kg) the inertial reel of Fig. 9 carries (mujoco)."
    ),
    save_policy: Path | None = typer.Option(
        None, "--save-policy", help="Write the first run's greedy policy here (JSON, for walk)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """On-line learning (Sec. IV-C) on the quasi-static plant or in physics, Q-learning or
    model-based.

    ``--learner q`` is the paper's Q-learning; dyna, prioritized and rmax learn a model on-line
    (dexmo.learn.model_based). ``--plant mujoco`` learns on the simulated uBot-5, falls
    included (each is penalized and followed by a reset)."""
    if task not in TASKS:
        typer.echo(f"error: unknown task {task!r}; choose one of {', '.join(TASKS)}", err=True)
        raise typer.Exit(2)
    if learner not in LEARNERS:
        typer.echo(
            f"error: unknown learner {learner!r}; choose one of {', '.join(LEARNERS)}", err=True
        )
        raise typer.Exit(2)
    from dexmo.cli.plant_choice import check_plant, plant_factory

    check_plant(plant, reel_kg)
    if save_policy is not None:
        check_output_file(save_policy, "--save-policy", (".json",))
    from dexmo.learn.runner import run_experiments

    chosen = _rules(rules)
    factory = plant_factory(plant, chosen, reel_kg)

    def learn_runs(on_step: Callable[[int], None] | None) -> Summary:
        return run_experiments(
            task,
            runs,
            seed,
            concurrency=not no_concurrency,
            steps=steps or None,
            episode_length=episode_length or None,
            learner=learner,
            plant=factory,
            on_step=on_step,
        )

    if as_json:  # no bar: nothing to advance at every step
        summary = learn_runs(None)
    else:
        from rich.progress import Progress

        with Progress(transient=True) as progress:
            bar = progress.add_task(f"learning {task} ({learner}) on the {plant} plant", total=None)
            summary = learn_runs(lambda _step: progress.advance(bar))
    if save_policy is not None:
        from dexmo.knuckle.reachability import KnuckleMDP
        from dexmo.learn.policy_file import PolicyFile

        mdp = KnuckleMDP(rules=chosen, concurrency=not no_concurrency)
        PolicyFile.from_result(summary.results[0], mdp).write(save_policy)
    data = summary.to_dict()
    if as_json:
        typer.echo(json.dumps(data))
        return
    typer.echo(
        f"{task} ({learner}, {plant} plant): {data['mean']:.1f} ± {data['std']:.1f} steps "
        f"(paper: {data['paper_mean']}); "
        f"{sum(data['succeeded'])}/{runs} policies succeed ({data['success_criterion']}); "
        f"{sum(data['falls'])} falls while learning"
    )
    for s, n, t, r, ok in zip(
        data["seeds"],
        data["convergence_steps"],
        data["greedy_translation_m"],
        data["greedy_rotation_rad"],
        data["succeeded"],
        strict=True,
    ):
        verdict = "succeeds" if ok else "FAILS"
        typer.echo(f"  seed {s}: {n:5d} steps, greedy policy: {t:+.3f} m, {r:+.3f} rad, {verdict}")


def figures(
    out: Path = typer.Option(Path("figures"), help="Output directory."),
    seed: int = typer.Option(0, min=0, help="Seed."),
) -> None:
    """Write the Fig. 6, 7 and 8 reproductions."""
    check_output_dir(out, "--out")
    from dexmo.report.figures import write_figures_for_seed

    result = write_figures_for_seed(out, seed)
    for name, path in result["files"].items():
        typer.echo(f"{name}: {out / path}")


def register(app: typer.Typer) -> None:
    app.command("states")(states)
    app.command("learn")(learn_cmd)
    app.command("figures")(figures)
