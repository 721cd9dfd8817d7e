"""The README's code examples run as written."""

import math
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_control_basis_example_reaches_the_quadruped_tilt():
    namespace: dict = {}
    exec(python_blocks()[0], namespace)  # noqa: S102 - our own README
    arm = namespace["arm"]
    assert abs(arm.pose.theta1 - math.pi / 6) < 1e-3
    assert abs(arm.pose.theta4 - math.pi / 2) < 1e-3
    assert str(namespace["pushup"]) == "shoulder ◁ forelimb"


def test_gymnasium_example_runs():
    namespace: dict = {}
    exec(python_blocks()[1], namespace)  # noqa: S102
    assert namespace["info"]["action_mask"].sum() >= 1
    assert namespace["frame"].shape == (400, 400, 3)
    assert namespace["rewards"].shape == (4,)
