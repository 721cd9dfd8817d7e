"""``dexmo demo brace``: the braced tripod from the command line, its figure and its errors."""

import json

import pytest
from typer.testing import CliRunner

from dexmo.cli import app
from dexmo.controllers.brace_endpoint import BRACE_LOAD, LOAD_TOLERANCE

runner = CliRunner()


def test_demo_brace_holds_and_reports_the_brace(tmp_path):
    figure = tmp_path / "brace.png"
    result = runner.invoke(
        app, ["demo", "brace", "--seed", "4", "--randomize", "1", "--json", "--figure", str(figure)]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["held"] is True and data["terrain"] == "wall:0.35"
    low, high = data["brace_force_n"]
    assert low > BRACE_LOAD / 2 and high < BRACE_LOAD + 3 * LOAD_TOLERANCE
    assert 0.0 < data["brace_slide_m"] < 0.02
    assert figure.read_bytes()[:4] == b"\x89PNG"


def test_a_wall_out_of_reach_is_a_failed_brace_not_a_hold():
    result = runner.invoke(app, ["demo", "brace", "--wall", "0.7"])
    assert result.exit_code == 1
    assert "pressed 0 N of 30 N" in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--wall", "0.1"], "--wall 0.1: terrain wall:0.1: the value must lie in [0.2, 1.5] m"),
        (["--figure", "brace.jpg"], "--figure brace.jpg: the file name must end in .png"),
        (["--stabilizer", "lqr"], "--stabilizer 'lqr'"),
        (["--randomize", "9"], "--randomize"),
    ],
)
def test_bad_options_are_named_before_any_physics(args, message):
    result = runner.invoke(app, ["demo", "brace", *args])
    assert result.exit_code == 2
    assert message in result.output
