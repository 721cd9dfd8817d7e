import numpy as np
import pytest

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.geometry import stability_margin
from dexmo.knuckle.quasistatic import QuasiStaticPlant
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import STABLE_QUADRUPED


@pytest.fixture(scope="module")
def plant():
    return QuasiStaticPlant()


def test_reset_is_the_stable_quadruped(plant):
    assert plant.reset() == STABLE_QUADRUPED


@pytest.mark.parametrize("seed", range(4))
def test_plant_predicates_agree_with_the_transition_model(plant, seed):
    mdp = KnuckleMDP()
    rng = np.random.default_rng(seed)
    state = plant.reset()
    for _ in range(250):
        actions = mdp.valid_actions(state)
        action = actions[int(rng.integers(len(actions)))]
        result = plant.execute(action)
        assert result.state == mdp.rules.next_state(state, action), (state, action.label)
        state = result.state


def test_forward_stops_at_the_three_centimetre_limit(plant):
    plant.reset()
    result = plant.execute(Action((4,)))
    assert result.forward > 0.02
    assert result.state[3] == 1 and result.state[0] == 1
    assert result.rotation_cw == pytest.approx(0.0, abs=1e-9)


def test_clockwise_turns_clockwise(plant):
    plant.reset()
    plant.execute(Action((2,)))
    result = plant.execute(Action((6,)))
    assert result.rotation_cw > 0.05


GAIT = ((2,), (4, 9), (11,), (3,), (4, 8), (10,), (1,))


def test_a_hand_written_gait_walks_forward_as_a_fixed_bit_policy(plant):
    state = plant.reset()
    policy, progress = {}, []
    for _ in range(4):
        total = 0.0
        for ids in GAIT:
            assert policy.setdefault(state, ids) == ids or state == STABLE_QUADRUPED
            result = plant.execute(Action(ids))
            total += result.forward
            state = result.state
        progress.append(total)
    assert min(progress[1:]) > 0.10  # metres per 7-action cycle once in the gait


def test_raising_the_supporting_endpoint_is_a_reported_fall(plant):
    plant.reset()
    plant.execute(Action((2,)))
    plant.execute(Action((9,)))  # left tripod with the right endpoint raised
    # Table III forbids raising the left endpoint now; the plant itself must still catch it
    with pytest.raises(PlantFault, match="raise_left.*fall"):
        plant.transition(plant.configuration, Action((8,)))


def test_stability_margin_sign():
    square = [np.array(p) for p in ((0, 0), (1, 0), (1, 1), (0, 1))]
    assert stability_margin(np.array([0.5, 0.5]), square) == pytest.approx(0.5)
    assert stability_margin(np.array([1.5, 0.5]), square) == pytest.approx(-0.5)
