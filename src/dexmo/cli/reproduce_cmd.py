"""``dexmo reproduce``: run every reproduction that exists and write ``results.json``."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.progress import BarColumn, Progress, SpinnerColumn, TimeElapsedColumn

from dexmo.reproduce import run_reproduction


def reproduce(
    out: Path = typer.Option(Path("reproduction"), help="Output directory."),
    quick: bool = typer.Option(False, help="Fewer runs, for a first look (under a minute)."),
    seed: int = typer.Option(0, min=0, help="Seed of every random choice."),
) -> None:
    """Reproduce the paper's results and write DIR/results.json (and the report, when built)."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        typer.echo(f"error: output directory {out} is not writable: {exc}", err=True)
        raise typer.Exit(2) from exc
    sections = 6
    with Progress(
        SpinnerColumn(),
        "[progress.description]{task.description}",
        BarColumn(),
        TimeElapsedColumn(),
    ) as bar:
        task = bar.add_task("reproducing", total=sections)

        def advance(label: str) -> None:
            bar.update(task, description=label, advance=1)

        results = run_reproduction(out, quick=quick, seed=seed, progress=advance)
    (out / "results.json").write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    typer.echo(f"wrote {out / 'results.json'} and {out / 'report.html'}")


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce)
