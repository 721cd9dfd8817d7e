"""``dexmo states``, ``dexmo learn`` and ``dexmo figures``: the knuckle-walking MDP (Sec. IV)."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from dexmo.cli.choices import EPISODE_LENGTH, LEARNERS, RULES, TASKS
from dexmo.cli.limits import MAX_RUNS, MAX_STEPS
from dexmo.cli.paths import (
    check_output_dir,
    check_output_file,
    interrupted_exit_code,
    interruption,
)
from dexmo.cli.plant_choice import RANDOMIZE_HELP, STABILIZER_HELP, TERRAIN_HELP, checked_rules

if TYPE_CHECKING:
    from collections.abc import Callable

    from dexmo.learn.runner import Summary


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

    chosen = checked_rules(rules)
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
    steps: int = typer.Option(
        0, min=0, max=MAX_STEPS, help="Learn exactly N steps (0: stop at convergence)."
    ),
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
    randomize: float = typer.Option(0.0, "--randomize", help=RANDOMIZE_HELP),
    terrain: str = typer.Option("flat", "--terrain", help=TERRAIN_HELP),
    stabilizer: str = typer.Option("auto", "--stabilizer", help=STABILIZER_HELP),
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
    from dexmo.cli.plant_choice import checked_plant

    choice = checked_plant(plant, reel_kg, randomize, terrain, stabilizer)
    if save_policy is not None:
        check_output_file(save_policy, "--save-policy", (".json",))
    from dexmo.learn.runner import run_experiments

    chosen = checked_rules(rules)
    factory = choice.factory(chosen)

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

    try:
        summary = _with_progress(
            learn_runs,
            f"learning {task} ({learner}) on the {plant} plant",
            runs * steps or None,
            to_stderr=as_json,
        )
    except BaseException as exc:  # Ctrl-C, or SIGTERM / SIGHUP (guarded)
        stop = interruption(exc)
        if stop is None:
            raise
        typer.echo("interrupted: the runs were stopped, nothing was written", err=True)
        raise typer.Exit(interrupted_exit_code(stop)) from None
    data = summary.to_dict()
    data["terrain"] = choice.terrain.spec
    data["stabilizer"] = choice.stabilizer
    # the numbers first: a policy file that cannot be written (a full disk) loses none of them
    if as_json:
        typer.echo(json.dumps(data))
    else:
        _print_learning(data, task, learner, plant, runs)
    if save_policy is not None:
        from dexmo.knuckle.reachability import KnuckleMDP
        from dexmo.learn.policy_file import PolicyFile

        mdp = KnuckleMDP(rules=chosen, concurrency=not no_concurrency)
        PolicyFile.from_result(summary.results[0], mdp).write(save_policy)


PROGRESS_EVERY = 64
"""Learning steps between two advances of the progress bar (an advance costs far more than a
quasi-static step)."""


def _with_progress(
    learn_runs: Callable[[Callable[[int], None] | None], Summary],
    label: str,
    total: int | None,
    *,
    to_stderr: bool,
) -> Summary:
    """``learn_runs(on_step)`` under a progress bar: on stdout, or with ``to_stderr`` (``--json``,
    whose stdout is the JSON) on stderr when it is a terminal, else no bar."""
    import sys

    from rich.console import Console
    from rich.progress import Progress

    if to_stderr and not sys.stderr.isatty():
        return learn_runs(None)
    console = Console(stderr=True) if to_stderr else None
    with Progress(transient=True, console=console) as progress:
        bar = progress.add_task(label, total=total)
        count = 0

        def advance(_step: int) -> None:
            nonlocal count
            count += 1
            if count % PROGRESS_EVERY == 0:
                progress.advance(bar, PROGRESS_EVERY)

        return learn_runs(advance)


def _print_learning(data: dict[str, Any], task: str, learner: str, plant: str, runs: int) -> None:
    typer.echo(
        f"{task} ({learner}, {plant} plant): {data['mean']:.1f} ± {data['std']:.1f} steps "
        f"(paper: {data['paper_mean']}); "
        f"{sum(data['succeeded'])}/{runs} policies succeed ({data['success_criterion']}); "
        f"{sum(data['falls'])} falls while learning"
    )
    if data["optimal_return"] is not None:
        typer.echo(
            f"  optimality: the greedy 50-action return over the quasi-static optimum's "
            f"({data['optimal_return']:.3f}, dexmo optimal)"
        )
    for s, n, t, r, opt, ok, why in zip(
        data["seeds"],
        data["convergence_steps"],
        data["greedy_translation_m"],
        data["greedy_rotation_rad"],
        data["optimality"],
        data["succeeded"],
        data["shortfall"],
        strict=True,
    ):
        verdict = "succeeds" if ok else f"FAILS ({why})"
        quality = "" if opt is None else f", optimality {opt:.2f}"
        typer.echo(
            f"  seed {s}: {n:5d} steps, greedy policy: {t:+.3f} m, {r:+.3f} rad{quality}, {verdict}"
        )


def figures(
    out: Path = typer.Option(Path("figures"), help="Output directory."),
    seed: int = typer.Option(0, min=0, help="Seed."),
) -> None:
    """Write the Fig. 6, 7 and 8 reproductions."""
    created = not out.exists()
    check_output_dir(out, "--out")
    from dexmo.atomic import WriteError
    from dexmo.report.figures import write_figures_for_seed

    try:
        result = write_figures_for_seed(out, seed)
    except (WriteError, KeyboardInterrupt):
        if created:  # a directory this command made and could not fill goes again
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    for name, path in result["files"].items():
        typer.echo(f"{name}: {out / path}")


def register(app: typer.Typer) -> None:
    app.command("states")(states)
    app.command("learn")(learn_cmd)
    app.command("figures")(figures)
