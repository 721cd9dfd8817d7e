import numpy as np
import pytest

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import (
    BASE_RELATIVE_RULES,
    RULE_SETS,
    STABLE_QUADRUPED,
    TransitionRules,
)
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
from dexmo.plants.quasistatic.geometry import stability_margin


@pytest.fixture(scope="module")
def plant():
    return QuasiStaticPlant()


def test_reset_is_the_stable_quadruped(plant):
    assert plant.reset() == STABLE_QUADRUPED


@pytest.mark.parametrize("rules", sorted(RULE_SETS))
@pytest.mark.parametrize("seed", range(4))
def test_plant_predicates_agree_with_the_transition_model(seed, rules):
    # 4 x 250 = 1000 random valid actions per rule set
    plant = QuasiStaticPlant(config=QuasiStaticConfig(rules=RULE_SETS[rules]))
    mdp = KnuckleMDP(rules=RULE_SETS[rules])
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


def walk_fixed_bit_policy(plant, prefix, gait, cycles):
    """Run ``prefix`` then ``gait`` ``cycles`` times, checking that the gait is a fixed policy
    over the bits (the same state always gets the same action); return progress per cycle."""
    state = plant.reset()
    for ids in prefix:
        state = plant.execute(Action(ids)).state
    policy, progress = {}, []
    for _ in range(cycles):
        total = 0.0
        for ids in gait:
            assert policy.setdefault(state, ids) == ids
            result = plant.execute(Action(ids))
            total += result.forward
            state = result.state
        progress.append(total)
    return progress


def test_the_four_action_gait_walks_forward_as_a_fixed_bit_policy(plant):
    progress = walk_fixed_bit_policy(plant, ((3,),), ((4, 8), (10,), (4, 9), (11,)), 6)
    # each step gains a full 3 cm motion: a place forms a new stance where the knuckle stands
    assert min(progress) == pytest.approx(0.06, abs=1e-3)


def test_the_base_relative_rules_need_a_six_action_gait():
    plant = QuasiStaticPlant(config=QuasiStaticConfig(rules=BASE_RELATIVE_RULES))
    gait = ((2,), (4, 9), (11,), (3,), (4, 8), (10,))
    progress = walk_fixed_bit_policy(plant, (), gait, 4)
    # two full 3 cm motions per 6-action cycle: the stepping keeps both arms in reach
    assert min(progress) == pytest.approx(0.06, abs=1e-3)


def test_placing_forms_the_tripod_at_the_com(plant):
    plant.reset()
    for ids in ((3,), (4, 8)):
        plant.execute(Action(ids))
    before = plant.pose
    result = plant.execute(Action((10,)))
    assert result.state == (0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0)  # left tripod, motion bit cleared
    assert plant.pose == before  # placing does not move the base
    config = plant.configuration
    assert config.stance == 2
    (stance, zmp), *_ = config.zmps
    com = plant.geometry.com
    assert stance == 2 and np.hypot(zmp[0] - com[0], zmp[1] - com[1]) < 1e-3  # COM = ZMP
    # ... so the next motion has its whole 3 cm allowance again
    assert plant.execute(Action((4, 9))).forward == pytest.approx(0.03, abs=2e-3)


def run(plant, labels, repeats):
    """Net forward translation and clockwise rotation of ``labels`` repeated from the reset."""
    plant.reset()
    forward = rotation = 0.0
    for _ in range(repeats):
        for ids in labels:
            result = plant.execute(Action(ids))
            forward += result.forward
            rotation += result.rotation_cw
    return forward, rotation


def test_rerunning_a_converged_stabilizer_does_nothing(plant):
    plant.reset()
    before = plant.configuration
    result = plant.execute(Action((1,)))
    assert (result.forward, result.rotation_cw) == (0.0, 0.0)
    assert plant.configuration == before


@pytest.mark.parametrize("cycle", [((4,), (1,)), ((2,), (1,)), ((3,), (1,)), ((2,), (3,))])
def test_without_stepping_the_robot_cannot_creep(plant, cycle):
    # the stance ZMP stays world-fixed while the contacts do: rolling and re-stabilizing, or
    # switching stances, always comes back (registering it afresh each time ratcheted the base
    # 0.4 m and 5.6 rad in 50 actions)
    forward, rotation = run(plant, cycle, 10)
    assert abs(forward) < 2e-3
    assert abs(rotation) < 1e-3


def test_roll_then_restabilize_returns_to_the_start(plant):
    plant.reset()
    out = plant.execute(Action((4,)))
    back = plant.execute(Action((1,)))
    assert out.forward == pytest.approx(0.03, abs=2e-3)  # the 3 cm limit
    assert back.forward == pytest.approx(-out.forward, abs=1e-3)


def test_a_loaded_endpoint_cannot_be_placed(plant):
    plant.reset()
    before = plant.configuration
    result = plant.execute(Action((10,)))  # the left knuckle is down and carries load
    assert result.state == STABLE_QUADRUPED
    assert plant.configuration == before


def test_repositioning_variant_moves_a_loaded_endpoint():
    rules = TransitionRules(place_requires_raised=False)
    plant = QuasiStaticPlant(config=QuasiStaticConfig(rules=rules))
    plant.reset()
    before = plant.configuration.left
    result = plant.execute(Action((10,)))
    assert result.state[9] == 1
    assert plant.configuration.left != before


def test_a_base_motion_clears_the_place_bits_only_under_base_relative_rules(plant):
    old = QuasiStaticPlant(config=QuasiStaticConfig(rules=BASE_RELATIVE_RULES))
    for p, kept in ((old, 0), (plant, 1)):
        p.reset()
        p.execute(Action((2,)))
        p.execute(Action((9,)))
        assert p.execute(Action((11,))).state[10] == 1
        assert p.execute(Action((2,))).state[10] == kept


def test_stabilized_stances_leave_the_com_safely_inside(plant):
    cfg = plant.config
    for stance in (2, 3):
        plant.reset()
        plant.execute(Action((stance,)))
        margin = stability_margin(plant.geometry.com, support_polygon(plant, stance))
        assert margin >= cfg.minimum_margin - cfg.stabilizer_tolerance


def support_polygon(plant, stance):
    config = plant.configuration
    points = [plant.geometry.wheel(-1), plant.geometry.wheel(+1)]
    sides = {1: ("left", "right"), 2: ("left",), 3: ("right",)}[stance]
    points += [np.array(getattr(config, side)) for side in sides]
    return points


def test_the_centroid_zmp_variant_needs_a_rotation_to_stabilize_a_tripod():
    # equal load shares put the tripod ZMP 6 cm to the side: the base must turn about 0.46 rad
    plant = QuasiStaticPlant(config=QuasiStaticConfig(zmp_margin=None))
    plant.reset()
    assert abs(plant.execute(Action((2,))).rotation_cw) > 0.3
    assert abs(QuasiStaticPlant().execute(Action((2,))).rotation_cw) < 1e-9


def test_zmp_margin_below_the_motion_margin_is_refused():
    with pytest.raises(ValueError, match="zmp_margin .* minimum_margin"):
        QuasiStaticConfig(zmp_margin=0.005)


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


def test_placing_an_endpoint_makes_its_tripod_satisfy_com_equals_zmp(plant):
    # Sec. IV-B: "place left endpoint repositions the left endpoint on the ground plane so that
    # the resulting left tripod satisfies COM = ZMP"
    for stance, raise_, place, side in ((2, 9, 11, "right"), (3, 8, 10, "left")):
        plant.reset()
        for ids in ((stance,), (raise_,), (place,)):
            plant.execute(Action(ids))
        tripod = {"right": 3, "left": 2}[side]
        margin = stability_margin(plant.geometry.com, support_polygon(plant, tripod))
        assert margin >= plant.config.zmp_margin  # the tripod's ZMP is the COM itself


def test_the_memoised_stability_margin_is_the_margin_and_stays_bounded():
    import numpy as np

    from dexmo.plants.quasistatic import geometry
    from dexmo.ubot import support

    geometry._margin.cache_clear()
    rng = np.random.default_rng(5)
    for _ in range(40):
        polygon = [rng.normal(size=2) for _ in range(int(rng.integers(2, 6)))]
        point = rng.normal(size=2) * 0.3
        want = support.stability_margin(point, polygon)
        assert geometry.stability_margin(point, polygon) == want
        assert geometry.stability_margin(point.copy(), [p.copy() for p in polygon]) == want
    info = geometry._margin.cache_info()
    assert info.maxsize == geometry.MARGIN_MEMO_SIZE  # bounded: least recently used goes first
    assert info.currsize <= info.maxsize
    assert info.hits >= 40  # the copies were answered from the memo
    # a polygon with one more vertex is another key, even if its coordinates begin alike
    square = [np.array(p, dtype=float) for p in ((0, 0), (1, 0), (1, 1), (0, 1))]
    centre = np.array([0.5, 0.5])
    assert geometry.stability_margin(centre, square) == 0.5
    assert geometry.stability_margin(centre, square[:3]) == support.stability_margin(
        centre, square[:3]
    )
