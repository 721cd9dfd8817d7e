import json

from typer.testing import CliRunner

from dexmo import __version__
from dexmo.cli import app

runner = CliRunner()


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert __version__ in result.stdout


def test_demo_pushup_json_descends_both_potentials():
    result = runner.invoke(app, ["demo", "pushup", "--json"])
    assert result.exit_code == 0, result.stdout
    data = json.loads(result.stdout)
    assert data["controller"] == "shoulder_elevation ◁ forelimb_attitude"
    first, last = data["samples"][0], data["samples"][-1]
    assert last["phi_shoulder"] < 1e-3 * first["phi_shoulder"]
    assert last["phi_forelimb"] < 1e-3 * first["phi_forelimb"]


def test_reproduce_refuses_an_unwritable_directory(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = runner.invoke(app, ["reproduce", "--out", str(blocker / "sub")])
    assert result.exit_code != 0
    assert "not writable" in result.output


def test_model_json_contract():
    result = runner.invoke(app, ["model", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["actuated_dof"] == 11
    assert data["total_mass_kg"] == 19.0
    assert 0.6 <= data["upright_height_m"] <= 0.75
    assert data["warnings"] == 0


def test_render_unknown_posture():
    result = runner.invoke(app, ["render", "--posture", "sitting"])
    assert result.exit_code == 2
    assert "unknown posture" in result.output
