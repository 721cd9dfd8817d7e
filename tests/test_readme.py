"""The README serves a newcomer: its code runs as written, its commands exist, its links resolve,
and it stays short, with a headline table of short cells (details live in docs/)."""

import math
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def python_blocks(path: Path = README) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


def test_control_basis_example_reaches_the_quadruped_tilt():
    namespace: dict = {}
    exec(python_blocks()[0], namespace)  # noqa: S102 - our own README
    arm = namespace["arm"]
    assert abs(arm.pose.theta1 - math.pi / 6) < 1e-3
    assert abs(arm.pose.theta4 - math.pi / 2) < 1e-3
    assert str(namespace["pushup"]) == "shoulder ◁ forelimb"


def test_gymnasium_examples_run():
    namespace: dict = {}
    exec(python_blocks()[1], namespace)  # noqa: S102
    assert namespace["info"]["action_mask"].sum() >= 1
    namespace = {}
    exec(python_blocks(ROOT / "docs" / "gymnasium.md")[0], namespace)  # noqa: S102
    assert namespace["frame"].shape == (400, 400, 3)
    assert namespace["rewards"].shape == (4,)


def test_the_readme_is_short_with_a_headline_table_of_short_cells():
    text = README.read_text()
    assert len(text.splitlines()) <= 150
    headline = text.split("## What it reproduces", 1)[1].split("\n\n", 2)[1]
    rows = [line for line in headline.splitlines() if line.startswith("|")]
    assert len(rows) >= 8
    for row in rows:
        for cell in row.strip("|").split("|"):
            assert len(cell.split()) <= 15, cell


def test_the_two_commands_are_the_ones_ci_runs():
    text = README.read_text()
    assert "python3 dev.py reproduce" in text and "python3 dev.py test" in text
    assert (ROOT / ".ci" / "run").read_text().strip().endswith("python3 dev.py test")


def test_every_link_resolves():
    for page in (README, *sorted((ROOT / "docs").glob("*.md"))):
        for target in re.findall(r"\]\(([^)#]+)\)", page.read_text()):
            if "://" not in target:
                assert (page.parent / target).exists(), f"{page.name}: {target}"


def test_every_command_the_readme_shows_exists():
    from dexmo.cli.root import app

    names = {info.name for info in app.registered_commands}
    names |= {group.name for group in app.registered_groups}
    shown = re.findall(r"^dexmo (\w+)", README.read_text(), flags=re.M)
    assert len(shown) >= 8
    assert set(shown) <= names, set(shown) - names
