"""mj_step throughput of the uBot-5 scene, bare and with every accessor read each step.

Issue 4 target: reading every accessor costs at most 50 % over the bare step. Both loops run in
one process, alternated, and the best of several repeats is kept. Run: ``python benchmarks/sim.py``.
"""

from __future__ import annotations

import time

import mujoco

from dexmo.ubot.physics import LEFT_TRIPOD_SUPPORT, QUADRUPED_SUPPORT, UBotPhysics
from dexmo.ubot.posing import pose


def bare(physics: UBotPhysics, n: int) -> float:
    m, d = physics.model, physics.data
    start = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    return time.perf_counter() - start


def with_accessors(physics: UBotPhysics, n: int) -> float:
    m, d = physics.model, physics.data
    start = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
        physics.body_tilt()
        physics.shoulder_angle("left")
        physics.elbow_angle("left")
        physics.forelimb_attitude("left")
        physics.forelimb_attitude("right")
        physics.endpoint_axle_distance("left")
        physics.com_ground()
        physics.zmp(QUADRUPED_SUPPORT)
        physics.zmp(LEFT_TRIPOD_SUPPORT)
    return time.perf_counter() - start


def main() -> None:
    n = 2000
    physics = UBotPhysics()
    best_bare = best_acc = float("inf")
    for _ in range(5):
        pose(physics, "quadruped")
        best_bare = min(best_bare, bare(physics, n))
        pose(physics, "quadruped")
        best_acc = min(best_acc, with_accessors(physics, n))
    print(f"bare mj_step          : {n / best_bare:10,.0f} steps/s ({best_bare / n * 1e6:.1f} us)")
    print(f"step + all accessors  : {n / best_acc:10,.0f} steps/s ({best_acc / n * 1e6:.1f} us)")
    print(f"accessor overhead     : {100 * (best_acc / best_bare - 1):.0f} % (target <= 50 %)")
    print(f"real-time factor bare : {n * physics.timestep / best_bare:.0f}x")


if __name__ == "__main__":
    main()
