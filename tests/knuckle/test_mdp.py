from dataclasses import replace

import pytest

from dexmo.knuckle.actions import Action, allowable_actions
from dexmo.knuckle.exceptions import InvalidActionError
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import (
    BASE_RELATIVE_RULES,
    DEFAULT_RULES,
    PAPER_COUNT_RULES,
    STABLE_QUADRUPED,
    TransitionRules,
    get_rules,
)
from dexmo.knuckle.validity import why_invalid


def test_exactly_25_allowable_actions_out_of_231():
    actions = allowable_actions()
    assert len(actions) == 25
    assert sum(1 for a in actions if len(a.controllers) == 3) == 4
    assert Action((4, 6, 9)) in actions
    assert Action((4, 5)) not in actions
    assert Action((9, 6, 4)).bits == (0, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0)  # the paper's example


def test_validity_from_table_three_and_the_reason():
    left_tripod = (0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0)  # the paper's example state
    assert why_invalid(left_tripod, Action((9,))) is None
    reason = why_invalid(left_tripod, Action((8,)))
    assert reason is not None and "C(2, 8) = F" in reason
    right_tripod = (0, 0, 1) + (0,) * 8
    assert "C(3, 9) = F" in why_invalid(right_tripod, Action((9,)))
    assert "no stability controller" in why_invalid((0,) * 11, Action((1,)))
    with pytest.raises(InvalidActionError, match="11 bits"):
        why_invalid((1, 0), Action((1,)))


def test_the_default_rules_give_the_papers_144_states_and_walk():
    mdp = KnuckleMDP()
    assert mdp.summary() == {"allowable_actions": 25, "reachable_states": 144, "transitions": 612}
    assert all(any(s[:3]) for s in mdp.states)  # a stability controller is always converged
    assert mdp.has_cycle_with(4) and mdp.has_cycle_with(6)


def test_the_four_action_gait_is_a_cycle_of_the_default_rules():
    rules = DEFAULT_RULES
    start = rules.next_state(STABLE_QUADRUPED, Action((3,)))
    state, seen = start, []
    for _ in range(3):
        for ids in ((4, 8), (10,), (4, 9), (11,)):
            assert why_invalid(state, Action(ids)) is None, (state, ids)
            state = rules.next_state(state, Action(ids))
            seen.append(state)
    seen = seen[4:]  # from the second step on both place bits are set
    assert seen[:4] == seen[4:]  # a fixed bit policy: the gait repeats state for state
    # placing forms its side's tripod and clears the motion bit (module docstring)
    assert seen[1] == (0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1)


def test_the_base_relative_rules_give_39_states():
    mdp = KnuckleMDP(rules=BASE_RELATIVE_RULES)
    assert mdp.summary() == {"allowable_actions": 25, "reachable_states": 39, "transitions": 193}
    # a place bit is set only by placing, after which no stabilizer has run
    assert all(s[0] == 0 for s in mdp.states if s[9] or s[10])


def test_without_the_place_rules_there_are_84_states():
    rules = replace(
        BASE_RELATIVE_RULES, base_motion_clears_placement=False, place_requires_raised=False
    )
    assert KnuckleMDP(rules=rules).summary()["reachable_states"] == 84


def test_the_paper_count_rules_give_the_papers_144_but_no_gait():
    mdp = KnuckleMDP(rules=PAPER_COUNT_RULES)
    assert mdp.summary()["reachable_states"] == 144
    assert mdp.summary()["transitions"] == 612
    assert not mdp.has_cycle_with(4)


def test_rule_sets_by_name():
    assert get_rules("stepping") is DEFAULT_RULES
    assert BASE_RELATIVE_RULES.name == "base-relative"
    assert TransitionRules(place_makes_stance=False).name == "custom"
    with pytest.raises(ValueError, match="unknown transition rules 'x'; choose one of stepping"):
        get_rules("x")


@pytest.mark.parametrize("concurrency", [True, False])
def test_walking_and_turning_cycles_are_reachable(concurrency):
    mdp = KnuckleMDP(concurrency=concurrency)
    assert mdp.has_cycle_with(4)
    assert mdp.has_cycle_with(6)


@pytest.mark.parametrize("concurrency", [True, False])
def test_base_relative_rules_also_walk(concurrency):
    mdp = KnuckleMDP(rules=BASE_RELATIVE_RULES, concurrency=concurrency)
    assert mdp.has_cycle_with(4)
    assert mdp.has_cycle_with(6)


def test_transition_model_examples():
    rules = DEFAULT_RULES
    s = rules.next_state(STABLE_QUADRUPED, Action((4,)))
    assert s == (1, 0, 0, 1) + (0,) * 7
    s = rules.next_state(s, Action((2,)))  # the stabilizer keeps the motion bit
    assert s == (0, 1, 0, 1) + (0,) * 7
    s = rules.next_state(s, Action((9,)))
    assert s == (0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0)
    s = rules.next_state(s, Action((11,)))  # the right tripod forms, the motion bit clears
    assert s == (0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1)
    assert rules.next_state(s, Action((6,)))[10] == 1  # a motion keeps the place bit
    old = BASE_RELATIVE_RULES
    s = old.next_state(STABLE_QUADRUPED, Action((2,)))
    s = old.next_state(s, Action((4, 9)))
    s = old.next_state(s, Action((11,)))
    assert s == (0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 1)
    # the right tripod stabilizer moves the base: the right endpoint is no longer where its
    # place controller put it, so bit 11 clears with the motion bit
    assert old.next_state(s, Action((3,))) == (0, 0, 1) + (0,) * 8


def test_placing_an_endpoint_that_is_down_changes_nothing():
    for rules in (DEFAULT_RULES, BASE_RELATIVE_RULES):
        assert rules.next_state(STABLE_QUADRUPED, Action((10,))) == STABLE_QUADRUPED
    reposition = TransitionRules(place_requires_raised=False)
    assert reposition.next_state(STABLE_QUADRUPED, Action((10,)))[9] == 1


def test_require_valid_agrees_with_why_invalid_on_every_state_and_action():
    # require_valid returns early through is_valid; whatever it refuses is named as before
    from dexmo.knuckle.tables import KnuckleTables
    from dexmo.knuckle.validity import require_valid

    tables = KnuckleTables.paper()
    mdp = KnuckleMDP()
    for state in mdp.states:
        for action in allowable_actions():
            reason = why_invalid(state, action, tables)
            if reason is None:
                require_valid(state, action, tables)
            else:
                with pytest.raises(InvalidActionError, match=r"invalid in state") as caught:
                    require_valid(state, action, tables)
                assert reason in str(caught.value)
    for malformed in ((1, 0), (2,) + (0,) * 10, (1,) * 12):
        with pytest.raises(InvalidActionError, match="11 bits"):
            require_valid(malformed, Action((1,)), tables)


def test_checked_action_is_require_valid():
    mdp = KnuckleMDP()
    for state in mdp.states[:40]:
        valid = set(mdp.valid_action_indices(state))
        for k, action in enumerate(mdp.actions):
            reason = why_invalid(state, action, mdp.tables)
            if reason is None:
                assert mdp.checked_action(state, k) is action
            else:
                assert k not in valid
                with pytest.raises(InvalidActionError, match="is invalid in state"):
                    mdp.checked_action(state, k)
