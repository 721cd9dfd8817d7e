"""Process pools for independent runs, started clean.

Workers are spawned, not forked: a forked child inherits whatever threads and native state the
parent holds (a Ray client, an EGL renderer), and a worker forked after Ray had run in the same
process crashed in Ray's native library. A spawned worker imports dexmo afresh (about a second),
and a run depends only on its arguments, so results are the same either way.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

T = TypeVar("T")


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes."""
    if workers < 1:
        raise ValueError(f"process_pool: workers must be >= 1, got {workers}")
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


def in_fresh_process(fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)`` in one spawned process that ends when it returns (an exception
    it raises is raised here).

    For work whose native memory outlives it: a software renderer's GL context (about 150 MiB
    on llvmpipe) is not given back to the system when its camera closes, so a caller that
    renders once and goes on computing would carry it to the end. ``fn`` and its arguments
    must pickle (a module-level function)."""
    with process_pool(1) as pool:
        return pool.submit(fn, *args, **kwargs).result()
