"""A seeded, randomized robot and floor (dexmo.ubot.variation): drawn within its documented
ranges, the same for the same seed and level, nominal at level 0, and written into the model."""

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from dexmo.cli import app
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.variation import (
    DEFAULT_RANGES,
    FRICTION_PARTS,
    MAX_LEVEL,
    PhysicsVariation,
    check_level,
)
from tests.cli.helpers import flat


@pytest.fixture(scope="module")
def model():
    return UBotPhysics().model


def test_the_same_seed_and_level_give_the_same_robot(model):
    a, b = (PhysicsVariation.sample(model, 7, 1.0) for _ in range(2))
    assert a == b
    assert PhysicsVariation.sample(model, 8, 1.0) != a


@pytest.mark.parametrize("level", [0.5, 1.0, 1.5])
def test_every_draw_lies_within_its_documented_range(model, level):
    r = DEFAULT_RANGES
    for seed in range(20):
        v = PhysicsVariation.sample(model, seed, level)
        assert set(v.friction_scale) == set(FRICTION_PARTS)
        assert all(abs(s - 1) <= level * r.friction for s in v.friction_scale.values())
        assert all(abs(s - 1) <= level * r.mass for s in v.mass_scale)
        assert all(abs(c) <= level * r.com_offset_m for o in v.com_offset_m for c in o)
        assert all(abs(s - 1) <= level * r.servo_gain for s in v.servo_gain_scale.values())
        assert all(abs(s - 1) <= level * r.damping for s in v.damping_scale.values())
        assert all(abs(q) <= level * r.posture_rad for q in v.posture_offset_rad.values())
        assert all(abs(t) <= level * r.floor_tilt_rad for t in v.floor_tilt_rad)
    # the servos varied are the position servos: the trunk and the eight arm joints
    assert len(v.servo_gain_scale) == 9 and "left_wheel" not in v.servo_gain_scale


def test_level_zero_is_the_nominal_robot():
    physics, nominal = UBotPhysics(), UBotPhysics()
    physics.vary(PhysicsVariation.sample(physics.model, 3, 0.0))
    for field in ("geom_friction", "body_mass", "body_inertia", "body_ipos", "dof_damping"):
        assert np.array_equal(getattr(physics.model, field), getattr(nominal.model, field)), field
    assert np.allclose(physics.model.opt.gravity, nominal.model.opt.gravity, atol=1e-15)


def test_a_variation_is_written_into_the_model():
    physics, nominal = UBotPhysics(), UBotPhysics()
    v = PhysicsVariation.sample(physics.model, 11, 1.0)
    physics.vary(v)
    m, n = physics.model, nominal.model
    knuckle = m.geom("left_knuckle").id
    assert m.geom_friction[knuckle, 0] == pytest.approx(
        n.geom_friction[knuckle, 0] * v.friction_scale["knuckle"]
    )
    assert np.allclose(m.body_mass[1:], n.body_mass[1:] * np.array(v.mass_scale))
    assert np.allclose(m.body_ipos[1:] - n.body_ipos[1:], np.array(v.com_offset_m))
    kp = m.actuator("left_elbow").id
    assert m.actuator_gainprm[kp, 0] == pytest.approx(
        n.actuator_gainprm[kp, 0] * v.servo_gain_scale["left_elbow"]
    )
    assert m.actuator_biasprm[kp, 1] == pytest.approx(-m.actuator_gainprm[kp, 0])
    # the floor tilts, gravity keeps its size
    g, g0 = m.opt.gravity, n.opt.gravity
    assert np.linalg.norm(g) == pytest.approx(np.linalg.norm(g0))
    roll, pitch = v.floor_tilt_rad
    tilt = math.acos(-g[2] / np.linalg.norm(g))
    assert tilt == pytest.approx(math.acos(math.cos(roll) * math.cos(pitch)))
    assert m.body_subtreemass[1] == pytest.approx(m.body_mass[1:].sum())  # mj_setConst ran


def test_a_randomized_knuckle_walker_stands_and_a_nominal_one_is_unchanged():
    nominal = MuJoCoFactory()(5)
    assert nominal.physics.variation is None
    varied = MuJoCoFactory(randomize=1.0)(5)
    assert varied.physics.variation == PhysicsVariation.sample(UBotPhysics().model, 5, 1.0)
    assert any(varied.state[:3]) and varied.physics.com_ground()[0] != pytest.approx(
        nominal.physics.com_ground()[0], abs=1e-6
    )


@pytest.mark.parametrize("bad", [-0.1, MAX_LEVEL + 0.5, float("nan")])
def test_a_level_out_of_range_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="randomize must be a level in"):
        check_level(bad)
    with pytest.raises(ValueError):
        MuJoCoFactory(randomize=bad)


@pytest.mark.parametrize(
    ("command", "message"),
    [
        (["tour", "--randomize", "4"], "--randomize must be a level in [0, 3]"),
        (["walk", "--randomize", "-1"], "--randomize must be a level in [0, 3]"),
        (["learn", "--randomize", "1"], "randomized physics needs --plant mujoco"),
        (["walk", "--plant", "quasistatic", "--randomize", "1"], "needs --plant mujoco"),
    ],
)
def test_the_cli_refuses_a_bad_randomize_before_any_work(command, message):
    result = CliRunner().invoke(app, command)
    assert result.exit_code == 2, result.output
    assert message in flat(result.output)


def test_the_environment_takes_a_level_and_refuses_a_bad_one():
    import gymnasium as gym

    import dexmo.envs  # noqa: F401 - registers the environment

    env = gym.make("dexmo/KnuckleWalk-v1", plant="mujoco", randomize=1.0)
    env.reset(seed=4)
    assert env.unwrapped.plant.physics.variation.level == 1.0
    env.close()
    with pytest.raises(ValueError, match="randomize must be a level"):
        gym.make("dexmo/KnuckleWalk-v1", plant="mujoco", randomize=5.0)
    with pytest.raises(ValueError, match="needs plant='mujoco'"):
        gym.make("dexmo/KnuckleWalk-v1", randomize=1.0)
    with pytest.raises(TypeError, match="randomize must be a number"):
        gym.make("dexmo/KnuckleWalk-v1", randomize="high")


def test_a_randomized_walk_reports_the_robot_it_walked_on():
    result = CliRunner().invoke(app, ["walk", "--randomize", "1", "--actions", "3", "--json"])
    assert result.exit_code == 0, result.output
    import json

    drawn = json.loads(result.stdout)["randomized"]
    assert drawn["level"] == 1.0 and drawn["seed"] == 0
    assert set(drawn["friction_scale"]) == set(FRICTION_PARTS)
    assert abs(drawn["floor_tilt_deg"][0]) <= 2.0
    nominal = CliRunner().invoke(app, ["walk", "--actions", "1", "--json"])
    assert json.loads(nominal.stdout)["randomized"] is None
