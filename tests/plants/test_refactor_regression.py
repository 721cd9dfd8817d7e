"""The quasi-static MDP and what the paper's Q-learning learns on it are pinned: the reachable
states and, for seeds 0-9, the steps to a fixed policy and the greedy gaits' translation and
rotation equal those recorded at commit 6a54bec (``data/``; every refactor since must keep them).
Whether a gait *succeeds* is a criterion applied to these numbers (:mod:`dexmo.learn.success`,
tested with the learners), not part of what is pinned: it changed in issue 27."""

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
def test_seeds_0_to_9_learn_the_recorded_steps_and_gaits(task):
    summary = run_experiments(task, 10, seed=0).to_dict()
    recorded = RECORDED[task]
    for key in ("seeds", "convergence_steps"):
        assert summary[key] == recorded[key], key
    for key in ("greedy_translation_m", "greedy_rotation_rad"):
        assert summary[key] == pytest.approx(recorded[key], abs=1e-12), key
