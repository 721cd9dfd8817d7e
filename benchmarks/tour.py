"""Real-time factor of the postural tour in physics, in wall and CPU time, beside the ceiling
that bare ``mj_step`` sets for the same model and number of steps (targets: issue 11 >= 40x in
CPU time, issue 16 >= 80x). Run: ``python benchmarks/tour.py [SEEDS...]``.

BLAS runs single-threaded here (``OPENBLAS_NUM_THREADS=1`` unless set): the tour's matrices are
3 x 3 to 10 x 10, and with two threads OpenBLAS's idle worker spins after each call, which adds
about 25 % of CPU time (47x instead of 58x on seed 0) without changing wall time.
"""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before NumPy is imported (docstring)

import mujoco  # noqa: E402

from dexmo.posture.tour import run_tour, tour_summary  # noqa: E402
from dexmo.ubot.physics import UBotPhysics  # noqa: E402
from dexmo.ubot.posing import pose  # noqa: E402


def bare_ceiling(steps: int) -> float:
    """Simulated seconds per CPU second of ``steps`` bare mj_step calls from the quadruped."""
    physics = UBotPhysics()
    pose(physics, "quadruped")
    m, d = physics.model, physics.data
    start = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps * physics.timestep / (time.process_time() - start)


def main(seeds: list[int]) -> None:
    timestep = UBotPhysics().timestep
    for seed in seeds:
        wall0, cpu0 = time.perf_counter(), time.process_time()
        summary = tour_summary(run_tour(seed))
        wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
        sim = summary["simulated_s"]
        ceiling = bare_ceiling(int(sim / timestep))
        print(
            f"seed {seed}: {sim:.1f} s simulated; {sim / wall:.1f}x real time in wall time, "
            f"{sim / cpu:.1f}x in CPU time (targets >= 40x / >= 80x); bare mj_step ceiling "
            f"{ceiling:.0f}x; success={summary['success']}"
        )


if __name__ == "__main__":
    main([int(s) for s in sys.argv[1:]] or [0, 1])
