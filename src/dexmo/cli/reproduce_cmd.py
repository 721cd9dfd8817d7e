"""``dexmo reproduce``: run every reproduction that exists and write ``results.json``.

The reproduction is built in a hidden temporary directory inside ``--out`` and moved out of it
only when complete, each file with :func:`os.replace`, ``results.json`` last; files an earlier
run wrote (listed in its ``results.json``) that this run did not write are removed. An
interrupted or failed run leaves ``--out`` exactly as it was, and says so.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import typer

from dexmo import atomic
from dexmo.cli.paths import check_output_dir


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
    atomic.write_text(out / "results.json", json.dumps(results, indent=2, sort_keys=True) + "\n")


def reproduce(
    out: Path = typer.Option(Path("reproduction"), help="Output directory."),
    quick: bool = typer.Option(False, help="Fewer runs, for a first look (minutes, not ten)."),
    seed: int = typer.Option(0, min=0, help="Seed of every random choice."),
) -> None:
    """Reproduce the paper's results and write DIR/results.json and DIR/report.html."""
    check_output_dir(out, "--out")
    from rich.progress import BarColumn, Progress, SpinnerColumn, TimeElapsedColumn

    build = Path(tempfile.mkdtemp(prefix=f".{out.name or 'reproduction'}.building-", dir=out))
    try:
        with Progress(
            SpinnerColumn(),
            "[progress.description]{task.description}",
            BarColumn(),
            TimeElapsedColumn(),
        ) as bar:
            from dexmo.reproduce import SECTIONS

            task = bar.add_task("reproducing", total=len(SECTIONS))

            def advance(label: str) -> None:
                bar.update(task, description=label, advance=1)

            results = run_reproduction(build, quick=quick, seed=seed, progress=advance)
        publish(build, out, results)
    except KeyboardInterrupt:
        kept = "the earlier results are kept" if (out / "results.json").exists() else "nothing"
        typer.echo(f"interrupted: {out} left as it was ({kept}); nothing of this run was written")
        raise typer.Exit(130) from None
    finally:
        shutil.rmtree(build, ignore_errors=True)
    typer.echo(f"wrote {out / 'results.json'} and {out / 'report.html'}")


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce)
