"""Stances and gaits on terrain (issue 32): what the moment-residual stabilizer holds, beside
the paper's flat-floor ZMP stabilizer on the same ground.

* :func:`stance_job`: from the seed's quadruped on the terrain, reach a stance (the quadruped,
  or a tripod by raising the other knuckle subject to it, Table I's ``2+9`` and ``3+8``) and hold
  it :data:`HOLD_S` with its stabilizer running; success when every check of the stance holds
  (:func:`dexmo.plants.mujoco.checks.stance_failures`: no wheel lifted, every support loaded, the
  body tilt and COM within bounds).
* :func:`walk_job`: a 50-action greedy walk of a policy on the terrain: its gain and falls.

``benchmarks/terrain.py`` runs both over unseen seeds.
"""

from __future__ import annotations

import math
from typing import Any

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.walk import WalkStep, walk
from dexmo.plants.mujoco import MuJoCoConfig, MuJoCoFactory
from dexmo.plants.mujoco.stance import loaded_knuckles, stabilize
from dexmo.ubot.params import SIDES
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.terrain import Terrain

HOLD_S = 5.0
"""How long a stance must hold (issue 32)."""

STANCE_ACTIONS = {"quadruped": (1,), "left_tripod": (2, 9), "right_tripod": (3, 8)}
"""The action that reaches each stance from the quadruped: its stabilizer, with the other
knuckle raised subject to it for a tripod."""


def _plant(terrain: str, stabilizer: str, seed: int, randomize: float = 0.0) -> Any:
    config = MuJoCoConfig(stabilizer=stabilizer)
    factory = MuJoCoFactory(terrain=Terrain.parse(terrain), config=config, randomize=randomize)
    return factory(seed)


def stance_job(job: tuple[str, str, str, int, float]) -> tuple[bool, str]:
    """``(terrain, stabilizer, stance, seed, randomize)``: does the stance hold :data:`HOLD_S`
    on the seed's robot (randomized at level ``randomize``, :mod:`dexmo.ubot.variation`), and
    if not its first failure."""
    terrain, stabilizer, stance, seed, randomize = job
    try:
        plant = _plant(terrain, stabilizer, seed, randomize)
        plant.execute(Action(STANCE_ACTIONS[stance]))
    except PlantFault as exc:
        return False, str(exc)[:80]
    phase = stabilize(plant.hold, stance, config=plant.config, zmp=plant.zmp, settle_s=HOLD_S)
    if phase.success:
        return True, ""
    return False, (phase.failures[0] if phase.failures else phase.note)[:80]


def walk_job(job: tuple[PolicyFile, str, str, int, float, int]) -> dict[str, Any]:
    """``(policy, terrain, stabilizer, seed, randomize, actions)``: a walk's forward gain (m),
    turn (rad), falls and first fault, and how far it went on after both knuckles first stood
    on raised ground (None: they never did)."""
    policy, terrain, stabilizer, seed, randomize, actions = job
    mdp = policy.mdp()
    try:
        plant = _plant(terrain, stabilizer, seed, randomize)
    except PlantFault as exc:
        return {
            "forward_m": 0.0,
            "rotation_rad": 0.0,
            "falls": 1,
            "fault": str(exc)[:80],
            "gain_after_raised_m": None,
        }
    trail: list[tuple[float, bool, bool]] = []  # per action: axle x, both knuckles up, fell

    def on_step(step: WalkStep) -> None:
        trail.append((plant.pose[0], both_knuckles_raised_ground(plant.physics), step.fell))

    result = walk(
        plant, mdp, policy.chooser(mdp), actions, task=policy.task, seed=seed, on_step=on_step
    )
    faults = [s.fault for s in result.steps if s.fell]
    return {
        "forward_m": float(result.trace.forward[-1]),
        "rotation_rad": float(result.trace.rotation[-1]),
        "falls": int(result.trace.falls),
        "fault": faults[0][:80] if faults else "",
        "gain_after_raised_m": gain_after_raised(trail),
    }


def gain_after_raised(trail: list[tuple[float, bool, bool]]) -> float | None:
    """How far (m, along the start heading) a walk went on after both knuckles first stood on
    raised ground, before its first fall (None: they never did). ``trail`` holds, per action,
    the axle's x, whether both knuckles stood on raised ground, and whether it fell."""
    start = None
    best = -math.inf
    for x, raised, fell in trail:
        if fell:
            break
        if start is None and raised:
            start = x
        if start is not None:
            best = max(best, x)
    return None if start is None else best - start


def both_knuckles_raised_ground(physics: UBotPhysics) -> bool:
    """Do both knuckles carry load on raised ground (a block's or platform's top) now?"""
    loaded = loaded_knuckles(physics)
    for side in SIDES:
        k = physics.knuckle_position(side)
        if side not in loaded or physics.ground_height(float(k[0]), float(k[1])) <= 0.0:
            return False
    return True
