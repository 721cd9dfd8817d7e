"""Falls while learning and in the greedy evaluation (dexmo.learn.experiment): penalized, the
episode ended, the plant reset, the falls counted."""

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.plant import FALLEN, StepResult
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import FALL_REWARD, PlantSession, learn, run_policy
from dexmo.plants.quasistatic import QuasiStaticPlant


class FallsOnRaise(QuasiStaticPlant):
    """The quasi-static plant, except that raising the right endpoint (controller 9) falls."""

    def __init__(self) -> None:
        super().__init__()
        self.resets = 0

    def reset(self):
        self.resets += 1
        return super().reset()

    def execute(self, action: Action) -> StepResult:
        if 9 in action.controllers:
            raise PlantFault("raise right endpoint: the robot fell (test)")
        return super().execute(action)


def test_a_fall_is_penalized_and_ends_the_episode():
    plant = FallsOnRaise()
    mdp = KnuckleMDP()
    session = PlantSession(plant, mdp, "forward")
    session.step(mdp.actions.index(Action((2,))))  # left tripod: right endpoint free
    reward, state, valid = session.step(mdp.actions.index(Action((9,))))
    assert (reward, state, valid) == (FALL_REWARD, FALLEN, ())
    assert session.falls == 1 and "fell (test)" in session.last_fault


def test_learning_resets_after_falls_and_counts_them():
    plant = FallsOnRaise()
    result = learn(plant, "forward", seed=0, steps=300)
    assert result.falls > 0
    assert plant.resets >= result.falls  # every fall was followed by a reset
    # where it fell, the greedy policy no longer raises the right endpoint
    mdp = KnuckleMDP()
    raise_right = mdp.actions.index(Action((9,)))
    left_tripod = (0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    assert left_tripod in result.policy and result.policy[left_tripod] != raise_right
    assert FALLEN not in result.policy  # a dead end has no greedy action


def test_the_greedy_evaluation_counts_falls_and_carries_on():
    plant = FallsOnRaise()
    mdp = KnuckleMDP()
    raise_right = mdp.actions.index(Action((9,)))
    tripod = mdp.actions.index(Action((2,)))

    def choose(state, valid):
        return raise_right if raise_right in valid else tripod

    trace = run_policy(plant, mdp, choose, 10)
    assert trace.falls == 5 and len(trace.actions) == 10
