import json

import pytest
from typer.testing import CliRunner

from dexmo.cli import app

runner = CliRunner()


def test_states_json_contract():
    result = runner.invoke(app, ["states", "--json"])
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["allowable_actions"] == 25
    assert data["reachable_states"] == 144
    assert data["valid_pairs"] == 612
    assert data["forward_cycle"] and data["clockwise_cycle"]
    assert data["paper_count_rules"]["reachable_states"] == 144
    assert not data["paper_count_rules"]["forward_cycle"]
    old = json.loads(runner.invoke(app, ["states", "--json", "--rules", "base-relative"]).stdout)
    assert (old["reachable_states"], old["valid_pairs"]) == (39, 193)


def test_states_unknown_rules_fail_clearly():
    result = runner.invoke(app, ["states", "--rules", "nope"])
    assert result.exit_code == 2
    assert "unknown transition rules 'nope'" in result.output


@pytest.mark.parametrize("learner", ["dyna", "prioritized", "rmax"])
def test_learn_with_a_model_based_learner(learner):
    result = runner.invoke(
        app, ["learn", "--learner", learner, "--runs", "1", "--seed", "300", "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["learner"] == learner
    assert data["converged"] == [True] and data["succeeded"] == [True]


def test_learn_unknown_learner_fails_clearly():
    result = runner.invoke(app, ["learn", "--learner", "sarsa"])
    assert result.exit_code == 2
    assert "unknown learner 'sarsa'" in result.output


def test_learn_json_contract():
    result = runner.invoke(
        app, ["learn", "--task", "forward", "--runs", "2", "--seed", "5", "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert len(data["convergence_steps"]) == 2
    assert len(data["greedy_translation_m"]) == 2 and len(data["greedy_rotation_rad"]) == 2
    assert data["mean"] == sum(data["convergence_steps"]) / 2


def test_learn_unknown_task_fails_clearly():
    result = runner.invoke(app, ["learn", "--task", "fly"])
    assert result.exit_code == 2
    assert "unknown task 'fly'" in result.output


def test_learn_under_the_earlier_rules():
    result = runner.invoke(
        app, ["learn", "--rules", "base-relative", "--runs", "1", "--seed", "1", "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["rules"] == "base-relative" and data["succeeded"] == [True]
    bad = runner.invoke(app, ["learn", "--rules", "nope"])
    assert bad.exit_code == 2 and "unknown transition rules 'nope'" in bad.output
