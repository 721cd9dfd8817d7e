"""A tripod braced on a wall in physics (issue 32): the brace endpoint presses its load, and
the braced tripod holds 5 s with the moment-residual stabilizer counting the brace."""

import numpy as np
import pytest

from dexmo.analysis.terrain import HOLD_S, stance_job
from dexmo.controllers.brace_endpoint import BRACE_LOAD, LOAD_TOLERANCE
from dexmo.knuckle.actions import Action
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.plants.mujoco.brace import (
    WALL_NORMAL_Z,
    brace_endpoint,
    braced_contacts,
    hold_braced,
    wall_force,
)
from dexmo.plants.mujoco.checks import SLIP_LIMIT
from dexmo.ubot.terrain import Terrain

WALL = Terrain.parse("wall:0.35")


@pytest.fixture(scope="module")
def braced():
    """The right tripod of a randomized robot (level 1) beside the wall, its raised left knuckle
    braced, then held 5 s."""
    plant = MuJoCoFactory(terrain=WALL, randomize=1.0)(7)
    plant.execute(Action((3, 8)))
    phase, brace = brace_endpoint(plant.hold, "left", plant.config)
    contacts = braced_contacts(plant.physics, "right_tripod", brace)
    held = hold_braced(plant.hold, "right_tripod", brace, plant.config, hold_s=HOLD_S)
    return plant, phase, brace, contacts, held


def test_the_brace_presses_the_wall_with_its_load(braced):
    plant, phase, brace, contacts, _ = braced
    assert phase.success, phase.note
    assert brace is not None
    assert brace.depth > 0.0  # the reference is inside the wall
    wall = {c.name: c for c in contacts}["left_knuckle"]
    assert abs(float(wall.normal[2])) < WALL_NORMAL_Z  # a wall contact, not a floor one
    assert float(wall.normal[1]) < -0.9  # pushing the robot away from the wall (+y)
    weight = plant.physics.total_mass() * 9.81
    assert wall.max_normal == pytest.approx(BRACE_LOAD / weight)
    assert {c.name for c in contacts} == {
        "left_wheel",
        "right_wheel",
        "right_knuckle",
        "left_knuckle",
    }


def test_the_braced_tripod_holds_five_seconds(braced):
    plant, _, brace, _, held = braced
    assert held.success, held.note
    assert held.duration_s >= HOLD_S
    assert wall_force(plant.physics, "left") > BRACE_LOAD - 2 * LOAD_TOLERANCE
    assert held.slip_m is not None and held.slip_m <= SLIP_LIMIT
    # still braced where it touched: on the wall, within the slip limit of its touch point
    knuckle = plant.physics.knuckle_position("left")
    assert float(np.linalg.norm(knuckle[[0, 2]] - brace.touch[[0, 2]])) < 2 * SLIP_LIMIT


def test_no_wall_no_brace():
    plant = MuJoCoFactory()(0)
    plant.execute(Action((3, 8)))
    phase, brace = brace_endpoint(plant.hold, "left", plant.config)
    assert brace is None
    assert not phase.success
    assert "terrain flat has no wall" in phase.note


def test_the_benchmark_job_runs_the_braced_stance():
    ok, why = stance_job(("wall:0.35", "moment_residual", "right_tripod_braced", 3, 0.0))
    assert ok, why


def test_the_brace_widens_the_region_of_static_balance_beyond_the_floor_tripod(tmp_path):
    from dexmo.analysis.terrain import braced_run
    from dexmo.report.brace_figure import draw_braced_tripod
    from dexmo.report.style import natural_width_px
    from dexmo.ubot.support import convex_hull, stability_margin

    run = braced_run(seed=11, randomize=1.0, camera=None)
    assert run.success, run.note
    floor = convex_hull(run.floor_polygon)
    # every corner of the floor tripod is held with the brace too (to the region's margin)
    assert all(stability_margin(p, run.braced_region) > -1e-3 for p in floor)
    # and the region reaches at least 3 cm past the tripod's edge that faces the wall
    beyond = max(-stability_margin(p, floor) for p in run.braced_region)
    assert beyond > 0.03
    forces = [f for _, f, _ in run.trace]
    assert min(forces) > BRACE_LOAD / 2
    assert max(s for _, _, s in run.trace) <= SLIP_LIMIT
    path = draw_braced_tripod(run, tmp_path / "braced.png")
    assert natural_width_px(path) > 800
