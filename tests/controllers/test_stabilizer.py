"""The stance stabilizer of Sec. III-B, on its own: J3, convergence, limits."""

import math

import numpy as np
import pytest

from dexmo.controllers import (
    limited_base_step,
    registered_zmp,
    stance_stabilizer,
    zmp_sensitivity,
)


def _base_frame_zmp(zmp_world, pose):
    """The world-fixed ZMP in the frame of a base at ``pose`` = (x, y, ccw heading from +y)."""
    x, y, h = pose
    d = np.asarray(zmp_world) - np.array([x, y])
    right = np.array([math.cos(h), math.sin(h)])
    forward = np.array([-math.sin(h), math.cos(h)])
    return np.array([d @ right, d @ forward])


@pytest.mark.parametrize("seed", range(10))
def test_j3_is_the_zmp_sensitivity_to_rolling_back_and_turning_clockwise(seed):
    rng = np.random.default_rng(seed)
    zmp = rng.uniform([-0.2, 0.05], [0.2, 0.5])
    eps = 1e-6
    base = _base_frame_zmp(zmp, (0.0, 0.0, 0.0))
    # dy_z rolls the base backwards, dalpha turns it clockwise (Sec. III-B)
    back = _base_frame_zmp(zmp, (0.0, -eps, 0.0))
    cw = _base_frame_zmp(zmp, (0.0, 0.0, -eps))
    numeric = np.column_stack([(back - base) / eps, (cw - base) / eps])
    assert np.allclose(zmp_sensitivity(base), numeric, atol=1e-5)


class _RigidBase:
    """A base carrying a fixed COM (base frame) over a world-fixed ZMP: the paper's model."""

    def __init__(self, zmp_world, com=(0.0, 0.135)):
        self.pose = np.zeros(3)
        self.zmp = np.asarray(zmp_world, dtype=float)
        self.com = np.asarray(com, dtype=float)

    def com_base(self):
        return self.com

    def zmp_base(self):
        return _base_frame_zmp(self.zmp, self.pose)

    def move(self, forward, turn):
        h = self.pose[2]
        self.pose += [-forward * math.sin(h), forward * math.cos(h), turn]


@pytest.mark.parametrize("stance", ["quadruped", "left_tripod", "right_tripod"])
@pytest.mark.parametrize("seed", range(10))
def test_the_stabilizer_brings_the_com_to_the_zmp_from_random_starts(stance, seed):
    rng = np.random.default_rng(100 + seed)
    plant = _RigidBase(rng.uniform([-0.08, 0.05], [0.08, 0.25]))
    controller = stance_stabilizer(stance, tolerance=1e-3, gain=0.5)
    for _ in range(500):
        out = controller.step(plant)
        if controller.predicate.converged:
            break
        plant.move(*limited_base_step(out.delta_tau, 0.02, 0.05))
    assert controller.predicate.converged
    assert np.linalg.norm(plant.com_base() - plant.zmp_base()) < 1e-3


def test_limited_base_step_scales_both_axes_together():
    forward, turn = limited_base_step(np.array([0.1, 0.01]), 0.02, 0.05)
    assert forward == pytest.approx(-0.02)
    assert turn == pytest.approx(-0.002)  # same factor 1/5: the direction is kept
    assert limited_base_step(np.array([0.001, 0.001]), 0.02, 0.05) == (-0.001, -0.001)


def test_registered_zmp_is_the_com_when_it_is_safe_and_the_centroid_without_margin():
    square = [np.array(p, dtype=float) for p in ((-0.2, 0.0), (0.2, 0.0), (0.2, 0.4), (-0.2, 0.4))]
    assert np.allclose(registered_zmp(np.array([0.05, 0.2]), square, 0.02), [0.05, 0.2])
    assert np.allclose(registered_zmp(np.array([0.19, 0.2]), square, 0.02), [0.18, 0.2])
    assert np.allclose(registered_zmp(np.array([0.19, 0.2]), square, None), [0.0, 0.2])


def test_bad_stance_and_tolerance_are_named():
    with pytest.raises(ValueError, match="unknown stance 'tripod'"):
        stance_stabilizer("tripod", 1e-3, 1.0)
    with pytest.raises(ValueError, match="stabilize_quadruped: tolerance must be positive"):
        stance_stabilizer("quadruped", 0.0, 1.0)
