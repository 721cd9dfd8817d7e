"""The base motions on the MuJoCo uBot-5: controllers 4-7 of Table I in physics (Sec. IV-B).

A motion rolls or turns the base at its reference rate (:mod:`dexmo.controllers.motion`) while
a :class:`~dexmo.plants.mujoco.tracker.StanceTracker` keeps every loaded knuckle at its contact,
which is how a motion runs subject to its stance. It stops when its predicate converges (the
COM has strayed ``allowable_distance`` from the active stance's registered ZMP), or earlier when
an arm can no longer hold its knuckle (a joint within :data:`REACH_MARGIN` of its range), when
the COM comes within ``minimum_margin`` of the edge of the stance's support polygon, or after
:data:`MAX_MOTION_S`; all of these are its stopping condition, as in the quasi-static plant.
"""

from __future__ import annotations

import numpy as np

from dexmo.controllers import MotionPredicate, motion_direction
from dexmo.plants.mujoco.checks import NearFallWatch, slip_failure
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.phase import Phase, PhaseMonitor
from dexmo.plants.mujoco.stance import contact_points, control_period, stance_parts
from dexmo.plants.mujoco.tracker import StanceHold
from dexmo.ubot.support import stability_margin

MOTION_SPEED = 0.03
"""Reference base speed of forward and reverse (m/s)."""

MOTION_TURN_RATE = 0.15
"""Reference turning rate of the rotations (rad/s)."""

REACH_MARGIN = 0.05
"""A motion stops before any held arm's joint comes this close (rad) to its range."""

HEADROOM = 0.005
"""A motion stops this far (m) short of the allowance: raising an endpoint afterwards shifts
the measured COM by up to a few millimetres (the lifted arm, the body settling on three
contacts), which would otherwise end the stance's convergence that the motion ran under."""

MAX_MOTION_S = 6.0
"""A motion that has not met its stopping condition after this long stops (reported)."""


def run_motion(
    hold: StanceHold,
    motions: tuple[str, ...],
    stance: str,
    zmp: np.ndarray,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
) -> tuple[Phase, MotionPredicate]:
    """Run the concurrent ``motions`` subject to ``stance`` (whose registered world ZMP is
    ``zmp``) until their stopping condition; the phase and the motions' predicate. ``hold`` is
    the robot's :class:`~dexmo.plants.mujoco.tracker.StanceHold`."""
    physics = hold.physics
    sign_forward, sign_turn = motion_direction(motions)
    dt = config.control_period_steps * physics.timestep
    step_forward, step_turn = sign_forward * MOTION_SPEED * dt, sign_turn * MOTION_TURN_RATE * dt
    predicate = MotionPredicate(config.allowable_distance)
    tracker = hold.tracker(config.stance_tilt)
    monitor = PhaseMonitor(physics, held=tuple(tracker.targets))
    watch = NearFallWatch(physics, config)
    parts = stance_parts(stance)
    stop, fall = "", None
    last = float(np.linalg.norm(physics.com_ground() - zmp))
    while True:
        distance = float(np.linalg.norm(physics.com_ground() - zmp))
        # stop at the last control period that does not overrun the allowance (as the
        # quasi-static plant does): the next period would add about as much as the last one
        ahead = distance + max(0.0, distance - last) + HEADROOM
        last = distance
        predicate.observe(distance)
        if predicate.converged or predicate.would_converge(ahead):
            stop = f"COM {distance * 100:.1f} cm from the {stance} ZMP"
            break
        if monitor.elapsed >= MAX_MOTION_S:
            stop = f"timed out after {MAX_MOTION_S:.0f} s"
            break
        if tracker.joint_limit_distance() < REACH_MARGIN:
            stop = "an arm reached the edge of its workspace"
            break
        margin = stability_margin(physics.com_ground(), contact_points(physics, parts))
        if margin < config.minimum_margin:
            stop = f"COM {margin * 100:.1f} cm from the edge of the {stance} support polygon"
            break
        tracker.move_base(step_forward, step_turn)
        fall = control_period(tracker, monitor, watch, config.control_period_steps)
        if fall is not None:
            break
    failures = ([] if fall is None else [fall]) + slip_failure(monitor.slip)
    name = "+".join(motions)
    phase = Phase(
        name,
        not failures,
        monitor.elapsed,
        com_zmp_distance_m=float(np.linalg.norm(physics.com_ground() - zmp)),
        peak_torques_nm=monitor.peak_dict(),
        fell=physics.body_on_floor(),
        note="; ".join([*failures, f"stopped: {stop}" if stop else "", watch.summary]).strip("; "),
        slip_m=monitor.slip,
        failures=failures,
    )
    return phase, predicate
