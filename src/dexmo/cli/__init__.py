"""The ``dexmo`` command (typer). Each sub-command lives in its own module.

:func:`main` (the console script) answers ``dexmo --version`` before it imports typer and rich,
which are most of the command's start-up; :data:`app` is imported on first use."""

from __future__ import annotations

import importlib
import sys
from typing import Any

__all__ = ["app", "main"]


def main() -> None:
    """Entry point of the ``dexmo`` console script."""
    if sys.argv[1:] == ["--version"]:
        from dexmo import __version__

        print(f"dexmo {__version__}")
        return
    _load().main()


def _load() -> Any:
    """Import the typer app's module (:mod:`dexmo.cli.root`)."""
    return importlib.import_module("dexmo.cli.root")


def __getattr__(name: str) -> Any:
    if name == "app":
        return _load().app
    raise AttributeError(f"module 'dexmo.cli' has no attribute {name!r}")
