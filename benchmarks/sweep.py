"""Sweep throughput: runs per second for 1 and 2 local workers and for Ray on 2 CPUs, side by
side (issue 6 target: at least 1.6x from 1 to 2 local workers). Each run is a full forward
learning experiment on a fresh quasi-static plant. Run: ``python benchmarks/sweep.py [RUNS]``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from dexmo.learn.sweep import sweep


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for label, backend, workers in (
            ("local, 1 worker", "local", 1),
            ("local, 2 workers", "local", 2),
            ("ray, 2 CPUs", "ray", 2),
        ):
            try:
                summary = sweep(
                    "rotate",
                    runs,
                    0,
                    Path(tmp) / f"{backend}{workers}.csv",
                    backend=backend,
                    workers=workers,
                )
            except Exception as exc:  # Ray is optional
                print(f"{label:<18} skipped: {exc}")
                continue
            results[label] = runs / summary["wall_s"]
            print(
                f"{label:<18} {results[label]:6.2f} runs/s  ({summary['wall_s']:.1f} s for {runs})"
            )
    if "local, 1 worker" in results and "local, 2 workers" in results:
        ratio = results["local, 2 workers"] / results["local, 1 worker"]
        print(f"speed-up 1 -> 2 local workers: {ratio:.2f}x (target >= 1.6x)")


if __name__ == "__main__":
    main()
