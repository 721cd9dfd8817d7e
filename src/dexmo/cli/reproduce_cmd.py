"""``dexmo reproduce``: run every reproduction that exists and write ``results.json``.

The reproduction is built in a hidden temporary directory inside ``--out`` and moved out of it
only when complete, each file with :func:`os.replace`, ``results.json`` last; files an earlier
run wrote (listed in its ``results.json``) that this run did not write are removed. An
interrupted (Ctrl-C, SIGTERM, SIGHUP) or failed run leaves ``--out`` exactly as it was, and
says so. A run holds a lock on ``--out`` (:func:`output_lock`) from start to publish, so a
second run into the same directory refuses at once instead of mixing its files with the
first's; build directories that killed runs left behind are removed at the next start.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import socket
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import typer

from dexmo import atomic
from dexmo.cli.paths import (
    Terminated,
    check_output_dir,
    fail,
    interrupted_exit_code,
    interruption,
)


def run_reproduction(build: Path, **kwargs: Any) -> dict[str, Any]:
    """:func:`dexmo.reproduce.run_reproduction`, imported when the command runs."""
    from dexmo.reproduce import run_reproduction as run

    return run(build, **kwargs)


def _previous_files(out: Path) -> list[str]:
    try:
        listed = json.loads((out / "results.json").read_text()).get("files", [])
    except (OSError, ValueError, AttributeError):
        return []
    return [name for name in listed if isinstance(name, str) and "/" not in name]


def publish(build: Path, out: Path, results: dict[str, Any]) -> None:
    """Move every file of ``build`` into ``out`` (results.json last), removing the files of an
    earlier run that this one did not write."""
    names = sorted(p.name for p in build.iterdir() if p.is_file())
    files = [*names, "results.json"]
    results["files"] = files
    for stale in set(_previous_files(out)) - set(files):
        (out / stale).unlink(missing_ok=True)
    for name in names:
        os.replace(build / name, out / name)
    # in the order the report and the results page read them (a fixed order, run after run)
    atomic.write_text(out / "results.json", json.dumps(results, indent=2) + "\n")


def reproduce(
    out: Path = typer.Option(Path("reproduction"), help="Output directory."),
    quick: bool = typer.Option(False, help="Fewer runs, for a first look (minutes, not ten)."),
    seed: int = typer.Option(0, min=0, help="Seed of every random choice."),
    docs: Path | None = typer.Option(
        None, help="Also copy results.json and results.md here (the repository's docs/)."
    ),
    backend: str = typer.Option(
        "local", help="Where the physics learning runs go: local (2 processes) or ray."
    ),
    address: str = typer.Option(
        "", help="Ray cluster address (host:port) for --backend ray; empty: start Ray here."
    ),
) -> None:
    """Reproduce the paper's results and write DIR/results.json, DIR/results.md and
    DIR/report.html."""
    from dexmo.learn.backend import check_backend
    from dexmo.learn.sweep import SweepError

    check_output_dir(out, "--out")
    if docs is not None:
        check_output_dir(docs, "--docs")
    try:
        check_backend(backend, address or None)
    except SweepError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2) from None
    with output_lock(out):
        removed = remove_stale_builds(out)
        if removed:
            typer.echo(f"removed {removed} unfinished build(s) of killed runs from {out}", err=True)
        _reproduce_into(out, quick, seed, backend=backend, address=address or None)
    typer.echo(f"wrote {out / 'results.json'}, {out / 'results.md'} and {out / 'report.html'}")
    if docs is not None:
        for name in ("results.json", "results.md"):
            atomic.write_text(docs / name, (out / name).read_text())
        typer.echo(f"copied results.json and results.md into {docs}")


def _reproduce_into(
    out: Path, quick: bool, seed: int, *, backend: str = "local", address: str | None = None
) -> None:
    from rich.progress import BarColumn, Progress, SpinnerColumn, TimeElapsedColumn

    from dexmo.report.results_page import results_markdown

    build = Path(tempfile.mkdtemp(prefix=f"{BUILD_PREFIX}{out.name or 'reproduction'}.", dir=out))
    try:
        with Progress(
            SpinnerColumn(),
            "[progress.description]{task.description}",
            BarColumn(),
            TimeElapsedColumn(),
        ) as bar:
            from dexmo.reproduce import SECTIONS

            task = bar.add_task("reproducing", total=len(SECTIONS))

            def advance(label: str, advance: bool = True) -> None:
                bar.update(task, description=label, advance=1 if advance else 0)

            results = run_reproduction(
                build,
                quick=quick,
                seed=seed,
                progress=advance,
                backend=backend,
                address=address,
            )
        atomic.write_text(build / "results.md", results_markdown(results))
        publish(build, out, results)
    except BaseException as exc:  # Ctrl-C, or SIGTERM / SIGHUP (guarded)
        stop = interruption(exc)
        if stop is None:
            raise
        kept = "the earlier results are kept" if (out / "results.json").exists() else "nothing"
        how = f" by {stop}" if isinstance(stop, Terminated) else ""
        typer.echo(
            f"interrupted{how}: {out} left as it was ({kept}); nothing of this run was written"
        )
        raise typer.Exit(interrupted_exit_code(stop)) from None
    finally:
        shutil.rmtree(build, ignore_errors=True)


BUILD_PREFIX = ".dexmo-build."
"""How a run's hidden build directory inside ``--out`` begins (then the output's name and a
random suffix)."""

_STALE_BUILD = re.compile(r"^\.(dexmo-build\..+|.+\.building-.+)$")
"""Build directories of runs that were killed before they could clean up: this code's, and
the ``.NAME.building-XXXX`` of earlier versions."""

LOCK_NAME = ".dexmo-reproduce.lock"
"""The lock file inside ``--out``: it holds the pid and start time of the run writing there."""


def remove_stale_builds(out: Path) -> int:
    """Remove the build directories that killed runs left in ``out`` (called with the output
    lock held, so no live run is building there); return how many."""
    stale = [p for p in out.iterdir() if p.is_dir() and _STALE_BUILD.match(p.name)]
    for path in stale:
        shutil.rmtree(path, ignore_errors=True)
    return len(stale)


@contextlib.contextmanager
def output_lock(out: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``out`` while the block runs, or exit 2 naming the run that
    holds it: two reproductions into one directory would mix their files. The lock is the
    kernel's (``flock``), so a killed run releases it; on a platform without ``fcntl`` there
    is none."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    path = out / LOCK_NAME
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 200).decode(errors="replace").strip() or "another process"
            os.close(fd)
            raise fail(
                f"--out {out}: another dexmo reproduce is writing there ({holder}); wait for "
                "it to finish, or give another --out"
            ) from None
        try:
            same = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:  # not a lock file its last holder removed while we waited to open it
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        started = time.strftime("%Y-%m-%d %H:%M:%S")
        os.write(fd, f"pid {os.getpid()} on {socket.gethostname()}, since {started}".encode())
        yield
    finally:
        with contextlib.suppress(OSError):
            path.unlink()
        os.close(fd)


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce)
