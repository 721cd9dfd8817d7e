"""On-line learning in physics: how fast the MuJoCo plant learns (issue 12).

``python benchmarks/learn_physics.py [--steps N] [--seed S]`` runs the paper's Q-learning on the
MuJoCo plant for N steps (default 200, forward task, concurrent actions) and prints, side by
side in one run:

* simulated seconds per wall second and per CPU second of the learning (target >= 40x real
  time in CPU time);
* Q-learning steps (actions run to convergence) per wall and CPU second;
* the bare ``mj_step`` ceiling: the same number of physics steps, nothing else, from the plant's
  stable quadruped with its servo references held (so with the same contacts);
* from a second, identical run with every ``mj_step`` call timed: the learning's own
  ``mj_step`` calls as a real-time factor (its speed with no Python at all) and their share of
  its CPU time, the form of the speed that carries across machines.

BLAS runs single-threaded (as in ``benchmarks/tour.py``): the controllers' matrices are tiny.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before NumPy is imported

import mujoco  # noqa: E402

from _mj_timer import MjStepTimer  # noqa: E402
from dexmo.knuckle.actions import Action  # noqa: E402
from dexmo.knuckle.plant import StepResult  # noqa: E402
from dexmo.learn.experiment import learn  # noqa: E402
from dexmo.plants.mujoco.plant import MuJoCoPlant  # noqa: E402


class TimedPlant(MuJoCoPlant):
    """The MuJoCo plant, summing the simulated time of the actions it runs."""

    simulated_s = 0.0
    physics_steps = 0

    def execute(self, action: Action) -> StepResult:
        before = self.physics.data.time
        try:
            return super().execute(action)
        finally:
            elapsed = self.physics.data.time - before
            self.simulated_s += elapsed
            self.physics_steps += round(elapsed / self.physics.timestep)


def bare_ceiling(plant: MuJoCoPlant, steps: int) -> float:
    """Simulated seconds per CPU second of ``steps`` bare mj_step calls from the stable
    quadruped, servo references held."""
    plant.reset()
    m, d = plant.physics.model, plant.physics.data
    start = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps * m.opt.timestep / (time.process_time() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="Q-learning steps (default 200)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.steps < 1:
        parser.error("--steps must be >= 1")
    plant = TimedPlant(args.seed)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    result = learn(plant, "forward", seed=args.seed, steps=args.steps)
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    actions = args.steps + len(result.greedy_trace.actions)  # learning + greedy evaluation
    sim = plant.simulated_s
    ceiling = bare_ceiling(plant, plant.physics_steps)
    print(
        f"physics learning, seed {args.seed}: {args.steps} Q-steps + "
        f"{len(result.greedy_trace.actions)} greedy actions, {sim:.0f} s simulated, "
        f"{result.falls} falls"
    )
    print(
        f"  {sim / wall:.1f}x real time in wall time, {sim / cpu:.1f}x in CPU time "
        f"(target >= 40x); bare mj_step ceiling {ceiling:.1f}x"
    )
    print(f"  {actions / wall:.1f} actions per wall second, {actions / cpu:.1f} per CPU second")
    print(f"  {sim / actions:.2f} s simulated per action")
    plant = TimedPlant(args.seed)
    with MjStepTimer() as timer:
        cpu0 = time.process_time()
        learn(plant, "forward", seed=args.seed, steps=args.steps)
        cpu = time.process_time() - cpu0
    inside = plant.simulated_s / timer.seconds
    print(
        f"  second run, mj_step timed: its own mj_step calls {inside:.1f}x real time, "
        f"{timer.seconds / cpu:.0%} of its CPU time"
    )


if __name__ == "__main__":
    main()
