"""``dexmo torques``: the static joint-torque and thermal analysis of a learned gait (Sec. IV)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import typer

from dexmo.cli.limits import MAX_CYCLES, check_reel
from dexmo.cli.paths import check_output_dir, fail

TASKS = ("forward", "rotate")


def torques(
    task: str = typer.Option("forward", help="The learned gait: forward or rotate."),
    reel_kg: float = typer.Option(
        0.0, "--reel-kg", min=0.0, help="Weight (kg) the inertial reel of Fig. 9 carries."
    ),
    cycles: int = typer.Option(
        100, min=1, max=MAX_CYCLES, help="Gait cycles to heat the drives' windings over."
    ),
    seed: int = typer.Option(0, min=0, help="Seed of the Q-learning that fixes the gait."),
    plant: str = typer.Option(
        "quasistatic",
        help="quasistatic: static torques of its converged configurations; mujoco: the torques "
        "of the gait as the simulated robot walks it (50 actions, dexmo.analysis.walked).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    out: Path | None = typer.Option(
        None, "--out", help="Also write torques.json and a per-joint torque plot here."
    ),
) -> None:
    """Static torques per arm drive along the gait, RMS against the drive's continuous rating,
    winding temperature after the cycles, the drives near their thermal limit, and the uBot-6
    specification (dexmo.analysis.gait)."""
    if task not in TASKS:
        raise fail(f"--task {task!r}: choose one of {', '.join(TASKS)}")
    if plant not in ("quasistatic", "mujoco"):
        raise fail(f"--plant {plant!r}: choose one of quasistatic, mujoco")
    check_reel(reel_kg)
    if out is not None:
        if plant == "mujoco":
            raise fail("--out: the walked analysis prints its numbers (--json); drop --out")
        check_output_dir(out, "--out")
    if plant == "mujoco":
        _walked(task, seed, reel_kg, cycles, as_json)
        return
    from dexmo.analysis.gait import analyze_gait

    analysis = analyze_gait(task, seed=seed, reel_kg=reel_kg, cycles=cycles)
    result = analysis.to_dict()
    # the numbers first: files that cannot be written (a full disk) lose none of them
    if as_json:
        typer.echo(json.dumps(result))
    else:
        _print_analysis(result, task, seed, reel_kg, cycles)
    if out is not None:
        from dexmo.atomic import write_text
        from dexmo.report.torque_figure import torque_figure

        write_text(out / "torques.json", json.dumps(result, indent=1))
        torque_figure([analysis], out / "torques.png")


def _walked(task: str, seed: int, reel_kg: float, repeats: int, as_json: bool) -> None:
    """``--plant mujoco``: the walked gait's torques (:mod:`dexmo.analysis.walked`)."""
    from dexmo.analysis.walked import walked_torques

    result = walked_torques(task, seed=seed, reel_kg=reel_kg, repeats=repeats).to_dict()
    if as_json:
        typer.echo(json.dumps(result))
        return
    typer.echo(
        f"{task} gait as walked in physics (seed {seed}, reel {reel_kg:g} kg): "
        f"{len(result['actions'])} actions, {result['simulated_s']:.1f} s, "
        f"{result['falls']} falls; winding after {repeats} walks"
    )
    typer.echo(
        f"{'joint':<26} {'rms':>6} {'peak':>6} {'cont':>5} {'limit':>6} {'rms/cont':>8} "
        f"{'winding':>8} {'at limit':>9}"
    )
    for d in result["drives"]:
        typer.echo(
            f"{d['name']:<26} {d['rms_nm']:6.2f} {d['peak_nm']:6.2f} "
            f"{d['continuous_rating_nm']:5.1f} {d['peak_rating_nm']:6.1f} "
            f"{d['thermal_fraction']:8.2f} {d['final_winding_c']:6.0f} C "
            f"{100 * d['saturated_fraction']:7.1f} %" + ("  NEAR LIMIT" if d["near_limit"] else "")
        )
    typer.echo(f"saturated: {', '.join(result['saturated']) or 'none'}")


def _print_analysis(
    result: dict[str, Any], task: str, seed: int, reel_kg: float, cycles: int
) -> None:
    typer.echo(
        f"{task} gait {' '.join(result['cycle'])} (seed {seed}), reel {reel_kg:g} kg, "
        f"{cycles} cycles; winding limit {result['winding_limit_c']:.0f} C"
    )
    typer.echo(
        f"{'joint':<26} {'static':>14} {'rms':>6} {'dyn pk':>7} {'cont':>5} {'peak':>5} "
        f"{'rms/cont':>8} {'winding':>8}"
    )
    for j in result["joints"]:
        rng = f"{j['static_min_nm']:.2f}..{j['static_max_nm']:.2f}"
        dyn = "-" if j["dynamic_peak_nm"] is None else f"{j['dynamic_peak_nm']:.2f}"
        typer.echo(
            f"{j['name']:<26} {rng:>14} {j['rms_nm']:6.2f} {dyn:>7} "
            f"{j['continuous_rating_nm']:5.1f} {j['peak_rating_nm']:5.1f} "
            f"{j['thermal_fraction']:8.2f} {j['final_winding_c']:6.0f} C"
            + ("  NEAR LIMIT" if j["near_limit"] else "")
        )
    near = result["near_thermal_limit"]
    typer.echo(f"near the thermal limit: {', '.join(near) if near else 'none'}")
    typer.echo(f"uBot-6 specification (x{result['spec_margin']} margin, both arms):")
    for row in result["ubot6_specification"]:
        typer.echo(
            f"  {row['joint']:<20} continuous {row['needed_continuous_nm']:5.2f} N m "
            f"(uBot-5 {row['ubot5_continuous_nm']:.1f}), peak {row['needed_peak_nm']:5.2f} N m "
            f"(uBot-5 {row['ubot5_peak_nm']:.1f})"
        )
    for note in result["notes"]:
        typer.echo(f"note: {note}")


def register(app: typer.Typer) -> None:
    app.command("torques")(torques)
