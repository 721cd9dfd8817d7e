"""One loop runs every stage (dexmo.controllers.execution), and both plants use it."""

import importlib

import pytest

from dexmo.controllers import execution
from dexmo.controllers.execution import StageEnd, converged, run_stage, stopped
from dexmo.knuckle.actions import Action
from dexmo.knuckle.tables import FORWARD, LEFT_TRIPOD, PLACE_RIGHT, RAISE_RIGHT


class _Countdown:
    """Converges (or stops, or faults) after ``n`` applied periods."""

    def __init__(self, n, end="converged"):
        self.n, self.end, self.applied, self.updates = n, end, 0, 0

    def update(self):
        self.updates += 1
        if self.applied < self.n:
            return None
        if self.end == "fault":
            return None
        return converged("done") if self.end == "converged" else stopped("edge")

    def apply(self):
        self.applied += 1
        if self.end == "fault" and self.applied == self.n:
            return "near-fall"
        return None


def test_a_stage_runs_until_its_predicate_converges():
    loop = _Countdown(3)
    end = run_stage(loop, 10)
    assert end == StageEnd("converged", "done", 3)
    assert (loop.updates, loop.applied) == (4, 3)  # read after the last period, not applied


def test_a_stopping_condition_and_a_fault_end_it():
    assert run_stage(_Countdown(2, "stopped"), 10) == StageEnd("stopped", "edge", 2)
    loop = _Countdown(2, "fault")
    assert run_stage(loop, 10) == StageEnd("fault", "near-fall", 2)
    assert loop.applied == 2  # nothing runs after the fault


def test_it_times_out_after_max_periods():
    loop = _Countdown(100)
    end = run_stage(loop, 5)
    assert end.kind == "timed_out" and end.periods == 5 and not end.converged
    assert loop.applied == 5
    with pytest.raises(ValueError, match="max_periods"):
        run_stage(loop, -1)


STAGE_MODULES = {
    "mujoco": [
        "dexmo.plants.mujoco.stance",
        "dexmo.plants.mujoco.motion",
        "dexmo.plants.mujoco.endpoints",
    ],
    "quasistatic": ["dexmo.plants.quasistatic.episode"],
}


@pytest.mark.parametrize("plant_name", ["quasistatic", "mujoco"])
def test_every_stage_of_an_action_runs_through_the_one_loop(plant_name, monkeypatch):
    loops = []

    def spy(loop, max_periods):
        loops.append(type(loop).__name__)
        return execution.run_stage(loop, max_periods)

    for name in STAGE_MODULES[plant_name]:
        monkeypatch.setattr(importlib.import_module(name), "run_stage", spy)
    if plant_name == "mujoco":
        from dexmo.plants.mujoco.plant import MuJoCoPlant

        plant = MuJoCoPlant(0)
        plant.reset()
        run = plant.execute
    else:
        from dexmo.plants.quasistatic import episode
        from dexmo.plants.quasistatic.plant import QuasiStaticPlant

        episode._converged_coordinate.cache_clear()  # a place remembered elsewhere runs none
        plant = QuasiStaticPlant()
        plant.reset()
        run = plant.execute
    # a stabilizer, a raise with a motion, a place: every kind of stage
    for ids in [(LEFT_TRIPOD,), (FORWARD, RAISE_RIGHT), (PLACE_RIGHT,)]:
        before = len(loops)
        run(Action(ids))
        assert len(loops) > before, f"action {ids} ran no stage through run_stage"
    assert {"_StabilizerLoop", "_MotionLoop"} <= set(loops)
    assert {"_CarryLoop"} <= set(loops) if plant_name == "mujoco" else "_CoordinateLoop" in loops
