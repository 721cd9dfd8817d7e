"""Every reproduction of the paper that dexmo has, gathered into one results dictionary."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from dexmo.posture.pushup import QUADRUPED_TILT, run_kinematic_pushup
from dexmo.ubot.sagittal import arm_angles_for


def kinematic_pushup() -> dict[str, Any]:
    """Sec. III-A on the closed chain alone: both priority orders from the same start."""
    t2, t3 = arm_angles_for(1.40, 2.0)
    result: dict[str, Any] = {}
    for label, reverse in (("forelimb_superior", False), ("shoulder_superior", True)):
        samples = run_kinematic_pushup(
            t2, t3, QUADRUPED_TILT, iterations=200, reversed_priority=reverse
        )
        result[label] = {
            "iterations": len(samples),
            "final_theta1_error_rad": abs(samples[-1].theta1 - QUADRUPED_TILT),
            "final_forelimb_error_rad": abs(samples[-1].theta4 - math.pi / 2),
            "mean_forelimb_error_rad": sum(abs(s.theta4 - math.pi / 2) for s in samples)
            / len(samples),
        }
    return result


def run_reproduction(out: Path, *, quick: bool = False, seed: int = 0) -> dict[str, Any]:
    """Run every section; ``out`` receives figures and other artefacts."""
    return {"seed": seed, "quick": quick, "pushup_kinematic": kinematic_pushup()}
