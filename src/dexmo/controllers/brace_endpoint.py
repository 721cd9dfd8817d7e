r"""Brace endpoint: a knuckle pressed against a wall, the paper's "leaning on a wall" (Sec. V-B).

A braced knuckle is a contact whose surface normal is horizontal: it carries no weight on its
own, but its push, with friction, lets the stance's other contacts hold the COM where they
alone could not (the moment-residual stabilizer's region of static balance,
:mod:`dexmo.controllers.moment_residual`). The brace is two objectives in sequence, as a place
is a carry and a descent:

* **approach** (:func:`brace_point`): carry the raised knuckle to the point where its ball
  touches the wall, at :data:`BRACE_HEIGHT` above the floor, level with the COM;
* **press** (:func:`press_controller`): a force objective, the quadratic potential
  :math:`\phi = (f_n - f^*)^2` on the knuckle's measured normal force :math:`f_n` over one
  resource, the depth :math:`d` its position reference is set inside the wall. The position
  servos behind the knuckle are a spring, so :math:`\partial f_n / \partial d` is the arm's
  stiffness along the normal (:data:`PRESS_STIFFNESS`, an estimate: the Newton step needs only
  its order of magnitude); converged within :data:`LOAD_TOLERANCE` of :math:`f^*`.

The load :math:`f^*` (:data:`BRACE_LOAD`) is also the largest normal force the moment-residual
region may give the brace: the press holds it there, no more. Plant-free: a plant supplies the
wall, the knuckle and the force.
"""

from __future__ import annotations

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)

BRACE_LOAD = 30.0
"""Normal force (N) a brace presses the wall with. The shoulder roll carries it on the lever of
the shoulder's height above the knuckle: 30 N at the 0.16 m of :data:`BRACE_HEIGHT` is 4.8 N m
of the roll's 10 N m; 40 N at the raised knuckle's 9 cm would be 13 N m."""

BRACE_HEIGHT = 0.25
"""Height (m) of the braced knuckle's centre above the floor: high on the wall, to keep the
shoulder roll's lever short (:data:`BRACE_LOAD`), and below the shoulders (0.41 m in the
stance), so that the arm reaches it with its elbow bent."""

LOAD_TOLERANCE = 5.0
"""The press has converged within this (N) of its load."""

PRESS_STIFFNESS = 400.0
"""Estimated stiffness (N/m) of an arm's position servos along a wall's normal, the press's
sensitivity: 1-6 cm inside the wall gave 2-21 N on the simulated uBot-5 (seed 0)."""

MAX_PRESS = 0.15
"""The deepest (m) a press sets its reference inside the wall: an arm that has not reached its
load by then is against a joint limit, and pressing on would only wind up the servo."""


def brace_point(
    beside: np.ndarray, wall_point: np.ndarray, wall_normal: np.ndarray, radius: float
) -> np.ndarray:
    """Where the knuckle ball's centre touches the wall: level with the floor point ``beside``
    (the COM's: the wall's push then passes nearest the COM, and yaws the body least), moved
    along the wall's outward unit ``wall_normal`` (into the robot, horizontal) to ``radius``
    from the plane through ``wall_point``, at :data:`BRACE_HEIGHT`."""
    n = _unit(wall_normal)
    k = np.array([*np.asarray(beside, dtype=float).reshape(-1)[:2], BRACE_HEIGHT])
    offset = float((k - np.asarray(wall_point, dtype=float)) @ n) - radius
    touch: np.ndarray = k - offset * n
    touch[2] = BRACE_HEIGHT
    return touch


def pressed_reference(touch: np.ndarray, wall_normal: np.ndarray, depth: float) -> np.ndarray:
    """The knuckle's position reference ``depth`` (m) inside the wall from its ``touch``
    point."""
    pressed: np.ndarray = np.asarray(touch, dtype=float) - depth * _unit(wall_normal)
    return pressed


def press_controller(
    side: str,
    load: float = BRACE_LOAD,
    tolerance: float = LOAD_TOLERANCE,
    stiffness: float = PRESS_STIFFNESS,
    gain: float = 0.5,
) -> Controller:
    r"""The press objective of the ``side`` brace: :math:`\phi = (f_n - f^*)^2` over the depth
    :math:`d` (module docstring); its context is the measured normal force (N)."""
    for name, value in (("load", load), ("tolerance", tolerance), ("stiffness", stiffness)):
        if not value > 0.0:
            raise ValueError(f"press_{side}: {name} must be positive, got {value}")
    if tolerance >= load:
        raise ValueError(f"press_{side}: tolerance {tolerance} N must be below the load {load} N")
    name = f"press_{side}"
    resource = ControlResource(f"{name}.depth", (f"{name}.d",))
    sensor = SensorResource(
        f"{side}_knuckle_wall_force",
        1,
        lambda force: np.atleast_1d(np.asarray(force, dtype=float)),
        {resource.name: lambda _force: np.array([[stiffness]])},
    )
    return Controller(
        name,
        QuadraticPotential(),
        sensor,
        resource,
        np.array([load]),
        gain=gain,
        predicate=ConvergencePredicate(phi_tolerance=tolerance**2, rate_tolerance=0.0),
    )


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.asarray(v, dtype=float).reshape(3)
    norm = float(np.linalg.norm(n))
    if norm < 1e-9:
        raise ValueError("brace: the wall's normal is zero")
    unit: np.ndarray = n / norm
    return unit
