"""Places that end off their target are counted while learning and reported per action by a
walk (issue 27's measurement; dexmo.knuckle.plant.PLACE_MISS_KEY), and every placed knuckle's
offset from its target is read after every action (PLACE_OFFSET_KEY)."""

from dataclasses import replace

import pytest

from dexmo.controllers import DEFAULT_CONTROL
from dexmo.knuckle.actions import Action
from dexmo.knuckle.plant import PLACE_MISS_KEY, PLACE_OFFSET_KEY, StepResult
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import PlantSession
from dexmo.plants.quasistatic import QuasiStaticPlant

TOLERANCE = DEFAULT_CONTROL.place_tolerance


class ReportsMisses(QuasiStaticPlant):
    """The quasi-static plant, reporting a chosen miss for every place it runs."""

    def __init__(self, misses: list[float]) -> None:
        super().__init__()
        self.misses = list(misses)

    def execute(self, action: Action) -> StepResult:
        result = super().execute(action)
        sides = {10: "left", 11: "right"}
        info = {
            PLACE_MISS_KEY + sides[c]: self.misses.pop(0) for c in action.controllers if c in sides
        }
        return replace(result, info={**result.info, **info})


def test_a_session_counts_the_places_beyond_the_tolerance_and_keeps_the_worst():
    plant = ReportsMisses([TOLERANCE / 2, TOLERANCE * 3, TOLERANCE * 1.01])
    mdp = KnuckleMDP()
    session = PlantSession(plant, mdp, "forward")
    for ids in ((2,), (9,), (11,), (3,), (8,), (10,), (2,), (9,), (11,)):
        session.step(mdp.actions.index(Action(ids)))
    assert session.place_misses == 2
    assert session.worst_place_miss_m == pytest.approx(TOLERANCE * 3)


def test_the_physics_plant_reports_each_places_miss():
    from dexmo.plants.mujoco import MuJoCoFactory

    plant = MuJoCoFactory()(0)
    mdp = KnuckleMDP()
    for ids in ((3,), (8,)):
        plant.execute(mdp.actions[mdp.actions.index(Action(ids))])
    result = plant.execute(Action((10,)))
    miss = result.info[PLACE_MISS_KEY + "left"]
    assert plant.phases[-1].miss_m == miss
    assert 0.0 <= miss < TOLERANCE  # a nominal place lands within the tolerance
    assert result.info[PLACE_OFFSET_KEY + "left"] == pytest.approx(miss, abs=1e-12)
    later = plant.execute(Action((1,))).info
    assert not any(k.startswith(PLACE_MISS_KEY) for k in later)  # no place ran
    assert PLACE_OFFSET_KEY + "left" in later  # but the placed knuckle's offset is read again
