#!/usr/bin/env python3
"""The project's two entry points, runnable on a machine that holds only Python >= 3.11 and pip.

    python3 dev.py reproduce [ARGS...]   set up .venv if needed, then run `dexmo reproduce ARGS`
    python3 dev.py test      [ARGS...]   set up .venv if needed, then ruff, mypy and pytest ARGS

The virtual environment lives in `.venv/` and is rebuilt when `pyproject.toml` changes.
Any other first word is passed to the `dexmo` command inside the environment.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
STAMP = VENV / ".dexmo-installed"
EXTRAS = "dev,gym"


def _run(cmd: list[str], **kwargs: object) -> int:
    print("+", " ".join(cmd), flush=True)
    return subprocess.call(cmd, cwd=ROOT, **kwargs)  # type: ignore[arg-type]


def ensure_environment() -> None:
    """Create `.venv` and install dexmo with its test extras, once per pyproject.toml version."""
    digest = hashlib.sha256((ROOT / "pyproject.toml").read_bytes() + EXTRAS.encode()).hexdigest()
    if STAMP.exists() and STAMP.read_text() == digest:
        return
    if not (BIN / "python").exists():
        print(f"creating virtual environment in {VENV}", flush=True)
        venv.create(VENV, with_pip=True)
    py = str(BIN / "python")
    steps = [
        [py, "-m", "pip", "install", "--quiet", "--upgrade", "pip"],
        [py, "-m", "pip", "install", "--quiet", "-e", f".[{EXTRAS}]"],
    ]
    for step in steps:
        if _run(step) != 0:
            sys.exit(f"dev.py: set-up step failed: {' '.join(step)}")
    STAMP.write_text(digest)


def main(argv: list[str]) -> int:
    if not argv or argv[0] in {"-h", "--help"}:
        print(__doc__)
        return 0
    ensure_environment()
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    command, rest = argv[0], argv[1:]
    if command == "test":
        checks = [
            [str(BIN / "ruff"), "check", "src", "tests", "benchmarks", "examples", "dev.py"],
            [str(BIN / "mypy")],
            [
                str(BIN / "python"),
                "-m",
                "pytest",
                "-n",
                "auto",
                "--dist",
                "loadgroup",
                "-q",
                "--durations=20",
                *rest,
            ],
        ]
        for check in checks:
            code = _run(check, env=env)
            if code != 0:
                return code
        return 0
    return _run([str(BIN / "dexmo"), command, *rest], env=env)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
