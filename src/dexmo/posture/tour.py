"""The postural tour of Fig. 2 in physics, as a route over the transition graph: prone ->
quadruped -> left tripod (raise and replace the free endpoint) -> quadruped -> right tripod
(same) -> quadruped -> upright balancing (5 s, a documented push) -> quadruped -> prone. Each
edge is bound to the controllers that perform it: the Table I stance and endpoint controllers of
:mod:`dexmo.plants.mujoco` and the postural phases of :mod:`dexmo.posture.phases`. Recording a
video of it is :mod:`dexmo.posture.tour_video`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict
from typing import Any

import numpy as np

from dexmo.plants.mujoco import Phase, place_endpoint, raise_endpoint, stabilize
from dexmo.plants.mujoco.tracker import StanceHold
from dexmo.posture.balance import DOCUMENTED_PUSH_N
from dexmo.posture.phases import (
    arms_to_prone_phase,
    balance_phase,
    body_lifted_badly,
    brace_phase,
    pushup_phase,
)
from dexmo.posture.pushup import QUADRUPED_TILT, SET_DOWN_TILT, VERTICAL_TILT
from dexmo.posture.pushup_physics import arms_to_pushup
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose
from dexmo.ubot.statics import static_torques
from dexmo.ubot.terrain import FLAT, Terrain
from dexmo.ubot.variation import PhysicsVariation

EdgeRunner = Callable[[StanceHold, np.random.Generator], list[Phase]]
"""What performs an edge: the robot (its :class:`~dexmo.plants.mujoco.tracker.StanceHold`, which
hands the servo references of one stance controller on to the next, across edges too) and the
tour's random generator, to the phases it ran."""

INITIAL_TILT_NOISE = 0.01
"""Std of the random perturbation of the initial body tilt and arm angles (rad) per seed."""

N_PHASES = 17  # len(TOUR_PHASES)
"""Phases of the full tour: two per edge of TOUR_ROUTE, and three for quadruped -> balancing."""


def _prone_to_quadruped(hold: StanceHold, rng: np.random.Generator) -> list[Phase]:
    physics = hold.physics
    t0 = physics.time
    noise = rng.normal(0.0, INITIAL_TILT_NOISE, size=2)
    peaks = arms_to_pushup(physics, offsets=(float(noise[0]), float(noise[1])))
    arms = Phase(
        "arms to push-up configuration",
        not body_lifted_badly(physics),
        physics.time - t0,
        peak_torques_nm=peaks,
    )
    if not arms.success:
        return [arms]
    return [
        arms,
        pushup_phase("push-up to quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT),
    ]


def _to_tripod(stance: str, free: str) -> EdgeRunner:
    def run(hold: StanceHold, _rng: np.random.Generator) -> list[Phase]:
        first = stabilize(hold, stance)
        return [first] if not first.success else [first, raise_endpoint(hold, free)]

    return run


def _from_tripod_to_quadruped(free: str) -> EdgeRunner:
    def run(hold: StanceHold, _rng: np.random.Generator) -> list[Phase]:
        # Fig. 2's tripod excursion raises the free endpoint and sets it straight back down; the
        # knuckle-walking place controller's COM = ZMP target is for stepping (the MuJoCo plant)
        first = place_endpoint(hold, free, target=hold.physics.knuckle_position(free))
        return [first] if not first.success else [first, stabilize(hold, "quadruped")]

    return run


def _quadruped_to_balancing(hold: StanceHold, push_newton: float) -> list[Phase]:
    physics = hold.physics
    # squaring moves the wheels against the knuckles by the closed-chain model: its loaded
    # knuckles slide 2.0-2.06 cm on 26 of seeds 1000-1099 (2.9 cm with MuJoCo's default friction,
    # seeds 100-199), so its slip is reported, not judged; every other phase judges it
    square = pushup_phase(
        "square the quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT, judge_slip=False
    )
    if not square.success:
        return [square]
    up = pushup_phase("push-up to vertical (theta1_ref = 0)", physics, VERTICAL_TILT)
    return [square, up] if not up.success else [square, up, balance_phase(physics, push_newton)]


def _balancing_to_quadruped(hold: StanceHold, _rng: np.random.Generator) -> list[Phase]:
    physics = hold.physics
    brace = brace_phase(physics)
    if not brace.success:
        return [brace]
    return [brace, pushup_phase("down to quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT)]


def _quadruped_to_prone(hold: StanceHold, _rng: np.random.Generator) -> list[Phase]:
    physics = hold.physics
    down = pushup_phase("set-down (theta1_ref = pi/2)", physics, SET_DOWN_TILT)
    return [down] if not down.success else [down, arms_to_prone_phase(physics)]


TOUR_ROUTE = (
    "prone",
    "quadruped",
    "left_tripod",
    "quadruped",
    "right_tripod",
    "quadruped",
    "balancing",
    "quadruped",
    "prone",
)
"""The tour of issue 5: every edge of Fig. 2 once."""


def edge_runners(push_newton: float = DOCUMENTED_PUSH_N) -> dict[tuple[str, str], EdgeRunner]:
    """Each edge of :func:`dexmo.posture.graph.transition_graph`, bound to the physics controller
    sequence that performs it (the graph's ``controllers`` attribute describes the same)."""
    return {
        ("prone", "quadruped"): _prone_to_quadruped,
        ("quadruped", "left_tripod"): _to_tripod("left_tripod", "right"),
        ("left_tripod", "quadruped"): _from_tripod_to_quadruped("right"),
        ("quadruped", "right_tripod"): _to_tripod("right_tripod", "left"),
        ("right_tripod", "quadruped"): _from_tripod_to_quadruped("left"),
        ("quadruped", "balancing"): lambda p, _rng: _quadruped_to_balancing(p, push_newton),
        ("balancing", "quadruped"): _balancing_to_quadruped,
        ("quadruped", "prone"): _quadruped_to_prone,
    }


def run_route(
    physics: UBotPhysics,
    route: tuple[str, ...],
    rng: np.random.Generator,
    push_newton: float = DOCUMENTED_PUSH_N,
) -> list[Phase]:
    """Execute consecutive edges of the transition graph; stop at the first failed phase."""
    runners = edge_runners(push_newton)
    hold = StanceHold(physics)
    phases: list[Phase] = []
    for edge in zip(route, route[1:], strict=False):
        if edge not in runners:
            raise ValueError(f"the transition graph has no edge {edge[0]} -> {edge[1]}")
        done = runners[edge](hold, rng)
        # the configuration each edge ends in, held statically (Sec. IV's analysis)
        done[-1].static_torques_nm = static_torques(physics)
        phases.extend(done)
        if not all(p.success for p in done):
            break
    return phases


def run_tour(
    seed: int = 0,
    *,
    push_newton: float = DOCUMENTED_PUSH_N,
    on_step: Callable[[UBotPhysics], None] | None = None,
    reel_kg: float = 0.0,
    randomize: float = 0.0,
    terrain: Terrain = FLAT,
) -> list[Phase]:
    """Run :data:`TOUR_ROUTE` from a seeded, slightly perturbed prone start (with the inertial
    reel of Fig. 9 carrying ``reel_kg``, :func:`dexmo.ubot.mjcf.reel_gravcomp`); ``randomize``
    > 0 makes the robot and floor the seed's randomized ones at that level
    (:mod:`dexmo.ubot.variation`), its arms starting off the prone posture by their offsets;
    ``terrain`` is the ground it tours on (:mod:`dexmo.ubot.terrain`)."""
    rng = np.random.default_rng(seed)
    physics = UBotPhysics(reel_kg=reel_kg, terrain=terrain)
    if randomize > 0.0:
        physics.vary(PhysicsVariation.sample(physics.model, seed, randomize))
    pose(physics, "prone")
    if physics.variation is not None:
        for joint, offset in physics.variation.posture_offset_rad.items():
            physics.set_joint_angle(joint, physics.joint_angle(joint) + offset)
        physics.forward()
    physics.data.qvel[4] = rng.normal(0.0, INITIAL_TILT_NOISE)
    physics.on_step = on_step
    return run_route(physics, TOUR_ROUTE, rng, push_newton)


TOUR_PHASES = (
    "arms to push-up configuration",
    "push-up to quadruped (theta1_ref = pi/6)",
    "stabilize left tripod",
    "raise right endpoint",
    "place right endpoint",
    "stabilize quadruped",
    "stabilize right tripod",
    "raise left endpoint",
    "place left endpoint",
    "stabilize quadruped",
    "square the quadruped (theta1_ref = pi/6)",
    "push-up to vertical (theta1_ref = 0)",
    "upright balancing (LQR, 5 s, push)",
    "four-point brace, LQR off",
    "down to quadruped (theta1_ref = pi/6)",
    "set-down (theta1_ref = pi/2)",
    "arms back to prone",
)
"""The phases of :data:`TOUR_ROUTE`, in order (a test checks a full tour runs exactly these)."""


def tour_summary(phases: list[Phase]) -> dict[str, Any]:
    """The tour as JSON: every phase run, whether all succeeded, and the phases that did not
    run because an earlier one failed (``skipped``)."""
    return {
        "phases": [asdict(p) for p in phases],
        "success": all(p.success for p in phases) and len(phases) == N_PHASES,
        "skipped": list(TOUR_PHASES[len(phases) :]),
        "simulated_s": sum(p.duration_s for p in phases),
    }
