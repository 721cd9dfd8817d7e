"""Time spent inside ``mujoco.mj_step``, summed over a block of code (the benchmarks' share of
CPU time that is MuJoCo's: the speed the code would have with no Python at all)."""

from __future__ import annotations

import time
from types import TracebackType

import mujoco


class MjStepTimer:
    """``with MjStepTimer() as t: ...`` sums in ``t.seconds`` the time of every ``mj_step``
    call made inside the block (``mujoco.mj_step`` is wrapped for its duration). The wrapper
    adds about 1 us per call, so time the block in a run of its own."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self._original = mujoco.mj_step

    def __enter__(self) -> MjStepTimer:
        original = self._original

        def timed(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
            start = time.perf_counter()
            original(m, d, nstep=nstep)
            self.seconds += time.perf_counter() - start

        mujoco.mj_step = timed
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        mujoco.mj_step = self._original
