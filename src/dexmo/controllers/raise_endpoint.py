r"""Raise endpoint, controllers 8-9 of Table I (Sec. IV-B).

The paper's raise controller lifts an endpoint off the floor by maximizing the arm's
manipulability. Here it is the prioritized pair

    raise = manipulability ◁ height

a quadratic potential on the knuckle's height above its floor contact (to
:attr:`~dexmo.controllers.parameters.ControlParameters.raised_height`), and, in its nullspace,
gradient ascent on Yoshikawa's measure :math:`w(q) = \sqrt{\det J(q) J(q)^T}` of the arm's
endpoint Jacobian :math:`J`, so that the lifted arm settles in its best-conditioned
configuration. The quasi-static plant has no arm joints: it runs the height objective alone.
It may run only while the remaining support polygon contains the COM (else lifting is a fall),
which both plants check with :func:`remaining_support_margin`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.ubot.support import stability_margin

HEIGHT_TOLERANCE = 0.005
"""The height objective has converged within this (m) of the raised height."""


def manipulability(jacobian: np.ndarray) -> float:
    """Yoshikawa's manipulability :math:`\\sqrt{\\det(J J^T)}` (0 at a singularity)."""
    j = np.asarray(jacobian, dtype=float)
    return float(np.sqrt(max(0.0, float(np.linalg.det(j @ j.T)))))


def manipulability_gradient(
    jacobian_of: Callable[[np.ndarray], np.ndarray], q: np.ndarray, step: float = 1e-4
) -> np.ndarray:
    """Central-difference gradient of :func:`manipulability` over the arm joints ``q``. The
    ``2 n`` Jacobians are stacked and their measures taken in one batched product and
    determinant: each matrix gets the computation :func:`manipulability` gives it alone
    (tested equal), without ``2 n`` rounds of NumPy call overhead (the raise controller asks
    every control period)."""
    q = np.asarray(q, dtype=float)
    probes = []
    for i in range(q.size):
        for sign in (step, -step):
            dq = np.zeros_like(q)
            dq[i] = sign
            probes.append(np.asarray(jacobian_of(q + dq), dtype=float))
    stack = np.stack(probes)
    w = np.sqrt(np.maximum(0.0, np.linalg.det(stack @ stack.transpose(0, 2, 1))))
    grad: np.ndarray = w[0::2] - w[1::2]
    scaled: np.ndarray = grad / (2.0 * step)
    return scaled


def height_controller(side: str, raised_height: float) -> Controller:
    """The primary objective: a quadratic potential on the ``side`` knuckle's height above its
    floor contact, over a 1-D resource (the height reference); the context is that height."""
    name = f"raise_{side}"
    resource = ControlResource(f"{name}.height", (f"{name}.z",))
    sensor = SensorResource(
        f"{side}_knuckle_height",
        1,
        lambda height: np.atleast_1d(np.asarray(height, dtype=float)),
        {resource.name: lambda _height: np.eye(1)},
    )
    return Controller(
        name,
        QuadraticPotential(),
        sensor,
        resource,
        np.array([raised_height]),
        gain=1.0,
        predicate=ConvergencePredicate(phi_tolerance=HEIGHT_TOLERANCE**2, rate_tolerance=0.0),
    )


def remaining_support_margin(com: np.ndarray, remaining: Sequence[np.ndarray]) -> float:
    """Stability margin (m) of the COM in the polygon of the contacts that remain once the
    endpoint is raised: lifting is safe only if it is non-negative."""
    return stability_margin(np.asarray(com, dtype=float), [np.asarray(p) for p in remaining])
