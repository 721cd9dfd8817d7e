"""``dexmo tour``: the postural tour of Fig. 2 in physics."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dexmo.cli.limits import check_reel
from dexmo.cli.paths import check_output_file, fail
from dexmo.cli.plant_choice import (
    RANDOMIZE_HELP,
    TERRAIN_HELP,
    check_randomize,
    checked_terrain,
)


def tour(
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    video: Path | None = typer.Option(None, "--video", help="Also record an MP4 here."),
    seed: int = typer.Option(0, min=0, help="Seed of the perturbed initial condition."),
    reel_kg: float = typer.Option(
        0.0, "--reel-kg", min=0.0, help="Weight (kg) the inertial reel of Fig. 9 carries."
    ),
    randomize: float = typer.Option(0.0, "--randomize", help=RANDOMIZE_HELP),
    terrain: str = typer.Option("flat", "--terrain", help=TERRAIN_HELP),
) -> None:
    """The Fig. 2 tour in MuJoCo: prone, quadruped, both tripods, balancing, back to prone."""
    check_reel(reel_kg, knuckle_walking=False)  # the tour reports a phase that fails
    check_randomize(randomize)
    ground = checked_terrain(terrain)
    if video is not None:
        check_output_file(video, "--video", (".mp4",))
    from dexmo.posture.tour import run_tour, tour_summary
    from dexmo.posture.tour_video import record_tour

    if video is not None:
        from dexmo.ubot.render import RenderingUnavailable

        try:
            summary = record_tour(seed, video, reel_kg=reel_kg, randomize=randomize, terrain=ground)
        except RenderingUnavailable as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(3) from exc
    else:
        summary = tour_summary(run_tour(seed, reel_kg=reel_kg, randomize=randomize, terrain=ground))
    if as_json:
        typer.echo(json.dumps(summary))
    else:
        for phase in summary["phases"]:
            mark = "ok " if phase["success"] else "FAIL"
            typer.echo(
                f"[{mark}] {phase['name']:<45} {phase['duration_s']:5.2f} s"
                + ("  fell" if phase["fell"] else "")
            )
        if summary["skipped"]:
            typer.echo(f"not run (an earlier phase failed): {', '.join(summary['skipped'])}")
    if "write_error" in summary:  # the tour ran and is reported; its video could not be
        raise fail(summary["write_error"], code=1)
    if not summary["success"]:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command("tour")(tour)
