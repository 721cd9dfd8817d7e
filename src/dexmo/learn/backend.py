"""Where independent jobs run: a local process pool (the default) or a Ray cluster.

:func:`map_in_order` applies a module-level function to each job and returns the results in the
jobs' order, on either backend. A learning run depends only on its seed, so the results do not
depend on the backend or on how many workers there are (tested). ``dexmo sweep`` streams rows as
they finish (:mod:`dexmo.learn.sweep`); ``dexmo reproduce`` maps its physics learning runs here.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Hashable, Mapping, Sequence
from typing import Any, TypeVar

from dexmo.learn.pool import process_pool
from dexmo.learn.sweep import BACKENDS, SweepError, check_ray_address

J = TypeVar("J")
R = TypeVar("R")
K = TypeVar("K", bound=Hashable)

Call = tuple[Callable[[Any], Any], Any]
"""A job of :func:`map_groups`: a module-level function and its one argument."""


def check_backend(backend: str, address: str | None) -> None:
    """Fail fast, naming what is wrong, for an unknown backend, a Ray address given to the local
    backend, a missing Ray, or a Ray address that does not answer (:class:`SweepError`)."""
    if backend not in BACKENDS:
        raise SweepError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if backend == "local":
        if address:
            raise SweepError(f"--address {address} needs --backend ray")
        return
    try:
        import ray  # noqa: F401
    except ImportError as exc:
        raise SweepError("the ray backend needs Ray: pip install 'dexmo[ray]'") from exc
    if address:
        check_ray_address(address)


def init_ray(workers: int, address: str | None) -> bool:
    """Join the Ray cluster at ``address``, or start a new one here with ``workers`` CPUs,
    unless Ray is running in this process already; whether it was started here (then the
    caller shuts it down)."""
    import ray

    if ray.is_initialized():
        return False
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
    if address:
        kwargs["address"] = address
    else:
        # a Ray of its own: without "local", ray.init joins whatever cluster was started last
        # on this machine (another user's, another test's), and refuses num_cpus there
        kwargs["address"] = "local"
        kwargs["num_cpus"] = workers
    ray.init(**kwargs)
    return True


def map_in_order(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    *,
    backend: str = "local",
    workers: int = 2,
    address: str | None = None,
    on_done: Callable[[int], None] | None = None,
) -> list[R]:
    """``[fn(job) for job in jobs]``, spread over ``workers`` local processes or a Ray cluster
    (at ``address``, or one started here with ``workers`` CPUs). ``fn`` must be importable by
    the workers (a module-level function). ``on_done(k)`` is called as the ``k``-th job has
    finished (for a progress bar)."""
    check_backend(backend, address)
    if not jobs:
        return []
    done = on_done or (lambda _k: None)
    if backend == "local":
        results: list[R] = []
        if workers <= 1 or len(jobs) == 1:
            for job in jobs:
                results.append(fn(job))
                done(len(results))
            return results
        with process_pool(min(workers, len(jobs))) as pool:
            for result in pool.map(fn, jobs):  # in order, as each is ready
                results.append(result)
                done(len(results))
        return results
    import ray

    started_here = init_ray(workers, address)
    refs: list[Any] = []
    try:
        remote = ray.remote(fn)
        refs = [remote.remote(job) for job in jobs]
        pending = list(refs)
        while pending:
            finished, pending = ray.wait(pending, num_returns=1)
            done(len(refs) - len(pending))
        ordered: list[R] = ray.get(refs)
        refs = []
        return ordered
    finally:
        for ref in refs:  # an interruption or a failed job: nothing left running
            ray.cancel(ref, force=True)
        if started_here:
            ray.shutdown()


def call(pair: Call) -> Any:
    """``fn(job)`` for a ``(fn, job)`` pair (what :func:`map_groups` maps; module-level, so
    that a worker can import it)."""
    fn, job = pair
    return fn(job)


def map_groups(
    groups: Mapping[K, Sequence[Call]],
    *,
    backend: str = "local",
    workers: int = 2,
    address: str | None = None,
    on_group: Callable[[K], None] | None = None,
) -> dict[K, list[Any]]:
    """Per key, ``[fn(job) for fn, job in groups[key]]``: every group's jobs in one
    :func:`map_in_order` (one pool, or one Ray session, for all), instead of a pool per group.
    A spawned pool costs each worker an import of dexmo (about a second), and a group's last
    job leaves the other workers idle; a reproduction's terrain section mapped 20 groups of one
    or two jobs (issue 29). ``on_group(key)`` is called once a group's jobs have all finished
    (locally, in order; on Ray, by the count finished)."""
    keys = list(groups)
    ends = list(itertools.accumulate(len(groups[k]) for k in keys))
    announced = 0

    def done(finished: int) -> None:
        nonlocal announced
        while announced < len(keys) and ends[announced] <= finished:
            if on_group is not None:
                on_group(keys[announced])
            announced += 1

    calls = [c for k in keys for c in groups[k]]
    results = map_in_order(
        call, calls, backend=backend, workers=workers, address=address, on_done=done
    )
    return {k: results[end - len(groups[k]) : end] for k, end in zip(keys, ends, strict=True)}
