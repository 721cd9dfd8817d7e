"""Raise and place endpoint on the MuJoCo uBot-5: controllers 8-11 of Table I in physics.

* **raise** (:mod:`dexmo.controllers.raise_endpoint`): refused unless the remaining support
  polygon contains the COM; then the knuckle's height objective lifts it by ``raised_height``
  (a cosine profile over :data:`MOVE_S`) while, in the nullspace of the knuckle's position, the
  arm climbs the gradient of its manipulability; the other knuckles stay at their contacts.
* **place** (:mod:`dexmo.controllers.place_endpoint`): the raised knuckle is carried to above
  the point, ``place_lateral`` (0.08 m) from the mid-plane, where the resulting tripod's
  equal-load centroid has the COM's forward coordinate (COM = ZMP), then set down until it
  takes load.
"""

from __future__ import annotations

import math

import numpy as np

from dexmo.controllers import (
    place_target,
    remaining_support_margin,
    to_base,
    to_world,
)
from dexmo.controllers.execution import StageEnd, converged, run_stage
from dexmo.knuckle.vocabulary import SIDE_SIGN, SIDES
from dexmo.plants.mujoco.checks import NearFallWatch, near_fall, slip_failure
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.phase import Phase, PhaseMonitor
from dexmo.plants.mujoco.stance import contact_points, loaded_knuckles
from dexmo.plants.mujoco.tracker import StanceHold, StanceTracker
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.terrain import EDGE_CLEARANCE

HOLD_S = 1.0
"""How long the tour holds a raised endpoint up before replacing it (s)."""

MOVE_S = 0.6
"""Duration of a knuckle's lift, carry or descent (s)."""

CARRY_MIN = 0.005
"""A place target closer than this (m) to the raised knuckle's ground point is reached by a
straight descent, without a carry."""

PRESS = 0.005
"""A placed knuckle aims this far (m) below the floor, so that it takes load."""

TOUCH_LOAD = 10.0
"""A descending knuckle has touched down once it carries this normal force (N); its target then
stays where it is, so the arm does not lever the body off a wheel (aiming PRESS below the floor
to the end lifted the opposite wheel 13 mm)."""

ALIGN_TOLERANCE = 0.003
"""A place's carry has converged once its knuckle lies this close (m, horizontally) above the
point it was carried to; only then does the descent start."""

ALIGN_GAIN = 0.2
"""Fraction of the carried knuckle's measured horizontal error added to its target per control
period while the carry converges (the arm's servos leave it about 1.1 cm short on the nominal
robot, up to 3.4 cm on a level-1 one, and a descent begun there set it down that far off). At
0.2 it converges in 3-8 periods on both; at 0.5 a level-1 arm, 20 ms late, oscillated."""

ALIGN_MAX_S = 0.4
"""Longest the carry may take to converge (s); the descent then starts from where it is."""

MANIPULABILITY_GAIN = 0.02
"""Gradient-ascent gain (rad per unit of manipulability per control period) of the raise
controller's nullspace objective."""


class _CarryLoop:
    """A raise's or place's :class:`~dexmo.controllers.execution.StageLoop` in physics: the
    carried knuckle's target moves along its path, one control period at a time, while the
    tracker holds the other knuckles; converged at the end of the path and the hold."""

    def __init__(
        self,
        tracker: StanceTracker,
        side: str,
        path: list[np.ndarray],
        hold_s: float,
        monitor: PhaseMonitor,
        watch: NearFallWatch,
        period: int,
    ) -> None:
        physics = self.physics = tracker.physics
        self.tracker, self.side, self.path, self.monitor, self.watch = (
            tracker,
            side,
            path,
            monitor,
            watch,
        )
        self.move = int(MOVE_S / physics.timestep)
        self.steps = self.move * (len(path) - 1) + int(hold_s / physics.timestep)
        self.period = period
        self.max_periods = -(-self.steps // period) + 1  # the last update ends it
        self.k = 0
        self.until_loaded = False
        self.touched: np.ndarray | None = None
        self.align = False
        """Converge the carry (the first segment) before the next starts (a place)."""
        self.offset = np.zeros(3)
        """Correction added to the path after the carry: the servos' measured shortfall."""
        self.align_periods = 0
        self.max_align_periods = -(-int(ALIGN_MAX_S / physics.timestep) // period)
        self._aligned = False

    def update(self) -> StageEnd | None:
        if self.k >= self.steps:
            return converged("carried")
        physics, side, move, k = self.physics, self.side, self.move, self.k
        load = physics.sensors.support_forces().get(f"{side}_knuckle", 0.0)
        if self.until_loaded and self.touched is None and load > TOUCH_LOAD:
            self.touched = physics.knuckle_position(side).copy()
        if self.touched is not None:
            self.tracker.targets[side] = self.touched  # on the floor: stop pressing
        else:
            path = self.path
            segment = min(k // move, len(path) - 2)
            if segment >= 1 and self._aligning():
                return None
            a = min(1.0, (k - segment * move + self.period) / move)
            s = 0.5 - 0.5 * math.cos(math.pi * a)
            target = path[segment] + s * (path[segment + 1] - path[segment])
            self.tracker.targets[side] = target + self.offset if segment >= 1 else target
        return None

    def _aligning(self) -> bool:
        """Hold the path at the end of the carry, the target corrected by the knuckle's measured
        horizontal error (:data:`ALIGN_GAIN`), until the knuckle is within
        :data:`ALIGN_TOLERANCE` of it or :data:`ALIGN_MAX_S` has passed; True while it does."""
        if not self.align or self._aligned:
            return False
        goal = self.path[1]
        error = goal[:2] - self.physics.knuckle_position(self.side)[:2]
        if float(np.hypot(*error)) < ALIGN_TOLERANCE or (
            self.align_periods >= self.max_align_periods
        ):
            self._aligned = True
            return False
        self.offset[:2] += ALIGN_GAIN * error
        self.tracker.targets[self.side] = goal + self.offset
        self.align_periods += 1
        self.k -= self.period  # the path waits (apply advances k by a period)
        return True

    def apply(self) -> str | None:
        tracker = self.tracker
        tracker.move_base(0.0, 0.0)
        tracker.command()
        self.monitor.sample_slip()
        fall = self.watch.check()
        if fall is not None:
            return fall
        tracker.advance(self.monitor, min(self.period, self.steps - self.k))
        self.k += self.period
        return None


def move_knuckle(
    hold: StanceHold,
    side: str,
    path: list[np.ndarray],
    hold_s: float,
    name: str,
    config: MuJoCoConfig,
    manipulability: bool = False,
    until_loaded: bool = False,
    align: bool = False,
) -> tuple[PhaseMonitor, str | None]:
    """Carry the ``side`` knuckle along the straight segments of ``path`` (world points), each
    over :data:`MOVE_S` with a cosine profile, then hold ``hold_s`` s; the other loaded knuckles
    stay put. With ``align``, the rest of the path waits until the knuckle has converged above
    the end of the first segment (:meth:`_CarryLoop._aligning`). Stops at a near-fall and
    returns its description."""
    if len(path) < 2:
        raise ValueError(f"{name}: a knuckle path needs at least two points")
    physics = hold.physics
    tracker = hold.tracker(config.stance_tilt)
    if manipulability:
        tracker.maximize_manipulability = {side: MANIPULABILITY_GAIN}
    tracker.moving = {side}
    held = tuple(s for s in tracker.targets if s != side)
    monitor = PhaseMonitor(physics, held=held)
    watch = NearFallWatch(physics, config)
    loop = _CarryLoop(tracker, side, path, hold_s, monitor, watch, config.control_period_steps)
    loop.until_loaded = until_loaded
    loop.align = align and len(path) > 2
    end = run_stage(loop, loop.max_periods + (loop.max_align_periods if loop.align else 0))
    if end.kind == "fault":
        return monitor, end.why
    monitor.sample_slip()
    return monitor, near_fall(physics, config)


def raise_endpoint(
    hold: StanceHold,
    side: str,
    hold_s: float = HOLD_S,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
) -> Phase:
    """Lift the ``side`` knuckle off the floor, guarded by the remaining support polygon, and
    hold it up ``hold_s``. ``hold`` is the robot's
    :class:`~dexmo.plants.mujoco.tracker.StanceHold`."""
    physics = hold.physics
    name = f"raise {side} endpoint"
    others = [f"{s}_knuckle" for s in SIDES if s != side]
    remaining = contact_points(physics, ("left_wheel", "right_wheel", *others))
    margin = remaining_support_margin(physics.sensors.com_ground(), remaining)
    if margin < 0.0:
        why = f"refused: COM {-margin * 100:.1f} cm outside the remaining support"
        return Phase(name, False, 0.0, note=why, failures=[why])
    start = physics.knuckle_position(side)
    top = start + np.array([0.0, 0.0, config.raised_height])
    monitor, fall = move_knuckle(hold, side, [start, top], hold_s, name, config, True)
    height = physics.knuckle_height(side)
    failures = [] if fall is None else [fall]
    if height < physics.params.knuckle_radius + config.raised_height / 2:
        failures.append(f"{name}: knuckle centre only {height:.3f} m up")
    note = f"support margin {margin * 100:.1f} cm; knuckle centre {height:.3f} m up"
    return endpoint_phase(physics, name, monitor, failures, note)


def place_target_world(
    physics: UBotPhysics, side: str, config: MuJoCoConfig = DEFAULT_MUJOCO
) -> np.ndarray:
    """World floor point where the ``side`` knuckle's tripod has COM = ZMP (module docstring)."""
    origin, forward = physics.base_frame()
    com = to_base(physics.sensors.com_ground(), origin, forward)
    wheels = [
        to_base(w, origin, forward) for w in contact_points(physics, ("left_wheel", "right_wheel"))
    ]
    target = to_world(
        place_target(SIDE_SIGN[side], com, wheels, config.place_lateral), origin, forward
    )
    clearance = physics.params.knuckle_radius + EDGE_CLEARANCE
    return within_reach(
        physics, side, physics.clear_of_edges(target, clearance), config.place_reach
    )


def within_reach(physics: UBotPhysics, side: str, target: np.ndarray, reach: float) -> np.ndarray:
    """``target`` (world floor point), pulled in towards the ``side`` shoulder until the knuckle
    set down there lies at most ``reach`` of the arm's length (l2 + l3) from the shoulder: an
    arm stretched straighter cannot carry load (the quasi-static plant clamps its places to the
    arm's floor workspace too)."""
    p = physics.params
    shoulder = physics.data.xpos[physics.model.body(f"{side}_shoulder").id]
    ground = physics.ground_height(float(target[0]), float(target[1]))
    drop = float(shoulder[2]) - (ground + p.knuckle_radius)
    longest = reach * (p.l2 + p.l3)
    if drop >= longest:
        return target
    horizontal = np.asarray(target, dtype=float) - shoulder[:2]
    distance = float(np.linalg.norm(horizontal))
    allowed = math.sqrt(longest**2 - drop**2)
    if distance <= allowed:
        return target
    return np.asarray(shoulder[:2] + horizontal * (allowed / distance), dtype=float)


def place_endpoint(
    hold: StanceHold,
    side: str,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
    target: np.ndarray | None = None,
) -> Phase:
    """Carry the raised ``side`` knuckle above its place target and set it down. ``target``
    (world floor point) overrides the COM = ZMP target of Table I's place controller: the
    postural tour replaces a raised endpoint where it was lifted (Fig. 2's tripod excursion).
    ``hold`` is the robot's :class:`~dexmo.plants.mujoco.tracker.StanceHold`."""
    physics = hold.physics
    name = f"place {side} endpoint"
    start = physics.knuckle_position(side)
    ground = place_target_world(physics, side, config) if target is None else np.asarray(target)[:2]
    above = np.array([ground[0], ground[1], start[2]])
    down = np.array([ground[0], ground[1], physics.params.knuckle_radius - PRESS])
    carry = float(np.linalg.norm(above[:2] - start[:2])) > CARRY_MIN
    path = [start, above, down] if carry else [start, down]
    monitor, fall = move_knuckle(hold, side, path, 0.3, name, config, until_loaded=True, align=True)
    failures = [] if fall is None else [fall]
    if side not in loaded_knuckles(physics, config):
        failures.append(f"{name}: the knuckle does not take load")
    miss = float(np.linalg.norm(physics.knuckle_position(side)[:2] - ground))
    note = f"placed {miss * 100:.1f} cm from its target"
    phase = endpoint_phase(physics, name, monitor, failures, note)
    phase.miss_m = miss
    return phase


def endpoint_phase(
    physics: UBotPhysics, name: str, monitor: PhaseMonitor, failures: list[str], note: str
) -> Phase:
    """The phase of an endpoint move: its failures and the held knuckles' slip, or ``note``."""
    failures = failures + slip_failure(monitor.slip)
    zmp = physics.zmp()
    distance = None if zmp is None else float(np.linalg.norm(physics.com_ground() - zmp))
    return Phase(
        name,
        not failures,
        monitor.elapsed,
        com_zmp_distance_m=distance,
        peak_torques_nm=monitor.peak_dict(),
        saturated_s=monitor.saturated_s,
        fell=physics.body_on_floor(),
        note="; ".join(failures) or note,
        slip_m=monitor.slip,
        failures=failures,
    )
