"""Process pools for independent runs, started clean.

Workers are spawned, not forked: a forked child inherits whatever threads and native state the
parent holds (a Ray client, an EGL renderer), and a worker forked after Ray had run in the same
process crashed in Ray's native library. A spawned worker imports dexmo afresh (about a second),
and a run depends only on its arguments, so results are the same either way.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes."""
    if workers < 1:
        raise ValueError(f"process_pool: workers must be >= 1, got {workers}")
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
