import json

from typer.testing import CliRunner

from dexmo.cli import app

runner = CliRunner()


def test_states_json_contract():
    result = runner.invoke(app, ["states", "--json"])
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["allowable_actions"] == 25
    assert data["reachable_states"] == 39
    assert data["transitions"] == 193
    assert data["paper_count_rules"]["reachable_states"] == 144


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
