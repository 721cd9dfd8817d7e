"""Each Table I controller on its own in the MuJoCo plant, from 10 randomized starts (the seed
perturbs the initial arm angles; :class:`~dexmo.plants.mujoco.plant.MuJoCoPlant`)."""

import numpy as np
import pytest

from dexmo.controllers import DEFAULT_CONTROL
from dexmo.knuckle.actions import Action
from dexmo.knuckle.transitions import DEFAULT_RULES
from dexmo.plants.mujoco import place_endpoint
from dexmo.plants.mujoco.checks import SLIP_LIMIT, stance_failures
from dexmo.plants.mujoco.motion import HEADROOM
from dexmo.plants.mujoco.plant import MuJoCoPlant
from dexmo.plants.mujoco.stance import REST_SPEEDS, SETTLE_S, at_rest, stabilize

SEEDS = range(10)


@pytest.fixture(scope="module")
def plants():
    return {}


def plant_for(plants, seed):
    if seed not in plants:
        plants[seed] = MuJoCoPlant(seed)
    plant = plants[seed]
    plant.reset()
    return plant


@pytest.mark.parametrize("seed", SEEDS)
def test_the_initial_quadruped_holds_and_reset_restores_it(plants, seed):
    plant = plant_for(plants, seed)
    assert plant.state == (1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    assert stance_failures(plant.physics, "quadruped", plant.zmp) == []
    plant.execute(Action((4,)))
    assert plant.reset() == (1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    assert plant.pose == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


@pytest.mark.parametrize("motion", [4, 5, 6, 7])
@pytest.mark.parametrize("seed", SEEDS)
def test_each_motion_stops_with_the_com_its_headroom_short_of_3_cm(plants, seed, motion):
    plant = plant_for(plants, seed)
    result = plant.execute(Action((motion,)))
    phase = plant.phases[-1]
    distance = float(np.linalg.norm(plant.physics.com_ground() - plant.zmp))
    assert phase.success, phase.note
    stop = DEFAULT_CONTROL.allowable_distance - HEADROOM
    assert stop - 0.004 <= distance <= stop + 0.002
    assert phase.slip_m <= SLIP_LIMIT
    # the state the plant measures is the transition model's prediction
    assert result.state == DEFAULT_RULES.next_state(plant.reset(), Action((motion,)))
    # and the motion went the way it says
    if motion in (4, 5):
        assert (1 if motion == 4 else -1) * result.forward > 0.02
        assert abs(result.rotation_cw) < 0.02
    else:
        assert (1 if motion == 6 else -1) * result.rotation_cw > 0.05


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("seed", SEEDS)
def test_tripod_stabilizer_then_raise_then_set_down(plants, seed, side):
    plant = plant_for(plants, seed)
    stance, free = (2, 9) if side == "left" else (3, 8)
    other = "right" if side == "left" else "left"
    start = plant.state
    after_stance = plant.execute(Action((stance,))).state
    assert after_stance == DEFAULT_RULES.next_state(start, Action((stance,)))
    assert stance_failures(plant.physics, f"{side}_tripod", plant.zmp) == []
    after_raise = plant.execute(Action((free,))).state
    assert after_raise == DEFAULT_RULES.next_state(after_stance, Action((free,)))
    raised = plant.physics.knuckle_position(other)
    assert raised[2] > plant.physics.params.knuckle_radius + DEFAULT_CONTROL.raised_height / 2
    assert plant.phases[-1].slip_m <= SLIP_LIMIT
    # the tour's set-down: straight back down where the raised knuckle is
    phase = place_endpoint(plant.hold, other, target=raised)
    assert phase.success, phase.note
    assert np.linalg.norm(plant.physics.knuckle_position(other)[:2] - raised[:2]) < 0.03


@pytest.mark.parametrize("seed", [0, 3])
def test_a_converged_stabilizer_holds_until_the_robot_is_at_rest(plants, seed):
    plant = plant_for(plants, seed)
    rest = REST_SPEEDS
    # the stable quadruped at rest: stabilizing it again converges at once and holds one period
    period = plant.config.control_period_steps * plant.physics.timestep
    settled = stabilize(plant.hold, "quadruped", config=plant.config, zmp=plant.zmp, rest=rest)
    assert settled.success, settled.note
    assert settled.duration_s <= 2 * period + 1e-9
    assert at_rest(plant.physics, rest)
    held = stabilize(plant.hold, "quadruped", config=plant.config, zmp=plant.zmp)
    assert held.duration_s >= SETTLE_S - 1e-9  # without rest: the whole SETTLE_S
    # after a motion the robot still moves: the stabilizer back holds until it is at rest
    plant.execute(Action((4,)))
    assert not at_rest(plant.physics, rest)
    back = stabilize(plant.hold, "quadruped", config=plant.config, zmp=plant.zmp, rest=rest)
    assert back.success, back.note
    assert at_rest(plant.physics, rest) or back.duration_s >= SETTLE_S
    assert back.duration_s > 2 * period


GAIT = ("3", "4+8", "10", "5+6+9", "11", "2", "6+9", "11", "3", "7+8", "10")
"""Motions, raises and places: four places whose carries run 4-9 cm."""
SIDE_ORDER = ("left", "right", "right", "left")


@pytest.mark.parametrize("seed", range(4))
def test_a_place_sets_its_knuckle_down_on_its_target(plants, seed):
    """Each place (10, 11) of a walked gait: the carry converges above the COM = ZMP target
    before the descent (``ALIGN_TOLERANCE``), so the knuckle lands within 7 mm of it (measured
    1.0-5.8 mm); descending at the end of a timed carry, the arm's servos left it 7.8-14.1 mm
    short on these seeds."""
    plant = plant_for(plants, seed)
    places = []
    for label in GAIT:
        plant.execute(Action(tuple(int(c) for c in label.split("+"))))
        if label in ("10", "11"):
            places.append(plant.phases[-1])
    assert [p.name for p in places] == [f"place {s} endpoint" for s in SIDE_ORDER]
    for place in places:
        assert place.success, place.note
        assert place.miss_m < 0.007
        assert place.slip_m <= SLIP_LIMIT
