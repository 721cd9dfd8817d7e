"""Moving the controllers into :mod:`dexmo.controllers` and the plant into
:mod:`dexmo.plants.quasistatic` (issue 11) changed no transition: the reachable states and the
learned numbers for seeds 0-9 equal those recorded before the move (``data/``)."""

import json
from pathlib import Path

import pytest

from dexmo.knuckle import KnuckleMDP
from dexmo.learn.runner import run_experiments

RECORDED = json.loads((Path(__file__).parent / "data" / "learned_before_refactor.json").read_text())


def test_reachable_states_and_pairs_are_unchanged():
    mdp = KnuckleMDP()
    assert len(mdp.states) == RECORDED["reachable_states"]
    assert sum(len(mdp.valid_action_indices(s)) for s in mdp.states) == RECORDED["valid_pairs"]


@pytest.mark.parametrize("task", ["forward", "rotate"])
def test_learned_numbers_for_seeds_0_to_9_are_unchanged(task):
    summary = run_experiments(task, 10, seed=0).to_dict()
    recorded = RECORDED[task]
    for key in ("seeds", "convergence_steps", "succeeded"):
        assert summary[key] == recorded[key], key
    for key in ("greedy_translation_m", "greedy_rotation_rad"):
        assert summary[key] == pytest.approx(recorded[key], abs=1e-12), key
