"""Knuckle walking's stances on terrain in physics (issue 32): the moment-residual stabilizer
in the MuJoCo plant, the terrain-aware predicates, and the command line and environment."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from dexmo.analysis.terrain import stance_job
from dexmo.cli import app
from dexmo.controllers import registered_zmp
from dexmo.plants.mujoco import MuJoCoConfig, MuJoCoFactory
from dexmo.plants.mujoco.stance import (
    contact_points,
    stance_balance_point,
    stance_parts,
    uses_moment_residual,
)
from dexmo.ubot.terrain import Terrain
from tests.cli.helpers import flat

BLOCK = Terrain.parse("block:0.05")


def test_auto_runs_the_moment_residual_stabilizer_off_the_flat_floor_only():
    on_block = MuJoCoFactory(terrain=BLOCK)(0)
    assert uses_moment_residual(on_block.physics, on_block.config)
    nominal = MuJoCoFactory()(0)
    assert not uses_moment_residual(nominal.physics, nominal.config)
    assert not nominal.physics.balance_along_gravity
    forced = MuJoCoFactory(config=MuJoCoConfig(stabilizer="zmp"), terrain=BLOCK)(0)
    assert not uses_moment_residual(forced.physics, forced.config)
    with pytest.raises(ValueError, match="MuJoCoConfig.stabilizer 'lqr'"):
        MuJoCoConfig(stabilizer="lqr")


def test_a_knuckle_loaded_on_the_block_is_not_raised():
    plant = MuJoCoFactory(terrain=BLOCK)(0)
    state = plant.reset()
    assert state[0] == 1  # the quadruped stands
    assert state[7] == 0 and state[8] == 0  # neither knuckle raised: the left one is on the block
    assert plant.physics.knuckle_position("left")[2] > 0.07


def test_on_the_block_the_balance_point_is_the_projections_zmp():
    # vertical normals: friction cannot widen the region past the contacts' projections
    plant = MuJoCoFactory(terrain=BLOCK)(1)
    physics, margin = plant.physics, plant.config.zmp_margin
    point = stance_balance_point(physics, "quadruped", margin)
    points = contact_points(physics, stance_parts("quadruped"))
    assert np.allclose(point, registered_zmp(physics.com_ground(), points, margin), atol=1e-6)


@pytest.mark.parametrize("stance", ["quadruped", "left_tripod", "right_tripod"])
@pytest.mark.parametrize("stabilizer", ["zmp", "moment_residual"])
def test_every_stance_holds_five_seconds_with_a_knuckle_on_a_block(stance, stabilizer):
    for seed in (7000, 7001):  # seeds no tuning used
        ok, why = stance_job(("block:0.05", stabilizer, stance, seed, 0.0))
        assert ok, f"seed {seed}: {why}"


def test_on_a_ramp_the_balance_point_lies_where_the_weights_line_meets_the_floor():
    plant = MuJoCoFactory(terrain=Terrain.parse("ramp:5"))(0)
    physics = plant.physics
    assert physics.balance_along_gravity
    com = physics.com()
    # gravity leans back on an uphill ramp: the weight's line meets the floor behind the COM
    assert physics.com_ground()[0] < com[0] - 0.02


@pytest.mark.parametrize(
    ("command", "message"),
    [
        (["tour", "--terrain", "stairs:0.1"], "unknown terrain 'stairs:0.1'"),
        (["walk", "--terrain", "ramp:30"], "must lie in [-15, 15] deg"),
        (["learn", "--terrain", "wall:0.35"], "the quasi-static plant has no brace"),
        (["walk", "--plant", "quasistatic", "--terrain", "block:0.1"], "cannot step onto"),
        (["sweep", "--plant", "mujoco", "--stabilizer", "lqr"], "choose one of auto, zmp"),
    ],
)
def test_the_cli_refuses_a_bad_terrain_or_stabilizer_before_any_work(command, message):
    result = CliRunner().invoke(app, command)
    assert result.exit_code == 2, result.output
    assert message in flat(result.output)


def test_a_walk_on_a_block_reports_its_ground_and_stabilizer():
    result = CliRunner().invoke(
        app, ["walk", "--terrain", "block:0.05", "--actions", "2", "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["terrain"] == "block:0.05" and data["stabilizer"] == "auto"
    assert data["falls"] == 0


def test_the_environment_takes_a_terrain_and_refuses_a_bad_one():
    import gymnasium as gym

    import dexmo.envs  # noqa: F401 - registers the environment

    env = gym.make("dexmo/KnuckleWalk-v1", plant="mujoco", terrain="block:0.05")
    assert env.unwrapped.plant.physics.terrain == BLOCK
    env.close()
    with pytest.raises(ValueError, match="the quasi-static plant has no brace"):
        gym.make("dexmo/KnuckleWalk-v1", terrain="wall:0.35")
    env = gym.make("dexmo/KnuckleWalk-v1", terrain="ramp:5")
    assert env.unwrapped.plant.config.terrain == Terrain("ramp", 5.0)
    env.close()
    with pytest.raises(TypeError, match="terrain must be a string"):
        gym.make("dexmo/KnuckleWalk-v1", terrain=0.05)
    with pytest.raises(ValueError, match="unknown terrain"):
        gym.make("dexmo/KnuckleWalk-v1", plant="mujoco", terrain="stairs")


def test_the_platform_gain_counts_from_both_knuckles_up_to_the_first_fall():
    from dexmo.analysis.terrain import gain_after_raised

    trail = [(0.1, False, False), (0.2, True, False), (0.35, False, False), (0.5, True, False)]
    assert gain_after_raised(trail) == pytest.approx(0.3)
    assert gain_after_raised([*trail[:3], (0.6, False, True), (0.9, True, False)]) == (
        pytest.approx(0.15)
    )
    assert gain_after_raised(trail[:1]) is None


def test_downhill_only_the_moment_residual_stabilizer_walks_the_forward_gait():
    # the ZMP stabilizer balances the COM's projection along the floor's normal, 2.4 cm behind
    # the weight's line on a 5 degree slope (docs/terrain.md): its raises leave no stance
    # converged and the walk falls again and again
    from dexmo.analysis.robustness import quasistatic_policies
    from dexmo.analysis.terrain import walk_job

    policy = quasistatic_policies(0)["forward"]
    zmp = walk_job((policy, "ramp:-5", "zmp", 7000, 0.0, 50))
    residual = walk_job((policy, "ramp:-5", "moment_residual", 7000, 0.0, 50))
    assert residual["falls"] == 0 and residual["forward_m"] >= 0.3
    assert zmp["falls"] > 0 and zmp["forward_m"] < 0.3
    assert "no stability controller converged" in zmp["fault"]


@pytest.mark.parametrize("terrain", ["platform:0.05", "ramp:5"])
def test_the_forward_gait_walks_onto_the_platform_and_up_the_ramp(terrain):
    # issue 32's demonstrations in physics, with the moment-residual stabilizer: on the platform
    # both knuckles come to rest on it and the walk goes on at least 0.2 m more without a fall
    from dexmo.analysis.robustness import quasistatic_policies
    from dexmo.analysis.terrain import walk_job

    policy = quasistatic_policies(0)["forward"]
    walked = walk_job((policy, terrain, "moment_residual", 7000, 0.0, 50))
    assert walked["falls"] == 0 and walked["forward_m"] >= 0.3, walked
    if terrain.startswith("platform"):
        assert walked["gain_after_raised_m"] is not None
        assert walked["gain_after_raised_m"] >= 0.2
    else:
        assert walked["gain_after_raised_m"] is None  # a ramp has no raised ground
