"""Bad input gets a clear message and exit 2 before any work starts, with no traceback."""

import pytest
from typer.testing import CliRunner

from dexmo.cli import app

runner = CliRunner()


def flat(output: str) -> str:
    """The output with rich's box drawing and line wrapping removed."""
    return " ".join(output.replace("│", " ").replace("╭", " ").replace("╰", " ").split())


@pytest.mark.parametrize(
    "command",
    [
        ["learn"],
        ["tour"],
        ["model"],
        ["figures"],
        ["reproduce"],
        ["sweep"],
    ],
)
def test_a_negative_seed_is_refused_before_any_work(command, tmp_path):
    out = tmp_path / "rows.csv"
    extra = ["--out", str(out)] if command == ["sweep"] else []
    result = runner.invoke(app, [*command, "--seed", "-1", *extra])
    assert result.exit_code == 2, result.output
    text = flat(result.output)
    assert "Invalid value for '--seed'" in text and "greater than or equal to 0" in text
    assert "Traceback" not in result.output
    assert not out.exists()  # sweep wrote no header-only CSV


@pytest.mark.parametrize("command", [["learn"], ["sweep"]])
@pytest.mark.parametrize("runs", ["-3", "0", str(10**23)])
def test_run_counts_out_of_range_are_refused(command, runs):
    result = runner.invoke(app, [*command, "--runs", runs])
    assert result.exit_code == 2, result.output
    text = flat(result.output)
    assert "Invalid value for '--runs'" in text
    assert "0/-3" not in text and "Traceback" not in result.output
