"""Stances and gaits on terrain (issue 32): what the moment-residual stabilizer holds, beside
the paper's flat-floor ZMP stabilizer on the same ground.

* :func:`stance_job`: from the seed's quadruped on the terrain, reach a stance (the quadruped,
  or a tripod by raising the other knuckle subject to it, Table I's ``2+9`` and ``3+8``) and hold
  it :data:`HOLD_S` with its stabilizer running; success when every check of the stance holds
  (:func:`dexmo.plants.mujoco.checks.stance_failures`: no wheel lifted, every support loaded, the
  body tilt and COM within bounds). Beside a wall, a tripod whose raised knuckle is braced on
  it (:data:`BRACED_STANCES`).
* :func:`walk_job`: a 50-action greedy walk of a policy on the terrain: its gain and falls.
* :func:`quasistatic_learning_job`: the paper's Q-learning on the quasi-static plant on the
  terrain (:mod:`dexmo.plants.quasistatic.ground`), so that a gait can be learned there first.

``benchmarks/terrain.py`` runs the first two over unseen seeds, ``benchmarks/terrain_learning.py``
the third, and physics walks of the gaits it learns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import ExperimentResult, learn
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.walk import WalkStep, walk
from dexmo.plants.mujoco import MuJoCoConfig, MuJoCoFactory
from dexmo.plants.mujoco.brace import brace_endpoint, hold_braced
from dexmo.plants.mujoco.stance import loaded_knuckles, stabilize
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
from dexmo.ubot.params import SIDES
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.terrain import Terrain

HOLD_S = 5.0
"""How long a stance must hold (issue 32)."""

STANCE_ACTIONS = {"quadruped": (1,), "left_tripod": (2, 9), "right_tripod": (3, 8)}
"""The action that reaches each stance from the quadruped: its stabilizer, with the other
knuckle raised subject to it for a tripod."""

BRACED_STANCES = {"right_tripod_braced": ("right_tripod", "left")}
"""Stances braced on a wall (``wall:D`` terrain): the tripod the floor supports form and the
knuckle braced on the wall (:mod:`dexmo.plants.mujoco.brace`), reached from the tripod's
action by bracing its raised knuckle."""


def _plant(terrain: str, stabilizer: str, seed: int, randomize: float = 0.0) -> Any:
    config = MuJoCoConfig(stabilizer=stabilizer)
    factory = MuJoCoFactory(terrain=Terrain.parse(terrain), config=config, randomize=randomize)
    return factory(seed)


def stance_job(job: tuple[str, str, str, int, float]) -> tuple[bool, str]:
    """``(terrain, stabilizer, stance, seed, randomize)``: does the stance hold :data:`HOLD_S`
    on the seed's robot (randomized at level ``randomize``, :mod:`dexmo.ubot.variation`), and
    if not its first failure."""
    terrain, stabilizer, stance, seed, randomize = job
    floor, braced = BRACED_STANCES.get(stance, (stance, None))
    try:
        plant = _plant(terrain, stabilizer, seed, randomize)
        plant.execute(Action(STANCE_ACTIONS[floor]))
    except PlantFault as exc:
        return False, str(exc)[:80]
    if braced is not None:
        return _braced_job(plant, floor, braced)
    phase = stabilize(plant.hold, stance, config=plant.config, zmp=plant.zmp, settle_s=HOLD_S)
    if phase.success:
        return True, ""
    return False, (phase.failures[0] if phase.failures else phase.note)[:80]


def _braced_job(plant: Any, stance: str, side: str) -> tuple[bool, str]:
    """Brace the raised ``side`` knuckle on the wall and hold the braced ``stance``
    :data:`HOLD_S` (:func:`~dexmo.plants.mujoco.brace.hold_braced`)."""
    phase, brace = brace_endpoint(plant.hold, side, plant.config)
    if brace is None or not phase.success:
        return False, (phase.failures[0] if phase.failures else phase.note)[:80]
    held = hold_braced(plant.hold, stance, brace, plant.config, hold_s=HOLD_S)
    if held.success:
        return True, ""
    return False, (held.failures[0] if held.failures else held.note)[:80]


@dataclass
class BracedRun:
    """One braced tripod, for the report: whether it held and why not, the floor supports'
    polygon and the region of static balance with the brace (world floor points), the COM and
    the brace's touch point at the end, and the hold's trace (time s, brace force N, slide m)."""

    success: bool
    note: str
    floor_polygon: list[np.ndarray]
    braced_region: list[np.ndarray]
    com: np.ndarray
    touch: np.ndarray
    trace: list[tuple[float, float, float]]
    image: np.ndarray | None = None


def braced_run(
    seed: int = 0,
    randomize: float = 0.0,
    terrain: str = "wall:0.35",
    stabilizer: str = "auto",
    camera: str | None = "front",
) -> BracedRun:
    """Brace the right tripod's left knuckle on the wall and hold it :data:`HOLD_S`, recording
    what :class:`BracedRun` holds; with a ``camera``, an image of the end (MUJOCO_GL=egl)."""
    from dexmo.controllers import equilibrium_polygon
    from dexmo.plants.mujoco.brace import braced_contacts
    from dexmo.plants.mujoco.stance import contact_points, stance_parts

    plant = _plant(terrain, stabilizer, seed, randomize)
    plant.execute(Action(STANCE_ACTIONS["right_tripod"]))
    physics = plant.physics
    phase, brace = brace_endpoint(plant.hold, "left", plant.config)
    if brace is None or not phase.success:
        raise PlantFault(f"braced_run seed {seed}: {phase.note}")
    trace: list[tuple[float, float, float]] = []
    held = hold_braced(plant.hold, "right_tripod", brace, plant.config, HOLD_S, trace=trace)
    # gravity-frame xy to world xy: exact beside a wall on level gravity, within a few mm
    # under the randomized floor tilt (at most 2 degrees at level 1)
    rotation = physics.gravity_frame()
    region = equilibrium_polygon(braced_contacts(physics, "right_tripod", brace))
    floor = contact_points(physics, stance_parts("right_tripod"))
    image = None
    if camera is not None:
        from dexmo.ubot.render import Camera

        cam = Camera(physics, camera, 640, 480)
        try:
            image = cam.frame()
        finally:
            cam.close()
    return BracedRun(
        held.success,
        held.note,
        floor,
        [rotation.T[:2, :2] @ p for p in region],
        physics.com_ground(),
        brace.touch,
        trace,
        image,
    )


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
            "displacement_m": 0.0,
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
        "displacement_m": float(result.trace.displacement),
        "falls": int(result.trace.falls),
        "fault": faults[0][:80] if faults else "",
        "gain_after_raised_m": gain_after_raised(trail),
    }


def quasistatic_learning(terrain: str, stabilizer: str, task: str, seed: int) -> ExperimentResult:
    """The paper's Q-learning of ``task`` on the quasi-static plant on ``terrain`` (a
    ``--terrain`` text) with ``stabilizer``."""
    config = QuasiStaticConfig(terrain=Terrain.parse(terrain), stabilizer=stabilizer)
    return learn(QuasiStaticPlant(config=config), task, seed=seed, mdp=KnuckleMDP())


def quasistatic_learning_job(job: tuple[str, str, str, int]) -> dict[str, Any]:
    """``(terrain, stabilizer, task, seed)``: :func:`quasistatic_learning`'s steps to a fixed
    policy, falls while learning, and its greedy 50 actions' gain, turn, falls and success."""
    terrain, stabilizer, task, seed = job
    result = quasistatic_learning(terrain, stabilizer, task, seed)
    return {
        "steps": result.convergence_steps if result.converged else None,
        "learning_falls": result.falls,
        "forward_m": result.greedy_translation_m,
        "rotation_rad": result.greedy_rotation_rad,
        "greedy_falls": result.greedy_trace.falls,
        "succeeded": result.succeeded,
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


REPORT_TERRAINS = ("block:0.05", "ramp:5", "ramp:-5", "platform:0.05", "wall:0.35")
"""The terrains the reproduction report measures (issue 32's demonstrations)."""

STABILIZERS = ("zmp", "moment_residual")
"""The paper's stance stabilizer and the moment-residual one, side by side."""


def terrain_summary(
    stance_seeds: range,
    walk_seeds: range,
    policy: PolicyFile,
    terrains: tuple[str, ...] = REPORT_TERRAINS,
    workers: int = 2,
    backend: str = "local",
    address: str | None = None,
) -> dict[str, Any]:
    """Per terrain and stabilizer, the stances held :data:`HOLD_S` (each stance of
    :data:`STANCE_ACTIONS`, and beside a wall :data:`BRACED_STANCES`, on ``stance_seeds``) and
    the 50-action forward walks of ``policy`` on ``walk_seeds``: how many succeed (at least
    0.3 m, no fall), their mean gain and their falls. Jobs go through
    :func:`dexmo.learn.backend.map_groups` (one local pool, or Ray)."""
    from dexmo.learn.backend import Call, map_groups

    stances = {
        t: [*STANCE_ACTIONS, *(BRACED_STANCES if t.startswith("wall") else ())] for t in terrains
    }
    groups: dict[tuple[str, str, str], list[Call]] = {}
    for terrain in terrains:
        for stabilizer in STABILIZERS:
            groups[terrain, stabilizer, "stances"] = [
                (stance_job, (terrain, stabilizer, st, s, 0.0))
                for st in stances[terrain]
                for s in stance_seeds
            ]
            groups[terrain, stabilizer, "walks"] = [
                (walk_job, (policy, terrain, stabilizer, s, 0.0, 50)) for s in walk_seeds
            ]
    done = map_groups(groups, backend=backend, workers=workers, address=address)
    table: dict[str, Any] = {}
    n = len(stance_seeds)
    for terrain in terrains:
        for stabilizer in STABILIZERS:
            held = done[terrain, stabilizer, "stances"]
            walks = done[terrain, stabilizer, "walks"]
            table.setdefault(terrain, {})[stabilizer] = {
                "stances_held": {
                    st: sum(ok for ok, _ in held[i * n : (i + 1) * n])
                    for i, st in enumerate(stances[terrain])
                },
                "walks_succeeded": sum(w["falls"] == 0 and w["forward_m"] >= 0.3 for w in walks),
                "walk_gain_m": float(np.mean([w["forward_m"] for w in walks])),
                "walk_falls": int(sum(w["falls"] for w in walks)),
            }
    return {
        "stance_seeds": list(stance_seeds),
        "walk_seeds": list(walk_seeds),
        "hold_s": HOLD_S,
        "terrains": table,
    }


QUASISTATIC_TERRAINS = tuple(t for t in REPORT_TERRAINS if not t.startswith("wall"))
"""The report's terrains that the quasi-static plant models (it has no brace)."""

LEARN_TASKS = ("forward", "rotate")


def quasistatic_terrain_learning(
    seeds: range,
    terrains: tuple[str, ...] = QUASISTATIC_TERRAINS,
    workers: int = 2,
    backend: str = "local",
    address: str | None = None,
) -> dict[str, Any]:
    """Per terrain, stabilizer and task, the paper's Q-learning on the quasi-static plant on
    that terrain (:func:`quasistatic_learning_job`, one run per seed): how many fixed policies
    succeed (:mod:`dexmo.learn.success`, no greedy fall), their mean gain (m forward, rad
    clockwise), the mean steps to a fixed policy and the falls while learning."""
    from dexmo.learn.backend import map_in_order

    keys = [(t, st, task) for t in terrains for st in STABILIZERS for task in LEARN_TASKS]
    jobs = [(t, st, task, seed) for t, st, task in keys for seed in seeds]
    rows = map_in_order(
        quasistatic_learning_job, jobs, backend=backend, workers=workers, address=address
    )
    n = len(seeds)
    table: dict[str, Any] = {}
    for i, (terrain, stabilizer, task) in enumerate(keys):
        runs = rows[i * n : (i + 1) * n]
        gain = "forward_m" if task == "forward" else "rotation_rad"
        steps = [r["steps"] for r in runs if r["steps"] is not None]
        table.setdefault(terrain, {}).setdefault(stabilizer, {})[task] = {
            "succeeded": sum(bool(r["succeeded"]) for r in runs),
            "gain": float(np.mean([r[gain] for r in runs])),
            "mean_steps": float(np.mean(steps)) if steps else None,
            "learning_falls": int(sum(r["learning_falls"] for r in runs)),
        }
    return {"seeds": list(seeds), "terrains": table}
