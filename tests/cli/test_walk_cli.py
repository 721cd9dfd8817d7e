"""``dexmo walk``, ``dexmo learn --plant mujoco --save-policy`` and ``dexmo sweep --plant``."""

import json

import pytest
from typer.testing import CliRunner

from dexmo.cli import app
from dexmo.learn.sweep import read_rows, sweep
from dexmo.plants.mujoco import MuJoCoFactory

runner = CliRunner()

WALK_KEYS = {"translation_m", "rotation_rad", "axle_displacement_m", "falls", "actions"}


def test_learn_in_physics_saves_a_policy_that_walk_runs(tmp_path):
    policy = tmp_path / "policy.json"
    learned = runner.invoke(
        app,
        ["learn", "--plant", "mujoco", "--runs", "1", "--steps", "30", "--json"]
        + ["--save-policy", str(policy)],
    )
    assert learned.exit_code == 0, learned.output
    data = json.loads(learned.stdout)
    assert data["plant"] == "mujoco" and len(data["falls"]) == 1
    saved = json.loads(policy.read_text())
    assert saved["plant"] == "mujoco" and saved["task"] == "forward" and saved["policy"]
    walked = runner.invoke(
        app, ["walk", "--plant", "quasistatic", "--policy", str(policy), "--actions", "8", "--json"]
    )
    assert walked.exit_code in (0, 1), walked.output  # 1: it fell (a 30-step policy may)
    out = json.loads(walked.stdout)
    assert set(out) >= WALK_KEYS and len(out["actions"]) == 8
    assert out["policy"]["learned_on"] == "mujoco"


def test_walk_learns_a_policy_when_given_none_and_reports_every_action():
    result = runner.invoke(app, ["walk", "--plant", "quasistatic", "--actions", "12", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) >= WALK_KEYS and data["falls"] == 0
    assert data["policy"]["learner"] == "structured"  # the best learner by default
    # its optimal gait: six 3 cm forward motions, each with a place, in the first 12 actions
    assert data["translation_m"] > 0.17
    assert [a["action"] for a in data["actions"]][:4] == ["2", "4+9", "11", "4+8"]
    # the learned gait's compositions converge: each action's controllers' bits end 1
    assert all(a["converged"] for a in data["actions"])


def test_walk_learns_the_papers_q_learning_policy_on_request():
    args = ["walk", "--plant", "quasistatic", "--actions", "12", "--learner", "q", "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["policy"]["learner"] == "q"
    assert [a["action"] for a in data["actions"]][:4] == ["4", "2", "9", "11"]
    assert 0.08 < data["translation_m"] < 0.17  # four forward motions: less than the best's six


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--task", "sideways"], "--task 'sideways'"),
        (["--plant", "moon"], "--plant 'moon'"),
        (["--plant", "quasistatic", "--reel-kg", "5"], "needs --plant mujoco"),
        (["--plant", "quasistatic", "--video", "w.mp4"], "--video needs --plant mujoco"),
        (["--video", "walk.gif"], "must end in .mp4"),
        (["--learner", "sarsa"], "--learner 'sarsa': choose one of"),
        (["--learner", "q", "--policy", "p.json"], "give one or the other"),
    ],
)
def test_walk_bad_input_fails_before_any_work(args, message):
    result = runner.invoke(app, ["walk", *args])
    assert result.exit_code == 2
    assert message in result.output


def test_walk_names_a_bad_policy_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(
        json.dumps(
            {
                "format": "dexmo-policy/1",
                "task": "forward",
                "plant": "x",
                "concurrency": True,
                "rules": "stepping",
                "seed": 0,
                "policy": {"10000000000": "4+5"},
            }
        )
    )
    result = runner.invoke(app, ["walk", "--policy", str(bad)])
    assert result.exit_code == 2
    assert str(bad) in result.output and "'4+5'" in result.output
    result = runner.invoke(app, ["walk", "--policy", str(tmp_path / "missing.json")])
    assert result.exit_code == 2 and "missing.json" in result.output


def test_a_physics_sweep_gives_the_same_rows_on_both_backends(tmp_path):
    pytest.importorskip("ray")
    kwargs = {"plant": MuJoCoFactory(), "steps": 12, "workers": 2}
    sweep("forward", 1, 5, tmp_path / "local.csv", **kwargs)
    sweep("forward", 1, 5, tmp_path / "ray.csv", backend="ray", **kwargs)
    local, ray = read_rows(tmp_path / "local.csv"), read_rows(tmp_path / "ray.csv")
    assert local == ray
    assert [r["plant"] for r in local] == ["mujoco"]


def test_walk_reports_each_actions_slip_and_time_at_force_limits():
    result = runner.invoke(app, ["walk", "--task", "rotate", "--actions", "12", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    slips = [a["slip_m"] for a in data["actions"]]
    assert all(isinstance(s, float) and 0.0 <= s < 0.02 for s in slips), slips
    assert data["worst_slip_m"] == max(slips)
    totals: dict[str, float] = {}
    for a in data["actions"]:
        assert all(0.0 < s <= a["duration_s"] for s in a["saturated_s"].values())
        for name, s in a["saturated_s"].items():
            totals[name] = totals.get(name, 0.0) + s
    assert data["saturated_s"] == pytest.approx(totals, abs=1e-3)
    # the rotate gait as walked holds a shoulder at its 16 N m limit (issue 31)
    assert data["saturated_s"].get("left_shoulder_pitch", 0.0) > 0.0
