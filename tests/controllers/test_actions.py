"""An action's order, written once (dexmo.controllers.actions), and both plants follow it."""

import pytest

from dexmo.controllers.actions import STAGE_ORDER, action_plan
from dexmo.knuckle import KnuckleMDP
from dexmo.knuckle.actions import Action

KINDS = [kind for kind, _ in STAGE_ORDER]


@pytest.mark.parametrize("action", KnuckleMDP().actions, ids=lambda a: a.label)
def test_every_allowable_action_runs_each_of_its_controllers_once_in_stage_order(action):
    plan = action_plan(action)
    ran = [c for stage in plan.stages for c in stage.controllers]
    assert sorted(ran) == list(action.controllers)
    kinds = [stage.kind for stage in plan.stages]
    assert kinds == sorted(kinds, key=KINDS.index)  # stabilize, raise, move, place
    assert kinds.count("move") <= 1  # the motions of an action run together
    assert all(len(s.controllers) == 1 for s in plan.stages if s.kind != "move")


@pytest.mark.parametrize(
    ("ids", "printed"),
    [
        ((2,), "stabilize_left_tripod"),
        ((4, 9), "raise_right ◁ stance; forward ◁ stance"),
        ((4, 6, 9), "raise_right ◁ stance; (forward, rotate_clockwise) ◁ stance"),
        ((11,), "place_right ◁ stance"),
    ],
)
def test_a_plan_prints_as_the_paper_writes_composition(ids, printed):
    assert str(action_plan(Action(ids))) == printed


def test_a_plan_is_built_once_per_action():
    assert action_plan(Action((4, 9))) is action_plan(Action((9, 4)))


@pytest.mark.parametrize("plant_module", ["quasistatic.plant", "mujoco.plant"])
def test_both_plants_run_an_action_by_its_plan(plant_module, monkeypatch):
    import importlib

    module = importlib.import_module(f"dexmo.plants.{plant_module}")
    asked = []

    def spy(action, tables=None):
        asked.append(action)
        return action_plan(action, tables)

    monkeypatch.setattr(module, "action_plan", spy)
    if plant_module == "quasistatic.plant":
        plant = module.QuasiStaticPlant()
    else:
        plant = module.MuJoCoPlant(0)
    plant.execute(Action((3,)))
    assert asked == [Action((3,))]


def test_the_stage_order_is_the_tables_kind_order():
    from dexmo.knuckle.tables import CONTROLLER_KINDS, KINDS, KnuckleTables

    assert tuple(KINDS) == tuple(kind for kind, _ in STAGE_ORDER)
    for kind, ids in STAGE_ORDER:
        assert KnuckleTables.paper().ids_of(kind) == ids
        assert all(CONTROLLER_KINDS[i - 1] == kind for i in ids)


def test_tables_are_values_a_cache_can_key_on():
    import numpy as np

    from dexmo.knuckle.tables import KnuckleTables

    paper = KnuckleTables.paper()
    again = KnuckleTables.from_matrices(paper.concurrency.copy(), paper.executability.copy())
    assert again == paper and hash(again) == hash(paper)
    with pytest.raises(ValueError, match="read-only"):
        paper.concurrency[0, 0] = True
    changed = paper.executability.copy()
    changed[0, 0] = not changed[0, 0]
    assert KnuckleTables.from_matrices(paper.concurrency, changed) != paper
    assert isinstance(paper.key, tuple) and np.shape(paper.concurrency) == (11, 11)


def test_the_composition_predicate_fails_only_where_a_controller_cannot_converge():
    """On the transition model, every valid action converges (all its controllers' bits are 1
    after it) except a place of a knuckle that is on the floor already, unplaced: a loaded
    knuckle is held by friction, so that place cannot move it and its bit stays 0."""
    from dexmo.knuckle.tables import PLACE_LEFT, PLACE_RIGHT, RAISE_LEFT, RAISE_RIGHT
    from dexmo.knuckle.transitions import DEFAULT_RULES

    mdp = KnuckleMDP()
    failed = []
    for state in mdp.states:
        for i in mdp.valid_action_indices(state):
            action = mdp.actions[i]
            if not action_plan(action).converged(DEFAULT_RULES.next_state(state, action)):
                failed.append((state, action))
    assert failed  # some do not
    for state, action in failed:
        (place,) = action.controllers
        raised = {PLACE_LEFT: RAISE_LEFT, PLACE_RIGHT: RAISE_RIGHT}[place]
        assert state[raised - 1] == 0 and state[place - 1] == 0  # down, and not placed
