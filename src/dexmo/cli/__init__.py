"""The ``dexmo`` command (typer). Each sub-command lives in its own module."""

from dexmo.cli.app import app, main

__all__ = ["app", "main"]
