"""Wall time of the 10-experiment forward reproduction on the quasi-static plant, and Q-updates
per second (target: the 10 experiments under 2 s), beside the model-based learners' runs and the
whole ``dexmo learn --runs 10`` command (process start and imports included).

Two timings side by side: a cold plant (empty transition memo, as a fresh process sees it) and
a warm one (memo filled by the first pass), plus the learner alone on a replayed table. The
cold timing is repeated with fresh plants and the best kept, because this machine is noisy.
Run: ``python benchmarks/learn.py``.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import learn
from dexmo.learn.model_based import LEARNERS
from dexmo.learn.qlearning import QLearner
from dexmo.plants.quasistatic import QuasiStaticPlant

DEXMO = Path(sys.executable).with_name("dexmo")


def ten_experiments(
    plant: QuasiStaticPlant, mdp: KnuckleMDP, learner: str = "q"
) -> tuple[float, int]:
    start = time.perf_counter()
    steps = sum(
        learn(plant, "forward", seed=k, mdp=mdp, learner=learner).convergence_steps
        for k in range(10)
    )
    return time.perf_counter() - start, steps


def whole_command(learner: str) -> float:
    """Wall time of ``dexmo learn --task forward --runs 10 --seed 0 --json``."""
    start = time.perf_counter()
    cmd = [str(DEXMO), "learn", "--task", "forward", "--runs", "10", "--seed", "0", "--json"]
    cmd += ["--learner", learner]
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - start


def q_updates_per_second(n: int = 200_000) -> float:
    mdp = KnuckleMDP()
    learner = QLearner(len(mdp.actions), seed=0)
    rng = np.random.default_rng(0)
    states = mdp.states
    valid = [mdp.valid_action_indices(s) for s in states]
    picks = rng.integers(len(states), size=(n, 2))
    start = time.perf_counter()
    for i, j in picks:
        s, t = states[i], states[j]
        k = learner.select(s, valid[i])
        learner.update(s, k, -0.05, t, valid[j])
        learner.refresh_greedy(s, valid[i])
    return n / (time.perf_counter() - start)


def main(repeats: int = 3) -> None:
    mdp = KnuckleMDP()
    colds, warms = [], []
    for _ in range(repeats):  # a fresh plant each time: its memo starts empty
        plant = QuasiStaticPlant()
        cold, steps = ten_experiments(plant, mdp)
        warm, _ = ten_experiments(plant, mdp)
        colds.append(cold)
        warms.append(warm)
    runs = ", ".join(f"{t:.2f}" for t in colds)
    print(
        f"10 forward experiments, cold plant : {min(colds):6.2f} s best of {repeats} ({runs} s;"
        f" {steps} learning steps; target < 2 s)"
    )
    print(f"10 forward experiments, warm plant : {min(warms):6.2f} s")
    print(f"Q-learning step (select+update+greedy) : {q_updates_per_second():,.0f} per s")
    for learner in LEARNERS:
        elapsed, steps = ten_experiments(QuasiStaticPlant(), mdp, learner)
        print(
            f"10 forward experiments, {learner:<11}: {elapsed:6.2f} s cold, {steps / 10:.1f} "
            f"steps each; whole command `dexmo learn --runs 10 --learner {learner}`: "
            f"{whole_command(learner):.2f} s"
        )


if __name__ == "__main__":
    main()
