import numpy as np
import pytest

from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.validity import is_valid
from dexmo.learn.experiment import learn, learning_loop
from dexmo.learn.qlearning import QLearner
from dexmo.learn.runner import run_experiments
from dexmo.learn.tasks import get_task
from dexmo.plants.quasistatic import QuasiStaticPlant


def test_q_update_is_the_papers():
    q = QLearner(3, alpha=0.1, gamma=0.9, seed=0)
    s, t = (1,) + (0,) * 10, (0, 1) + (0,) * 9
    q.values(t)[:] = [1.0, 2.0, 5.0]
    q.update(s, 1, reward=0.5, next_state=t, next_valid=(0, 1))  # max over valid only: 2.0
    assert q.values(s)[1] == pytest.approx(0.1 * (0.5 + 0.9 * 2.0))


def test_same_seed_same_q_table():
    a = learn(QuasiStaticPlant(), "forward", seed=3)
    b = learn(QuasiStaticPlant(), "forward", seed=3)
    assert a.convergence_steps == b.convergence_steps
    assert a.q.keys() == b.q.keys()
    for s in a.q:
        np.testing.assert_array_equal(a.q[s], b.q[s])


def test_no_invalid_action_is_ever_executed():
    plant = QuasiStaticPlant()
    mdp = KnuckleMDP()
    executed = []
    original = plant.execute

    def spy(action):
        executed.append((plant.state, action))
        return original(action)

    plant.execute = spy
    learn(plant, "rotate", seed=1, mdp=mdp, max_steps=400)
    assert executed
    assert all(is_valid(s, a, mdp.tables) for s, a in executed)


def test_unknown_task():
    with pytest.raises(ValueError, match="unknown task 'fly'"):
        get_task("fly")


class CountingSession:
    """A two-state stand-in that records resets and steps."""

    def __init__(self):
        self.resets = 0
        self.steps = 0

    def reset(self):
        self.resets += 1
        return (1,) + (0,) * 10, (0, 1)

    def step(self, k):
        self.steps += 1
        return (1.0 if k == 1 else -1.0), (1,) + (0,) * 10, (0, 1)


def test_fixed_steps_and_episodes():
    session = CountingSession()
    converged, first = learning_loop(session, QLearner(2, seed=0), steps=120, episode_length=50)
    assert session.steps == 120
    assert session.resets == 1 + 2  # the start, then after steps 50 and 100
    assert converged and first < 120


def test_paper_protocol_stops_at_convergence():
    session = CountingSession()
    converged, first = learning_loop(session, QLearner(2, seed=0))
    assert converged and session.steps == first


def test_bad_episode_length():
    with pytest.raises(ValueError, match="episode_length"):
        learning_loop(CountingSession(), QLearner(2), episode_length=0)


@pytest.fixture(scope="module")
def shared_plant():
    return QuasiStaticPlant()


@pytest.mark.parametrize("seed", [0, 1])
def test_the_converged_forward_policy_walks(shared_plant, seed):
    # the reproduction's claim (Sec. IV-C, Fig. 6): the paper's stopping rule fixes a policy
    # that knuckle-walks from the stable quadruped
    result = learn(shared_plant, "forward", seed=seed)
    assert result.converged and result.succeeded
    assert result.greedy_translation_m > 0.4
    labels = result.greedy_trace.actions
    assert {"8", "9"} & {c for label in labels for c in label.split("+")}  # it steps


def test_the_converged_rotate_policy_turns_in_place(shared_plant):
    result = learn(shared_plant, "rotate", seed=0)
    assert result.converged and result.succeeded
    assert result.greedy_rotation_rad > 0.7
    assert result.greedy_trace.displacement < 0.05


def test_concurrent_actions_make_a_faster_gait(shared_plant):
    # Fig. 8a: the learned concurrent policy covers more ground in 50 actions than the learned
    # single-controller one; R-max explores every pair it can reach and finds the 4+8, 10,
    # 4+9, 11 gait (the paper's Q-learner settles on 4, 8, 10, ... under the default rewards)
    concurrent = learn(shared_plant, "forward", seed=0, learner="rmax")
    single = learn(shared_plant, "forward", seed=0, concurrency=False, learner="rmax")
    assert single.succeeded and concurrent.succeeded
    assert concurrent.greedy_translation_m > single.greedy_translation_m + 0.15


def test_one_continuing_episode_is_available():
    session = CountingSession()
    learning_loop(session, QLearner(2, seed=0), steps=120, episode_length=None)
    assert session.resets == 1


def test_each_run_says_why_its_policy_fails():
    # dyna's seed 7 fixes a gait with a forward + counter-clockwise + raise step (docs/learners.md)
    summary = run_experiments("forward", 2, seed=6, learner="dyna").to_dict()
    assert summary["succeeded"] == [True, False]
    assert summary["shortfall"][0] == ""
    assert summary["shortfall"][1].endswith("rad turned (> 0.3)")
    assert abs(summary["greedy_rotation_rad"][1]) > 0.3
