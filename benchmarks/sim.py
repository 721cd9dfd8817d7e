"""mj_step throughput of the uBot-5 scene: bare, through ``physics.step()`` (which reads
MuJoCo's warning counters every step: NaN, divergence and the other faults), and with every
accessor read each step.

Issue 4 target: reading every accessor costs at most 50 % over the bare step. The paper's
variables are MuJoCo sensors (computed in C inside mj_step, so they are part of the bare step
too); what is measured here is the Python side of reading them, two ways:

* **individual accessors**: theta1, theta2, theta3, theta4 of both arms, l4, the COM ground
  projection and the ZMP of the quadruped and of the left tripod, one call each per step;
* **one snapshot**: :meth:`UBotPhysics.paper_variables`, all of the above plus the right
  tripod's ZMP and the per-part normal forces in one call.

The three loops run in one process, interleaved, many short repeats; the best (least
disturbed) repeat of each is kept, because this machine is noisy.
Run: ``python benchmarks/sim.py``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import mujoco

from dexmo.ubot.physics import LEFT_TRIPOD_SUPPORT, QUADRUPED_SUPPORT, UBotPhysics
from dexmo.ubot.posing import pose


def individual_accessors(physics: UBotPhysics) -> None:
    physics.body_tilt()
    physics.shoulder_angle("left")
    physics.elbow_angle("left")
    physics.forelimb_attitude("left")
    physics.forelimb_attitude("right")
    physics.endpoint_axle_distance("left")
    physics.com_ground()
    physics.zmp(QUADRUPED_SUPPORT)
    physics.zmp(LEFT_TRIPOD_SUPPORT)


def snapshot(physics: UBotPhysics) -> None:
    physics.paper_variables()


def nothing(physics: UBotPhysics) -> None:
    return None


def timed(
    physics: UBotPhysics, read: Callable[[UBotPhysics], None], n: int, checked: bool = False
) -> float:
    """Seconds per step of n steps, each followed by ``read``; ``checked`` steps through
    :meth:`UBotPhysics.step` (MuJoCo's warning counters read every step) instead of
    ``mj_step``."""
    m, d = physics.model, physics.data
    start = time.perf_counter()
    if checked:
        for _ in range(n):
            physics.step()
            read(physics)
    else:
        for _ in range(n):
            mujoco.mj_step(m, d)
            read(physics)
    return (time.perf_counter() - start) / n


def main(repeats: int = 30, n: int = 1000) -> None:
    physics = UBotPhysics()
    loops = {
        "bare mj_step": (nothing, False),
        "physics.step()": (nothing, True),
        "mj_step + individual accessors": (individual_accessors, False),
        "physics.step() + individual accessors": (individual_accessors, True),
        "mj_step + paper_variables()": (snapshot, False),
        "physics.step() + paper_variables()": (snapshot, True),
    }
    best = dict.fromkeys(loops, float("inf"))
    for _ in range(repeats):
        for name, (read, checked) in loops.items():
            pose(physics, "quadruped")
            best[name] = min(best[name], timed(physics, read, n, checked))
    bare = best["bare mj_step"]
    for name, t in best.items():
        print(
            f"{name:<40}: {1 / t:10,.0f} steps/s ({t * 1e6:5.1f} us), "
            f"overhead {100 * (t / bare - 1):4.0f} % (target for the whole path <= 50 %)"
        )
    print(f"real-time factor bare      : {physics.timestep / bare:.0f}x")


if __name__ == "__main__":
    main()
