"""Output paths checked before any work starts: a clear message and exit 2, never a traceback
after a long run; and :func:`guarded`, how every command meets a failed write or a signal."""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import typer

from dexmo.atomic import WriteError, probe_writable


def fail(message: str, code: int = 2) -> typer.Exit:
    """Print ``error: message`` on stderr and return the :class:`typer.Exit` to raise."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code)


def _writable_dir(directory: Path, option: str) -> None:
    """``directory`` exists (made if missing) and takes a byte (:func:`probe_writable`); if not,
    exit 2 naming why, and remove the directories this check made."""
    missing = [d for d in (directory, *directory.parents) if not d.exists()]
    try:
        directory.mkdir(parents=True, exist_ok=True)
        probe_writable(directory)
    except OSError as exc:
        for made in missing:  # deepest first
            with contextlib.suppress(OSError):
                made.rmdir()
        if isinstance(exc, FileExistsError):
            raise fail(f"{option} {directory}: a file is in the way of that directory") from None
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


def guarded(command: Callable[..., None]) -> Callable[..., None]:
    """``command`` as the CLI runs it: SIGTERM and SIGHUP end it as Ctrl-C does (each command's
    interrupt handling cleans up and keeps finished work), and a result file that cannot be
    written is ``error: PATH: reason`` with exit 1, not a traceback."""

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> None:
        with interrupt_on_termination():
            try:
                command(*args, **kwargs)
            except WriteError as exc:
                raise fail(str(exc), code=1) from None
            except (typer.Exit, typer.Abort, typer.TyperException):
                raise  # the command's own ending (it may have handled an interruption itself)
            except BaseException as exc:  # an interruption no command handled: say so
                stop = interruption(exc)
                if stop is None:
                    raise
                typer.echo(f"interrupted by {str(stop) or 'Ctrl-C'}", err=True)
                raise typer.Exit(interrupted_exit_code(stop)) from None

    return run


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where Ctrl-C would raise :class:`KeyboardInterrupt` so that the
    same clean-up runs."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def interruption(exc: BaseException) -> KeyboardInterrupt | None:
    """The Ctrl-C or :class:`Terminated` behind ``exc``, if any: itself, or the cause or context
    it was raised from. A signal that lands while a C extension initializes (a NumPy import)
    reaches the caller as an ``ImportError`` raised from it. A context suppressed with
    ``raise ... from None`` is not followed: whoever did that has handled it."""
    seen: BaseException | None = exc
    while seen is not None:
        if isinstance(seen, KeyboardInterrupt):
            return seen
        seen = seen.__cause__ or (None if seen.__suppress_context__ else seen.__context__)
    return None


def interrupted_exit_code(exc: KeyboardInterrupt) -> int:
    """The shell's code for a command ended by ``exc``: 128 + the signal's number (130 for
    Ctrl-C, 143 for SIGTERM, 129 for SIGHUP)."""
    return 128 + (exc.signum if isinstance(exc, Terminated) else signal.SIGINT)


@contextlib.contextmanager
def interrupt_on_termination() -> Iterator[None]:
    """Raise :class:`KeyboardInterrupt` on SIGTERM and SIGHUP while the block runs (in the main
    thread; elsewhere signals cannot be handled and nothing changes)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    names = [name for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name)]
    previous = {name: signal.getsignal(getattr(signal, name)) for name in names}

    def interrupt(signum: int, _frame: object) -> None:
        raise Terminated(signum)

    for name in names:
        signal.signal(getattr(signal, name), interrupt)
    try:
        yield
    finally:
        for name, handler in previous.items():
            signal.signal(getattr(signal, name), handler)
