"""Joint torques of the gait as the simulated robot walks it (issue 31; Sec. IV, Fig. 9).

:mod:`dexmo.analysis.gait` rates the drives from the *static* torques that hold each converged
configuration of a learned gait, plus probe sequences for the dynamic peaks. This module takes
the torques the drives actually produce while the MuJoCo plant walks the gait: the paper's
Q-learning fixes a policy on the quasi-static plant (seed ``seed``), the simulated uBot-5 runs
it greedily for ``actions`` actions from its stable quadruped, and every physics step's actuator
force is recorded. Per arm drive it reports

* the RMS over the walk against the drive's continuous rating (the thermal fraction) and the
  winding temperature after the walk is repeated ``repeats`` times from ambient
  (:func:`dexmo.analysis.thermal.simulate_cycles`, on the torque history averaged in quadrature
  over each control period, which keeps its RMS exactly);
* the peak |torque|, and the simulated time at the drive's force limit (saturation: where the
  servo asks for more than the drive gives, so the motion it commands is not what happens).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from dexmo.analysis.gait import ARM_DRIVES
from dexmo.analysis.thermal import simulate_cycles
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import learn
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.walk import walk
from dexmo.plants.mujoco import MuJoCoFactory
from dexmo.plants.mujoco.phase import PhaseMonitor
from dexmo.plants.quasistatic import QuasiStaticPlant
from dexmo.ubot.params import DEFAULT_PARAMETERS
from dexmo.ubot.physics import UBotPhysics

PERIOD_STEPS = 10
"""Physics steps averaged (in quadrature) into one entry of the thermal model's history."""


@dataclass(frozen=True)
class WalkedDrive:
    """One arm drive over the walked gait."""

    name: str
    rms_nm: float
    peak_nm: float
    continuous_rating_nm: float
    peak_rating_nm: float
    thermal_fraction: float
    """RMS over the continuous rating: 1 puts the winding at its limit in steady state."""
    final_winding_c: float
    """After the walk repeated ``repeats`` times from ambient."""
    saturated_s: float
    """Simulated time at the drive's force limit."""
    saturated_fraction: float
    """... as a fraction of the walk's simulated time."""
    near_limit: bool


@dataclass(frozen=True)
class WalkedTorques:
    task: str
    seed: int
    reel_kg: float
    actions: list[str]
    simulated_s: float
    falls: int
    repeats: int
    drives: list[WalkedDrive]

    def to_dict(self) -> dict[str, Any]:
        return {
            "task": self.task,
            "plant": "mujoco",
            "seed": self.seed,
            "reel_kg": self.reel_kg,
            "actions": self.actions,
            "simulated_s": self.simulated_s,
            "falls": self.falls,
            "repeats": self.repeats,
            "drives": [asdict(d) for d in self.drives],
            "saturated": [d.name for d in self.drives if d.saturated_s > 0.0],
            "near_thermal_limit": [d.name for d in self.drives if d.near_limit],
        }


class _ForceLog:
    """Every physics step's actuator forces (an :attr:`UBotPhysics.on_step` hook)."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.rows: list[np.ndarray] = []
        self.force = physics.data.actuator_force

    def __call__(self, _physics: UBotPhysics) -> None:
        self.rows.append(self.force.copy())


def walked_torques(
    task: str = "forward",
    *,
    seed: int = 0,
    reel_kg: float = 0.0,
    actions: int = 50,
    repeats: int = 100,
) -> WalkedTorques:
    """The analysis of the module docstring."""
    if actions < 1 or repeats < 1:
        raise ValueError(
            f"walked_torques: actions and repeats must be >= 1, got {actions}, {repeats}"
        )
    mdp = KnuckleMDP()
    result = learn(QuasiStaticPlant(), task, seed=seed, mdp=mdp)
    if not result.converged:
        raise ValueError(f"Q-learning did not fix a {task} policy for seed {seed}")
    policy = PolicyFile.from_result(result, mdp)
    plant = MuJoCoFactory(reel_kg=reel_kg)(seed)
    log = _ForceLog(plant.physics)
    plant.physics.on_step = log
    try:
        walked = walk(plant, mdp, policy.chooser(mdp), actions, task=task, seed=seed)
    finally:
        plant.physics.on_step = None
    m = plant.physics.model
    dt = plant.physics.timestep
    forces = np.abs(np.array(log.rows))
    params = DEFAULT_PARAMETERS
    drives = []
    for name in ARM_DRIVES:
        k = m.actuator(name).id
        series = forces[:, k]
        n = len(series) // PERIOD_STEPS * PERIOD_STEPS
        periods = np.sqrt((series[:n].reshape(-1, PERIOD_STEPS) ** 2).mean(axis=1))
        history = [(PERIOD_STEPS * dt, float(t)) for t in periods]
        rating = params.motor_rating(name)
        thermal = simulate_cycles(history, repeats, rating, params.motors)
        limit = float(m.actuator_forcerange[k, 1])
        saturated = float((series >= limit * PhaseMonitor.SATURATION).sum() * dt)
        total = len(series) * dt
        drives.append(
            WalkedDrive(
                name=name,
                rms_nm=float(math.sqrt((series**2).mean())),
                peak_nm=float(series.max()),
                continuous_rating_nm=rating.continuous_nm,
                peak_rating_nm=rating.peak_nm,
                thermal_fraction=thermal.thermal_fraction,
                final_winding_c=thermal.final_winding_c,
                saturated_s=saturated,
                saturated_fraction=saturated / total if total > 0.0 else 0.0,
                near_limit=thermal.near_limit,
            )
        )
    return WalkedTorques(
        task,
        seed,
        reel_kg,
        [s.action for s in walked.steps],
        len(log.rows) * dt,
        walked.falls,
        repeats,
        drives,
    )
