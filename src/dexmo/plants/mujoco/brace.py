"""A knuckle braced on a wall, in physics (Sec. V-B, issue 32): the brace endpoint of
:mod:`dexmo.controllers.brace_endpoint` and the braced tripod's hold.

* :func:`brace_endpoint`: the raised knuckle is carried to the wall (:func:`brace_point`), then
  the press objective regulates its normal force to :data:`BRACE_LOAD` by moving its position
  reference into the wall, while the tracker holds the stance's other knuckles.
* :func:`hold_braced`: the stance's stabilizer, subject to which the press keeps regulating
  (disjoint resources: the base for the one, the brace's depth for the other), registers its
  balance point with the brace among the contacts and holds it. The moment-residual stabilizer
  counts the brace as what it is, a contact whose normal is horizontal and whose load the press
  bounds; the paper's ZMP stabilizer as one more floor point, under the knuckle.

A braced stance holds when the stance's own checks hold (no near-fall, every floor support
loaded, the body's tilt), the COM is within the allowable distance of its balance point, the
brace still presses with at least half its load, and no held knuckle, the brace included, has
slid more than the slip limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dexmo.basis import Controller
from dexmo.controllers import SurfaceContact, registered_zmp
from dexmo.controllers.brace_endpoint import (
    BRACE_LOAD,
    LOAD_TOLERANCE,
    MAX_PRESS,
    brace_point,
    press_controller,
    pressed_reference,
)
from dexmo.controllers.execution import StageEnd, converged, run_stage, timed_out
from dexmo.plants.mujoco.checks import SLIP_LIMIT, NearFallWatch, slip_failure, stance_failures
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.endpoints import endpoint_phase, move_knuckle
from dexmo.plants.mujoco.phase import Phase, PhaseMonitor
from dexmo.plants.mujoco.stance import (
    PhysicsStance,
    _StabilizerLoop,
    balance_point,
    contact_points,
    control_period,
    stance_controller,
    stance_parts,
    surface_contacts,
    uses_moment_residual,
)
from dexmo.plants.mujoco.tracker import StanceHold, StanceTracker
from dexmo.ubot.physics import PARTS, UBotPhysics

STANDOFF = 0.03
"""How far (m) off the wall the approach first carries the knuckle, before it closes in along
the normal (a knuckle carried diagonally onto the wall would slide along it)."""

PRESS_S = 3.0
"""Longest the press may take to reach its load (s)."""

WALL_NORMAL_Z = 0.5
"""A contact whose normal's vertical component is under this is on a wall, not a floor."""


@dataclass
class Brace:
    """A knuckle on a wall: its side, where its ball touches the wall (world), the wall's
    normal into the robot, the press objective and its current depth (m inside the wall)."""

    side: str
    touch: np.ndarray
    normal: np.ndarray
    load: float = BRACE_LOAD
    depth: float = 0.0
    force: float = 0.0
    """The wall's normal force (N) on the knuckle when the press last regulated."""
    press: Controller = field(init=False)

    def __post_init__(self) -> None:
        self.press = press_controller(self.side, self.load)

    @property
    def reference(self) -> np.ndarray:
        """The knuckle's position reference, :attr:`depth` inside the wall."""
        return pressed_reference(self.touch, self.normal, self.depth)

    def regulate(self, physics: UBotPhysics, tracker: StanceTracker) -> bool:
        """One step of the press: the depth moves by the press's update for the measured
        normal force, and the tracker's target for the knuckle follows. Has the press reached
        its load? A press whose predicate reads converged because it stalled (no contact: the
        wall out of reach; the depth at its limit) has not."""
        force = self.force = wall_force(physics, self.side)
        out = self.press.step(force)
        loaded = abs(force - self.load) <= LOAD_TOLERANCE
        if not loaded:
            self.depth = min(MAX_PRESS, max(0.0, self.depth + float(out.delta_tau[0])))
        tracker.targets[self.side] = self.reference
        return loaded


def wall_force(physics: UBotPhysics, side: str) -> float:
    """Normal force (N) of the ``side`` knuckle's contacts with a wall (a ground surface whose
    normal is near horizontal, :data:`WALL_NORMAL_Z`)."""
    codes, _, normals, _, forces = physics.ground_contact_frames()
    part = f"{side}_knuckle"
    return float(
        sum(
            f
            for k, n, f in zip(codes.tolist(), normals, forces.tolist(), strict=True)
            if PARTS[k] == part and abs(float(n[2])) < WALL_NORMAL_Z
        )
    )


def braced_contacts(physics: UBotPhysics, stance: str, brace: Brace) -> list[SurfaceContact]:
    """The moment-residual stabilizer's contacts of a braced stance: the stance's floor
    supports and the brace, whose normal force the press bounds at its load (in weights)."""
    weight = physics.total_mass() * float(np.linalg.norm(physics.model.opt.gravity))
    contacts = []
    for c in surface_contacts(physics, (*stance_parts(stance), f"{brace.side}_knuckle")):
        if c.name == f"{brace.side}_knuckle":
            c = SurfaceContact(c.name, c.position, c.normal, c.friction, brace.load / weight)
        contacts.append(c)
    return contacts


def braced_balance_point(
    physics: UBotPhysics,
    stance: str,
    brace: Brace,
    margin: float,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
) -> np.ndarray:
    """The balance point the ``config``'s stabilizer registers for the braced stance: the point
    nearest the COM ``margin`` inside the moment-residual region of the floor supports and the
    brace, or, for the ZMP stabilizer, inside the support polygon with the brace's contact
    taken as a floor point (module docstring)."""
    if uses_moment_residual(physics, config):
        return balance_point(physics, braced_contacts(physics, stance, brace), margin)
    points = contact_points(physics, (*stance_parts(stance), f"{brace.side}_knuckle"))
    return registered_zmp(physics.sensors.com_ground(), points, margin)


def brace_endpoint(
    hold: StanceHold,
    side: str,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
    load: float = BRACE_LOAD,
) -> tuple[Phase, Brace | None]:
    """Carry the raised ``side`` knuckle to the wall and press it there with ``load`` N
    (module docstring): the phase, and the brace (None where there is no wall)."""
    physics = hold.physics
    name = f"brace {side} endpoint"
    face = physics.terrain.wall_face()
    if face is None:
        why = f"{name}: terrain {physics.terrain.spec} has no wall"
        return Phase(name, False, 0.0, note=why, failures=[why]), None
    point, normal = face
    start = physics.knuckle_position(side).copy()
    touch = brace_point(physics.sensors.com_ground(), point, normal, physics.params.knuckle_radius)
    brace = Brace(side, touch, normal, load)
    off = touch + STANDOFF * normal
    approach = [start, np.array([start[0], start[1], touch[2]]), off, touch]
    monitor, fall = move_knuckle(hold, side, approach, 0.0, name, config)
    failures = [] if fall is None else [fall]
    if fall is None:
        tracker = hold.tracker(config.stance_tilt)
        tracker.moving = {side}
        monitor = PhaseMonitor(physics, held=tuple(s for s in tracker.targets if s != side))
        loop = _PressLoop(tracker, brace, monitor, NearFallWatch(physics, config), config)
        end = run_stage(loop, loop.max_periods)
        if end.kind == "fault":
            failures.append(end.why)
        elif end.kind != "converged":
            failures.append(
                f"{name}: pressed {wall_force(physics, side):.0f} N of {load:.0f} N "
                f"in {PRESS_S:.0f} s"
            )
    force = wall_force(physics, side)
    note = f"pressing {force:.0f} N, {brace.depth * 100:.1f} cm deep"
    phase = endpoint_phase(physics, name, monitor, failures, note)
    return phase, brace


class _PressLoop:
    """The press's :class:`~dexmo.controllers.execution.StageLoop`: one press update per
    control period, the base still, until the load is reached or :data:`PRESS_S` passes."""

    def __init__(
        self,
        tracker: StanceTracker,
        brace: Brace,
        monitor: PhaseMonitor,
        watch: NearFallWatch,
        config: MuJoCoConfig,
    ) -> None:
        self.tracker, self.brace, self.monitor, self.watch = tracker, brace, monitor, watch
        self.period = config.control_period_steps
        self.max_periods = math.ceil(PRESS_S / (self.period * tracker.physics.timestep)) + 1

    def update(self) -> StageEnd | None:
        if self.brace.regulate(self.tracker.physics, self.tracker):
            return converged("pressed")
        if self.monitor.elapsed >= PRESS_S:
            return timed_out(f"{PRESS_S:.0f} s")
        return None

    def apply(self) -> str | None:
        self.tracker.move_base(0.0, 0.0)
        return control_period(self.tracker, self.monitor, self.watch, self.period)


class _BraceSlip:
    """The largest displacement (m, 3-D: along the wall too) of a braced knuckle since the
    hold began."""

    def __init__(self, physics: UBotPhysics, side: str) -> None:
        self.physics, self.side = physics, side
        self.anchor = physics.knuckle_position(side).copy()
        self.slip = 0.0

    def sample(self) -> None:
        moved = self.physics.knuckle_position(self.side) - self.anchor
        self.slip = max(self.slip, float(np.linalg.norm(moved)))


class _BracedLoop(_StabilizerLoop):
    """The braced stance's :class:`~dexmo.controllers.execution.StageLoop`: the stabilizer's
    loop (:class:`~dexmo.plants.mujoco.stance._StabilizerLoop`) until it converges, then the
    base stays and the hold runs ``hold_s``; every period the press regulates the brace."""

    def __init__(
        self,
        controller: Controller,
        context: PhysicsStance,
        tracker: StanceTracker,
        brace: Brace,
        monitor: PhaseMonitor,
        watch: NearFallWatch,
        config: MuJoCoConfig,
        max_time: float,
        hold_s: float,
    ) -> None:
        super().__init__(controller, context, tracker, monitor, watch, config, max_time)
        self.brace, self.hold_s = brace, hold_s
        dt = config.control_period_steps * tracker.physics.timestep
        self.max_periods = math.ceil((max_time + hold_s) / dt) + 2
        self.slip = _BraceSlip(tracker.physics, brace.side)
        self.converged_at: float | None = None
        self.forces: list[float] = []
        self.trace: list[tuple[float, float, float]] | None = None
        """Where asked for: per control period, (time s, brace force N, brace slide m)."""

    def update(self) -> StageEnd | None:
        physics, elapsed = self.tracker.physics, self.monitor.elapsed
        self.brace.regulate(physics, self.tracker)
        self.forces.append(self.brace.force)
        self.slip.sample()
        if self.trace is not None:
            self.trace.append((elapsed, self.forces[-1], self.slip.slip))
        if self.converged_at is None:
            end = super().update()  # sets the base step while the stabilizer runs
            if end is None or end.kind != "converged":
                return end
            self.converged_at = elapsed
            self.step = (0.0, 0.0)
        if elapsed - self.converged_at >= self.hold_s:
            return converged("held")
        return None


def hold_braced(
    hold: StanceHold,
    stance: str,
    brace: Brace,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
    hold_s: float = 5.0,
    max_time: float = 12.0,
    trace: list[tuple[float, float, float]] | None = None,
) -> Phase:
    """Register the braced stance's balance point (:func:`braced_balance_point`), stabilize to
    it and hold ``hold_s`` with the press running, then judge the braced stance (module
    docstring). ``stance`` is the stance of the floor
    supports (a tripod: ``right_tripod`` for a left brace). A ``trace`` list gets, per control
    period, (time s, brace force N, brace slide m)."""
    physics = hold.physics
    name = f"hold {stance.replace('_', ' ')} braced on the {brace.side} knuckle"
    try:
        zmp = braced_balance_point(physics, stance, brace, config.zmp_margin, config)
    except ValueError as exc:
        why = f"{name}: {exc}"
        return Phase(name, False, 0.0, note=why, failures=[why])
    tracker = hold.tracker(config.stance_tilt)
    brace.regulate(physics, tracker)  # the brace is held at its pressed reference, not where it is
    context = PhysicsStance(physics, zmp)
    controller = stance_controller(physics, stance, config)
    held = tuple(s for s in tracker.targets if s != brace.side)
    monitor = PhaseMonitor(physics, held=held)
    watch = NearFallWatch(physics, config)
    loop = _BracedLoop(
        controller, context, tracker, brace, monitor, watch, config, max_time, hold_s
    )
    loop.trace = trace
    end = run_stage(loop, loop.max_periods)
    failures = [] if end.kind == "converged" else [f"{name}: {end.why}"]
    failures += stance_failures(physics, stance, None, config)
    distance = float(np.linalg.norm(physics.sensors.com_ground() - zmp))
    if distance > config.allowable_distance:
        failures.append(
            f"{name}: COM {distance * 100:.1f} cm from its balance point "
            f"(allowed {config.allowable_distance * 100:.0f} cm)"
        )
    force = wall_force(physics, brace.side)
    if force < brace.load / 2:
        failures.append(f"{name}: the brace presses {force:.0f} N (load {brace.load:.0f} N)")
    if loop.slip.slip > SLIP_LIMIT:
        failures.append(
            f"{name}: the braced knuckle slid {loop.slip.slip * 100:.1f} cm on the wall "
            f"(limit {SLIP_LIMIT * 100:.0f} cm)"
        )
    failures = list(dict.fromkeys(failures + slip_failure(monitor.slip)))
    forces = loop.forces or [force]
    note = (
        f"brace {min(forces):.0f}-{max(forces):.0f} N, slid {loop.slip.slip * 100:.1f} cm; "
        f"COM {distance * 100:.1f} cm from its balance point"
    )
    return Phase(
        name,
        not failures,
        monitor.elapsed,
        theta1_error_rad=abs(physics.body_tilt() - config.stance_tilt),
        com_zmp_distance_m=distance,
        peak_torques_nm=monitor.peak_dict(),
        saturated_s=monitor.saturated_s,
        fell=physics.body_on_floor(),
        note="; ".join([*failures, note, watch.summary]).strip("; "),
        slip_m=max(monitor.slip, loop.slip.slip),
        failures=failures,
    )
