"""Learning on terrain on the quasi-static plant first (issue 32, item 3), then walking it.

``python benchmarks/terrain_learning.py`` runs, for each terrain and each stabilizer (``zmp``,
the paper's; ``moment_residual``):

1. the paper's Q-learning on the quasi-static plant on that terrain
   (:func:`dexmo.analysis.terrain.quasistatic_learning_job`), forward and rotate, on seeds
   0-9 and 100-109 (``--seeds``): successes (:mod:`dexmo.learn.success`, no greedy fall),
   steps to a fixed policy, falls while learning;
2. with ``--physics``, the forward and rotate policies learned there (``--walk-tasks``;
   moment-residual stabilizer, seed 0) walked 50 actions in physics on the same terrain
   (``--walk-terrains``), seeds 6000-6009 (``--walk-seeds``)
   (:func:`dexmo.analysis.terrain.walk_job`), beside the policy learned on the flat floor:
   success is :mod:`dexmo.learn.success`'s, with no fall.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from multiprocessing import Pool

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from dexmo.analysis.terrain import (  # noqa: E402
    quasistatic_learning,
    quasistatic_learning_job,
    walk_job,
)
from dexmo.knuckle.reachability import KnuckleMDP  # noqa: E402
from dexmo.learn.policy_file import PolicyFile  # noqa: E402
from dexmo.learn.success import succeeded  # noqa: E402


def seed_sets(text: str) -> list[list[int]]:
    out = []
    for part in text.split(","):
        a, b = (int(v) for v in part.split(":"))
        out.append(list(range(a, b)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terrains", default="flat,block:0.05,platform:0.05,ramp:5,ramp:-5")
    parser.add_argument("--stabilizers", default="zmp,moment_residual")
    parser.add_argument("--tasks", default="forward,rotate")
    parser.add_argument("--seeds", default="0:10,100:110")
    parser.add_argument("--physics", action="store_true")
    parser.add_argument("--walk-terrains", default="ramp:5,ramp:-5,platform:0.05")
    parser.add_argument("--walk-tasks", default="forward,rotate")
    parser.add_argument("--walk-seeds", default="6000:6010")
    parser.add_argument("--processes", type=int, default=2)
    args = parser.parse_args()
    start = time.time()
    with Pool(args.processes) as pool:
        print("quasi-static Q-learning on terrain: successes / runs, mean steps, learning falls")
        for terrain in args.terrains.split(","):
            for stabilizer in args.stabilizers.split(","):
                for task in args.tasks.split(","):
                    cells = []
                    for seeds in seed_sets(args.seeds):
                        jobs = [(terrain, stabilizer, task, s) for s in seeds]
                        rows = pool.map(quasistatic_learning_job, jobs)
                        ok = sum(r["succeeded"] for r in rows)
                        steps = [r["steps"] for r in rows if r["steps"] is not None]
                        mean = statistics.mean(steps) if steps else float("nan")
                        falls = sum(r["learning_falls"] for r in rows)
                        gain = statistics.mean(
                            r["forward_m"] if task in ("forward", "reverse") else r["rotation_rad"]
                            for r in rows
                        )
                        cells.append(
                            f"{seeds[0]}-{seeds[-1]}: {ok}/{len(rows)}, {mean:.0f} steps, "
                            f"{falls} falls, gain {gain:.2f}"
                        )
                    print(f"  {terrain:14s} {stabilizer:16s} {task:8s} " + " | ".join(cells))
        if args.physics:
            print("physics walks (moment residual) of policies learned on the quasi-static plant")
            mdp = KnuckleMDP()
            walk_seeds = seed_sets(args.walk_seeds)[0]
            for task in args.walk_tasks.split(","):
                for terrain in args.walk_terrains.split(","):
                    for learned_on in ("flat", terrain):
                        result = quasistatic_learning(learned_on, "auto", task, 0)
                        policy = PolicyFile.from_result(result, mdp)
                        jobs = [
                            (policy, terrain, "moment_residual", s, 0.0, 50) for s in walk_seeds
                        ]
                        rows = pool.map(walk_job, jobs)
                        ok = sum(
                            r["falls"] == 0
                            and succeeded(
                                task, r["forward_m"], r["rotation_rad"], r["displacement_m"]
                            )
                            for r in rows
                        )
                        key = "forward_m" if task in ("forward", "reverse") else "rotation_rad"
                        gain = statistics.mean(r[key] for r in rows)
                        falls = sum(r["falls"] for r in rows)
                        print(
                            f"  {task:8s} on {terrain:14s} learned on {learned_on:14s} "
                            f"{ok}/{len(rows)}, gain {gain:.2f}, {falls} falls"
                        )
    print(f"wall {time.time() - start:.0f} s")


if __name__ == "__main__":
    main()
