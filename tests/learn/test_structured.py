"""The learner that knows the MDP's structure (dexmo.learn.structured): the paper's transition
model where it has not tried a pair, what it measured where it has, rewards predicted from the
action's controllers, and the best gait in fewer than half the paper's steps."""

import pytest

from dexmo.knuckle.actions import Action
from dexmo.knuckle.plant import FALLEN
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import STABLE_QUADRUPED
from dexmo.learn.experiment import learn
from dexmo.learn.learners import make_learner
from dexmo.learn.optimum import optimal_return
from dexmo.learn.runner import PAPER_CONVERGENCE_STEPS
from dexmo.learn.structured import StructuredLearner
from dexmo.plants.quasistatic import QuasiStaticPlant


@pytest.fixture(scope="module")
def mdp():
    return KnuckleMDP()


@pytest.mark.parametrize("task", ["forward", "rotate"])
def test_it_finds_the_best_gait_in_under_half_the_papers_steps(task, mdp):
    result = learn(QuasiStaticPlant(), task, seed=100, mdp=mdp, learner="structured")
    assert result.converged and result.succeeded
    assert result.convergence_steps <= 0.5 * PAPER_CONVERGENCE_STEPS[task]
    assert result.greedy_trace.total_reward >= 0.95 * optimal_return(task)


def test_a_tried_pair_plans_on_what_happened_not_on_the_rules(mdp):
    agent = make_learner("structured", len(mdp.actions), mdp=mdp)
    start = STABLE_QUADRUPED
    k = mdp.actions.index(Action((2,)))
    predicted = mdp.rules.next_state(start, mdp.actions[k])
    # the robot fell instead of reaching the rules' successor: a dead end, worth nothing
    agent.observe(start, mdp.valid_action_indices(start), k, 0.2, FALLEN, ())
    assert agent.values(start)[k] == pytest.approx(0.2, abs=1e-5)
    # where it has not tried, it plans on the rules: an untried pair into the rules' successor
    best_after = max(agent.values(predicted)[j] for j in mdp.valid_action_indices(predicted))
    assert best_after > 0.2  # the rules' successor has optimistic, untried actions


def test_an_untried_concurrent_action_is_predicted_from_its_controllers(mdp):
    agent = make_learner("structured", len(mdp.actions), mdp=mdp)
    assert isinstance(agent, StructuredLearner)
    index = {a.label: k for k, a in enumerate(mdp.actions)}
    assert agent.predicted_reward(index["4+8"]) == 0.0  # nothing measured: optimism at 0
    agent.action_best[index["4"]] = 0.25
    assert agent.predicted_reward(index["4+8"]) == 0.25  # 8 never tried alone: the best seen
    agent.action_best[index["8"]] = -0.05
    assert agent.predicted_reward(index["4+8"]) == 0.25  # the work of its best controller
    agent.action_best[index["4"]] = 0.1
    agent.action_best[index["4+8"]] = -0.3
    assert agent.predicted_reward(index["4+8"]) == -0.3  # measured: what it earned


def test_it_needs_the_mdp_it_acts_in(mdp):
    with pytest.raises(ValueError, match="give it the MDP"):
        make_learner("structured", len(mdp.actions))
    with pytest.raises(ValueError, match="3 actions, but the MDP has 25"):
        StructuredLearner(3, mdp=mdp)


def test_its_greedy_action_holds_while_within_the_tie_tolerance(mdp):
    """Two near-equal actions whose values straddle the tolerance do not swap at every step (a
    physics rotate run swapped 1,312 times in 6,000 steps and never fixed its policy)."""
    agent = make_learner("structured", len(mdp.actions), mdp=mdp)
    assert isinstance(agent, StructuredLearner)
    state = STABLE_QUADRUPED
    valid = mdp.valid_action_indices(state)
    low, high = valid[0], valid[1]
    row = agent.values(state)
    row[list(valid)] = -1.0
    row[high] = 1.0
    row[low] = 1.0 - 2 * agent.tie_tolerance
    agent.refresh({state})
    assert agent.greedy[state] == high  # the lower index is not within the tolerance
    row[low] = 1.0 - 0.5 * agent.tie_tolerance
    assert agent.best(state, valid) == high  # now it is, but the held action still is too
    row[high] = 1.0 - 2 * agent.tie_tolerance
    assert agent.best(state, valid) == low  # the held one fell out of the tolerance
    agent.greedy.pop(state)
    row[high] = 1.0
    assert agent.best(state, valid) == low  # with nothing held, the lowest index among equals
