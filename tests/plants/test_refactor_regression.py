"""The quasi-static MDP and what the paper's Q-learning learns on it are pinned: the reachable
states and, for seeds 0-9, the steps to a fixed policy and the greedy gaits' translation and
rotation equal those recorded at commit 6a54bec (``data/``; every refactor since must keep them),
under the rewards of that commit: the walking tasks' turn charge (issue 27) is a change of task,
not of plant or learner, so it is switched off here and its effect tested on its own.
Whether a gait *succeeds* is a criterion applied to these numbers (:mod:`dexmo.learn.success`,
tested with the learners), not part of what is pinned: it changed in issue 27."""

import json
from pathlib import Path

import pytest

from dexmo.knuckle import KnuckleMDP
from dexmo.learn.runner import run_experiments
from dexmo.learn.tasks import TASKS, Task

RECORDED = json.loads((Path(__file__).parent / "data" / "learned_before_refactor.json").read_text())


def test_reachable_states_and_pairs_are_unchanged():
    mdp = KnuckleMDP()
    assert len(mdp.states) == RECORDED["reachable_states"]
    assert sum(len(mdp.valid_action_indices(s)) for s in mdp.states) == RECORDED["valid_pairs"]


@pytest.mark.parametrize("task", ["forward", "rotate"])
def test_seeds_0_to_9_learn_the_recorded_steps_and_gaits(task, monkeypatch):
    monkeypatch.setitem(TASKS, "forward", Task("forward", translation_sign=1.0))
    summary = run_experiments(task, 10, seed=0).to_dict()
    recorded = RECORDED[task]
    for key in ("seeds", "convergence_steps"):
        assert summary[key] == recorded[key], key
    for key in ("greedy_translation_m", "greedy_rotation_rad"):
        assert summary[key] == pytest.approx(recorded[key], abs=1e-12), key


def test_the_turn_charge_changes_only_the_forward_runs_that_turned():
    """With the turn charge, seed 6's forward gait (0.58 rad over 0.41 m under the old reward)
    becomes a straight one; the seeds whose learning never turned learn as recorded."""
    summary = run_experiments("forward", 10, seed=0).to_dict()
    recorded = RECORDED["forward"]
    assert abs(recorded["greedy_rotation_rad"][6]) > 0.5
    assert max(abs(r) for r in summary["greedy_rotation_rad"]) < 0.05
    steps = zip(summary["convergence_steps"], recorded["convergence_steps"], strict=True)
    same = [a == b for a, b in steps]
    assert not same[6]
    assert sum(same) >= 7  # measured: 7 of 10 learn step for step as recorded
