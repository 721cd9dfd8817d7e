"""Output paths checked before any work starts: a clear message and exit 2, never a traceback
after a long run."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import typer


def fail(message: str, code: int = 2) -> typer.Exit:
    """Print ``error: message`` on stderr and return the :class:`typer.Exit` to raise."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code)


def _writable_dir(directory: Path, option: str) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=directory):
            pass
    except FileExistsError:
        raise fail(f"{option} {directory}: a file is in the way of that directory") from None
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise fail(f"{option} {directory}: the directory is not writable ({reason})") from None


def check_output_file(path: Path, option: str, suffixes: Sequence[str]) -> Path:
    """``path`` must end in one of ``suffixes``, not be a directory, and its directory must be
    writable (created if missing)."""
    if path.is_dir():
        raise fail(f"{option} {path} is a directory; give a file name ending in {suffixes[0]}")
    if path.suffix.lower() not in suffixes:
        ends = " or ".join(suffixes)
        raise fail(f"{option} {path}: the file name must end in {ends}")
    if path.exists() and not os.access(path, os.W_OK):
        raise fail(f"{option} {path}: the file is not writable")
    _writable_dir(path.parent if str(path.parent) else Path("."), option)
    return path


def check_output_dir(path: Path, option: str) -> Path:
    """``path`` must be a writable directory (created if missing), not a file."""
    if path.exists() and not path.is_dir():
        raise fail(f"{option} {path} is a file; give a directory")
    _writable_dir(path, option)
    return path
