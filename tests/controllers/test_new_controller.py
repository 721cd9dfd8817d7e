"""A controller beyond Table I is one file plus one table row, and runs on both plants."""

import pytest

from dexmo.controllers.actions import action_plan
from dexmo.knuckle.actions import Action, allowable_actions
from dexmo.knuckle.exceptions import UnknownControllerError
from dexmo.knuckle.tables import N_CONTROLLERS, KnuckleTables, TableRow
from dexmo.knuckle.validity import is_valid, why_invalid
from tests.controllers.veer_left import ROW, VEER_LEFT

TABLES = KnuckleTables.paper().extended(ROW)
VEER = N_CONTROLLERS + 1
FORWARD_CCW = Action((4, 7))


def test_the_row_extends_the_tables_as_written():
    assert len(TABLES) == 12 and TABLES.names[-1] == "veer_left" and TABLES.kinds[-1] == "move"
    paper = KnuckleTables.paper()
    for other in paper.names:  # it behaves as forward does, both ways
        assert TABLES.A("veer_left", other) == paper.A("forward", other)
        assert TABLES.C(other, "veer_left") == paper.C(other, "forward")
    assert (TABLES.concurrency[:11, :11] == paper.concurrency).all()
    # the new actions: veer alone and with what forward runs with
    new = [a for a in allowable_actions(TABLES) if VEER in a]
    assert Action((VEER,)) in new and Action((VEER, 8)) in new
    assert len(allowable_actions(TABLES)) == len(allowable_actions()) + len(new)
    assert str(action_plan(Action((VEER, 9)), TABLES)) == "raise_right ◁ stance; veer_left ◁ stance"
    assert action_plan(Action((2, VEER)), TABLES).composition("quadruped") == (
        "veer_left ◁ stabilize_left_tripod"
    )


def test_a_bad_row_or_id_is_named():
    with pytest.raises(Exception, match="'hop'.*runs_when names 'fly'"):
        KnuckleTables.paper().extended(TableRow("hop", "Hop", "move", runs_when=("fly",)))
    with pytest.raises(UnknownControllerError, match="12"):
        action_plan(Action((VEER,)))  # Table I alone has no controller 12
    state = (1,) + (0,) * 11
    assert is_valid(state, Action((VEER,)), TABLES)
    assert "C(1, 12)" not in (why_invalid(state, Action((VEER,)), TABLES) or "")


@pytest.mark.parametrize("plant_name", ["quasistatic", "mujoco"])
def test_it_runs_on_both_plants_as_forward_and_ccw_together(plant_name):
    if plant_name == "mujoco":
        from dexmo.plants.mujoco.plant import MuJoCoPlant

        veer = MuJoCoPlant(0, tables=TABLES, definitions=(VEER_LEFT,))
        paper = MuJoCoPlant(0)
    else:
        from dexmo.plants.quasistatic.plant import QuasiStaticPlant

        veer = QuasiStaticPlant(tables=TABLES, definitions=(VEER_LEFT,))
        paper = QuasiStaticPlant()
    start = veer.reset()
    assert len(start) == 12 and start[:11] == paper.reset()
    result = veer.execute(Action((VEER,)))
    assert result.state[VEER - 1] == 1  # its predicate converged: its bit
    assert result.state[3] == 0 and result.state[6] == 0  # not forward's, not ccw's
    both = paper.execute(FORWARD_CCW)
    assert result.forward > 0.005 and result.rotation_cw < -0.01  # forward, turning ccw
    if plant_name == "quasistatic":  # exact: the same references give the same motion
        assert (result.forward, result.rotation_cw) == (both.forward, both.rotation_cw)
    else:  # the same servo references from the same state: the same physics
        assert result.forward == pytest.approx(both.forward, abs=1e-9)
        assert result.rotation_cw == pytest.approx(both.rotation_cw, abs=1e-9)
    assert result.state[:3] == both.state[:3]


def test_a_plant_refuses_tables_it_cannot_run():
    from dexmo.plants.quasistatic.plant import QuasiStaticPlant

    with pytest.raises(ValueError, match="'veer_left'.*no BaseMotion"):
        QuasiStaticPlant(tables=TABLES)
    lean = KnuckleTables.paper().extended(TableRow("lean_left", "Lean left", "stabilize"))
    with pytest.raises(ValueError, match="'lean_left' of kind 'stabilize'"):
        QuasiStaticPlant(tables=lean)
