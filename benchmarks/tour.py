"""The postural tour in physics: success over many unseen seeds, and its real-time factor.

``python benchmarks/tour.py`` runs

1. **speed**: seeds 0 and 1 one after the other, wall and CPU time beside two ceilings: bare
   ``mj_step`` from the quadruped at rest for the same number of steps, and the time the tour's
   own ``mj_step`` calls take, with their share of the tour's CPU time (timed in a second run,
   within which both are measured), the speed with no Python at all, and the tour's speed as a
   fraction of the bare ceiling, the form of the target that carries across machines (targets:
   issue 11 >= 40x in CPU time, issue 16 >= 80x; issue 16 measured a ceiling of about 120x,
   so 80x is two thirds of it);
2. **robustness**: the tour from 100 seeds that no tuning used (``--seeds 1000:1100``, 2
   processes), each phase judged by its end checks (:mod:`dexmo.plants.mujoco.checks`), with the
   worst knuckle slip of the stance and endpoint phases, the worst interpenetration of two robot
   geoms (limit 5 mm), and the worst |theta4 - pi/2| of each push-up phase.

``--seeds A:B`` or a list of seeds changes the robustness set; ``--no-speed`` skips part 1.

BLAS runs single-threaded here (``OPENBLAS_NUM_THREADS=1`` unless set): the tour's matrices are
3 x 3 to 10 x 10, and with two threads OpenBLAS's idle worker spins after each call, which adds
about 25 % of CPU time (47x instead of 58x on seed 0) without changing wall time.
"""

from __future__ import annotations

import os
import sys
import time
from multiprocessing import Pool

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before NumPy is imported (docstring)

import mujoco  # noqa: E402

from _mj_timer import MjStepTimer  # noqa: E402
from dexmo.posture.tour import TOUR_PHASES, run_tour, tour_summary  # noqa: E402
from dexmo.ubot.physics import UBotPhysics  # noqa: E402
from dexmo.ubot.posing import pose  # noqa: E402

STANCE_PHASES = ("stabilize", "raise", "place")


def bare_ceiling(steps: int) -> float:
    """Simulated seconds per CPU second of ``steps`` bare mj_step calls from the quadruped."""
    physics = UBotPhysics()
    pose(physics, "quadruped")
    m, d = physics.model, physics.data
    start = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps * physics.timestep / (time.process_time() - start)


def mj_step_share(seed: int) -> tuple[float, float]:
    """(the tour's own mj_step calls as a real-time factor, their share of the tour's CPU
    time), both from one run with every mj_step call timed: the speed the tour would have with
    no Python at all (its steps cost more than the quadruped's at rest: moving contacts, more
    solver work), and how close it comes, measured within one run so that the machine's speed
    drifting between runs does not enter. The timing adds about 1 us per step."""
    with MjStepTimer() as timer:
        cpu0 = time.process_time()
        summary = tour_summary(run_tour(seed))
        cpu = time.process_time() - cpu0
    return float(summary["simulated_s"]) / timer.seconds, timer.seconds / cpu


def speed(seeds: list[int]) -> None:
    timestep = UBotPhysics().timestep
    for seed in seeds:
        wall0, cpu0 = time.perf_counter(), time.process_time()
        summary = tour_summary(run_tour(seed))
        wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
        sim = summary["simulated_s"]
        ceiling = bare_ceiling(int(sim / timestep))
        inside, share = mj_step_share(seed)
        print(
            f"seed {seed}: {sim:.1f} s simulated; {sim / wall:.1f}x real time in wall time, "
            f"{sim / cpu:.1f}x in CPU time (targets >= 40x / >= 80x); ceilings: bare mj_step "
            f"from the quadruped {ceiling:.0f}x, the tour's own mj_step calls {inside:.0f}x; "
            f"the tour runs at {sim / cpu / ceiling:.0%} of the bare ceiling (80x of 120x: "
            f"67 %), and mj_step is {share:.0%} of its CPU time; success={summary['success']}"
        )


def one_tour(seed: int) -> dict[str, object]:
    worst = [0.0]

    def probe(physics: UBotPhysics) -> None:
        d = physics.data
        for i in range(d.ncon):
            c = d.contact[i]
            if floor not in (c.geom1, c.geom2):
                worst[0] = max(worst[0], -float(c.dist))

    floor = UBotPhysics().model.geom("floor").id
    summary = tour_summary(run_tour(seed, on_step=probe))
    summary["seed"] = seed
    summary["self_penetration_m"] = worst[0]
    return summary


def robustness(seeds: list[int]) -> None:
    start = time.perf_counter()
    with Pool(2) as pool:
        results = pool.map(one_tour, seeds)
    ok = [r for r in results if r["success"]]
    print(
        f"tour success: {len(ok)}/{len(results)} seeds ({seeds[0]}..{seeds[-1]}), "
        f"{time.perf_counter() - start:.0f} s wall"
    )
    for r in results:
        if not r["success"]:
            bad = [(p["name"], p["note"]) for p in r["phases"] if not p["success"]]
            print(f"  seed {r['seed']} failed: {bad}; not run: {len(r['skipped'])} phases")
    slips = [
        (p["slip_m"], p["name"], r["seed"])
        for r in results
        for p in r["phases"]
        if p["slip_m"] is not None and p["name"].startswith(STANCE_PHASES)
    ]
    slip, name, seed = max(slips)
    print(
        f"worst knuckle slip in a stance or endpoint phase: {slip * 100:.2f} cm ({name}, seed "
        f"{seed}; limit 2 cm)"
    )
    pen = max(results, key=lambda r: r["self_penetration_m"])
    print(
        f"worst robot-robot interpenetration: {pen['self_penetration_m'] * 1000:.1f} mm "
        f"(seed {pen['seed']}; limit 5 mm)"
    )
    for name in TOUR_PHASES:
        values = [
            p["worst_forelimb_deviation_rad"]
            for r in results
            for p in r["phases"]
            if p["name"] == name and p["worst_forelimb_deviation_rad"] is not None
        ]
        if values:
            print(f"worst |theta4 - pi/2| in {name!r}: {max(values):.3f} rad")


def parse_seeds(args: list[str]) -> list[int]:
    if len(args) == 1 and ":" in args[0]:
        lo, hi = (int(v) for v in args[0].split(":"))
        return list(range(lo, hi))
    return [int(a) for a in args]


def main(argv: list[str]) -> None:
    run_speed = "--no-speed" not in argv
    argv = [a for a in argv if a != "--no-speed"]
    if "--seeds" in argv:
        i = argv.index("--seeds")
        seeds = parse_seeds(argv[i + 1 :])
    else:
        seeds = list(range(1000, 1100))
    if not seeds:
        raise SystemExit("benchmarks/tour.py: --seeds needs A:B or a list of seeds")
    if run_speed:
        speed([0, 1])
    robustness(seeds)


if __name__ == "__main__":
    main(sys.argv[1:])
