"""Terrain under the uBot-5 (issue 32): parsing, the scene's geoms, ground contacts."""

import math

import numpy as np
import pytest

from dexmo.ubot.mjcf import SCENE, scene_xml
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import first_contacts, pose
from dexmo.ubot.terrain import (
    BLOCK_HALF_SIDE,
    FLAT,
    PLATFORM_GAP,
    PLATFORM_LENGTH,
    WALL_HALF_THICKNESS,
    Terrain,
)


@pytest.mark.parametrize(
    ("text", "kind", "value"),
    [
        ("flat", "flat", 0.0),
        ("block:0.05", "block", 0.05),
        ("platform:0.03", "platform", 0.03),
        ("ramp:-5", "ramp", -5.0),
        ("wall:0.35", "wall", 0.35),
    ],
)
def test_a_terrain_parses_and_prints_back(text, kind, value):
    terrain = Terrain.parse(text)
    assert (terrain.kind, terrain.value) == (kind, value)
    assert Terrain.parse(terrain.spec) == terrain


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("stairs:0.1", "unknown terrain 'stairs:0.1'"),
        ("block", "needs a value: block:H"),
        ("block:high", "'high' is not a number"),
        ("block:0", r"must lie in \(0, 0.15\] m"),
        ("platform:0.3", r"must lie in \(0, 0.15\] m"),
        ("ramp:20", r"must lie in \[-15, 15\] deg"),
        ("wall:0.1", r"must lie in \[0.2, 1.5\] m"),
        ("ramp:nan", "must lie in"),
    ],
)
def test_bad_terrains_are_refused_by_name(text, why):
    with pytest.raises(ValueError, match=why):
        Terrain.parse(text)


def test_the_flat_scene_is_the_papers_floor_unchanged():
    assert scene_xml(FLAT) is SCENE
    assert UBotPhysics().model.ngeom == UBotPhysics(terrain=FLAT).model.ngeom


def _geom(physics, name):
    m = physics.model
    g = m.geom(name)
    return np.asarray(m.geom_pos[g.id]), np.asarray(m.geom_size[g.id])


def test_the_block_lies_under_the_left_knuckles_first_contact():
    physics = UBotPhysics(terrain=Terrain.parse("block:0.05"))
    (x, y) = first_contacts()["left"]
    pos, size = _geom(physics, "terrain_block")
    assert np.allclose(pos, [x, y, 0.025]) and np.allclose(size, [BLOCK_HALF_SIDE] * 2 + [0.025])
    assert physics.ground_height(x, y) == 0.05
    assert physics.ground_height(x, -y) == 0.0


def test_the_platform_starts_ahead_of_the_knuckles_and_the_wall_stands_to_the_left():
    contacts = first_contacts()
    platform = UBotPhysics(terrain=Terrain.parse("platform:0.05"))
    pos, size = _geom(platform, "terrain_platform")
    start = max(x for x, _ in contacts.values()) + PLATFORM_GAP
    assert math.isclose(pos[0] - size[0], start, abs_tol=1e-5)
    assert math.isclose(size[0] * 2, PLATFORM_LENGTH) and math.isclose(pos[2] + size[2], 0.05)
    assert platform.ground_height(start - 0.01, 0.0) == 0.0
    assert platform.ground_height(start + 0.01, 0.0) == 0.05
    wall = UBotPhysics(terrain=Terrain.parse("wall:0.35"))
    pos, size = _geom(wall, "terrain_wall")
    assert math.isclose(pos[1] - size[1], 0.35) and size[1] == WALL_HALF_THICKNESS


@pytest.mark.parametrize("degrees", [5.0, -5.0])
def test_a_ramp_tilts_gravity_back_along_the_heading(degrees):
    physics = UBotPhysics(terrain=Terrain.parse(f"ramp:{degrees:g}"))
    g = physics.model.opt.gravity
    assert math.isclose(math.degrees(math.atan2(-g[0], -g[2])), degrees, abs_tol=1e-9)
    assert math.isclose(float(np.linalg.norm(g)), 9.81)
    rotation = physics.gravity_frame()
    assert np.allclose(rotation @ (-g / np.linalg.norm(g)), [0, 0, 1])
    assert np.allclose(rotation @ rotation.T, np.eye(3))


def test_on_a_ramp_the_balance_view_projects_the_com_along_gravity():
    physics = UBotPhysics(terrain=Terrain.parse("ramp:5"))
    pose(physics, "quadruped")
    com = physics.com()
    assert np.allclose(physics.com_ground(), com[:2])  # the paper's view: along the floor normal
    physics.balance_along_gravity = True
    uphill = math.tan(math.radians(5.0))
    # gravity leans back: the weight's line meets the floor behind the COM
    assert np.allclose(physics.com_ground(), [com[0] - com[2] * uphill, com[1]], atol=1e-12)
    flat = UBotPhysics()
    flat.balance_along_gravity = True
    assert not flat.balance_along_gravity  # level gravity: nothing to lean


def test_the_posed_quadruped_rests_its_left_knuckle_on_the_block():
    physics = UBotPhysics(terrain=Terrain.parse("block:0.05"))
    pose(physics, "quadruped")
    physics.step(500)
    loads = physics.support_forces()
    assert loads["left_knuckle"] > 20.0 and loads["right_knuckle"] > 20.0
    assert not physics.body_on_floor()
    knuckle = physics.knuckle_position("left")
    assert math.isclose(knuckle[2], 0.05 + physics.params.knuckle_radius, abs_tol=2e-3)
    codes, _, normals, friction, forces = physics.ground_contact_frames()
    assert len(codes) == len(normals) == len(friction) == len(forces)
    assert np.allclose(normals, [0.0, 0.0, 1.0], atol=1e-6)  # the floor's and the block's top
    assert (friction > 0.0).all()
