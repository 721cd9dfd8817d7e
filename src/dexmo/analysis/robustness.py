"""Success against randomization (issue 31): the tour and the learned gaits on randomized robots.

At each level of :mod:`dexmo.ubot.variation` (0: the nominal robot; 1: the documented ranges)
and on each seed, three behaviours run in physics:

* the postural tour of Fig. 2 (:func:`dexmo.posture.tour.run_tour`), judged by its phases' end
  checks;
* a forward and a rotate walk of 50 greedy actions on the MuJoCo plant, with the policy the
  paper's Q-learning fixes on the quasi-static plant (seed 0). A walk succeeds if it does its
  task (:mod:`dexmo.learn.success`) without a fall.

:func:`success_against_level` returns the success rate of each behaviour per level and, per
behaviour and level, the phases (or faults) that failed with their counts; ``benchmarks/
robustness.py`` and ``dexmo reproduce`` run it, the latter with fewer seeds.
"""

from __future__ import annotations

import collections
from collections.abc import Callable, Sequence
from typing import Any

from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import learn
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.success import shortfall
from dexmo.learn.walk import walk
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.plants.quasistatic import QuasiStaticPlant
from dexmo.posture.tour import run_tour, tour_summary

LEVELS = (0.0, 0.5, 1.0, 1.5)
"""The randomization levels measured by default: nominal, half, the ranges, half as wide again."""

WALK_ACTIONS = 50


def quasistatic_policies(seed: int = 0) -> dict[str, PolicyFile]:
    """The paper's Q-learning's forward and rotate policies on the quasi-static plant."""
    mdp = KnuckleMDP()
    return {
        task: PolicyFile.from_result(learn(QuasiStaticPlant(), task, seed=seed, mdp=mdp), mdp)
        for task in ("forward", "rotate")
    }


def tour_job(job: tuple[float, int]) -> tuple[bool, str]:
    """The tour of seed ``job[1]`` at level ``job[0]``: success, and its first failed phase."""
    level, seed = job
    phases = run_tour(seed, randomize=level)
    failed = [p.name for p in phases if not p.success]
    return tour_summary(phases)["success"], failed[0] if failed else ""


def walk_job(job: tuple[PolicyFile, float, int]) -> tuple[bool, str]:
    """A 50-action walk of ``policy`` on seed ``seed``'s robot at ``level``: success, and why
    not (the first fault, or "task not done: " and the part of the criterion missed)."""
    policy, level, seed = job
    mdp = policy.mdp()
    try:
        robot = MuJoCoFactory(randomize=level)(seed)
    except PlantFault as exc:  # a randomized quadruped that does not stand
        return False, f"start: {str(exc)[:60]}"
    result = walk(robot, mdp, policy.chooser(mdp), WALK_ACTIONS, task=policy.task, seed=seed)
    trace = result.trace
    missed = shortfall(
        policy.task, trace.forward[-1], trace.rotation[-1], trace.displacement, numbers=False
    )
    if trace.falls == 0 and not missed:
        return True, ""
    faults = [s.fault for s in result.steps if s.fell]
    if faults:
        return False, faults[0][:60]
    return False, f"task not done: {missed}"


def success_against_level(
    tour_seeds: Sequence[int],
    walk_seeds: Sequence[int],
    *,
    levels: Sequence[float] = LEVELS,
    policies: dict[str, PolicyFile] | None = None,
    workers: int = 2,
    backend: str = "local",
    address: str | None = None,
    on_done: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Success rates per behaviour and level (module docstring), with the failures' causes.
    ``policies`` (task to policy) default to :func:`quasistatic_policies`; ``on_done(label)``
    is called after each behaviour and level. The runs go to ``workers`` local processes or a
    Ray cluster (``backend``, ``address``: :func:`dexmo.learn.backend.map_groups`)."""
    from dexmo.learn.backend import Call, map_groups

    chosen = policies if policies is not None else quasistatic_policies()
    groups: dict[tuple[str, float], list[Call]] = {}
    for level in levels:
        if tour_seeds:
            groups["tour", level] = [(tour_job, (level, s)) for s in tour_seeds]
    for task, policy in chosen.items():
        for level in levels:
            if walk_seeds:
                groups[f"{task} walk", level] = [(walk_job, (policy, level, s)) for s in walk_seeds]

    def announce(key: tuple[str, float]) -> None:
        if on_done is not None:
            on_done(f"{key[0]}, level {key[1]:g}")

    outcomes = map_groups(
        groups, backend=backend, workers=workers, address=address, on_group=announce
    )
    rates: dict[str, dict[str, float]] = {}
    causes: dict[str, dict[str, dict[str, int]]] = {}
    for (name, level), out in outcomes.items():
        key = f"{level:g}"
        rates.setdefault(name, {})[key] = sum(ok for ok, _ in out) / len(out)
        counts = collections.Counter(why for ok, why in out if not ok)
        causes.setdefault(name, {})[key] = dict(counts.most_common())
    return {
        "levels": [float(v) for v in levels],
        "tour_seeds": list(tour_seeds),
        "walk_seeds": list(walk_seeds),
        "success": rates,
        "failures": causes,
    }


def draw_success(result: dict[str, Any], path: Any) -> Any:
    """Success against the level, one line per behaviour (matplotlib, PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for name, by_level in result["success"].items():
        levels = sorted(by_level, key=float)
        seeds = result["tour_seeds"] if name == "tour" else result["walk_seeds"]
        ax.plot(
            [float(v) for v in levels],
            [100 * by_level[v] for v in levels],
            marker="o",
            label=f"{name} ({len(seeds)} seeds)",
        )
    ax.set_xlabel("randomization level (1 = the documented ranges)")
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
