"""A stance that goes light with the robot still standing is a StanceLost, not a fall (issue 27,
item 4): its controller did not converge; the robot did not lose its footing."""

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault, StanceLost
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import run_policy
from dexmo.plants.mujoco import MuJoCoFactory

# Seed 102's greedy rotate gait of the structured learner in physics (2026-12-22). Its 33rd
# action places the left knuckle with about 12 N on it; the 34th, a clockwise rotation subject
# to the left tripod, unloads that knuckle at once, and the robot stands on both wheels and the
# right knuckle, with no stability controller converged.
_GAIT_TEXT = "3 8 10 6+9 11 2 6 3 8 10 6 3 8 10 6 3 8 10 3 8 10 6+9 11 8 10 6 3 8 10 6 3 8 10 6"
GAIT = tuple(_GAIT_TEXT.split())


def _action(label: str) -> Action:
    return Action(tuple(int(c) for c in label.split("+")))


def test_a_stance_that_goes_light_under_a_standing_robot_is_a_stance_loss():
    plant = MuJoCoFactory()(102)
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

    trace = run_policy(MuJoCoFactory()(102), mdp, replay, len(GAIT))
    assert trace.falls == 1 and trace.stance_losses == 1
