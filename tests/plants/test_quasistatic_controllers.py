"""Each Table I controller on its own in the quasi-static plant, from 10 randomized starts (a
random walk of valid actions from the stable quadruped), checked against its own definition
(:mod:`dexmo.controllers`), not against the transition rules."""

import numpy as np
import pytest

from dexmo.controllers import DEFAULT_CONTROL
from dexmo.knuckle import KnuckleMDP
from dexmo.knuckle.tables import MOTION, PLACE_LEFT, PLACE_RIGHT, RAISE_LEFT, RAISE_RIGHT
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
from dexmo.plants.quasistatic.config import SNAP
from dexmo.plants.quasistatic.episode import Episode as _Episode

SEEDS = range(10)
SIDE = {RAISE_LEFT: "left", RAISE_RIGHT: "right", PLACE_LEFT: "left", PLACE_RIGHT: "right"}


@pytest.fixture(scope="module")
def plant():
    return QuasiStaticPlant()


@pytest.fixture(scope="module")
def mdp():
    return KnuckleMDP()


def random_start(plant, mdp, seed):
    """The configuration after 3-12 random valid actions from the stable quadruped."""
    rng = np.random.default_rng(seed)
    state = plant.reset()
    for _ in range(int(rng.integers(3, 13))):
        valid = mdp.valid_action_indices(state)
        state = plant.execute(mdp.actions[int(rng.choice(valid))]).state
    return plant.configuration, state


def single_actions(mdp, state, kinds):
    return [
        a
        for k, a in enumerate(mdp.actions)
        if k in mdp.valid_action_indices(state)
        and len(a.controllers) == 1
        and a.controllers[0] in kinds
    ]


@pytest.mark.parametrize("seed", SEEDS)
def test_stabilizers_put_the_com_on_the_stance_zmp(plant, mdp, seed):
    config, state = random_start(plant, mdp, seed)
    for action in single_actions(mdp, state, (1, 2, 3)):
        after, _ = plant.transition(config, action)
        ep = _Episode(plant, after)
        assert after.stance == action.controllers[0]
        assert ep.com_error() <= QuasiStaticConfig().stabilizer_tolerance + 2 * SNAP
        assert plant.bits(after)[action.controllers[0] - 1] == 1


@pytest.mark.parametrize("seed", SEEDS)
def test_motions_stop_at_their_stopping_condition(plant, mdp, seed):
    config, state = random_start(plant, mdp, seed)
    tested = 0
    for action in single_actions(mdp, state, MOTION):
        after, delta = plant.transition(config, action)
        error = _Episode(plant, after).com_error()
        assert error <= DEFAULT_CONTROL.allowable_distance + 2 * SNAP
        assert plant.bits(after)[action.controllers[0] - 1] == 1
        # one more control step would overrun the 3 cm, or a workspace or margin limit stopped
        # it; either way the base moved, in the motion's direction
        m = action.controllers[0]
        if m in (4, 5):
            assert (1 if m == 4 else -1) * delta[1] >= 0.0
        else:
            assert (1 if m == 7 else -1) * delta[2] >= 0.0
        tested += 1
    assert tested or not single_actions(mdp, state, MOTION)


@pytest.mark.parametrize("seed", SEEDS)
def test_raise_and_place_do_what_they_are_defined_to(plant, mdp, seed):
    config, state = random_start(plant, mdp, seed)
    for action in single_actions(mdp, state, (RAISE_LEFT, RAISE_RIGHT, PLACE_LEFT, PLACE_RIGHT)):
        c = action.controllers[0]
        side = SIDE[c]
        after, _ = plant.transition(config, action)
        endpoint = after.left if side == "left" else after.right
        if c in (RAISE_LEFT, RAISE_RIGHT):
            assert endpoint is None
            assert plant.bits(after)[c - 1] == 1
        elif (config.left if side == "left" else config.right) is None:
            # a raised endpoint is set down where its tripod's centroid has the COM's forward
            # coordinate (COM = ZMP), unless the arm's workspace clamps it
            assert endpoint is not None
            wheels_forward = 0.0
            centroid_forward = (2 * wheels_forward + endpoint[1]) / 3
            geo = plant.geometry
            sign = -1 if side == "left" else 1
            target = np.array([sign * geo.shoulder_offset, 3 * geo.com_forward])
            clamped = not geo.in_workspace(sign, target)
            if not clamped:
                assert centroid_forward == pytest.approx(geo.com_forward, abs=2 * SNAP)
            assert plant.bits(after)[c - 1] == 1


def test_random_starts_cover_every_controller(plant, mdp):
    seen = set()
    for seed in SEEDS:
        _, state = random_start(plant, mdp, seed)
        for action in single_actions(mdp, state, range(1, 12)):
            seen.add(action.controllers[0])
    assert seen == set(range(1, 12))
