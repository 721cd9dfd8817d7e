"""The architecture's one-way dependencies, checked on the source (brief: basis imports nothing
from the others; knuckle and learn never import MuJoCo; lower layers never import higher ones)."""

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "dexmo"
# A layer may import the layers listed before it; knuckle also uses ubot (one parameter set) and
# report/cli may use everything.
FORBIDDEN = {
    "basis": {"ubot", "posture", "knuckle", "learn", "report", "envs", "cli"},
    "ubot": {"posture", "knuckle", "learn", "report", "envs", "cli"},
    "posture": {"knuckle", "learn", "report", "envs", "cli"},
    "knuckle": {"posture", "learn", "report", "envs", "cli"},
    "learn": {"posture", "report", "envs", "cli"},
}
NO_MUJOCO = {"basis", "knuckle", "learn"}


def imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_layer_does_not_import_higher_layers(layer):
    for path in (SRC / layer).glob("*.py"):
        for name in imports(path):
            parts = name.split(".")
            if parts[0] == "dexmo" and len(parts) > 1:
                assert parts[1] not in FORBIDDEN[layer], f"{path.name} imports {name}"
            if layer in NO_MUJOCO:
                assert parts[0] != "mujoco", f"{path.name} imports mujoco"


@pytest.mark.parametrize(
    "module",
    [
        "dexmo.basis",
        "dexmo.knuckle",
        "dexmo.learn",
        "dexmo.posture.graph",
        "dexmo.posture.pushup",
        "dexmo.envs",
    ],
)
def test_no_mujoco_even_transitively(module):
    import subprocess
    import sys

    code = f"import sys, {module}; print('mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", f"importing {module} imports mujoco"
