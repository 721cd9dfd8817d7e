"""Sweeps: many independent learning experiments on a local process pool or on Ray.

Each run is :func:`dexmo.learn.experiment.learn` on the plant its
:class:`~dexmo.knuckle.plant.PlantFactory` builds for its seed (by default the quasi-static
plant; :class:`dexmo.plants.mujoco.MuJoCoFactory` for physics, built on the worker), so a row
depends only on (plant, task, seed, concurrency): both backends give identical rows for the
same seeds.

Nothing already computed is lost and nothing already on disk is destroyed: rows are appended
as runs finish to a temporary ``.partial.csv`` beside the output (it survives even a killed
process); when the sweep ends, normally, by Ctrl-C or by an error, the rows it has are written
in seed order to the output file atomically, with a ``.summary.json`` beside it. A sweep that
ends with no row leaves an existing output file as it was.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import socket
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dexmo.atomic import WriteError, atomic_path, probe_writable, temporary_sibling, write_text
from dexmo.knuckle.plant import PlantFactory
from dexmo.learn.pool import process_pool
from dexmo.learn.runner import PAPER_CONVERGENCE_STEPS, ExperimentJob, run_job
from dexmo.learn.tasks import TASKS
from dexmo.plants.quasistatic import QuasiStaticFactory

BACKENDS = ("local", "ray")
ROW_FIELDS = (
    "plant",
    "task",
    "seed",
    "concurrency",
    "converged",
    "convergence_steps",
    "greedy_translation_m",
    "greedy_rotation_rad",
    "succeeded",
    "falls",
)
RAY_CONNECT_TIMEOUT_S = 5.0
"""How long a Ray address may take to accept a TCP connection before the sweep gives up."""

RAY_PROBE_TIMEOUT_S = 10.0
"""How long a probe process may take to join the Ray cluster at an address. A server that
accepts TCP but is not a Ray head (or a cluster that does not answer) makes ``ray.init`` hang
for minutes; the probe, a separate process, is killed at this limit instead."""

_RAY_PROBE = "import sys, ray; ray.init(address=sys.argv[1], log_to_driver=False); ray.shutdown()"


class SweepError(RuntimeError):
    """Bad sweep input (task, backend, output path, Ray address) or a missing backend."""


class SweepInterrupted(RuntimeError):
    """Ctrl-C (or SIGTERM) during a sweep; the finished rows are on disk, and :attr:`summary`
    says how many."""

    def __init__(self, message: str, summary: dict[str, Any], interrupt: KeyboardInterrupt) -> None:
        super().__init__(message)
        self.summary = summary
        self.interrupt = interrupt
        """What stopped it: Ctrl-C, or a signal turned into one (its ``signum``)."""


class SweepWriteError(RuntimeError):
    """The sweep ran, but its CSV or summary could not be written (a full disk); the message
    names the file and where the finished rows are, :attr:`summary` has the numbers."""

    def __init__(self, message: str, summary: dict[str, Any]) -> None:
        super().__init__(message)
        self.summary = summary


@dataclass(frozen=True)
class RunSpec:
    task: str
    seed: int
    concurrency: bool = True
    plant: PlantFactory = field(default_factory=QuasiStaticFactory)
    steps: int | None = None
    """Learn exactly this many steps (None: the paper's stop-at-convergence protocol)."""


def run_one(spec: RunSpec) -> dict[str, Any]:
    """One experiment as a CSV row (module-level so process pools and Ray can ship it)."""
    result = run_job(
        ExperimentJob(spec.plant, spec.task, spec.seed, spec.concurrency, steps=spec.steps)
    )
    return {
        "plant": spec.plant.name,
        "task": spec.task,
        "seed": spec.seed,
        "concurrency": spec.concurrency,
        "converged": result.converged,
        "convergence_steps": result.convergence_steps,
        "greedy_translation_m": round(result.greedy_translation_m, 9),
        "greedy_rotation_rad": round(result.greedy_rotation_rad, 9),
        "succeeded": result.succeeded,
        "falls": result.falls,
    }


def check_inputs(task: str, backend: str, out: Path) -> None:
    if task not in TASKS:
        raise SweepError(f"unknown task {task!r}; choose one of {', '.join(TASKS)}")
    if backend not in BACKENDS:
        raise SweepError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if out.is_dir():
        raise SweepError(f"--out {out} is a directory; give a CSV file name")
    parent = out.resolve().parent
    if not parent.is_dir():
        raise SweepError(f"output directory {parent} does not exist")
    try:
        probe_writable(parent)
    except OSError as exc:
        raise SweepError(f"output directory {parent} is not writable ({exc.strerror})") from None
    if out.exists() and not os.access(out, os.W_OK):
        raise SweepError(f"output file {out} is not writable")


def check_ray_address(address: str) -> None:
    """Fail fast, with a clear message, if a Ray head address does not accept connections."""
    if address in ("auto", "local"):
        return
    hostport = address.split("://", 1)[-1]
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise SweepError(f"Ray address {address!r} is not host:port")
    try:
        with socket.create_connection((host, int(port)), timeout=RAY_CONNECT_TIMEOUT_S):
            pass
    except OSError as exc:
        raise SweepError(f"Ray address {address} does not answer: {exc}") from exc
    probe_ray_cluster(address)


def probe_ray_cluster(address: str, timeout: float = RAY_PROBE_TIMEOUT_S) -> None:
    """Join the cluster at ``address`` from a child process, killed after ``timeout`` s."""
    try:
        done = subprocess.run(
            [sys.executable, "-c", _RAY_PROBE, address],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=dict(os.environ, RAY_USAGE_STATS_ENABLED="0"),
        )
    except subprocess.TimeoutExpired:
        raise SweepError(
            f"Ray address {address} accepts connections but no Ray cluster answered within "
            f"{timeout:.0f} s: is it a Ray head node (ray start --head)?"
        ) from None
    if done.returncode != 0:
        lines = [line for line in done.stderr.strip().splitlines() if line.strip()]
        last = lines[-1] if lines else f"exit code {done.returncode}"
        raise SweepError(f"Ray address {address}: could not join the cluster: {last}")


def _local(specs: list[RunSpec], workers: int) -> Iterator[dict[str, Any]]:
    with process_pool(workers) as pool:
        pending = {pool.submit(run_one, s) for s in specs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()


def _ray(specs: list[RunSpec], workers: int, address: str | None) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError as exc:
        raise SweepError("the ray backend needs Ray: pip install 'dexmo[ray]'") from exc
    if address:
        check_ray_address(address)
    from dexmo.learn.backend import init_ray  # it imports this module: here, not above

    started_here = init_ray(workers, address)
    remote = ray.remote(run_one)
    try:
        pending = [remote.remote(s) for s in specs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        for ref in locals().get("pending", []):
            ray.cancel(ref, force=True)
        if started_here:
            ray.shutdown()


def sweep(
    task: str,
    runs: int,
    seed: int,
    out: Path,
    *,
    backend: str = "local",
    workers: int = 2,
    address: str | None = None,
    concurrency: bool = True,
    on_row: Callable[[dict[str, Any]], None] | None = None,
    plant: PlantFactory | None = None,
    steps: int | None = None,
) -> dict[str, Any]:
    """Run ``runs`` experiments with seeds ``seed .. seed + runs - 1`` on ``plant``'s plants
    (default: quasi-static), each to convergence or for exactly ``steps`` learning steps; write
    rows and summary."""
    check_inputs(task, backend, out)
    if runs < 1:
        raise SweepError(f"runs must be >= 1, got {runs}")
    if steps is not None and steps < 1:
        raise SweepError(f"steps must be >= 1, got {steps}")
    factory = plant or QuasiStaticFactory()
    specs = [RunSpec(task, seed + k, concurrency, factory, steps) for k in range(runs)]
    rows: list[dict[str, Any]] = []
    start = time.perf_counter()
    try:
        partial = temporary_sibling(out)
    except OSError as exc:
        raise SweepError(f"{out}: cannot start the sweep's row file ({exc.strerror})") from None
    journal = _Journal(partial)
    try:
        source = _local(specs, workers) if backend == "local" else _ray(specs, workers, address)
        for row in source:
            rows.append(row)
            journal.add(row)
            if on_row is not None:
                on_row(row)
    except KeyboardInterrupt as interrupt:
        summary = _save(task, backend, rows, runs, start, out, journal)
        raise SweepInterrupted(
            f"interrupted after {len(rows)} of {runs} runs; finished rows kept in {out}"
            if rows
            else f"interrupted before any run finished; {out} left as it was",
            summary,
            interrupt,
        ) from None
    except BaseException:
        _save(task, backend, rows, runs, start, out, journal)
        raise
    finally:
        journal.close()
    return _save(task, backend, rows, runs, start, out, journal)


class _Journal:
    """The rows of a running sweep, appended to ``path`` as each run finishes (so that they
    survive a killed process). A write that fails (a full disk) stops the journal, not the
    sweep: the rows are still collected, and :attr:`complete` says whether ``path`` has all."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.complete = True
        self._handle = path.open("w", newline="")
        self._writer = csv.DictWriter(self._handle, fieldnames=ROW_FIELDS)
        self._write(self._writer.writeheader)

    def add(self, row: dict[str, Any]) -> None:
        self._write(lambda: self._writer.writerow(row))

    def _write(self, write: Callable[[], object]) -> None:
        if not self.complete:
            return
        try:
            write()
            self._handle.flush()
        except OSError:
            self.complete = False

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self._handle.close()

    def discard(self) -> None:
        self.close()
        self.path.unlink(missing_ok=True)


def _save(
    task: str,
    backend: str,
    rows: list[dict[str, Any]],
    requested: int,
    start: float,
    out: Path,
    journal: _Journal,
) -> dict[str, Any]:
    """Write the rows in seed order to ``out`` (atomically) and the summary beside it, then
    drop the journal; with no rows, write nothing (an earlier ``out`` stays as it was). If a
    file cannot be written the journal is kept when it holds every row, and
    :class:`SweepWriteError` says where the rows are."""
    summary = _summary(task, backend, rows, requested, time.perf_counter() - start, out)
    try:
        if rows:
            _finish(rows, out)
            write_text(_summary_path(out), json.dumps(summary, indent=2) + "\n")
    except WriteError as exc:
        journal.close()
        if journal.complete and rows:
            where = f"the {len(rows)} finished rows are kept in {journal.path}"
        else:
            journal.discard()
            where = "no file holds the rows: they are in the printed summary's 'row_data'"
            summary["row_data"] = rows
        raise SweepWriteError(f"{exc}; {where}", summary) from None
    journal.discard()
    return summary


def _summary_path(out: Path) -> Path:
    return out.with_suffix(out.suffix + ".summary.json")


def _finish(rows: list[dict[str, Any]], out: Path) -> None:
    """Write ``rows`` in seed order to ``out`` atomically."""
    rows.sort(key=lambda r: r["seed"])
    with atomic_path(out) as tmp, tmp.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=ROW_FIELDS)
        writer.writeheader()
        writer.writerows(rows)


def _summary(
    task: str, backend: str, rows: list[dict[str, Any]], requested: int, wall: float, out: Path
) -> dict[str, Any]:
    steps = [r["convergence_steps"] for r in rows]
    summary = {
        "task": task,
        "plant": rows[0]["plant"] if rows else None,
        "backend": backend,
        "runs_requested": requested,
        "runs_finished": len(rows),
        "mean_convergence_steps": statistics.fmean(steps) if steps else None,
        "std_convergence_steps": statistics.pstdev(steps) if steps else None,
        "paper_mean_convergence_steps": PAPER_CONVERGENCE_STEPS.get(task),
        "converged_fraction": sum(r["converged"] for r in rows) / len(rows) if rows else None,
        "falls": sum(r["falls"] for r in rows),
        "wall_s": wall,
        "rows": str(out),
    }
    return summary


def read_rows(path: Path) -> list[dict[str, str]]:
    with path.open() as handle:
        return list(csv.DictReader(handle))
