"""The command line starts light: ``--version`` and ``states`` import no MuJoCo, and the names
it offers mirror the registries they stand for."""

import json
import subprocess
import sys

import pytest

from dexmo.cli import choices, demo_cmd

PROBE = """
import sys
from typer.testing import CliRunner
from dexmo.cli import app
result = CliRunner().invoke(app, {args!r})
assert result.exit_code == 0, result.output
heavy = [m for m in ("mujoco", "scipy", "matplotlib") if m in sys.modules]
print(",".join(heavy) or "none")
"""


@pytest.mark.parametrize("args", [["--version"], ["states", "--json"]])
def test_light_commands_import_no_mujoco(args):
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(args=args)], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip().splitlines()[-1] == "none"


def test_version_imports_not_even_numpy():
    code = "import sys, dexmo.cli; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_offered_names_mirror_the_registries():
    from dexmo.knuckle.transitions import RULE_SETS
    from dexmo.learn.experiment import EPISODE_LENGTH
    from dexmo.learn.learners import LEARNERS
    from dexmo.learn.tasks import TASKS
    from dexmo.posture.pushup import QUADRUPED_TILT

    assert set(choices.TASKS) == set(TASKS)
    assert tuple(LEARNERS) == choices.LEARNERS
    assert tuple(RULE_SETS) == choices.RULES
    assert choices.EPISODE_LENGTH == EPISODE_LENGTH
    assert demo_cmd.QUADRUPED_TILT == QUADRUPED_TILT


def test_the_console_script_answers_version_before_importing_typer():
    code = (
        "import sys; sys.argv = ['dexmo', '--version']; import dexmo.cli; dexmo.cli.main(); "
        "print(sorted(m for m in ('typer', 'rich', 'numpy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    version, imported = out.stdout.strip().splitlines()
    assert version.startswith("dexmo ") and version.split()[1][0].isdigit()
    assert imported == "[]"


def test_the_console_script_runs_the_app_for_everything_else():
    code = (
        "import sys; sys.argv = ['dexmo', 'states', '--json']; import dexmo.cli; dexmo.cli.main()"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["reachable_states"] == 144


def test_learning_on_the_quasi_static_plant_imports_no_physics_and_no_graphs():
    code = (
        "import sys; from dexmo.learn.runner import run_experiments; "
        "run_experiments('forward', 1, 0); "
        "print(sorted(m for m in ('mujoco', 'scipy', 'matplotlib', 'networkx') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
