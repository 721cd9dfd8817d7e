"""``dexmo sweep``: many seeds on a local process pool or on Ray."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dexmo.cli.limits import MAX_RUNS, MAX_STEPS
from dexmo.cli.paths import check_output_file, interrupted_exit_code
from dexmo.cli.plant_choice import RANDOMIZE_HELP, STABILIZER_HELP, TERRAIN_HELP


def sweep_cmd(
    task: str = typer.Option("forward", help="forward, rotate, reverse or ccw."),
    runs: int = typer.Option(10, min=1, max=MAX_RUNS, help="Number of experiments."),
    seed: int = typer.Option(0, min=0, help="Seed of the first run (then seed+1, ...)."),
    backend: str = typer.Option("local", help="local (process pool) or ray."),
    workers: int = typer.Option(2, min=1, help="Local processes, or CPUs of a local Ray."),
    address: str = typer.Option("", help="Ray cluster address (host:port); empty: start Ray here."),
    no_concurrency: bool = typer.Option(False, "--no-concurrency", help="Single controllers only."),
    plant: str = typer.Option("quasistatic", help="quasistatic or mujoco (physics)."),
    reel_kg: float = typer.Option(
        0.0, "--reel-kg", min=0.0, help="Weight (kg) the inertial reel of Fig. 9 carries (mujoco)."
    ),
    randomize: float = typer.Option(0.0, "--randomize", help=RANDOMIZE_HELP),
    terrain: str = typer.Option("flat", "--terrain", help=TERRAIN_HELP),
    stabilizer: str = typer.Option("auto", "--stabilizer", help=STABILIZER_HELP),
    steps: int = typer.Option(
        0, min=0, max=MAX_STEPS, help="Learn exactly N steps (0: stop at convergence)."
    ),
    out: Path = typer.Option(Path("sweep.csv"), help="CSV of one row per run."),
) -> None:
    """Run independent learning experiments and write one row per run plus a summary."""
    from dexmo.cli.plant_choice import checked_plant

    choice = checked_plant(plant, reel_kg, randomize, terrain, stabilizer)
    check_output_file(out, "--out", (".csv",))
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from dexmo.knuckle.transitions import DEFAULT_RULES
    from dexmo.learn.sweep import (
        SweepError,
        SweepInterrupted,
        SweepWriteError,
        check_inputs,
        sweep,
    )

    factory = choice.factory(DEFAULT_RULES)
    try:
        check_inputs(task, backend, out)
        with Progress(
            "[progress.description]{task.description}",
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=Console(stderr=True),  # stdout is the summary's JSON alone
        ) as progress:
            bar = progress.add_task(f"{task} on the {plant} plant, {backend}", total=runs)
            summary = sweep(
                task,
                runs,
                seed,
                out,
                backend=backend,
                workers=workers,
                address=address or None,
                concurrency=not no_concurrency,
                on_row=lambda _row: progress.advance(bar),
                plant=factory,
                steps=steps or None,
            )
    except SweepError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2) from exc
    except SweepInterrupted as exc:
        typer.echo(json.dumps(exc.summary))
        typer.echo(f"interrupted: {exc}", err=True)
        raise typer.Exit(interrupted_exit_code(exc.interrupt)) from exc
    except SweepWriteError as exc:  # the runs finished: their numbers are printed all the same
        typer.echo(json.dumps(exc.summary))
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(1) from exc
    typer.echo(json.dumps(summary))


def register(app: typer.Typer) -> None:
    app.command("sweep")(sweep_cmd)
