"""``dexmo demo pushup``: the push-up objective pair of Sec. III-A on the sagittal model."""

from __future__ import annotations

import json
import math

import typer

QUADRUPED_TILT = math.pi / 6
"""The default reference (Sec. III-C); equal to :data:`dexmo.posture.pushup.QUADRUPED_TILT`
(tested), written here so that building the command line imports no NumPy."""

PRONE_START_TILT = 1.40
"""Body tilt (rad) of the kinematic demo's start: near prone, arms in push-up position."""

PRONE_START_FORELIMB = 1.75
"""Forelimb attitude (rad) at the demo's start: 0.18 rad off vertical, so both objectives act."""


def pushup(
    theta1_ref: float = typer.Option(QUADRUPED_TILT, help="Body tilt reference theta_1,ref (rad)."),
    reversed_priority: bool = typer.Option(False, help="Run forelimb ◁ shoulder instead."),
    iterations: int = typer.Option(80, min=1, help="Maximum control iterations."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of a table."),
) -> None:
    """Run c(eps2^2) ◁ c(eps1^2) on the closed chain of Fig. 3 and print phi per iteration."""
    from dexmo.posture.pushup import pushup_controller, run_kinematic_pushup
    from dexmo.ubot.sagittal import arm_angles_for

    if not (math.isfinite(theta1_ref) and abs(theta1_ref) <= math.pi / 2):
        typer.echo(
            f"error: --theta1-ref {theta1_ref} is not a body tilt: give a finite angle in "
            f"[-pi/2, pi/2] rad (0 is vertical, pi/6 the quadruped, Sec. III-A)",
            err=True,
        )
        raise typer.Exit(2)
    t2, t3 = arm_angles_for(PRONE_START_TILT, PRONE_START_FORELIMB)
    samples = run_kinematic_pushup(
        t2, t3, theta1_ref, iterations=iterations, reversed_priority=reversed_priority
    )
    stack = pushup_controller(theta1_ref, reversed_priority=reversed_priority)
    if as_json:
        typer.echo(json.dumps({"controller": str(stack), "samples": [s.__dict__ for s in samples]}))
        return
    typer.echo(f"push-up {stack}   theta1_ref = {theta1_ref:.4f} rad")
    header = ("iter", "theta1", "theta4", "l4 [m]", "phi_forelimb", "phi_shoulder")
    typer.echo("{:>4} {:>8} {:>8} {:>7} {:>13} {:>13}".format(*header))
    for s in samples:
        typer.echo(
            f"{s.iteration:4d} {s.theta1:8.4f} {s.theta4:8.4f} {s.l4:7.4f} "
            f"{s.phi_forelimb:13.3e} {s.phi_shoulder:13.3e}"
        )
    worst = max(abs(s.theta4 - math.pi / 2) for s in samples)
    start = samples[0].theta4 - math.pi / 2
    typer.echo(f"worst |theta4 - pi/2| over the run = {worst:.4f} rad (start: {start:+.4f})")


def register(app: typer.Typer) -> None:
    demo = typer.Typer(help="Small demonstrations of the control basis.", no_args_is_help=True)
    demo.command("pushup")(pushup)
    from dexmo.cli.brace_cmd import brace_cmd
    from dexmo.cli.paths import guarded

    demo.command("brace")(guarded(brace_cmd))
    app.add_typer(demo, name="demo")
