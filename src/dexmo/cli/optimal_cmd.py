"""``dexmo optimal``: the best 50-action gait on the quasi-static plant, the learners' yardstick."""

from __future__ import annotations

import json

import typer

from dexmo.cli.choices import RULES, TASKS
from dexmo.cli.paths import fail
from dexmo.cli.plant_choice import checked_rules

MAX_WIDTH = 100_000
"""The widest beam the command takes. Width 10,000 took 47-88 s a task here (2026-12-17), and
the cost grows about linearly with the width."""


def optimal(
    task: str = typer.Option("forward", help=f"One of: {', '.join(TASKS)}."),
    rules: str = typer.Option(
        "stepping", help=f"Transition rules: {', '.join(RULES)} (dexmo.knuckle.transitions)."
    ),
    no_concurrency: bool = typer.Option(False, "--no-concurrency", help="Single controllers only."),
    width: int = typer.Option(
        300, min=1, max=MAX_WIDTH, help="Configurations kept per action (beam width)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """The best 50-action return found from the stable quadruped (dexmo.learn.optimum): a
    search over the plant's configurations, not its 144 bit-states, whose reward depends on
    where the knuckles stand. A lower bound: the gait is replayed on the plant; no upper
    bound is proven."""
    if task not in TASKS:
        raise fail(f"unknown task {task!r}; choose one of {', '.join(TASKS)}")
    chosen = checked_rules(rules)
    from dexmo.learn.optimum import optimum
    from dexmo.plants.quasistatic import QuasiStaticConfig

    result = optimum(
        task,
        concurrency=not no_concurrency,
        config=QuasiStaticConfig(rules=chosen),
        rules_name=rules,
        width=width,
    )
    data = result.to_dict()
    if as_json:
        typer.echo(json.dumps(data))
        return
    unit = "m" if task in ("forward", "reverse") else "rad"
    actions = "single controllers" if no_concurrency else "concurrent actions"
    typer.echo(
        f"{task}, {actions}, {rules} rules: best return {result.optimal_return:.3f} "
        f"({result.optimal_gain:+.3f} {unit} in {result.horizon} actions, beam width {width})"
    )
    if result.cycle:
        typer.echo(f"  the gait: {' '.join(result.cycle)} (from action {result.cycle_start})")
    typer.echo(f"  actions: {' '.join(result.actions)}")
    ladder = ", ".join(f"width {w}: {r:.3f}" for w, r in result.widths.items())
    typer.echo(f"  best return by width: {ladder} (a lower bound; no upper bound proven)")


def register(app: typer.Typer) -> None:
    app.command("optimal")(optimal)
