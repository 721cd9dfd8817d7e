"""The moment-residual stance stabilizer (issue 32): static balance on non-coplanar contacts,
and its reduction to the ZMP stabilizer on flat ground."""

import math

import numpy as np
import pytest

from dexmo.controllers import registered_zmp, stance_stabilizer
from dexmo.controllers.moment_residual import (
    SurfaceContact,
    balancing_forces,
    cone_edges,
    equilibrium_polygon,
    moment_residual,
    moment_residual_stabilizer,
    registered_balance_point,
)
from dexmo.ubot.support import convex_hull, stability_margin

UP = np.array([0.0, 0.0, 1.0])


def _flat(points, friction=0.8):
    return [
        SurfaceContact(f"c{i}", np.array([x, y, 0.0]), UP, friction)
        for i, (x, y) in enumerate(points)
    ]


def _random_stance(rng, n=4):
    """Two wheels on the axle and ``n - 2`` knuckles ahead, as in Fig. 4 (base frame, m)."""
    wheels = [(0.12, 0.0), (-0.12, 0.0)]
    knuckles = [tuple(rng.uniform([-0.2, 0.2], [0.2, 0.4])) for _ in range(n - 2)]
    return wheels + knuckles


def _ordered(points):
    """A polygon's vertices from its lowest-then-leftmost one, counter-clockwise."""
    pts = [np.asarray(p, dtype=float) for p in points]
    start = min(range(len(pts)), key=lambda i: (round(pts[i][1], 9), round(pts[i][0], 9)))
    return np.array(pts[start:] + pts[:start])


@pytest.mark.parametrize("seed", range(8))
def test_on_flat_ground_the_balance_region_is_the_support_polygon(seed):
    rng = np.random.default_rng(seed)
    points = _random_stance(rng, n=3 + seed % 2)
    polygon = equilibrium_polygon(_flat(points, friction=rng.uniform(0.0, 1.2)))
    hull = convex_hull([np.array(p) for p in points])
    assert len(polygon) == len(hull)
    assert np.allclose(_ordered(polygon), _ordered(hull), atol=1e-9)


class _RigidBase:
    """A COM fixed in the base frame over a world-fixed balance point; arms move the COM."""

    def __init__(self, point_base, com, arm_jacobian=None):
        self.point, self.com = np.asarray(point_base), np.asarray(com)
        self.arm = arm_jacobian

    def com_base(self):
        return self.com

    def zmp_base(self):
        return self.point

    def com_arm_jacobian(self, side):
        return self.arm


@pytest.mark.parametrize("stance", ["quadruped", "left_tripod", "right_tripod"])
@pytest.mark.parametrize("seed", range(6))
def test_on_flat_ground_it_is_the_zmp_stabilizer_to_1e_9(stance, seed):
    rng = np.random.default_rng(50 + seed)
    points = _random_stance(rng, n=4 if stance == "quadruped" else 3)
    com = rng.uniform([-0.3, -0.1], [0.3, 0.5])
    margin = 0.02
    contacts = _flat(points)
    point = registered_balance_point(com, contacts, margin)
    zmp = registered_zmp(com, [np.array(p) for p in points], margin)
    assert np.allclose(point, zmp, atol=1e-9)
    zmp_ctl = stance_stabilizer(stance, 0.01, 0.7)
    mr_ctl = moment_residual_stabilizer(stance, 0.01, 0.7)
    a = zmp_ctl.evaluate(_RigidBase(zmp, com))
    b = mr_ctl.evaluate(_RigidBase(point, com))
    assert abs(a.phi - b.phi) < 1e-9
    assert np.allclose(a.jacobian, b.jacobian, atol=1e-9)
    assert np.allclose(a.delta_tau, b.delta_tau, atol=1e-9)
    assert a.dofs == b.dofs


@pytest.mark.parametrize("seed", range(6))
def test_the_balancing_forces_hold_the_robot_inside_their_cones(seed):
    rng = np.random.default_rng(seed)
    points = _random_stance(rng)
    heights = rng.uniform(0.0, 0.06, len(points))
    contacts = [
        SurfaceContact(f"c{i}", np.array([x, y, z]), UP, 0.6)
        for i, ((x, y), z) in enumerate(zip(points, heights, strict=True))
    ]
    polygon = equilibrium_polygon(contacts)
    target = np.mean(polygon, axis=0)
    forces = balancing_forces(contacts, target)
    assert np.allclose(forces.sum(axis=0), UP, atol=1e-9)
    com = np.array([target[0], target[1], rng.uniform(0.2, 0.5)])
    assert np.allclose(moment_residual(com, contacts, forces), 0.0, atol=1e-9)
    for c, f in zip(contacts, forces, strict=True):
        normal = float(f @ c.normal)
        tangent = float(np.linalg.norm(f - normal * c.normal))
        assert normal >= -1e-9 and tangent <= c.friction * normal + 1e-9
    # about any other COM the residual is the weight's moment arm, (c* - c) x z
    other = com + np.array([0.03, -0.02, 0.1])
    offset = np.append(target - other[:2], 0.0)
    assert np.allclose(moment_residual(other, contacts, forces), np.cross(offset, UP), atol=1e-9)


def test_frictionless_contacts_at_different_heights_support_only_their_projections():
    rng = np.random.default_rng(3)
    points = _random_stance(rng)
    contacts = [
        SurfaceContact(f"c{i}", np.array([x, y, 0.05 * i]), UP, 0.0)
        for i, (x, y) in enumerate(points)
    ]
    hull = convex_hull([np.array(p) for p in points])
    assert np.allclose(_ordered(equilibrium_polygon(contacts)), _ordered(hull), atol=1e-9)


def _wall_tripod(max_normal):
    """Both wheels and the right knuckle on the floor, the left knuckle on a wall 0.35 m to the
    robot's left (base frame: x to the right), pressing it with at most ``max_normal``."""
    floor = _flat([(0.12, 0.0), (-0.12, 0.0), (0.12, 0.3)])
    wall = SurfaceContact(
        "left_knuckle", np.array([-0.35, 0.3, 0.2]), np.array([1.0, 0, 0]), 0.8, max_normal
    )
    return floor, wall


def test_a_wall_knuckle_carries_no_weight_that_the_flat_zmp_stabilizer_gives_it():
    floor, wall = _wall_tripod(max_normal=0.3)
    projections = [c.position[:2] for c in [*floor, wall]]
    com = np.array([-0.2, 0.25])  # deep inside the flat-ground polygon of the four projections
    assert stability_margin(com, projections) > 0.04
    polygon = equilibrium_polygon([*floor, wall])
    assert stability_margin(com, polygon) < 0.0  # the wall cannot hold it there
    with pytest.raises(ValueError, match="cannot hold the COM"):
        balancing_forces([*floor, wall], com)
    # but the wall does widen the floor's own triangle: friction and the push move the COM
    floor_only = equilibrium_polygon(floor)
    assert len(polygon) >= 3
    area = _area(polygon)
    assert area > _area(floor_only) + 1e-4


def test_a_harder_push_on_the_wall_widens_the_balance_region():
    areas = [_area(equilibrium_polygon([*f, w])) for f, w in map(_wall_tripod, (0.1, 0.3, 1.0))]
    assert areas[0] < areas[1] < areas[2]


def _area(polygon):
    p = np.asarray(polygon)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(abs(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


def test_on_a_ramp_too_slippery_for_its_slope_nothing_balances():
    slope = math.radians(5.0)
    normal = np.array([0.0, -math.sin(slope), math.cos(slope)])  # uphill along +y
    points = _random_stance(np.random.default_rng(1))

    def on_ramp(friction):
        return [
            SurfaceContact(f"c{i}", np.array([x, y, y * math.tan(slope)]), normal, friction)
            for i, (x, y) in enumerate(points)
        ]

    assert equilibrium_polygon(on_ramp(0.05)) == []  # tan 5 deg = 0.087
    with pytest.raises(ValueError, match="no region of static balance"):
        registered_balance_point(np.zeros(2), on_ramp(0.05), 0.02)
    assert len(equilibrium_polygon(on_ramp(0.8))) >= 3


def test_the_arm_jacobian_is_the_residuals_sensitivity_to_the_arm_joints():
    rng = np.random.default_rng(7)
    jac = rng.normal(0.0, 0.05, (2, 4))  # how the COM moves per arm joint
    q0 = rng.normal(0.0, 0.3, 4)
    com0, point = np.array([0.02, 0.15]), np.array([-0.01, 0.2])
    ctl = moment_residual_stabilizer("right_tripod", 0.01, 1.0, arms=("left",))
    assert ctl.dofs[2:] == ("left_q1", "left_q2", "left_q3", "left_q4")

    def phi(q):
        return ctl.evaluate(_RigidBase(point, com0 + jac @ (q - q0), jac)).phi

    out = ctl.evaluate(_RigidBase(point, com0, jac))
    eps = 1e-6
    numeric = [(phi(q0 + eps * e) - phi(q0 - eps * e)) / (2 * eps) for e in np.eye(4)]
    assert np.allclose(out.jacobian[0, 2:], numeric, atol=1e-7)


def test_bad_contacts_and_stances_are_named():
    with pytest.raises(ValueError, match="'k': the normal is zero"):
        SurfaceContact("k", np.zeros(3), np.zeros(3), 0.5)
    with pytest.raises(ValueError, match="'k': friction must be >= 0"):
        SurfaceContact("k", np.zeros(3), UP, -0.1)
    with pytest.raises(ValueError, match="'k': position and normal must be 3-vectors"):
        SurfaceContact("k", np.zeros(2), UP, 0.5)
    with pytest.raises(ValueError, match="unknown stance 'biped'"):
        moment_residual_stabilizer("biped", 0.01, 1.0)
    with pytest.raises(ValueError, match="no contacts"):
        equilibrium_polygon([])
    with pytest.raises(ValueError, match="hold no point 0.5 m inside"):
        registered_balance_point(np.zeros(2), _flat([(0.1, 0.0), (-0.1, 0.0), (0.0, 0.3)]), 0.5)


def test_the_cone_pyramid_lies_inside_the_friction_cone():
    c = SurfaceContact("k", np.zeros(3), np.array([0.3, -0.2, 0.9]), 0.7)
    for e in cone_edges(c):
        normal = float(e @ c.normal)
        assert math.isclose(np.linalg.norm(e - normal * c.normal), 0.7 * normal, rel_tol=1e-12)
    assert cone_edges(SurfaceContact("k", np.zeros(3), UP, 0.0)).shape == (1, 3)
