import numpy as np
import pytest

from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import PlantSession, learn, learning_loop
from dexmo.learn.learners import LEARNERS, make_learner
from dexmo.learn.model_based import ModelBasedLearner, RMaxLearner
from dexmo.plants.quasistatic import QuasiStaticPlant


@pytest.fixture(scope="module")
def plant():
    return QuasiStaticPlant()


def test_planning_leaves_q_consistent_with_the_learned_model(plant):
    mdp = KnuckleMDP()
    learner = ModelBasedLearner(len(mdp.actions), seed=0)
    learning_loop(PlantSession(plant, mdp, "forward"), learner, steps=120)
    assert len(learner.model) > 20
    for (state, action), pair in learner.model.items():
        assert sum(pair.next_counts.values()) == pair.visits
        assert learner.q[state][action] == pytest.approx(learner.backup(state, action), abs=1e-5)
    # an untried valid pair keeps the initial value
    untried = [
        (s, k)
        for s, valid in learner.valid_of.items()
        for k in valid
        if (s, k) not in learner.model
    ]
    assert untried and all(learner.q[s][k] == 0.0 for s, k in untried)


def test_rmax_values_untried_pairs_at_the_best_reward_forever(plant):
    mdp = KnuckleMDP()
    learner = RMaxLearner(len(mdp.actions), seed=0)
    learning_loop(PlantSession(plant, mdp, "forward"), learner, steps=60)
    assert learner.r_max > 0.0
    s, k = next(
        (s, k) for s, v in learner.valid_of.items() for k in v if (s, k) not in learner.model
    )
    assert learner.q[s][k] == pytest.approx(learner.r_max / (1 - learner.gamma))


@pytest.mark.parametrize("name", ["dyna", "prioritized"])
def test_a_model_based_learner_fixes_a_walking_policy_in_far_fewer_steps(plant, name):
    paper = learn(plant, "forward", seed=1)
    fast = learn(plant, "forward", seed=1, learner=name)
    assert fast.converged and fast.succeeded and fast.learner == name
    assert fast.convergence_steps < paper.convergence_steps / 2


@pytest.mark.parametrize("name", sorted(LEARNERS))
def test_same_seed_same_learning(plant, name):
    a = learn(plant, "rotate", seed=4, learner=name, max_steps=300)
    b = learn(plant, "rotate", seed=4, learner=name, max_steps=300)
    assert a.convergence_steps == b.convergence_steps and a.policy == b.policy
    for s in a.q:
        np.testing.assert_array_equal(a.q[s], b.q[s])


def test_unknown_learner_is_named():
    with pytest.raises(ValueError, match="unknown learner 'sarsa'; choose one of q, dyna"):
        make_learner("sarsa", 25)


def test_a_state_without_valid_actions_is_worth_nothing():
    learner = ModelBasedLearner(2, seed=0)
    s, end = (1,) + (0,) * 10, (0,) * 11
    learner.observe(s, (0, 1), 0, 1.0, end, ())
    assert learner.q[s][0] == pytest.approx(1.0)  # r + gamma * 0, no -inf or NaN
    assert learner.state_value(end) == 0.0
