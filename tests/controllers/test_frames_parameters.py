"""The base frame and the shared numbers, each defined once."""

import math
from dataclasses import replace

import numpy as np
import pytest

from dexmo.controllers import DEFAULT_CONTROL, ControlParameters, forward_axis, to_base, to_world
from dexmo.plants.quasistatic import QuasiStaticConfig


@pytest.mark.parametrize("seed", range(10))
def test_to_world_inverts_to_base(seed):
    rng = np.random.default_rng(seed)
    origin, point = rng.normal(size=2), rng.normal(size=2)
    forward = forward_axis(rng.uniform(-math.pi, math.pi))
    assert np.allclose(to_world(to_base(point, origin, forward), origin, forward), point)


def test_base_frame_axes_x_right_y_forward():
    # heading 0: forward is world +x, so the robot's right is world -y
    assert np.allclose(to_base(np.array([1.0, 0.0]), np.zeros(2), forward_axis(0.0)), [0, 1])
    assert np.allclose(to_base(np.array([0.0, -1.0]), np.zeros(2), forward_axis(0.0)), [1, 0])


def test_both_plants_read_the_one_definition():
    from dexmo.plants.mujoco import MuJoCoConfig

    for config in (QuasiStaticConfig(), MuJoCoConfig()):
        assert config.allowable_distance == DEFAULT_CONTROL.allowable_distance
        assert config.raised_height == DEFAULT_CONTROL.raised_height
    assert MuJoCoConfig().stance_tilt == DEFAULT_CONTROL.stance_tilt


def test_the_shared_parameters_hold_no_plant_setting():
    from dataclasses import fields

    from dexmo.plants.mujoco import MuJoCoConfig

    shared = {f.name for f in fields(ControlParameters)}
    assert shared == {"allowable_distance", "stance_tilt", "raised_height", "place_tolerance"}
    # a plant setting lives in one plant's config; a shared one is named the same in each
    assert shared <= {f.name for f in fields(MuJoCoConfig)}
    assert not any(name.startswith(("mujoco_", "geometric_")) for name in shared)


def test_bad_parameters_are_named():
    from dexmo.plants.mujoco import MuJoCoConfig

    with pytest.raises(ValueError, match="ControlParameters.raised_height must be positive"):
        ControlParameters(raised_height=0.0)
    with pytest.raises(ValueError, match="stabilizer_tolerance must be below"):
        MuJoCoConfig(stabilizer_tolerance=0.05)
    with pytest.raises(ValueError, match="MuJoCoConfig.control_period_steps must be at least 1"):
        replace(MuJoCoConfig(), control_period_steps=0)
