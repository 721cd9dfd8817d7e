"""Stances and walks on terrain (issue 32), the moment-residual stabilizer beside the ZMP one.

``python benchmarks/terrain.py`` runs, on seeds no tuning used (6000-6019 for the stances,
6000-6009 for the walks, 2 processes), for each terrain and each stabilizer (``zmp``, the
paper's; ``moment_residual``):

1. the quadruped and both tripods held 5 s (:func:`dexmo.analysis.terrain.stance_job`), and
   beside a wall (``wall:D``) the right tripod with its left knuckle braced on the wall;
2. the forward policy of the paper's Q-learning on the quasi-static plant (seed 0) walked 50
   actions (``--actions``) (:func:`dexmo.analysis.terrain.walk_job`): success is a gain of at least
   ``--min-gain`` m (0.3) with no fall.

On a platform a walk also succeeds "onto the platform" when both knuckles come to rest on it and
the walk then gains ``--platform-gain`` m more (0.2) before its first fall.

``--terrains flat,wall:0.35`` and ``--stance-seeds A:B`` / ``--walk-seeds A:B`` change the sets;
``--no-walks`` / ``--no-stances`` skip a part; ``--randomize LEVEL`` runs each seed's randomized
robot and floor (:mod:`dexmo.ubot.variation`), so that the seeds vary friction, masses and
poses, not only the initial arm angles.
"""

from __future__ import annotations

import argparse
import os
import time
from collections import Counter
from multiprocessing import Pool

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from dexmo.analysis.robustness import quasistatic_policies  # noqa: E402
from dexmo.analysis.terrain import (  # noqa: E402
    BRACED_STANCES,
    STANCE_ACTIONS,
    stance_job,
    walk_job,
)

STABILIZERS = ("zmp", "moment_residual")


def seeds(text: str) -> list[int]:
    a, b = (int(v) for v in text.split(":"))
    return list(range(a, b))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terrains", default="flat,block:0.05,ramp:5,ramp:-5,platform:0.05")
    parser.add_argument("--stance-seeds", default="6000:6020")
    parser.add_argument("--walk-seeds", default="6000:6010")
    parser.add_argument("--min-gain", type=float, default=0.3)
    parser.add_argument("--randomize", type=float, default=0.0)
    parser.add_argument("--platform-gain", type=float, default=0.2)
    parser.add_argument("--actions", type=int, default=50)
    parser.add_argument("--no-walks", action="store_true")
    parser.add_argument("--no-stances", action="store_true")
    args = parser.parse_args()
    terrains = args.terrains.split(",")
    policy = None if args.no_walks else quasistatic_policies(0)["forward"]
    with Pool(2) as pool:
        for terrain in terrains:
            for stabilizer in STABILIZERS:
                start = time.perf_counter()
                line = [f"{terrain:<14} {stabilizer:<16}"]
                if not args.no_stances:
                    stances = [*STANCE_ACTIONS]
                    if terrain.startswith("wall"):
                        stances += [*BRACED_STANCES]
                    for stance in stances:
                        jobs = [
                            (terrain, stabilizer, stance, s, args.randomize)
                            for s in seeds(args.stance_seeds)
                        ]
                        results = pool.map(stance_job, jobs)
                        held = sum(ok for ok, _ in results)
                        line.append(f"{stance} {held}/{len(results)}")
                        why = Counter(w for ok, w in results if not ok)
                        for w, n in why.most_common(2):
                            line.append(f"  [{n}x {w}]")
                if policy is not None:
                    jobs = [
                        (policy, terrain, stabilizer, s, args.randomize, args.actions)
                        for s in seeds(args.walk_seeds)
                    ]
                    walks = pool.map(walk_job, jobs)
                    good = sum(w["falls"] == 0 and w["forward_m"] >= args.min_gain for w in walks)
                    gains = sorted(round(w["forward_m"], 2) for w in walks)
                    falls = sum(w["falls"] for w in walks)
                    line.append(f"walks {good}/{len(walks)} (gains {gains}, {falls} falls)")
                    if terrain.startswith("platform"):
                        after = [w["gain_after_raised_m"] for w in walks]
                        onto = sum(a is not None and a >= args.platform_gain for a in after)
                        shown = [None if a is None else round(a, 2) for a in after]
                        line.append(f"onto the platform {onto}/{len(walks)} (then {shown})")
                    faults = Counter(w["fault"] for w in walks if w["fault"])
                    for w, n in faults.most_common(1):
                        line.append(f"  [{n}x {w}]")
                line.append(f"({time.perf_counter() - start:.0f} s)")
                print("  ".join(line), flush=True)


if __name__ == "__main__":
    main()
