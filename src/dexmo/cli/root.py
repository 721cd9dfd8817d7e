"""Root of the ``dexmo`` command: ``--version`` and the registration of sub-commands."""

from __future__ import annotations

import typer

from dexmo import __version__
from dexmo.cli.paths import guarded

app = typer.Typer(
    name="dexmo",
    help="Dexterous mobility with the uBot-5: control basis, postures, knuckle-walking RL.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"dexmo {__version__}")
        raise typer.Exit()


@app.callback()
def root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Dexterous mobility with the uBot-5 (Kuindersma et al., ICAR 2009)."""


def _register() -> None:
    from dexmo.cli import (
        demo_cmd,
        knuckle_cmd,
        model_cmd,
        optimal_cmd,
        reproduce_cmd,
        sweep_cmd,
        torques_cmd,
        tour_cmd,
        walk_cmd,
    )

    demo_cmd.register(app)
    knuckle_cmd.register(app)
    model_cmd.register(app)
    optimal_cmd.register(app)
    reproduce_cmd.register(app)
    sweep_cmd.register(app)
    tour_cmd.register(app)
    torques_cmd.register(app)
    walk_cmd.register(app)
    groups = [group.typer_instance for group in app.registered_groups if group.typer_instance]
    for typer_app in (app, *groups):
        for info in typer_app.registered_commands:
            if info.callback is not None:
                info.callback = guarded(info.callback)


_register()


def main() -> None:
    app()
