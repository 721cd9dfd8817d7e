"""Issue 16's two absolute targets as ratios against the code the issue measured, side by side.

Issue 16 set two targets in absolute numbers on the machine of the day: ``PriorityStack.update``
under 20 us for 2 levels at 2 DOF (it measured 40-45 us) and the postural tour at >= 80x real
time in CPU time (it measured 41-45x). This machine's speed has drifted since, by more for
Python than for MuJoCo (on 2026-12-16 the code the issue measured ran 4-7x slower than on the
issue's day, bare ``mj_step`` 2.3-3.5x; its ceiling has been anywhere from 30x to 160x), so an
absolute number measured on a given day says more about the day than about the code. This script
measures the one thing that carries across days: how much faster the current code is than the
code the issue measured, both run on the same machine in the same minutes.

It extracts ``src/dexmo`` of ``--rev`` (default :data:`FILED_AT`, main when the issue measured
these) with ``git archive`` into a temporary folder and starts two worker processes, one
importing that copy and one importing this checkout. The parent then asks them in turn, ABBA
order, for

* ``update``: the best microseconds per call of ``PriorityStack.update`` for 2 levels at 2 DOF
  with 1-row tasks (:mod:`basis`'s case), best of 7 repeats of 1,000 calls, asked
  :data:`UPDATE_BURSTS` times in turn per round (the round keeps each worker's best); the two
  codes' updates are checked equal first, and
* ``tour``: one seed-0 tour (:func:`dexmo.posture.tour.run_tour`): simulated seconds per CPU
  second of the worker,

so that only one of them runs at a time and a burst of load hits both alike. Each round gives a
ratio; the medians and ranges are printed, with what they imply at the issue's own numbers:
the issue's update time divided by the update ratio, its tour speed times the tour ratio.

Run (from a git clone): ``python benchmarks/since_filing.py [--rounds N] [--rev REV]``.
BLAS runs single-threaded in both workers (as in :mod:`tour`).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
import timeit
from multiprocessing import get_context
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

FILED_AT = "f8cd323"
"""main when issue 16 measured the update and the tour: the first session on the issue diffed its
work against this commit and measured 44 us and 39.5x on it. (The issue's ``dexmo learn`` target
was measured later, on another protocol; this script does not compare it.)"""
ISSUE_UPDATE_US = (40.0, 45.0)
"""``PriorityStack.update``, 2 levels at 2 DOF, as issue 16 measured it (us)."""
ISSUE_TOUR_X = (41.0, 45.0)
"""The tour's real-time factor in CPU time as issue 16 measured it."""
UPDATE_BURSTS = 5
"""Update timings per worker per round, alternated; the round keeps each worker's best."""
UPDATE_TARGET_US = 20.0
TOUR_TARGET_X = 80.0
REPO = Path(__file__).resolve().parent.parent


def _update_case() -> tuple[Any, Any]:
    """``(stack, tau)``: :mod:`basis`'s 2-level, 2-DOF case with 1-row tasks, built through the
    public API that both codes share."""
    import numpy as np

    from dexmo.basis import (
        Controller,
        ControlResource,
        PriorityStack,
        QuadraticPotential,
        SensorResource,
    )

    rng = np.random.default_rng(0)
    q = ControlResource("q", ("q0", "q1"))
    controllers = []
    for k in range(2):
        a = rng.normal(size=(1, 2))
        sensor = SensorResource(f"s{k}", 1, lambda t, a=a: a @ t, {"q": lambda t, a=a: a})
        controllers.append(
            Controller(f"c{k}", QuadraticPotential(), sensor, q, rng.normal(size=1), gain=0.5)
        )
    return PriorityStack(controllers), rng.normal(size=2)


def _update_us() -> float:
    stack, tau = _update_case()
    return min(timeit.repeat(lambda: stack.update(tau), number=1000, repeat=7)) / 1000 * 1e6


def _update_result() -> list[float]:
    """The update that :func:`_update_us` times, as floats (the two codes must agree)."""
    stack, tau = _update_case()
    return [float(v) for v in stack.update(tau)]


def _tour_speed() -> tuple[float, bool]:
    from dexmo.posture.tour import run_tour

    start = time.process_time()
    phases = run_tour(seed=0)
    cpu = time.process_time() - start
    return sum(p.duration_s for p in phases) / cpu, all(p.success for p in phases)


def import_from(src: str, conn: Connection) -> bool:
    """Make this worker import dexmo from ``src``; tell the parent "ready", or send it the error
    and return False if dexmo came from elsewhere (an installed copy shadowing ``src``)."""
    sys.path.insert(0, src)
    import dexmo

    if not str(Path(dexmo.__file__).resolve()).startswith(str(Path(src).resolve())):
        conn.send(RuntimeError(f"worker for {src} imported dexmo from {dexmo.__file__}"))
        return False
    conn.send("ready")
    return True


def _worker(src: str, conn: Connection) -> None:
    if not import_from(src, conn):
        return
    jobs = {"update": _update_us, "update_result": _update_result, "tour": _tour_speed}
    while (job := conn.recv()) != "stop":
        conn.send(jobs[job]())


def _extract(rev: str, into: Path) -> Path:
    """``src/dexmo`` of ``rev`` under ``into``; a clear error if this is not a git clone or the
    revision is unknown."""
    archive = into / "src.tar"
    try:
        with archive.open("wb") as out:
            subprocess.run(
                ["git", "-C", str(REPO), "archive", rev, "src/dexmo"],
                check=True,
                stdout=out,
                stderr=subprocess.PIPE,
            )
    except (OSError, subprocess.CalledProcessError) as err:
        detail = getattr(err, "stderr", b"") or b""
        raise SystemExit(
            f"since_filing.py: cannot extract src/dexmo of {rev!r} with git archive in {REPO} "
            f"(a git clone with its history is needed): {detail.decode().strip() or err}"
        ) from err
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def _ratio_line(name: str, ratios: list[float]) -> str:
    return (
        f"{name}: median {statistics.median(ratios):.2f}x faster "
        f"(rounds {min(ratios):.2f}-{max(ratios):.2f}x)"
    )


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=6, help="ABBA rounds (default 6)")
    parser.add_argument("--rev", default=FILED_AT, help=f"the old code (default {FILED_AT})")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error("--rounds must be >= 1")
    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # inherited by both workers before NumPy loads
    results: dict[str, dict[str, list]] = {"then": {}, "now": {}}
    with tempfile.TemporaryDirectory(prefix="dexmo-since-filing-") as tmp:
        sources = {"then": _extract(args.rev, Path(tmp)), "now": REPO / "src"}
        ctx = get_context("spawn")
        conns, procs = {}, []
        for name, src in sources.items():
            parent, child = ctx.Pipe()
            proc = ctx.Process(target=_worker, args=(str(src), child), daemon=True)
            proc.start()
            procs.append(proc)
            ready = parent.recv()
            if isinstance(ready, Exception):
                raise SystemExit(f"since_filing.py: {ready}")
            conns[name] = parent
        try:
            answers = {}
            for name, conn in conns.items():
                conn.send("update_result")
                answers[name] = conn.recv()
            if not all(
                math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
                for a, b in zip(answers["then"], answers["now"], strict=True)
            ):
                raise SystemExit(
                    f"since_filing.py: the two codes' updates differ: {answers['then']} "
                    f"({args.rev}) against {answers['now']} (this checkout)"
                )
            for r in range(args.rounds):
                order = ["then", "now"] if r % 2 == 0 else ["now", "then"]
                best = dict.fromkeys(order, float("inf"))
                for _ in range(UPDATE_BURSTS):  # short, so alternated within the round
                    for name in order:
                        conns[name].send("update")
                        best[name] = min(best[name], conns[name].recv())
                for name in order:
                    results[name].setdefault("update", []).append(best[name])
                    conns[name].send("tour")
                    results[name].setdefault("tour", []).append(conns[name].recv())
                print(
                    f"round {r + 1}: update {results['then']['update'][-1]:.1f} us then, "
                    f"{results['now']['update'][-1]:.1f} us now; tour "
                    f"{results['then']['tour'][-1][0]:.1f}x then, "
                    f"{results['now']['tour'][-1][0]:.1f}x now",
                    flush=True,
                )
        finally:
            for conn in conns.values():
                conn.send("stop")
            for proc in procs:
                proc.join(timeout=30)
    failed = [n for n in results if not all(ok for _, ok in results[n]["tour"])]
    if failed:
        print(f"a tour failed in: {', '.join(failed)} (its speed is not comparable)")
    then, now = results["then"], results["now"]
    update = [a / b for a, b in zip(then["update"], now["update"], strict=True)]
    tour = [b[0] / a[0] for a, b in zip(then["tour"], now["tour"], strict=True)]
    print(f"\nthe code of {args.rev} against this checkout, {args.rounds} ABBA rounds:")
    print(_ratio_line("PriorityStack.update (2 levels, 2 DOF)", update))
    print(_ratio_line("seed-0 tour, real time in CPU time", tour))
    lo, hi = (ISSUE_UPDATE_US[0] / max(update), ISSUE_UPDATE_US[1] / min(update))
    med = statistics.median(ISSUE_UPDATE_US) / statistics.median(update)
    print(
        f"at the issue's {ISSUE_UPDATE_US[0]:.0f}-{ISSUE_UPDATE_US[1]:.0f} us: {med:.1f} us "
        f"(range {lo:.1f}-{hi:.1f}; target < {UPDATE_TARGET_US:.0f} us)"
    )
    lo, hi = (ISSUE_TOUR_X[0] * min(tour), ISSUE_TOUR_X[1] * max(tour))
    med = statistics.median(ISSUE_TOUR_X) * statistics.median(tour)
    print(
        f"at the issue's {ISSUE_TOUR_X[0]:.0f}-{ISSUE_TOUR_X[1]:.0f}x: {med:.0f}x "
        f"(range {lo:.0f}-{hi:.0f}x; target >= {TOUR_TARGET_X:.0f}x)"
    )


if __name__ == "__main__":
    main(sys.argv[1:])
