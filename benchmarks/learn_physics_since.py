"""Physics learning's CPU per step against the code issue 29 measured, side by side in one run.

Issue 29 asks for at most 0.5x the CPU per physics learning step of ``5213e07`` (the commit it
was filed against), measured in one run because this machine's speed drifts several times from
day to day. This script extracts ``src/dexmo`` of ``--rev`` (default :data:`FILED_AT`) with
``git archive`` (as :mod:`since_filing` does) and starts two worker processes, one importing
that copy and one this checkout. In ABBA order it asks each for ``--steps`` Q-learning steps on
the MuJoCo plant (seed ``--seed``), forward and rotate, and prints per code and task:

* CPU seconds per learning step (the ratio is the target);
* simulated seconds per action (the simulated time that settling waits and timeouts cost);
* the share of the CPU time inside ``mj_step`` (timed in the same run: the wrapper adds about
  1 us a call).

The two codes learn different trajectories (different numerics pick different actions), so a
ratio compares typical actions, not the same ones. Run (from a git clone):
``python benchmarks/learn_physics_since.py [--rounds N] [--steps N] [--rev REV]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from multiprocessing import get_context
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from since_filing import _extract, import_from

FILED_AT = "5213e07"
"""main when issue 29 was filed (its physics learning measurements)."""
TASKS = ("forward", "rotate")
REPO = Path(__file__).resolve().parent.parent


def _learn(task: str, steps: int, seed: int) -> dict[str, float]:
    import mujoco

    from dexmo.learn.experiment import learn
    from dexmo.plants.mujoco.plant import MuJoCoPlant

    plant = MuJoCoPlant(seed)
    simulated, actions, inside = [0.0], [0], [0.0]
    execute, original = plant.execute, mujoco.mj_step

    def counted(action: Any) -> Any:
        before = plant.physics.data.time
        try:
            return execute(action)
        finally:
            simulated[0] += plant.physics.data.time - before
            actions[0] += 1

    def timed(m: Any, d: Any, nstep: int = 1) -> None:
        start = time.perf_counter()
        original(m, d, nstep=nstep)
        inside[0] += time.perf_counter() - start

    plant.execute = counted  # type: ignore[method-assign]
    mujoco.mj_step = timed
    try:
        start = time.process_time()
        learn(plant, task, seed=seed, steps=steps)
        cpu = time.process_time() - start
    finally:
        mujoco.mj_step = original
    return {
        "cpu_per_step": cpu / steps,
        "sim_per_action": simulated[0] / max(1, actions[0]),
        "mj_share": inside[0] / cpu,
    }


def _worker(src: str, conn: Connection) -> None:
    if not import_from(src, conn):
        return
    while (job := conn.recv()) != "stop":
        conn.send(_learn(*job))


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2, help="ABBA rounds (default 2)")
    parser.add_argument("--steps", type=int, default=150, help="Q-steps a run (default 150)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rev", default=FILED_AT, help=f"the old code (default {FILED_AT})")
    args = parser.parse_args(argv)
    if args.rounds < 1 or args.steps < 1:
        parser.error("--rounds and --steps must be >= 1")
    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # inherited by both workers before NumPy loads
    results: dict[tuple[str, str], list[dict[str, float]]] = {}
    with tempfile.TemporaryDirectory(prefix="dexmo-learn-physics-") as tmp:
        sources = {"then": _extract(args.rev, Path(tmp)), "now": REPO / "src"}
        ctx = get_context("spawn")
        conns = {}
        for name, src in sources.items():
            parent, child = ctx.Pipe()
            ctx.Process(target=_worker, args=(str(src), child), daemon=True).start()
            ready = parent.recv()
            if isinstance(ready, Exception):
                raise SystemExit(f"learn_physics_since.py: {ready}")
            conns[name] = parent
        for r in range(args.rounds):
            order = ["then", "now"] if r % 2 == 0 else ["now", "then"]
            for task in TASKS:
                for name in order:
                    conns[name].send((task, args.steps, args.seed))
                    results.setdefault((name, task), []).append(conns[name].recv())
        for conn in conns.values():
            conn.send("stop")
    print(f"physics Q-learning, {args.steps} steps, seed {args.seed}: {args.rev} (then) vs now")
    for task in TASKS:
        then = [x["cpu_per_step"] for x in results[("then", task)]]
        now = [x["cpu_per_step"] for x in results[("now", task)]]
        ratios = [b / a for a, b in zip(then, now, strict=True)]
        print(
            f"  {task}: CPU per step {statistics.median(then) * 1e3:.1f} ms then, "
            f"{statistics.median(now) * 1e3:.1f} ms now: now/then {statistics.median(ratios):.2f}x "
            f"(rounds {min(ratios):.2f}-{max(ratios):.2f}x; target <= 0.5x)"
        )
        for name in ("then", "now"):
            runs = results[(name, task)]
            sim = statistics.median(x["sim_per_action"] for x in runs)
            share = statistics.median(x["mj_share"] for x in runs)
            print(f"    {name}: {sim:.2f} s simulated per action, mj_step {share:.0%} of CPU")


if __name__ == "__main__":
    main(sys.argv[1:])
