"""Success against randomization (issue 31): the tour and the learned gaits on randomized robots.

``python benchmarks/robustness.py`` runs, at each level of :mod:`dexmo.ubot.variation` (0: the
nominal robot; 1: the documented ranges; default levels 0, 0.5, 1, 1.5) and on seeds no tuning
used (default 5000-5099, 2 processes):

* the postural tour of Fig. 2 (:func:`dexmo.posture.tour.run_tour`), judged by its phases' end
  checks;
* a forward and a rotate walk of 50 greedy actions on the MuJoCo plant, each with the policy the
  paper's Q-learning learned on the quasi-static plant (seed 0) and the one it learned in
  physics on the nominal robot (seed 2, the first seed whose rotate policy succeeds there;
  forward seed 0). A walk succeeds if it does its task (:mod:`dexmo.learn.success`) without a
  fall.

It prints the success rate per behaviour and level, and the phases (or faults) that failed with
their counts. ``--seeds A:B``, ``--levels 0,1`` and ``--only`` (``tour``, ``walks``) narrow it;
``--figure PATH`` also draws the rates against the level.
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
from multiprocessing import Pool

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from dexmo.knuckle.reachability import KnuckleMDP  # noqa: E402
from dexmo.learn.experiment import learn  # noqa: E402
from dexmo.learn.policy_file import PolicyFile  # noqa: E402
from dexmo.learn.walk import walk  # noqa: E402
from dexmo.plants.mujoco import MuJoCoFactory  # noqa: E402
from dexmo.plants.quasistatic import QuasiStaticPlant  # noqa: E402
from dexmo.posture.tour import run_tour, tour_summary  # noqa: E402

PHYSICS_POLICY_SEEDS = {"forward": 0, "rotate": 2}
"""The physics-learned policies' learning seeds (module docstring)."""


def learned_policies() -> dict[str, PolicyFile]:
    """Each task's policy learned on each plant: ``"<task>/<plant>"``."""
    mdp = KnuckleMDP()
    policies = {}
    for task in ("forward", "rotate"):
        qs = learn(QuasiStaticPlant(), task, seed=0, mdp=mdp)
        policies[f"{task}/quasistatic"] = PolicyFile.from_result(qs, mdp)
        seed = PHYSICS_POLICY_SEEDS[task]
        mj = learn(MuJoCoFactory()(seed), task, seed=seed, mdp=mdp)
        if not mj.succeeded:
            raise RuntimeError(f"the {task} policy learned in physics (seed {seed}) fails")
        policies[f"{task}/mujoco"] = PolicyFile.from_result(mj, mdp)
    return policies


def tour_job(job: tuple[float, int]) -> tuple[bool, str]:
    level, seed = job
    phases = run_tour(seed, randomize=level)
    failed = [p.name for p in phases if not p.success]
    return tour_summary(phases)["success"], failed[0] if failed else ""


def walk_job(job: tuple[PolicyFile, float, int]) -> tuple[bool, str]:
    policy, level, seed = job
    mdp = policy.mdp()
    try:
        robot = MuJoCoFactory(randomize=level)(seed)
    except Exception as exc:  # noqa: BLE001 - a randomized quadruped that does not stand
        return False, f"start: {str(exc)[:60]}"
    result = walk(robot, mdp, policy.chooser(mdp), 50, task=policy.task, seed=seed)
    trace = result.trace
    from dexmo.learn.success import succeeded

    ok = trace.falls == 0 and succeeded(
        policy.task, trace.forward[-1], trace.rotation[-1], trace.displacement
    )
    if ok:
        return True, ""
    faults = [s.fault for s in result.steps if s.fell]
    return False, (faults[0][:60] if faults else "task not done")


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="5000:5100")
    parser.add_argument("--levels", default="0,0.5,1,1.5")
    parser.add_argument("--only", choices=("tour", "walks"), default=None)
    parser.add_argument("--figure", default=None)
    args = parser.parse_args(argv)
    a, b = (int(v) for v in args.seeds.split(":"))
    seeds = list(range(a, b))
    levels = [float(v) for v in args.levels.split(",")]
    rates: dict[str, dict[float, float]] = collections.defaultdict(dict)
    causes: dict[tuple[str, float], collections.Counter[str]] = {}
    with Pool(2) as pool:
        if args.only != "walks":
            for level in levels:
                out = pool.map(tour_job, [(level, s) for s in seeds])
                rates["tour"][level] = sum(ok for ok, _ in out) / len(out)
                causes[("tour", level)] = collections.Counter(why for ok, why in out if not ok)
                print(f"tour level {level:g}: {rates['tour'][level]:.0%}", flush=True)
        if args.only != "tour":
            for name, policy in learned_policies().items():
                for level in levels:
                    out = pool.map(walk_job, [(policy, level, s) for s in seeds])
                    rates[name][level] = sum(ok for ok, _ in out) / len(out)
                    causes[(name, level)] = collections.Counter(why for ok, why in out if not ok)
                    print(f"{name} walk level {level:g}: {rates[name][level]:.0%}", flush=True)
    print(f"\nsuccess on seeds {a}-{b - 1} ({len(seeds)})")
    print("behaviour".ljust(24) + "".join(f"level {lv:<6g}" for lv in levels))
    for name, by_level in rates.items():
        print(name.ljust(24) + "".join(f"{by_level[lv]:<12.0%}" for lv in levels))
    print("\nfailures by phase or fault:")
    for (name, level), counter in causes.items():
        for why, n in counter.most_common():
            print(f"  {name}, level {level:g}: {n} x {why}")
    if args.figure:
        draw(rates, args.figure, len(seeds))


def draw(rates: dict[str, dict[float, float]], path: str, n: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for name, by_level in rates.items():
        levels = sorted(by_level)
        ax.plot(levels, [100 * by_level[lv] for lv in levels], marker="o", label=name)
    ax.set_xlabel("randomization level (1 = the documented ranges)")
    ax.set_ylabel(f"success, % of {n} seeds")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1:])
