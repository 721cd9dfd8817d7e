"""The MuJoCo plant as a learning plant (issue 12): its measured bits against the transition
model, a learned gait walking in physics, and the plant factory."""

import numpy as np
import pytest

from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import DEFAULT_RULES
from dexmo.learn.experiment import learn
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.walk import walk
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.plants.quasistatic import QuasiStaticPlant

EPISODE = 25


def random_walk(seed: int, n: int):
    """``n`` random valid actions in episodes of 25 from the stable quadruped; every measured
    next state beside the transition model's prediction, and the falls."""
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
            measured = plant.execute(action).state
        except PlantFault as exc:
            falls.append(str(exc))
            state = plant.reset()
            continue
        pairs.append((state, action.label, measured, predicted))
        state = measured
    return pairs, falls


@pytest.mark.parametrize("seed", [0, 1])
def test_measured_bits_equal_the_transition_models_over_150_random_actions(seed):
    """2 x 150 = 300 random valid actions: every next state read from the controllers'
    predicates in physics is the one the transition rules predict (measured: 300 of 300)."""
    pairs, falls = random_walk(seed, 150)
    wrong = [(s, a, m, p) for s, a, m, p in pairs if m != p]
    assert not falls, falls
    assert len(pairs) == 150
    assert not wrong, f"{len(wrong)} of {len(pairs)} disagree, e.g. {wrong[:3]}"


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
