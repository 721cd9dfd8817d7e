"""Peak resident memory of ``dexmo reproduce`` (target: <= 350 MiB for the full run), measured
by ``/usr/bin/time -v`` around the whole command, quick and full, into temporary directories.
Run: ``python benchmarks/reproduce_memory.py [--quick-only]``."""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DEXMO = Path(sys.executable).with_name("dexmo")


def peak_rss_mib(args: list[str]) -> tuple[float, float]:
    """(peak RSS in MiB, wall seconds) of ``dexmo reproduce ARGS``."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        done = subprocess.run(
            ["/usr/bin/time", "-v", str(DEXMO), "reproduce", "--out", out, *args],
            capture_output=True,
            text=True,
            check=True,
        )
        wall = time.perf_counter() - start
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
    if match is None:
        raise RuntimeError(f"/usr/bin/time printed no peak RSS:\n{done.stderr[-2000:]}")
    return int(match.group(1)) / 1024, wall


def main() -> None:
    runs = [["--quick"]] if "--quick-only" in sys.argv else [["--quick"], []]
    for args in runs:
        rss, wall = peak_rss_mib(args)
        label = "quick" if args else "full"
        print(f"dexmo reproduce ({label}): peak RSS {rss:.0f} MiB in {wall:.0f} s (target <= 350)")


if __name__ == "__main__":
    main()
