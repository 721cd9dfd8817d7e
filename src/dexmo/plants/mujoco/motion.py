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

import math
from collections import deque
from collections.abc import Sequence

import numpy as np

from dexmo.controllers import BaseMotion, MotionPredicate, motion_direction
from dexmo.controllers.execution import StageEnd, converged, run_stage, stopped, timed_out
from dexmo.plants.mujoco.checks import NearFallWatch, slip_failure
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.phase import Phase, PhaseMonitor
from dexmo.plants.mujoco.stance import contact_points, control_period, stance_parts
from dexmo.plants.mujoco.tracker import StanceHold, StanceTracker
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

STEP_WINDOW = 10
"""With a noisy COM estimate (:attr:`~dexmo.ubot.sensing.Sensors.com_sigma_m` > 0) a motion
extrapolates the mean step of its last this many control periods, not the last one: 3 mm of
estimate noise puts up to 4 mm on one period's difference, against the 0.6 mm a period the
base moves, and stopped forward motions at 1.4-2.3 cm instead of 2.5 (issue 31). Exact
estimates keep the last step."""

MAX_MOTION_S = 6.0
"""A motion that has not met its stopping condition after this long stops (reported)."""


class StepExtrapolation:
    """Where the next control period will put a distance that grows as a motion runs: the
    reading now plus the mean growth of the last ``window`` periods (never negative). Window 1
    is the last period's step."""

    def __init__(self, first: float, window: int = 1) -> None:
        if window < 1:
            raise ValueError(f"StepExtrapolation: window must be >= 1, got {window}")
        self._history: deque[float] = deque([first], maxlen=window)

    def __call__(self, distance: float) -> float:
        """The extrapolated next reading, given the reading ``distance`` now."""
        history = self._history
        step = (distance - history[0]) / len(history)
        history.append(distance)
        return distance + max(0.0, step)


class _MotionLoop:
    """The concurrent motions' :class:`~dexmo.controllers.execution.StageLoop` in physics:
    read the COM's distance from the stance's ZMP and the stopping conditions, then roll or
    turn the desired base one control period at the reference rates."""

    def __init__(
        self,
        motions: tuple[str, ...],
        stance: str,
        zmp: np.ndarray,
        tracker: StanceTracker,
        monitor: PhaseMonitor,
        watch: NearFallWatch,
        config: MuJoCoConfig,
        direction: tuple[int, int],
    ) -> None:
        physics = self.physics = tracker.physics
        sign_forward, sign_turn = direction
        dt = config.control_period_steps * physics.timestep
        self.step_forward = sign_forward * MOTION_SPEED * dt
        self.step_turn = sign_turn * MOTION_TURN_RATE * dt
        self.max_periods = math.ceil(MAX_MOTION_S / dt) + 1
        self.predicate = MotionPredicate(config.allowable_distance)
        self.stance, self.zmp, self.parts = stance, zmp, stance_parts(stance)
        self.tracker, self.monitor, self.watch, self.config = tracker, monitor, watch, config
        window = STEP_WINDOW if physics.sensors.com_sigma_m > 0.0 else 1
        self.extrapolate = StepExtrapolation(
            float(np.linalg.norm(physics.sensors.com_ground() - zmp)), window
        )

    def update(self) -> StageEnd | None:
        physics, stance = self.physics, self.stance
        distance = float(np.linalg.norm(physics.sensors.com_ground() - self.zmp))
        # stop at the last control period that does not overrun the allowance (as the
        # quasi-static plant does): the next period would add about as much as the last ones
        ahead = self.extrapolate(distance) + HEADROOM
        self.predicate.observe(distance)
        if self.predicate.converged or self.predicate.would_converge(ahead):
            return converged(f"COM {distance * 100:.1f} cm from the {stance} ZMP")
        if self.monitor.elapsed >= MAX_MOTION_S:
            return timed_out(f"timed out after {MAX_MOTION_S:.0f} s")
        if self.tracker.joint_limit_distance() < REACH_MARGIN:
            return stopped("an arm reached the edge of its workspace")
        margin = stability_margin(physics.sensors.com_ground(), contact_points(physics, self.parts))
        if margin < self.config.minimum_margin:
            edge = f"COM {margin * 100:.1f} cm from the edge of the {stance} support polygon"
            return stopped(edge)
        return None

    def apply(self) -> str | None:
        self.tracker.move_base(self.step_forward, self.step_turn)
        return control_period(
            self.tracker, self.monitor, self.watch, self.config.control_period_steps
        )


def run_motion(
    hold: StanceHold,
    motions: tuple[str, ...],
    stance: str,
    zmp: np.ndarray,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
    definitions: Sequence[BaseMotion] = (),
) -> tuple[Phase, StageEnd]:
    """Run the concurrent ``motions`` subject to ``stance`` (whose registered world ZMP is
    ``zmp``) until their stopping condition; the phase and how the stage ended (converged at
    the allowance, stopped at another stopping condition, timed out, or a fault). ``hold`` is
    the robot's :class:`~dexmo.plants.mujoco.tracker.StanceHold`; ``definitions`` define
    motions beyond Table I's (:class:`~dexmo.controllers.motion.BaseMotion`)."""
    direction = motion_direction(motions, definitions)
    physics = hold.physics
    tracker = hold.tracker(config.stance_tilt)
    monitor = PhaseMonitor(physics, held=tuple(tracker.targets))
    watch = NearFallWatch(physics, config)
    loop = _MotionLoop(motions, stance, zmp, tracker, monitor, watch, config, direction)
    end = run_stage(loop, loop.max_periods)
    fall = end.why if end.kind == "fault" else None
    stop = end.why if end.kind != "fault" else ""
    failures = ([] if fall is None else [fall]) + slip_failure(monitor.slip)
    name = "+".join(motions)
    phase = Phase(
        name,
        not failures,
        monitor.elapsed,
        com_zmp_distance_m=float(np.linalg.norm(physics.com_ground() - zmp)),
        peak_torques_nm=monitor.peak_dict(),
        saturated_s=monitor.saturated_s,
        fell=physics.body_on_floor(),
        note="; ".join([*failures, f"stopped: {stop}" if stop else "", watch.summary]).strip("; "),
        slip_m=monitor.slip,
        failures=failures,
    )
    return phase, end
