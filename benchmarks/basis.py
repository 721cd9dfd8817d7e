"""Cost of one prioritized update (Eq. 2, cascaded): the public ``PriorityStack.update`` against a
plain NumPy Eq. (2) computing the same update, for 2, 3 and 5 levels at 2, 11 and 30 DOF, with
1-row tasks (a scalar sensor per level) and 3-row tasks (a 3-vector sensor per level).

Per case, microseconds per update, measured side by side in one process (the three timed in
turn within each of 15 repeats, the best repeat of each kept):

* ``naive``: reads each level's sensor (sigma_k = A_k tau), forms e_k, J_k = 2 e_k^T de_k/dtau
  and phi_k, then ``numpy.linalg.pinv`` of each J_k and of the stacked task Jacobians of the
  levels above for each projector, N = I - pinv(T) T;
* ``stack``: :meth:`PriorityStack.update` end to end (sensor resources, chain rule, every
  convergence predicate stepped), the method users call;
* ``core``: :func:`dexmo.basis.prioritized_update` from the same J_k and phi_k (for reference).

The two updates are checked equal (1e-9) before timing. Targets: the stack under 20 us for 2
levels at 2 DOF, and at least 3x faster than naive in every case.
Run: ``python benchmarks/basis.py``.
"""

from __future__ import annotations

import timeit
from collections.abc import Callable

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    PriorityStack,
    QuadraticPotential,
    SensorResource,
    prioritized_update,
    pseudoinverse,
)

GAIN = 0.5


def make_case(
    depth: int, n: int, rows: int, rng: np.random.Generator
) -> tuple[PriorityStack, list[np.ndarray], list[np.ndarray]]:
    """A stack of ``depth`` quadratic controllers on ``rows``-dimensional linear sensors."""
    q = ControlResource("q", tuple(f"q{i}" for i in range(n)))
    controllers, matrices, references = [], [], []
    for k in range(depth):
        a = rng.normal(size=(rows, n))
        ref = rng.normal(size=rows)
        sensor = SensorResource(f"s{k}", rows, lambda t, a=a: a @ t, {"q": lambda t, a=a: a})
        controllers.append(Controller(f"c{k}", QuadraticPotential(), sensor, q, ref, gain=GAIN))
        matrices.append(a)
        references.append(ref)
    return PriorityStack(controllers), matrices, references


def naive_update(tau: np.ndarray, matrices: list[np.ndarray], refs: list[np.ndarray]) -> np.ndarray:
    n = tau.shape[0]
    total = np.zeros(n)
    tasks = []
    for a, ref in zip(matrices, refs, strict=True):
        e = ref - a @ tau
        task = -a  # de/dtau
        jac = (2.0 * e @ task).reshape(1, -1)
        delta = -GAIN * float(e @ e) * (np.linalg.pinv(jac))[:, 0]
        if tasks:
            stacked = np.vstack(tasks)
            delta = (np.eye(n) - np.linalg.pinv(stacked) @ stacked) @ delta
        total += delta
        tasks.append(task)
    return total


def core_update(tau: np.ndarray, matrices: list[np.ndarray], refs: list[np.ndarray]) -> np.ndarray:
    deltas, tasks = [], []
    for a, ref in zip(matrices, refs, strict=True):
        e = ref - a @ tau
        jac = (2.0 * e @ -a).reshape(1, -1)
        deltas.append(-GAIN * float(e @ e) * pseudoinverse(jac)[:, 0])
        tasks.append(-a)
    return prioritized_update(deltas, tasks, remaining_nullspace=False)[0]


def per_call_us(
    fns: dict[str, Callable[[], object]], number: int, repeats: int = 15
) -> dict[str, float]:
    """Best microseconds per call of each function, the functions timed in turn within every
    repeat (so a burst of load on this noisy machine hits all of them alike)."""
    best = dict.fromkeys(fns, float("inf"))
    for _ in range(repeats):
        for name, fn in fns.items():
            best[name] = min(best[name], timeit.timeit(fn, number=number) / number * 1e6)
    return best


def main() -> None:
    rng = np.random.default_rng(0)
    print(f"{'case':<30}{'naive':>10}{'stack':>10}{'naive/stack':>13}{'core':>10}{'targets':>18}")
    worst = float("inf")
    for rows in (1, 3):
        for depth in (2, 3, 5):
            for n in (2, 11, 30):
                stack, matrices, refs = make_case(depth, n, rows, rng)
                tau = rng.normal(size=n)
                expected = naive_update(tau, matrices, refs)
                np.testing.assert_allclose(stack.update(tau), expected, atol=1e-9, rtol=1e-9)
                np.testing.assert_allclose(
                    core_update(tau, matrices, refs), expected, atol=1e-9, rtol=1e-9
                )
                times = per_call_us(
                    {
                        "naive": lambda t=tau, m=matrices, r=refs: naive_update(t, m, r),
                        "stack": lambda s=stack, t=tau: s.update(t),
                        "core": lambda t=tau, m=matrices, r=refs: core_update(t, m, r),
                    },
                    number=400 if n < 30 else 200,
                )
                naive, fast, core = times["naive"], times["stack"], times["core"]
                ratio = naive / fast
                worst = min(worst, ratio)
                marks = "ratio ok" if ratio >= 3 else "RATIO < 3"
                if depth == 2 and n == 2 and rows == 1:
                    marks += ", <20us ok" if fast < 20 else ", NOT <20us"
                label = f"{depth} levels, {n} DOF, {rows}-row tasks"
                print(
                    f"{label:<30}{naive:>8.1f}us{fast:>8.1f}us{ratio:>12.1f}x{core:>8.1f}us"
                    f"{marks:>18}"
                )
    print(f"worst naive/stack ratio: {worst:.1f}x (target >= 3x)")


if __name__ == "__main__":
    main()
