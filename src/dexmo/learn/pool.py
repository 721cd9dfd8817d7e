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


class ProcessPool(ProcessPoolExecutor):
    """A :class:`~concurrent.futures.ProcessPoolExecutor` that, left by an exception (Ctrl-C,
    or SIGTERM turned into one by :func:`dexmo.cli.paths.guarded`), ends its workers at once
    instead of waiting for their runs to finish: only the parent gets a SIGTERM, and a
    physics run takes minutes."""

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> bool | None:
        if exc_type is not None:
            self.terminate()
            return None
        return super().__exit__(exc_type, exc, tb)

    def terminate(self) -> None:
        """Cancel what has not started and end the workers now."""
        processes = list((getattr(self, "_processes", None) or {}).values())
        self.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5.0)


def process_pool(workers: int) -> ProcessPool:
    """A pool of ``workers`` spawned processes."""
    if workers < 1:
        raise ValueError(f"process_pool: workers must be >= 1, got {workers}")
    return ProcessPool(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


def in_fresh_process(fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)`` in one spawned process that ends when it returns (an exception
    it raises is raised here).

    For work whose native memory outlives it: a software renderer's GL context (about 150 MiB
    on llvmpipe) is not given back to the system when its camera closes, so a caller that
    renders once and goes on computing would carry it to the end. ``fn`` and its arguments
    must pickle (a module-level function)."""
    with process_pool(1) as pool:
        return pool.submit(fn, *args, **kwargs).result()
