"""The quasi-static plant on terrain (issue 32, item 3): heights and gravity in its geometry."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from dexmo.controllers import SurfaceContact, equilibrium_polygon
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import learn
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
from dexmo.plants.quasistatic.episode import Episode
from dexmo.plants.quasistatic.ground import from_world, to_world
from dexmo.ubot.support import convex_hull
from dexmo.ubot.terrain import PLATFORM_GAP, Terrain

MDP = KnuckleMDP()


def plant_on(spec: str, stabilizer: str = "auto") -> QuasiStaticPlant:
    return QuasiStaticPlant(
        config=QuasiStaticConfig(terrain=Terrain.parse(spec), stabilizer=stabilizer)
    )


def random_play(plant: QuasiStaticPlant, seed: int, n: int = 300) -> tuple[int, list]:
    """``n`` random valid actions; the falls, and every configuration with its world pose."""
    rng = random.Random(seed)
    state = plant.reset()
    falls, seen = 0, [(plant.configuration, plant.pose)]
    for _ in range(n):
        action = MDP.actions[rng.choice(MDP.valid_action_indices(state))]
        try:
            state = plant.execute(action).state
        except PlantFault:
            falls += 1
            state = plant.reset()
        seen.append((plant.configuration, plant.pose))
    return falls, seen


def test_world_and_base_frames_invert_each_other():
    pose = (0.3, -0.2, 0.7)
    point = np.array([0.05, 0.4])
    assert np.allclose(from_world(pose, to_world(pose, point)), point, atol=1e-12)
    # heading 0: the base's forward axis is world +x and its right axis world -y
    assert np.allclose(to_world((0.0, 0.0, 0.0), np.array([1.0, 2.0])), [2.0, -1.0])


def test_the_com_height_is_the_posed_robots():
    from dexmo.ubot.physics import UBotPhysics
    from dexmo.ubot.posing import pose

    physics = UBotPhysics()
    pose(physics, "quadruped")
    geo = QuasiStaticPlant().geometry
    assert geo.com_height == pytest.approx(float(physics.com()[2]), abs=0.005)


def test_a_knuckle_on_a_raised_surface_reaches_further():
    geo = QuasiStaticPlant().geometry
    assert geo.reach(0.0) == geo.reach_max
    assert geo.reach(1e-9) == pytest.approx(geo.reach_max, abs=1e-6)
    assert geo.reach(0.05) > geo.reach_max + 0.03
    far = geo.shoulder(-1) + np.array([0.0, geo.reach_max + 0.02])
    assert not geo.in_workspace(-1, far)
    assert geo.in_workspace(-1, far, 0.05)


def test_on_a_ramp_the_weights_line_meets_the_floor_downhill():
    plant = plant_on("ramp:5")
    assert plant.ground is not None
    lean = plant.geometry.com_height * math.tan(math.radians(5.0))
    # heading along the slope (uphill): behind the COM; turned a quarter, to the robot's right
    assert np.allclose(plant.ground.weight_offset(0.0), [0.0, -lean], atol=1e-12)
    assert np.allclose(plant.ground.weight_offset(math.pi / 2), [-lean, 0.0], atol=1e-12)
    up = plant.ground.up(0.0)
    assert up[1] == pytest.approx(math.sin(math.radians(5.0)), abs=1e-12)


def test_the_moment_residual_stabilizer_reduces_to_the_zmp_one_on_the_flat_floor():
    zmp, residual = QuasiStaticPlant(), plant_on("flat", "moment_residual")
    assert residual.moment_residual and not zmp.moment_residual
    rng = random.Random(3)
    state = zmp.reset()
    assert residual.reset() == state
    for _ in range(60):
        action = MDP.actions[rng.choice(MDP.valid_action_indices(state))]
        a, b = zmp.execute(action), residual.execute(action)
        assert a.state == b.state
        assert a.translation == pytest.approx(b.translation, abs=1e-3)
        assert a.rotation_cw == pytest.approx(b.rotation_cw, abs=1e-3)
        state = a.state


@pytest.mark.parametrize("spec", ["platform:0.05", "block:0.05"])
def test_level_contacts_at_different_heights_balance_over_their_polygon(spec):
    """Why the plant's falls use the support polygon on a block or platform: there the
    moment-residual region of Bretl & Lall (friction couples included) is that polygon."""
    plant = plant_on(spec)
    _, seen = random_play(plant, 0, 80)
    up = np.array([0.0, 0.0, 1.0])
    checked = 0
    for config, world in seen[::4]:
        ep = Episode(plant, config, world)
        if not ep.down:
            continue
        points = ep.contacts_base(tuple(ep.down))
        heights = [0.0, 0.0] + [ep.ground_height(ep.down[s]) for s in ep.down]
        contacts = [
            SurfaceContact(f"c{i}", np.array([p[0], p[1], h]), up, 0.9)
            for i, (p, h) in enumerate(zip(points, heights, strict=True))
        ]
        region = equilibrium_polygon(contacts)
        hull = convex_hull(points)
        assert len(region) == len(hull)
        for vertex in region:
            assert min(float(np.linalg.norm(vertex - v)) for v in hull) < 1e-6
        checked += 1
    assert checked >= 10


def test_downhill_the_zmp_stabilizer_falls_and_the_moment_residual_one_does_not():
    for seed in (0, 1):
        zmp_falls, _ = random_play(plant_on("ramp:-5", "zmp"), seed)
        residual_falls, _ = random_play(plant_on("ramp:-5", "moment_residual"), seed)
        assert zmp_falls >= 1
        assert residual_falls == 0


def test_the_forward_gait_learned_on_the_platform_climbs_onto_it():
    plant = plant_on("platform:0.05")
    assert plant.endpoint_heights() == {"left": 0.0, "right": 0.0}
    result = learn(plant, "forward", seed=0)
    assert result.succeeded and result.falls == 0
    assert result.greedy_translation_m >= 0.3
    # the greedy walk ends with both knuckles on the platform, none on its edge
    assert plant.endpoint_heights() == {"left": 0.05, "right": 0.05}
    assert plant.ground is not None
    start = max(x for _, x, _ in plant.ground.first_contacts) + PLATFORM_GAP
    ep = Episode(plant, plant.configuration, plant.pose)
    for p in ep.down.values():
        x = float(ep.world_point(p)[0])
        assert abs(x - start) >= plant.ground.clearance - 1e-9


def test_the_block_is_under_the_left_knuckle_from_the_start():
    plant = plant_on("block:0.05")
    assert plant.endpoint_heights() == {"left": 0.05, "right": 0.0}
    falls, _ = random_play(plant, 0, 120)
    assert falls == 0


def test_a_terrain_transition_needs_the_world_pose():
    plant = plant_on("ramp:5")
    action = MDP.actions[MDP.valid_action_indices(plant.reset())[0]]
    with pytest.raises(ValueError, match="depends on where the robot stands"):
        plant.transition(plant.configuration, action)
    with pytest.raises(ValueError, match="depend on the heading"):
        plant.bits(plant.configuration)
    # the flat floor ignores it
    QuasiStaticPlant().transition(QuasiStaticPlant().configuration, action)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"terrain": Terrain("wall", 0.35)}, "has no brace"),
        ({"terrain": Terrain("platform", 0.1)}, "cannot step onto a surface 0.1 m high"),
        ({"stabilizer": "lqr"}, "choose one of auto, zmp, moment_residual"),
        ({"stabilizer": "moment_residual", "zmp_margin": None}, "zmp_margin cannot be None"),
        ({"terrain": Terrain("ramp", 5.0), "zmp_margin": None}, "zmp_margin cannot be None"),
    ],
)
def test_the_config_refuses_what_the_plant_cannot_model(kwargs, message):
    with pytest.raises(ValueError, match=message):
        QuasiStaticConfig(**kwargs)


def test_dexmo_learn_runs_on_terrain_on_the_quasistatic_plant():
    import json

    from typer.testing import CliRunner

    from dexmo.cli import app

    args = ["learn", "--terrain", "ramp:-5", "--task", "rotate", "--runs", "1", "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["terrain"] == "ramp:-5" and data["plant"] == "quasistatic"
    # the yardstick is the flat floor's optimum: the search has no world pose
    assert data["optimal_return"] > 0.0
    zmp = CliRunner().invoke(app, [*args, "--stabilizer", "zmp"])
    assert zmp.exit_code == 0, zmp.output
    assert sum(json.loads(zmp.stdout)["falls"]) > 0  # downhill the paper's stabilizer falls
    assert sum(data["falls"]) == 0


def test_the_optimum_refuses_a_terrain_it_cannot_search():
    from dexmo.learn.optimum import search

    with pytest.raises(ValueError, match="searched on the flat floor"):
        search("forward", True, QuasiStaticConfig(terrain=Terrain("ramp", 5.0)))
