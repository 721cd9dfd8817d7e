"""The architecture's one-way dependencies, checked on the source, directly and transitively
(brief: basis imports nothing from the others; controllers, knuckle and learn never import
MuJoCo; lower layers never import higher ones)."""

import ast
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "dexmo"
ORDER = (
    "basis",
    "ubot",
    "knuckle",
    "controllers",
    "plants",
    "posture",
    "learn",
    "analysis",
    "report",
    "envs",
    "cli",
)
"""Layers from the bottom: a layer may import only the layers before it (report, envs and cli
may use everything below them)."""
ALLOWED_UP: dict[str, set[str]] = {}
NO_MUJOCO = {"basis", "controllers", "knuckle", "learn"}
TOP_LEVEL = {"atomic", "reproduce", "__init__"}
"""Modules at the package root: ``atomic`` is a leaf utility; ``reproduce`` sits with cli."""


def layer_of(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "dexmo" or len(parts) < 2:
        return None
    return parts[1]


def source_of(module: str) -> Path | None:
    rel = Path(*module.split(".")[1:])
    for candidate in (SRC / rel.with_suffix(".py"), SRC / rel / "__init__.py"):
        if candidate.exists():
            return candidate
    return None


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = ["dexmo", *rel.parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def direct_imports(module: str) -> frozenset[str]:
    """Every module a module's source imports, at module level or inside functions."""
    path = source_of(module)
    if path is None:
        return frozenset()
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    # importing a.b.c runs a/__init__ and a/b/__init__ too
    closure = set()
    for name in names:
        parts = name.split(".")
        closure.update(".".join(parts[:i]) for i in range(1, len(parts) + 1))
    return frozenset(n for n in closure if n.startswith("dexmo.") or n == "mujoco")


@cache
def transitive_imports(module: str) -> frozenset[str]:
    seen: set[str] = set()
    stack = [module]
    while stack:
        for dep in direct_imports(stack.pop()):
            if dep not in seen:
                seen.add(dep)
                if dep.startswith("dexmo."):
                    stack.append(dep)
    return frozenset(seen)


def modules_of(layer: str) -> list[str]:
    return sorted(module_name(p) for p in (SRC / layer).rglob("*.py"))


@pytest.mark.parametrize("layer", ORDER)
def test_no_layer_imports_a_higher_one_even_transitively(layer):
    higher = set(ORDER[ORDER.index(layer) + 1 :])
    for module in modules_of(layer):
        for dep in transitive_imports(module):
            other = layer_of(dep)
            assert other not in higher, f"{module} imports {dep} (layer {other} is above {layer})"


@pytest.mark.parametrize("layer", sorted(NO_MUJOCO))
def test_mujoco_free_layers_never_reach_mujoco(layer):
    for module in modules_of(layer):
        assert "mujoco" not in transitive_imports(module), f"{module} reaches mujoco"
        assert not any(
            dep.startswith("dexmo.plants.mujoco") for dep in transitive_imports(module)
        ), f"{module} reaches the MuJoCo plant"


def test_the_layer_list_names_every_package():
    packages = {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in SRC.glob("*.py")}
    assert packages <= set(ORDER) | {"ubot"}, packages - set(ORDER)
    assert modules <= TOP_LEVEL, modules - TOP_LEVEL


@pytest.mark.parametrize(
    "module",
    [
        "dexmo.basis",
        "dexmo.controllers",
        "dexmo.knuckle",
        "dexmo.plants",
        "dexmo.plants.quasistatic",
        "dexmo.learn",
        "dexmo.posture.graph",
        "dexmo.posture.pushup",
        "dexmo.envs",
    ],
)
def test_no_mujoco_at_run_time_either(module):
    code = f"import sys, {module}; print('mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", f"importing {module} imports mujoco"
