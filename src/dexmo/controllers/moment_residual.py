r"""The moment-residual stance stabilizer: stances on non-coplanar contacts (Sec. V-B).

The paper's future work: "generalize the quasi-static ZMP-based controller to a moment residual
controller [5], allowing the robot to achieve stable quadruped and tripod postures when the
surface contacts are non-coplanar". This module is that controller, plant-free.

**Contacts.** Each :class:`SurfaceContact` is a point with its surface normal and Coulomb
friction, anywhere (a knuckle on a block, on a ramp, against a wall). Its friction cone is
approximated from inside by a pyramid of :data:`CONE_EDGES` edges (Trinkle, Pang et al. 1997;
Bretl & Lall 2008, Sec. II), so a force the pyramid allows the cone allows too.

**The moment residual.** With forces :math:`f_i` at contacts :math:`p_i` balancing gravity
(:math:`\sum f_i = m g \hat z`), the moment they leave about the COM :math:`c` is

.. math:: M(c) = \sum_i (p_i - c) \times f_i .

The contacts hold the robot statically iff some forces inside the cones make :math:`M = 0`.
That set of COM positions is a convex polygon in the horizontal plane (Bretl & Lall, "Testing
static equilibrium for legged robots", IEEE T-RO 24(4), 2008): the projection of a polytope,
computed here exactly by their iterative projection with linear programs
(``scipy.optimize.linprog``, HiGHS). On coplanar horizontal contacts it is the convex hull of
the contacts (the ZMP stabilizer's support polygon); a contact on a wall adds no vertical
support but lets friction and the wall's push move it; contacts at different heights let
friction couples extend it.

**The stabilizer.** As the ZMP stabilizer registers a ZMP, this one registers a balance point
:math:`c^*` in the equilibrium polygon (:func:`registered_balance_point`: the point nearest the
COM that lies the margin inside it) and the forces :math:`f^*` that hold the robot with its COM
there (:func:`balancing_forces`). Its sensor is the moment residual of :math:`f^*` about the
measured COM, per unit weight, :math:`\sigma = M(c)/(m g) = (c^* - c) \times \hat z`, and its
potential :math:`\phi = |\sigma|^2`, over :math:`\tau = [y_z\ \alpha]` (and, optionally, the
joints of free arms, which move the COM). On flat ground :math:`c^*` is the ZMP stabilizer's
registered ZMP and :math:`\phi, J` are :func:`~dexmo.controllers.stabilizer.stance_stabilizer`'s
(tested to 1e-9).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.controllers.stabilizer import zmp_sensitivity
from dexmo.knuckle.vocabulary import STANCES
from dexmo.ubot.support import convex_hull, gravity_frame, nearest_safe_point, to_floor

CONE_EDGES = 8
"""Edges of the inner pyramid that stands for each friction cone. Eight edges keep
cos(pi/8) = 92 % of the cone's friction; four would keep 71 %."""

POLYGON_TOLERANCE = 1e-9
"""Bretl & Lall's stopping rule (m): an edge of the inner polygon is final when the support
point in its outward normal lies no farther out than this."""

REGION_LIMIT_M = 100.0
"""The box (m) that bounds the equilibrium region, which two opposing walls can make
unbounded."""

FORCE_LIMIT = 1e3
"""Bound on each edge's force, in robot weights, for the same reason."""

ARM_JOINTS = 4
"""Joints per arm whose motion moves the COM (the arm resources of a free arm)."""

STABILIZERS = ("auto", "zmp", "moment_residual")
"""The stance stabilizers a plant can run: ``zmp`` (Sec. III-B, the paper's, for coplanar
contacts), ``moment_residual`` (this module), or ``auto``: the ZMP stabilizer on the flat floor,
the moment-residual one on any other terrain (:func:`runs_moment_residual`). Both plants'
configs take these names."""


def runs_moment_residual(stabilizer: str, flat: bool) -> bool:
    """Does the ``stabilizer`` setting (one of :data:`STABILIZERS`) run the moment-residual
    stabilizer on a terrain that is ``flat`` or not? On the flat floor the two agree to 1e-9
    (tested), but not bit for bit, so ``auto`` keeps the paper's there."""
    if stabilizer not in STABILIZERS:
        raise ValueError(f"stabilizer {stabilizer!r}: choose one of {', '.join(STABILIZERS)}")
    if stabilizer == "auto":
        return not flat
    return stabilizer == "moment_residual"


@dataclass(frozen=True)
class SurfaceContact:
    """A point contact on a surface: ``position`` (m) and the surface's outward ``normal`` (into
    the robot), in a frame whose ``z`` points up against gravity; Coulomb ``friction``; and the
    largest normal force the limb can press with, in robot weights (a knuckle pressing a wall
    sideways is limited by its arm's torques; ``inf``: no limit)."""

    name: str
    position: np.ndarray
    normal: np.ndarray
    friction: float
    max_normal: float = math.inf

    def __post_init__(self) -> None:
        p = np.asarray(self.position, dtype=float).reshape(-1)
        n = np.asarray(self.normal, dtype=float).reshape(-1)
        if p.shape != (3,) or n.shape != (3,):
            raise ValueError(
                f"contact {self.name!r}: position and normal must be 3-vectors, got shapes "
                f"{p.shape} and {n.shape}"
            )
        if not (np.isfinite(p).all() and np.isfinite(n).all()):
            raise ValueError(f"contact {self.name!r}: non-finite position or normal")
        norm = float(np.linalg.norm(n))
        if norm < 1e-9:
            raise ValueError(f"contact {self.name!r}: the normal is zero")
        if not (math.isfinite(self.friction) and self.friction >= 0.0):
            raise ValueError(f"contact {self.name!r}: friction must be >= 0, got {self.friction}")
        if not self.max_normal > 0.0:
            raise ValueError(
                f"contact {self.name!r}: max_normal must be positive, got {self.max_normal}"
            )
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "normal", n / norm)


def cone_edges(contact: SurfaceContact, edges: int = CONE_EDGES) -> np.ndarray:
    """The ``edges`` x 3 edge directions of the pyramid inside the contact's friction cone
    (unit normal plus friction times a tangent); just the normal when friction is zero."""
    if edges < 3:
        raise ValueError(f"cone_edges: need at least 3 edges, got {edges}")
    n = contact.normal
    if contact.friction == 0.0:
        return n.reshape(1, 3)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    angles = 2.0 * math.pi * np.arange(edges) / edges
    tangents = np.outer(np.cos(angles), t1) + np.outer(np.sin(angles), t2)
    pyramid: np.ndarray = n + contact.friction * tangents
    return pyramid


@dataclass(frozen=True)
class _Wrenches:
    """The linear map from edge forces (per unit weight) to the net force and the moment about
    the origin; one column per cone edge, ``owner[k]`` the contact of edge ``k``."""

    force: np.ndarray
    moment: np.ndarray
    owner: np.ndarray
    normal_load: np.ndarray
    """n x k: each contact's normal force per unit of each edge force."""
    max_normal: np.ndarray

    @classmethod
    def of(cls, contacts: Sequence[SurfaceContact], edges: int) -> _Wrenches:
        if not contacts:
            raise ValueError("moment residual: no contacts")
        dirs, moms, owner = [], [], []
        for i, c in enumerate(contacts):
            e = cone_edges(c, edges)
            dirs.append(e)
            moms.append(np.cross(c.position, e))
            owner += [i] * len(e)
        force = np.vstack(dirs).T
        load = np.zeros((len(contacts), force.shape[1]))
        for j, i in enumerate(owner):
            load[i, j] = float(contacts[i].normal @ force[:, j])
        limits = np.array([min(c.max_normal, FORCE_LIMIT) for c in contacts])
        return cls(force, np.vstack(moms).T, np.array(owner), load, limits)

    def load_limits(self, extra: int) -> tuple[np.ndarray, np.ndarray]:
        """``A_ub, b_ub`` over ``[beta, <extra variables>]``: each contact's normal force at
        most its ``max_normal``."""
        n = self.normal_load.shape[0]
        return np.hstack([self.normal_load, np.zeros((n, extra))]), self.max_normal

    def equilibrium(self) -> tuple[np.ndarray, np.ndarray]:
        """``A_eq, b_eq`` over ``[beta, c_x, c_y]``: the edge forces balance unit gravity and
        their moment about the origin equals gravity's at the COM, ``c x z = (c_y, -c_x, 0)``."""
        k = self.force.shape[1]
        a = np.zeros((6, k + 2))
        a[:3, :k] = self.force
        a[3:, :k] = self.moment
        a[3, k + 1] = -1.0  # moment x: c_y
        a[4, k] = 1.0  # moment y: -c_x
        b = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        return a, b


def _support(w: _Wrenches, direction: np.ndarray) -> np.ndarray | None:
    """The equilibrium region's farthest COM point in ``direction`` (None: no equilibrium)."""
    from scipy.optimize import linprog  # here: the quasi-static learner never needs scipy

    a, b = w.equilibrium()
    k = w.force.shape[1]
    cost = np.zeros(k + 2)
    cost[k:] = -direction
    bounds = [(0.0, FORCE_LIMIT)] * k + [(-REGION_LIMIT_M, REGION_LIMIT_M)] * 2
    a_ub, b_ub = w.load_limits(2)
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, A_eq=a, b_eq=b, bounds=bounds, method="highs")
    if res.status == 2:
        return None
    if res.status != 0:
        raise RuntimeError(f"moment residual: the support LP failed ({res.message})")
    return np.asarray(res.x[k:], dtype=float)


def equilibrium_polygon(
    contacts: Sequence[SurfaceContact],
    edges: int = CONE_EDGES,
    tolerance: float = POLYGON_TOLERANCE,
) -> list[np.ndarray]:
    """The counter-clockwise vertices of the COM positions (horizontal) at which ``contacts``
    hold the robot statically, by Bretl & Lall's iterative projection: grow an inner polygon
    by the support point in each edge's outward normal until no edge moves by ``tolerance``.
    Empty when no COM position is held; fewer than three points when the region is degenerate
    (a segment or a point: two contacts)."""
    w = _Wrenches.of(contacts, edges)
    points: list[np.ndarray] = []
    for angle in (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0):
        q = _support(w, np.array([math.cos(angle), math.sin(angle)]))
        if q is None:
            return []
        points.append(q)
    hull = convex_hull(_distinct(points, tolerance))
    if len(hull) == 2:  # two directions found one vertex: look across the segment both ways
        edge = hull[1] - hull[0]
        normal = np.array([edge[1], -edge[0]]) / float(np.linalg.norm(edge))
        for sign in (1.0, -1.0):
            q = _support(w, sign * normal)
            assert q is not None
            points.append(q)
        hull = convex_hull(_distinct(points, tolerance))
    final: set[tuple[float, float, float, float]] = set()
    for _ in range(200):
        if len(hull) < 3:
            return hull
        grew = False
        for a, b in zip(hull, hull[1:] + hull[:1], strict=True):
            key = (float(a[0]), float(a[1]), float(b[0]), float(b[1]))
            if key in final:
                continue
            edge = b - a
            normal = np.array([edge[1], -edge[0]]) / float(np.linalg.norm(edge))
            q = _support(w, normal)
            assert q is not None  # the region is not empty: the first LPs found points
            if float(normal @ (q - a)) > tolerance:
                points.append(q)
                grew = True
            else:
                final.add(key)
        if not grew:
            return hull
        hull = convex_hull(_distinct(points, tolerance))
    raise RuntimeError("equilibrium_polygon: the projection did not converge in 200 rounds")


def _distinct(points: list[np.ndarray], tolerance: float) -> list[np.ndarray]:
    """``points`` without those within ``tolerance`` of an earlier one (an LP returns a vertex
    to within its rounding, and the hull must not keep both copies)."""
    kept: list[np.ndarray] = []
    for p in points:
        if all(float(np.max(np.abs(p - k))) > tolerance for k in kept):
            kept.append(p)
    return kept


def registered_balance_point(
    com: np.ndarray, contacts: Sequence[SurfaceContact], margin: float, edges: int = CONE_EDGES
) -> np.ndarray:
    """The balance point the stabilizer registers: the point nearest ``com`` (horizontal) that
    lies ``margin`` inside the equilibrium polygon (``com`` itself when it is that safe), as
    :func:`~dexmo.controllers.stabilizer.registered_zmp` does in the support polygon. Raises
    ``ValueError`` naming the contacts when they hold no such point."""
    polygon = equilibrium_polygon(contacts, edges)
    names = ", ".join(c.name for c in contacts)
    if len(polygon) < 3:
        raise ValueError(f"moment residual: contacts {names} hold no region of static balance")
    try:
        return nearest_safe_point(np.asarray(com, dtype=float)[:2], polygon, margin)
    except ValueError:
        raise ValueError(
            f"moment residual: contacts {names} hold no point {margin} m inside their "
            "region of static balance"
        ) from None


def floor_balance_point(
    com: np.ndarray,
    contacts: Sequence[SurfaceContact],
    up: np.ndarray,
    margin: float,
    edges: int = CONE_EDGES,
) -> np.ndarray:
    """:func:`registered_balance_point` for a robot described in a floor frame (its ``z`` the
    floor's normal) under gravity along ``-up`` (``up`` in that frame; a ramp tilts it): the 3-D
    ``com`` and the ``contacts`` are turned into the gravity frame
    (:func:`~dexmo.ubot.support.gravity_frame`), the point registered there and carried along
    the weight's line back down to the floor (:func:`~dexmo.ubot.support.to_floor`): a floor
    point (2,), which a COM read along gravity reaches when balanced."""
    rotation = gravity_frame(up)
    turned = [
        SurfaceContact(c.name, rotation @ c.position, rotation @ c.normal, c.friction, c.max_normal)
        for c in contacts
    ]
    point = registered_balance_point(
        (rotation @ np.asarray(com, dtype=float))[:2], turned, margin, edges
    )
    return to_floor(point, rotation)


def balancing_forces(
    contacts: Sequence[SurfaceContact], balance_point: np.ndarray, edges: int = CONE_EDGES
) -> np.ndarray:
    """Contact forces per unit weight (n x 3) inside the cones that hold the robot with its COM
    at ``balance_point``, choosing the distribution whose smallest normal force is largest (the
    most robust to a contact's loss of load; Kerr & Roth 1986). Raises ``ValueError`` when none
    holds it there."""
    from scipy.optimize import linprog

    w = _Wrenches.of(contacts, edges)
    a, b = w.equilibrium()
    k = w.force.shape[1]
    n = len(contacts)
    # variables [beta (k), c_x, c_y, t]: maximize t with every normal force >= t
    a_eq = np.hstack([a, np.zeros((6, 1))])
    a_eq = np.vstack([a_eq, np.eye(k + 3)[k : k + 2]])
    b_eq = np.concatenate([b, np.asarray(balance_point, dtype=float)[:2]])
    limit_ub, limit_b = w.load_limits(3)
    a_ub = np.vstack([np.hstack([-w.normal_load, np.zeros((n, 2)), np.ones((n, 1))]), limit_ub])
    b_ub = np.concatenate([np.zeros(n), limit_b])
    cost = np.zeros(k + 3)
    cost[-1] = -1.0
    bounds = [(0.0, FORCE_LIMIT)] * k + [(None, None)] * 2 + [(None, 1.0)]
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs")
    if res.status != 0:
        names = ", ".join(c.name for c in contacts)
        raise ValueError(
            f"moment residual: contacts {names} cannot hold the COM at "
            f"{np.round(balance_point[:2], 4).tolist()} ({res.message})"
        )
    beta = res.x[:k]
    forces = np.zeros((n, 3))
    for j in range(k):
        forces[int(w.owner[j])] += beta[j] * w.force[:, j]
    return forces


def moment_residual(
    com: np.ndarray, contacts: Sequence[SurfaceContact], forces: np.ndarray
) -> np.ndarray:
    r""":math:`M(c) = \sum_i (p_i - c) \times f_i` (forces per unit weight: the moment per unit
    weight, m) about the 3-D point ``com``."""
    c = np.asarray(com, dtype=float).reshape(3)
    total = np.zeros(3)
    for contact, f in zip(contacts, np.asarray(forces, dtype=float), strict=True):
        total += np.cross(contact.position - c, f)
    return total


class BalanceContext(Protocol):
    """What the moment-residual stabilizer reads (base frame of Fig. 4): the COM projection and
    the registered balance point (a plant's ``zmp_base``: on flat ground it is the ZMP of the
    registered forces), and, for each free arm it drives, how the COM moves with that arm's
    joints."""

    def com_base(self) -> np.ndarray:
        """COM projection on the floor, base frame (m)."""

    def zmp_base(self) -> np.ndarray:
        """The registered balance point, base frame (m)."""

    def com_arm_jacobian(self, side: str) -> np.ndarray:
        """2 x 4: the COM projection's motion (base frame) per joint of the ``side`` arm."""


_PERP = np.array([[0.0, 1.0], [-1.0, 0.0], [0.0, 0.0]])
"""``v -> v x z`` for a horizontal ``v``: the moment per unit weight of a COM offset ``v``."""


def moment_residual_stabilizer(
    stance: str, tolerance: float, gain: float, arms: Sequence[str] = ()
) -> Controller:
    r"""The moment-residual stabilizer of ``stance``: :math:`\phi = |M/(m g)|^2` over
    :math:`\tau = [y_z\ \alpha]` and the joints of the free ``arms``, converged when the residual
    per unit weight is under ``tolerance`` (m), as the ZMP stabilizer's ``|COM - ZMP|``."""
    if stance not in STANCES:
        raise ValueError(f"unknown stance {stance!r}: expected one of {', '.join(STANCES)}")
    if not tolerance > 0.0:
        raise ValueError(f"moment_residual_{stance}: tolerance must be positive, got {tolerance}")
    arms = tuple(arms)
    dofs = ("y_z", "alpha", *(f"{s}_q{j}" for s in arms for j in range(1, ARM_JOINTS + 1)))
    control = ControlResource("base" if not arms else "base_and_arms", dofs)

    def residual(ctx: BalanceContext) -> np.ndarray:
        result: np.ndarray = _PERP @ (ctx.zmp_base() - ctx.com_base())
        return result

    def sensitivity(ctx: BalanceContext) -> np.ndarray:
        # the balance point is world-fixed: it moves in the base frame by J_3; the COM is fixed
        # in the base frame but moves with a free arm's joints
        blocks = [_PERP @ zmp_sensitivity(ctx.zmp_base())]
        blocks += [-_PERP @ np.asarray(ctx.com_arm_jacobian(s), dtype=float) for s in arms]
        return np.hstack(blocks)

    sensor = SensorResource(f"moment_residual_{stance}", 3, residual, {control.name: sensitivity})
    return Controller(
        f"moment_residual_{stance}",
        QuadraticPotential(),
        sensor,
        control,
        np.zeros(3),
        gain=gain,
        predicate=ConvergencePredicate(phi_tolerance=tolerance**2, rate_tolerance=0.0),
    )
