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
