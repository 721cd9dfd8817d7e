"""The MuJoCo plant as a learning plant (issue 12): its measured bits against the transition
model, a learned gait walking in physics, and the plant factory."""

import numpy as np
import pytest

from dexmo.controllers import DEFAULT_CONTROL
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.plant import PLACE_OFFSET_KEY
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.tables import PLACE_LEFT, PLACE_RIGHT
from dexmo.knuckle.transitions import DEFAULT_RULES
from dexmo.learn.experiment import learn
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.walk import walk
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.plants.quasistatic import QuasiStaticPlant

EPISODE = 25
TOLERANCE = DEFAULT_CONTROL.place_tolerance


def random_walk(seed: int, n: int):
    """``n`` random valid actions in episodes of 25 from the stable quadruped; every measured
    next state beside the transition model's prediction and the action's place misses, and the
    falls."""
    mdp = KnuckleMDP()
    rng = np.random.default_rng(seed)
    plant = MuJoCoFactory()(seed)
    pairs, falls = [], []
    state = plant.reset()
    for i in range(n):
        if i % EPISODE == 0:
            state = plant.reset()
        action = mdp.actions[int(rng.choice(mdp.valid_action_indices(state)))]
        predicted = DEFAULT_RULES.next_state(state, action)
        try:
            result = plant.execute(action)
        except PlantFault as exc:
            falls.append(str(exc))
            state = plant.reset()
            continue
        offsets = {
            k.removeprefix(PLACE_OFFSET_KEY): v
            for k, v in result.info.items()
            if k.startswith(PLACE_OFFSET_KEY)
        }
        pairs.append((state, action.label, result.state, predicted, offsets))
        state = result.state
    return pairs, falls


def missed_places_only(measured, predicted, offsets) -> bool:
    """Does ``measured`` differ from ``predicted`` only in place bits that read what their
    knuckle's offset from its place's target says: 0 beyond the tolerance (the place missed, or
    the knuckle slid off since), 1 back within it (the model's places always land and never
    slide)?"""
    for k, (m, p) in enumerate(zip(measured, predicted, strict=True)):
        if m == p:
            continue
        side = {PLACE_LEFT - 1: "left", PLACE_RIGHT - 1: "right"}.get(k)
        if side is None or side not in offsets or m != int(offsets[side] <= TOLERANCE):
            return False
    return True


@pytest.mark.parametrize("seed", [0, 1])
def test_measured_bits_are_the_transition_models_but_for_missed_places(seed):
    """2 x 150 = 300 random valid actions: every next state read from the controllers'
    predicates in physics is the one the transition rules predict, except a place bit whose
    knuckle lies across ``place_tolerance`` from its place's target from where the model puts it.
    The target is held in the base frame the place ended in (``MuJoCoConfig.place_frame``), so
    a motion or stabilizer that carries the body more than the tolerance off a planted knuckle
    unconverges its place, where the rules keep it: measured 10 and 11 of 150 on seeds 0 and 1,
    8 and 11 of them after a motion that turns (no straight motion), the rest after a stabilizer
    (with the target on the floor: 2 of 300)."""
    pairs, falls = random_walk(seed, 150)
    wrong = [(s, a, m, p, x) for s, a, m, p, x in pairs if m != p]
    assert not falls, falls
    assert len(pairs) == 150
    # a place bit reads converged only within the tolerance of its target: the largest offset
    # of a converged place is at most place_tolerance (issue 27)
    converged = [
        x[side]
        for _, _, m, _, x in pairs
        for side, bit in (("left", PLACE_LEFT), ("right", PLACE_RIGHT))
        if m[bit - 1]
    ]
    assert converged and max(converged) <= TOLERANCE
    unexplained = [w for w in wrong if not missed_places_only(w[2], w[3], w[4])]
    assert not unexplained, f"{len(unexplained)} of {len(pairs)} disagree: {unexplained[:3]}"
    assert len(wrong) <= 15  # 10 and 11 measured


def test_a_place_that_misses_its_target_leaves_its_bit_unconverged(monkeypatch):
    import dexmo.plants.mujoco.plant as plant_module
    from dexmo.knuckle.actions import Action

    real = plant_module.place_endpoint

    def off_target(hold, side, config, target):
        # the knuckle lands 4 cm behind where its controller aimed
        return real(hold, side, config=config, target=target + np.array([0.0, -0.04]))

    plant = MuJoCoFactory()(0)
    for ids in ((3,), (8,)):
        plant.execute(Action(ids))
    landed = plant.execute(Action((10,)))
    assert landed.state[PLACE_LEFT - 1] == 1  # on target: converged
    assert landed.info[PLACE_OFFSET_KEY + "left"] <= TOLERANCE
    plant.reset()
    monkeypatch.setattr(plant_module, "place_endpoint", off_target)
    for ids in ((3,), (8,)):
        plant.execute(Action(ids))
    missed = plant.execute(Action((10,)))
    assert missed.state[PLACE_LEFT - 1] == 0  # loaded, but not where its controller aimed
    assert missed.info[PLACE_OFFSET_KEY + "left"] > TOLERANCE


def test_a_knuckle_carried_off_its_target_unconverges_its_place_later():
    from dexmo.knuckle.actions import Action

    plant = MuJoCoFactory()(0)
    for ids in ((3,), (8,), (10,)):
        state = plant.execute(Action(ids)).state
    assert state[PLACE_LEFT - 1] == 1
    after = plant.execute(Action((4,)))  # a motion: the knuckle stays on its contact
    assert after.state[PLACE_LEFT - 1] == 1
    assert after.info[PLACE_OFFSET_KEY + "left"] <= TOLERANCE
    # the predicate is read with every state: a knuckle 4 cm off its target is not converged
    plant.place_targets["left"] = plant.place_targets["left"] + np.array([0.04, 0.0])
    assert plant.state[PLACE_LEFT - 1] == 0


@pytest.mark.parametrize("frame", ["base", "world"])
def test_a_turn_that_swings_the_body_off_a_placed_knuckle_unconverges_it(frame):
    """Seed 1's stall (issue 27): a place's target is where COM = ZMP for the body, so once a
    clockwise turn in the left tripod has swung the planted left knuckle out in the body's
    frame, the place has not converged, though the knuckle has not moved on the floor."""
    from dexmo.knuckle.actions import Action
    from dexmo.plants.mujoco import MuJoCoConfig

    plant = MuJoCoFactory(config=MuJoCoConfig(place_frame=frame))(1)
    for ids in ((2,), (6, 9), (11,), (8,), (10,)):
        placed = plant.execute(Action(ids))
    assert placed.state[PLACE_LEFT - 1] == 1
    on_floor = plant.physics.knuckle_position("left")[:2].copy()
    turned = plant.execute(Action((6, 9)))
    assert turned.rotation_cw > 0.15
    assert np.linalg.norm(plant.physics.knuckle_position("left")[:2] - on_floor) < 0.01
    offset = turned.info[PLACE_OFFSET_KEY + "left"]
    if frame == "base":
        assert offset > 0.05  # about the turn times the knuckle's 0.39 m reach
        assert turned.state[PLACE_LEFT - 1] == 0
    else:
        assert offset < TOLERANCE
        assert turned.state[PLACE_LEFT - 1] == 1


def test_the_quasistatic_forward_gait_walks_in_physics():
    mdp = KnuckleMDP()
    policy = PolicyFile.from_result(learn(QuasiStaticPlant(), "forward", seed=0), mdp)
    result = walk(MuJoCoFactory()(3), mdp, policy.chooser(mdp), 13, task="forward", seed=3)
    data = result.to_dict()
    assert data["falls"] == 0
    # four forward motions of a 2.5 cm allowance, less what the stabilizer takes back
    assert data["translation_m"] > 0.08
    assert abs(data["rotation_rad"]) < 0.1
    assert data["axle_displacement_m"] == pytest.approx(data["translation_m"], abs=0.01)
    assert [s["action"] for s in data["actions"]][:4] == ["4", "2", "9", "11"]
    assert all(s["duration_s"] > 0.0 for s in data["actions"])
    assert data["peak_torques_nm"]["left_elbow"] > 0.5


def test_the_factory_seeds_the_initial_quadruped_and_checks_the_reel():
    a, b, c = MuJoCoFactory()(0), MuJoCoFactory()(0), MuJoCoFactory()(1)
    assert np.array_equal(a.physics.data.qpos, b.physics.data.qpos)
    assert not np.array_equal(a.physics.data.qpos, c.physics.data.qpos)
    with pytest.raises(ValueError, match="reel_kg"):
        MuJoCoFactory(reel_kg=-1.0)


def test_a_place_whose_knuckle_takes_no_load_is_not_a_fall(monkeypatch):
    """Issue 27: a controller that does not converge leaves its bit 0; the robot still stands on
    the stance the place ran under (the rotate gait's greedy 'falls' were such places)."""
    import dexmo.plants.mujoco.plant as plant_module
    from dexmo.knuckle.actions import Action
    from dexmo.knuckle.tables import RAISE_LEFT, RIGHT_TRIPOD
    from dexmo.plants.mujoco.phase import Phase

    def never_lands(hold, side, config, target):
        return Phase(f"place {side} endpoint", False, 0.0, note="the knuckle does not take load")

    plant = MuJoCoFactory()(0)
    for ids in ((3,), (8,)):
        plant.execute(Action(ids))
    monkeypatch.setattr(plant_module, "place_endpoint", never_lands)
    state = plant.execute(Action((10,))).state  # no PlantFault
    assert state[PLACE_LEFT - 1] == 0 and state[RAISE_LEFT - 1] == 1  # still up, not placed
    assert state[RIGHT_TRIPOD - 1] == 1 and plant.stance == "right_tripod"


@pytest.mark.parametrize("room", [0.0, 0.005])
def test_a_converged_tripod_leaves_its_motion_room_to_move(room):
    """Seed 5's greedy rotate gait (issue 27): with the ZMP 4 cm inside the tripod and a 1.5 cm
    stabilizer tolerance, the left tripod converged 2.4 cm from its edge, inside the motions'
    2.5 cm stopping margin, and its second 6+9 turned nothing. ``stance_room`` stabilizes again
    until the COM is 5 mm beyond that margin."""
    from dexmo.knuckle.actions import Action
    from dexmo.plants.mujoco import MuJoCoConfig

    plant = MuJoCoFactory(config=MuJoCoConfig(stance_room=room))(5)
    plant.reset()
    labels = ["3", "4+8", "10", "5+6+9", "11", "2", "6+9", "11", "2", "6+9"]
    turns = []
    for label in labels:
        action = Action(tuple(int(c) for c in label.split("+")))
        result = plant.execute(action)
        turns.append(result.rotation_cw)
        if label == "2":
            margin = plant._edge_margin()
            if room:
                assert margin >= plant.config.minimum_margin + room - 1e-3
    assert turns[6] > 0.1  # the first 6+9 turns either way
    if room:
        assert turns[9] > 0.03  # 0.06 rad: it turns again
    else:
        assert abs(turns[9]) < 0.01  # the stall the setting removes
