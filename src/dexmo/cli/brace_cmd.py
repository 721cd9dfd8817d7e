"""``dexmo demo brace``: a tripod leans its left knuckle on a wall and holds (Sec. V-B)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dexmo.cli.paths import check_output_file, fail
from dexmo.cli.plant_choice import (
    RANDOMIZE_HELP,
    STABILIZER_HELP,
    check_randomize,
    checked_stabilizer,
)


def brace_cmd(
    seed: int = typer.Option(0, min=0, help="Seed of the robot (and of its randomization)."),
    wall: float = typer.Option(0.35, "--wall", help="The wall's distance (m) left of the body."),
    randomize: float = typer.Option(0.0, "--randomize", help=RANDOMIZE_HELP),
    stabilizer: str = typer.Option("auto", "--stabilizer", help=STABILIZER_HELP),
    figure: Path | None = typer.Option(
        None, "--figure", help="Also draw the robot, its balance region and the brace (PNG)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """From the right tripod, brace the raised left knuckle on a wall and hold 5 s in physics."""
    from dexmo.ubot.terrain import Terrain

    try:
        terrain = Terrain("wall", wall)
    except ValueError as exc:
        raise fail(f"--wall {wall:g}: {exc}") from None
    check_randomize(randomize)
    stabilizer_name = checked_stabilizer(stabilizer)
    if figure is not None:
        check_output_file(figure, "--figure", (".png",))
    from dexmo.analysis.terrain import braced_run
    from dexmo.knuckle.exceptions import PlantFault

    try:
        run = braced_run(
            seed, randomize, terrain.spec, stabilizer_name, "front" if figure else None
        )
    except PlantFault as exc:
        raise fail(f"the brace did not reach the wall: {exc}", code=1) from None
    forces = [f for _, f, _ in run.trace]
    slide = max((s for _, _, s in run.trace), default=0.0)
    summary = {
        "held": run.success,
        "note": run.note,
        "terrain": terrain.spec,
        "stabilizer": stabilizer_name,
        "brace_force_n": [round(min(forces), 1), round(max(forces), 1)],
        "brace_slide_m": round(slide, 4),
    }
    if figure is not None:
        from dexmo.report.brace_figure import draw_braced_tripod

        title = f"right tripod braced on a wall {wall:g} m to the left (seed {seed})"
        draw_braced_tripod(run, figure, title)
        summary["figure"] = str(figure)
    if as_json:
        typer.echo(json.dumps(summary))
    else:
        verdict = "held 5 s" if run.success else "did not hold"
        typer.echo(f"braced tripod {verdict}: {run.note}")
        if figure is not None:
            typer.echo(f"figure: {figure}")
    if not run.success:
        raise typer.Exit(1)
