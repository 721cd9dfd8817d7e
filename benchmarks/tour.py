"""Real-time factor of the postural tour in physics (issue 5 target: at least 20x faster than
real time). Run: ``python benchmarks/tour.py``."""

from __future__ import annotations

import time

from dexmo.posture.tour import run_tour, tour_summary


def main() -> None:
    for seed in (0, 1):
        start = time.perf_counter()
        summary = tour_summary(run_tour(seed))
        wall = time.perf_counter() - start
        sim = summary["simulated_s"]
        print(
            f"seed {seed}: {sim:.1f} s simulated in {wall:.2f} s wall = {sim / wall:.1f}x real time"
            f" (target >= 20x), success={summary['success']}"
        )


if __name__ == "__main__":
    main()
