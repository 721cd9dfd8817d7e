"""Cost of one prioritized update (Eq. 2, cascaded), dexmo vs. a plain NumPy reference.

Three numbers per case, all microseconds per update, measured side by side in one process:

* ``reference``: a straightforward NumPy Eq. (2): ``numpy.linalg.pinv`` of each J_k and of the
  stacked superior Jacobians for the projector, starting from the J_k and phi_k;
* ``dexmo core``: :func:`dexmo.basis.pseudoinverse` + :func:`dexmo.basis.prioritized_update` from
  the same J_k and phi_k;
* ``dexmo stack``: :meth:`PriorityStack.update` end to end, which also reads the sensor
  resources, forms each J by the chain rule and steps every convergence predicate.

Targets (issue 2): core at least 3x faster than the reference at the paper's sizes, and a 2-level
update at 2 DOF under 20 us.  Run: ``python benchmarks/basis.py``.
"""

from __future__ import annotations

import timeit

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


def reference_update(jacobians: list[np.ndarray], phis: list[float]) -> np.ndarray:
    n = jacobians[0].shape[1]
    delta = -(np.linalg.pinv(jacobians[0]) * phis[0])[:, 0]
    for k in range(1, len(jacobians)):
        stacked = np.vstack(jacobians[:k])
        projector = np.eye(n) - np.linalg.pinv(stacked) @ stacked
        delta = delta + projector @ (-(np.linalg.pinv(jacobians[k]) * phis[k])[:, 0])
    return delta


def core_update(jacobians: list[np.ndarray], phis: list[float]) -> np.ndarray:
    deltas = [-phi * pseudoinverse(j)[:, 0] for j, phi in zip(jacobians, phis, strict=True)]
    return prioritized_update(deltas, jacobians, remaining_nullspace=False)[0]


def make_stack(depth: int, n: int, rng: np.random.Generator) -> PriorityStack:
    q = ControlResource("q", tuple(f"q{i}" for i in range(n)))
    controllers = []
    for k in range(depth):
        a = rng.normal(size=(1, n))
        sensor = SensorResource(f"s{k}", 1, lambda t, a=a: a @ t, {"q": lambda t, a=a: a})
        controllers.append(Controller(f"c{k}", QuadraticPotential(), sensor, q, [1.0], gain=0.5))
    return PriorityStack(controllers)


def per_call_us(fn, number: int) -> float:  # type: ignore[no-untyped-def]
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e6


def main() -> None:
    rng = np.random.default_rng(0)
    print(f"{'case':<22}{'reference':>11}{'dexmo core':>12}{'ratio':>8}{'dexmo stack':>13}")
    for depth, n in ((2, 2), (5, 2 + 3), (2, 11), (5, 11)):
        jacobians = [rng.normal(size=(1, n)) for _ in range(depth)]
        phis = [float(x) for x in rng.uniform(0.1, 1.0, size=depth)]
        np.testing.assert_allclose(
            core_update(jacobians, phis), reference_update(jacobians, phis), atol=1e-9
        )
        stack = make_stack(depth, n, rng)
        tau = rng.normal(size=n)
        number = 2000
        ref = per_call_us(lambda j=jacobians, p=phis: reference_update(j, p), number)
        core = per_call_us(lambda j=jacobians, p=phis: core_update(j, p), number)
        full = per_call_us(lambda s=stack, t=tau: s.update(t), number)
        print(
            f"{f'{depth}-level, {n} DOF':<22}{ref:>9.1f}us{core:>10.1f}us{ref / core:>7.1f}x"
            f"{full:>11.1f}us"
        )


if __name__ == "__main__":
    main()
