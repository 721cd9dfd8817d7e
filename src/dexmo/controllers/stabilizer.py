r"""The stance stabilizers, controllers 1-3 of Table I (Sec. III-B).

:math:`\phi_T = |\sigma_{com} - \sigma_{zmp}|^2` over :math:`\tau = [y_z\ \alpha]^T`: the base
rolls backwards by :math:`\Delta y_z` and turns clockwise by :math:`\Delta\alpha`. With the COM
fixed in the base frame and the ZMP fixed in the world (the paper's assumption), the ZMP moves in
the base frame with the sensitivity

.. math:: J_3 = \begin{bmatrix} 0 & -\rho\sin\alpha \\ 1 & \rho\cos\alpha \end{bmatrix}

where :math:`(\rho, \alpha)` are the ZMP's polar coordinates in the base frame. One definition,
read by both plants through a :class:`~dexmo.controllers.context.StanceContext`.
"""

from __future__ import annotations

import math

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.controllers.context import StanceContext
from dexmo.knuckle.vocabulary import STANCES
from dexmo.ubot.support import nearest_safe_point

STABILIZER_RESOURCE = ControlResource("base", ("y_z", "alpha"))
"""tau = [y_z alpha] of Sec. III-B."""


def zmp_sensitivity(zmp: np.ndarray) -> np.ndarray:
    """J_3 of Sec. III-B at the ZMP's base-frame position ``zmp``."""
    x, y = float(zmp[0]), float(zmp[1])
    rho, alpha = math.hypot(x, y), math.atan2(y, x)
    return np.array([[0.0, -rho * math.sin(alpha)], [1.0, rho * math.cos(alpha)]])


def _zero_sensitivity(_ctx: StanceContext) -> np.ndarray:
    return np.zeros((2, 2))


def _com(ctx: StanceContext) -> np.ndarray:
    return ctx.com_base()


def _zmp(ctx: StanceContext) -> np.ndarray:
    return ctx.zmp_base()


def _zmp_jacobian(ctx: StanceContext) -> np.ndarray:
    return zmp_sensitivity(ctx.zmp_base())


def stance_stabilizer(stance: str, tolerance: float, gain: float) -> Controller:
    """The stabilizer of ``stance`` (one of :data:`STANCES`): converged when
    ``|COM - ZMP| < tolerance`` (m). Its ``delta_tau`` is ``(dy_z, dalpha)``: roll the base
    ``-dy_z`` forward and turn it ``-dalpha`` counter-clockwise."""
    if stance not in STANCES:
        raise ValueError(f"unknown stance {stance!r}: expected one of {', '.join(STANCES)}")
    if not tolerance > 0.0:
        raise ValueError(f"stabilize_{stance}: tolerance must be positive, got {tolerance}")
    com = SensorResource("com", 2, _com, {"base": _zero_sensitivity})
    zmp = SensorResource(f"zmp_{stance}", 2, _zmp, {"base": _zmp_jacobian})
    return Controller(
        f"stabilize_{stance}",
        QuadraticPotential(),
        com,
        STABILIZER_RESOURCE,
        zmp,
        gain=gain,
        predicate=ConvergencePredicate(phi_tolerance=tolerance**2, rate_tolerance=0.0),
    )


def registered_zmp(com: np.ndarray, contacts: list[np.ndarray], margin: float | None) -> np.ndarray:
    """The ZMP a stabilizer registers for a stance (both plants, same frame as the inputs): the
    point nearest the COM that lies ``margin`` inside the polygon of the stance's contacts (the
    COM itself when it is that safe already, so the stabilizer moves the base only as far as it
    must), or, with ``margin`` None, the equal-load centroid of the contacts. The quasi-static
    plant's docstring gives the reasons and the measured alternatives."""
    if margin is None:
        centroid: np.ndarray = np.mean(contacts, axis=0)
        return centroid
    return nearest_safe_point(np.asarray(com, dtype=float), contacts, margin)


def limited_base_step(
    delta_tau: np.ndarray, max_forward: float, max_turn: float
) -> tuple[float, float]:
    """The stabilizer's update as a base move ``(forward, ccw turn)``, scaled down uniformly so
    that neither exceeds its limit (per-axis clipping would bend the descent direction)."""
    dy, dalpha = float(delta_tau[0]), float(delta_tau[1])
    scale = max(abs(dy) / max_forward, abs(dalpha) / max_turn, 1.0)
    return -dy / scale, -dalpha / scale
