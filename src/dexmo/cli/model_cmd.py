"""``dexmo model`` and ``dexmo render``: the simulated uBot-5."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dexmo.cli.paths import check_output_file, fail


def model(
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    seed: int = typer.Option(0, min=0, help="Seed of the random-control check."),
) -> None:
    """Facts about the MuJoCo model and a 1 s random-control check of scene.xml."""
    from dexmo.ubot.physics import UBotPhysics
    from dexmo.ubot.posing import pose
    from dexmo.ubot.smoke import random_control_rollout

    physics = UBotPhysics()
    pose(physics, "upright")
    data = {
        "actuated_dof": int(physics.model.nu),
        "actuators": [physics.model.actuator(i).name for i in range(physics.model.nu)],
        "total_mass_kg": physics.total_mass(),
        "upright_height_m": physics.head_top_height(),
        "random_control_1s": random_control_rollout(1.0, seed),
    }
    data["warnings"] = data["random_control_1s"]["warnings"]  # type: ignore[index]
    if as_json:
        typer.echo(json.dumps(data))
        return
    for key in ("actuated_dof", "total_mass_kg", "upright_height_m", "warnings"):
        typer.echo(f"{key:<18} {data[key]}")


def render(
    posture: str = typer.Option("quadruped", help="prone, quadruped or upright."),
    out: Path = typer.Option(Path("ubot5.png"), help="PNG file to write."),
    camera: str = typer.Option("side", help="side, front or track."),
    width: int = typer.Option(640, min=16),
    height: int = typer.Option(480, min=16),
) -> None:
    """Render a named posture to a PNG (offscreen)."""
    from dexmo.ubot.physics import UBotPhysics
    from dexmo.ubot.posing import POSTURES, pose
    from dexmo.ubot.render import (
        RenderingUnavailable,
        RenderRequestError,
        check_request,
        render_png,
    )

    if posture not in POSTURES:
        raise fail(f"unknown posture {posture!r}; choose one of {', '.join(POSTURES)}")
    check_output_file(out, "--out", (".png",))
    physics = UBotPhysics()
    try:
        check_request(physics.model, camera, width, height)
    except RenderRequestError as exc:
        raise fail(str(exc)) from None
    pose(physics, posture)
    try:
        render_png(physics, out, camera, width, height)
    except RenderingUnavailable as exc:
        raise fail(str(exc), code=3) from exc
    typer.echo(f"wrote {out}")


def register(app: typer.Typer) -> None:
    app.command("model")(model)
    app.command("render")(render)
