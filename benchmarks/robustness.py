"""Success against randomization (issue 31): the tour and the learned gaits on randomized robots.

``python benchmarks/robustness.py`` runs :func:`dexmo.analysis.robustness.success_against_level`
at levels 0, 0.5, 1 and 1.5 on seeds no tuning used (default 5000-5099 for the tour, 5000-5049
for the walks, 2 processes), with the walks' policies learned by the paper's Q-learning on the
quasi-static plant (seed 0) and, with ``--physics-policies``, also the ones it learned in physics
on the nominal robot (per task, the first learning seed from 0 whose policy succeeds there:
forward seed 1 and rotate seed 0 on 2026-12-22, second session). It prints the success rate
per behaviour and level and the phases (or faults) that failed, with their counts.
``--tour-seeds A:B``, ``--walk-seeds A:B`` and ``--levels 0,1`` change the sets; ``--figure
PATH`` draws the rates against the level.
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from dexmo.analysis.robustness import (  # noqa: E402
    draw_success,
    quasistatic_policies,
    success_against_level,
)
from dexmo.knuckle.reachability import KnuckleMDP  # noqa: E402
from dexmo.learn.experiment import learn  # noqa: E402
from dexmo.learn.policy_file import PolicyFile  # noqa: E402
from dexmo.plants.mujoco import MuJoCoFactory  # noqa: E402

PHYSICS_POLICY_TRIES = 10
"""Learning seeds tried, from 0, for a physics-learned policy that succeeds (module docstring)."""


def physics_policies() -> dict[str, PolicyFile]:
    """Per task, the policy of the first learning seed whose greedy policy succeeds in physics
    on the nominal robot; raises ``RuntimeError`` if none of :data:`PHYSICS_POLICY_TRIES` does."""
    mdp = KnuckleMDP()
    policies = {}
    for task in ("forward", "rotate"):
        for seed in range(PHYSICS_POLICY_TRIES):
            result = learn(MuJoCoFactory()(seed), task, seed=seed, mdp=mdp)
            if result.succeeded:
                print(f"the {task} policy learned in physics: seed {seed}", file=sys.stderr)
                policies[task] = PolicyFile.from_result(result, mdp)
                break
        else:
            raise RuntimeError(
                f"no {task} policy learned in physics on seeds 0-{PHYSICS_POLICY_TRIES - 1} "
                "succeeds"
            )
    return policies


def seeds(text: str) -> list[int]:
    a, b = (int(v) for v in text.split(":"))
    return list(range(a, b))


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tour-seeds", default="5000:5100")
    parser.add_argument("--walk-seeds", default="5000:5050")
    parser.add_argument("--levels", default="0,0.5,1,1.5")
    parser.add_argument("--physics-policies", action="store_true")
    parser.add_argument("--figure", default=None)
    args = parser.parse_args(argv)
    levels = [float(v) for v in args.levels.split(",")]
    result = success_against_level(
        seeds(args.tour_seeds),
        seeds(args.walk_seeds),
        levels=levels,
        policies=quasistatic_policies(),
        on_done=lambda label: print(f"done: {label}", flush=True),
    )
    if args.physics_policies:
        physics = success_against_level(
            [], seeds(args.walk_seeds), levels=levels, policies=physics_policies()
        )
        for kind in ("success", "failures"):
            for name, by_level in physics[kind].items():
                result[kind][f"{name} (learned in physics)"] = by_level
    print(f"\nsuccess (tour seeds {args.tour_seeds}, walk seeds {args.walk_seeds})")
    print("behaviour".ljust(34) + "".join(f"level {lv:<6g}" for lv in levels))
    for name, by_level in result["success"].items():
        print(name.ljust(34) + "".join(f"{by_level[f'{lv:g}']:<12.0%}" for lv in levels))
    print("\nfailures by phase or fault:")
    for name, by_level in result["failures"].items():
        for level, counts in by_level.items():
            for why, n in counts.items():
                print(f"  {name}, level {level}: {n} x {why}")
    if args.figure:
        draw_success(result, args.figure)


if __name__ == "__main__":
    main(sys.argv[1:])
