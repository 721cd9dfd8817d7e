"""A stance that goes light with the robot still standing is a StanceLost, not a fall (issue 27,
item 4): its controller did not converge; the robot did not lose its footing."""

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault, StanceLost
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import run_policy
from dexmo.plants.mujoco import MuJoCoFactory

# An episode of the paper's Q-learning, rotate, in physics on seed 1 (2026-12-22, with places
# that converge their carry): its 18th action raises the left knuckle (8) from the right
# tripod just after a forward motion (4); the robot then stands on both wheels and the right
# knuckle with no stability controller converged. (Seed 102's structured-learner
# gait did this before the places converged; it no longer does.)
SEED = 1
_GAIT_TEXT = "3 5+8 10 6+9 11 2 6 1 3 8 10 6 3 8 10 3 4 8"
GAIT = tuple(_GAIT_TEXT.split())


def _action(label: str) -> Action:
    return Action(tuple(int(c) for c in label.split("+")))


def test_a_stance_that_goes_light_under_a_standing_robot_is_a_stance_loss():
    plant = MuJoCoFactory()(SEED)
    plant.reset()
    for label in GAIT[:-1]:
        plant.execute(_action(label))
    try:
        plant.execute(_action(GAIT[-1]))
    except StanceLost as exc:
        assert "no stability controller converged" in str(exc)
        assert "still stands on left_wheel, right_wheel, right_knuckle" in str(exc)
    else:  # pragma: no cover - the assertion names what happened instead
        raise AssertionError("the last action of the gait should leave no stance converged")
    assert not plant.physics.body_on_floor()
    assert issubclass(StanceLost, PlantFault)  # an episode still ends there


def test_an_evaluation_counts_a_stance_loss_among_its_falls():
    mdp = KnuckleMDP()
    index = {a.label: k for k, a in enumerate(mdp.actions)}
    step = iter(GAIT)

    def replay(state, valid):
        return index[next(step)]

    trace = run_policy(MuJoCoFactory()(SEED), mdp, replay, len(GAIT))
    assert trace.falls == 1 and trace.stance_losses == 1
