r"""Stance stabilization on the MuJoCo uBot-5 (Sec. III-B): controllers 1-3 of Table I in physics.

The stabilizer is :func:`dexmo.controllers.stance_stabilizer`, the one the quasi-static plant
runs: :math:`\phi_T = |\sigma_{com} - \sigma_{zmp}|^2` over :math:`\tau = (y_z, \alpha)` with the
Jacobian :math:`J_3`, the ZMP registered when the stabilizer starts and held world-fixed (the
paper's assumption), the COM measured. Its output moves a desired base pose that a
:class:`~dexmo.plants.mujoco.tracker.StanceTracker` realizes with the wheels and arms.

**Which ZMP.** The ZMP is registered by :func:`dexmo.controllers.registered_zmp`, the rule the
quasi-static plant uses, on the measured contact points. The postural tour takes it with equal
load shares over the stance's contacts (their centroid, ``margin`` None); the knuckle-walking
:class:`~dexmo.plants.mujoco.plant.MuJoCoPlant` takes the point nearest the COM
``MuJoCoConfig.zmp_margin`` (4 cm) inside the stance's polygon. Using the measured-force
ZMP of the tripod's contacts as the reference instead (re-measured every control step) was tried:
with MuJoCo's rigid contacts the load split of a four-point stance is erratic and no tour
succeeded (0 of 10 seeds). The measured-force ZMP is still what the tour reports
(:meth:`dexmo.ubot.physics.UBotPhysics.zmp`).
"""

from __future__ import annotations

import math

import numpy as np

from dexmo.basis import Controller
from dexmo.controllers import (
    SurfaceContact,
    limited_base_step,
    moment_residual_stabilizer,
    registered_balance_point,
    registered_zmp,
    runs_moment_residual,
    stance_stabilizer,
    to_base,
)
from dexmo.controllers.execution import StageEnd, converged, run_stage, timed_out
from dexmo.knuckle.vocabulary import SIDES, STANCE_SIDES
from dexmo.plants.mujoco.checks import (
    NearFallWatch,
    slip_failure,
    stance_failures,
)
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.phase import Phase, PhaseMonitor
from dexmo.plants.mujoco.tracker import StanceHold, StanceTracker
from dexmo.ubot.physics import PARTS, UBotPhysics
from dexmo.ubot.support import to_floor

SETTLE_S = 0.3
"""How long a converged stabilizer holds its stance before the phase ends (s), at most
(:func:`stabilize`'s ``rest``)."""


REST_SPEEDS = (0.005, 0.02, 0.05)
"""Speeds (base m/s, base rad/s, joint rad/s) below which :func:`at_rest` was tried as the end
of a stabilizer's hold (:attr:`~dexmo.plants.mujoco.config.MuJoCoConfig.settle_rest`): chosen
once from the speeds at the end of the fixed holds (median after a stabilizer that converged
at once: 1 mm/s, 0.006 rad/s, 0.02 rad/s), not tuned on learning."""


def at_rest(physics: UBotPhysics, speeds: tuple[float, float, float]) -> bool:
    """Whether every speed of the robot is below ``speeds``: the base's linear (m/s) and
    angular (rad/s) velocity components, and every joint's (rad/s, the wheels' included)."""
    v = physics.data.qvel
    linear, angular, joints = speeds
    return bool(
        np.abs(v[:3]).max() < linear
        and np.abs(v[3:6]).max() < angular
        and np.abs(v[6:]).max() < joints
    )


def contact_points(physics: UBotPhysics, parts: tuple[str, ...]) -> list[np.ndarray]:
    """One floor point per loaded part of ``parts`` (the mean of its contact points: a wheel
    touches the floor at several), in the order the parts first appear among the contacts.

    The means are summed in Python floats, row after row, and divided by the count: the
    roundings of ``np.mean(points, axis=0)``, without its cost (a motion asks every control
    period; tested equal)."""
    codes, positions, forces = physics.contact_arrays()
    sums: dict[str, list[float]] = {}
    for k, (x, y, _), f in zip(codes.tolist(), positions.tolist(), forces.tolist(), strict=True):
        part = PARTS[k]
        if part in parts and f > 1e-6:
            total = sums.get(part)
            if total is None:
                sums[part] = [x, y, 1.0]
            else:
                total[0] += x
                total[1] += y
                total[2] += 1.0
    return [np.array([x / n, y / n]) for x, y, n in sums.values()]


def stance_parts(stance: str) -> tuple[str, ...]:
    """The support parts of ``stance``: both wheels and its knuckles."""
    return ("left_wheel", "right_wheel", *(f"{s}_knuckle" for s in STANCE_SIDES[stance]))


def stance_zmp(
    physics: UBotPhysics,
    stance: str,
    margin: float | None = None,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
) -> np.ndarray:
    """The ZMP a stabilizer registers (world floor point), by
    :func:`dexmo.controllers.registered_zmp`: with ``margin`` None (the tour) equal load shares
    over the stance's contacts (module docstring); with a margin, as in the quasi-static plant,
    the point nearest the COM that far inside the stance's polygon (the knuckle-walking plant).
    Where ``config`` runs the moment-residual stabilizer (:func:`uses_moment_residual`) and
    a margin is given, the balance point of :func:`stance_balance_point` instead."""
    if margin is not None and uses_moment_residual(physics, config):
        return stance_balance_point(physics, stance, margin)
    points = contact_points(physics, stance_parts(stance))
    return registered_zmp(physics.sensors.com_ground(), points, margin)


def uses_moment_residual(physics: UBotPhysics, config: MuJoCoConfig) -> bool:
    """Does ``config`` stabilize stances by their moment residual on this robot's terrain
    (:attr:`~dexmo.plants.mujoco.config.MuJoCoConfig.stabilizer`)?"""
    return runs_moment_residual(config.stabilizer, physics.terrain.flat)


def surface_contacts(physics: UBotPhysics, parts: tuple[str, ...]) -> list[SurfaceContact]:
    """One :class:`~dexmo.controllers.moment_residual.SurfaceContact` per loaded part of
    ``parts`` (the mean of its contacts' points and normals), in the gravity frame
    (:meth:`~dexmo.ubot.physics.UBotPhysics.gravity_frame`)."""
    codes, positions, normals, friction, forces = physics.ground_contact_frames()
    rotation = physics.gravity_frame()
    contacts = []
    for part in parts:
        rows = [i for i, k in enumerate(codes.tolist()) if PARTS[k] == part and forces[i] > 1e-6]
        if rows:
            normal = normals[rows].mean(axis=0)
            contacts.append(
                SurfaceContact(
                    part,
                    rotation @ positions[rows].mean(axis=0),
                    rotation @ normal,
                    float(friction[rows].mean()),
                )
            )
    return contacts


def stance_balance_point(physics: UBotPhysics, stance: str, margin: float) -> np.ndarray:
    """The moment-residual stabilizer's registered balance point, as a world floor point: the
    point nearest the COM ``margin`` inside the region where the stance's contacts hold the
    robot (:func:`balance_point`)."""
    return balance_point(physics, surface_contacts(physics, stance_parts(stance)), margin)


def balance_point(
    physics: UBotPhysics, contacts: list[SurfaceContact], margin: float
) -> np.ndarray:
    """The point nearest the COM ``margin`` inside the region where ``contacts`` (gravity frame,
    :func:`surface_contacts`) hold the robot
    (:func:`~dexmo.controllers.moment_residual.registered_balance_point`), as a world floor
    point: carried along gravity down to the floor."""
    rotation = physics.gravity_frame()
    com = rotation @ physics.com()
    return to_floor(registered_balance_point(com[:2], contacts, margin), rotation)


def stance_controller(
    physics: UBotPhysics, stance: str, config: MuJoCoConfig = DEFAULT_MUJOCO
) -> Controller:
    """The stance's stabilizer that ``config`` runs on this robot: Table I's ZMP stabilizer, or
    the moment-residual one (:func:`uses_moment_residual`)."""
    tolerance, gain = config.stabilizer_tolerance, config.stabilizer_gain
    if uses_moment_residual(physics, config):
        return moment_residual_stabilizer(stance, tolerance, gain)
    return stance_stabilizer(stance, tolerance, gain)


def loaded_knuckles(physics: UBotPhysics, config: MuJoCoConfig = DEFAULT_MUJOCO) -> tuple[str, ...]:
    forces = physics.sensors.support_forces()
    return tuple(s for s in SIDES if forces.get(f"{s}_knuckle", 0.0) > config.support_load)


class PhysicsStance:
    """The :class:`~dexmo.controllers.context.StanceContext` of the MuJoCo robot: the measured
    COM and a registered world ZMP, both in the current base frame."""

    def __init__(self, physics: UBotPhysics, zmp: np.ndarray) -> None:
        self.physics = physics
        self.zmp = np.asarray(zmp, dtype=float)

    def com_base(self) -> np.ndarray:
        return to_base(self.physics.sensors.com_ground(), *self.physics.base_frame())

    def zmp_base(self) -> np.ndarray:
        return to_base(self.zmp, *self.physics.base_frame())


def control_period(
    tracker: StanceTracker, monitor: PhaseMonitor, watch: NearFallWatch, steps: int
) -> str | None:
    """Send the tracker's references and run one control period of ``steps`` physics steps;
    the near-fall it ends in, if any."""
    tracker.command()
    tracker.advance(monitor, steps)
    monitor.sample_slip()
    return watch.check()


class _StabilizerLoop:
    """The stabilizer's :class:`~dexmo.controllers.execution.StageLoop` in physics: its update
    moves the desired base, which the tracker realizes for one control period."""

    def __init__(
        self,
        controller: Controller,
        context: PhysicsStance,
        tracker: StanceTracker,
        monitor: PhaseMonitor,
        watch: NearFallWatch,
        config: MuJoCoConfig,
        max_time: float,
    ) -> None:
        self.controller, self.context, self.tracker = controller, context, tracker
        self.monitor, self.watch, self.config, self.max_time = monitor, watch, config, max_time
        dt = config.control_period_steps * tracker.physics.timestep
        self.max_forward, self.max_turn = config.max_base_speed * dt, config.max_turn_rate * dt
        self.max_periods = math.ceil(max_time / dt) + 1
        self.step = (0.0, 0.0)

    def update(self) -> StageEnd | None:
        if self.monitor.elapsed >= self.max_time:
            return timed_out(f"{self.max_time:.0f} s")
        out = self.controller.step(self.context)
        if self.controller.predicate.converged:
            return converged()
        self.step = limited_base_step(out.delta_tau, self.max_forward, self.max_turn)
        return None

    def apply(self) -> str | None:
        self.tracker.move_base(*self.step)
        return control_period(
            self.tracker, self.monitor, self.watch, self.config.control_period_steps
        )


def stabilize(
    hold: StanceHold,
    stance: str,
    max_time: float = 12.0,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
    zmp: np.ndarray | None = None,
    settle_s: float = SETTLE_S,
    rest: tuple[float, float, float] | None = None,
) -> Phase:
    """Run the stance's stabilizer until |COM - ZMP| < ``config.stabilizer_tolerance`` (or
    ``max_time`` passes), hold it ``settle_s`` (with ``rest``, :func:`at_rest`'s speeds: only
    until the robot is at rest, at most ``settle_s``), and check that the stance holds. ``zmp`` is
    the stance's registered world ZMP; by default it is registered now (:func:`stance_zmp`).
    ``hold`` is the robot's :class:`~dexmo.plants.mujoco.tracker.StanceHold`."""
    physics = hold.physics
    zmp = stance_zmp(physics, stance) if zmp is None else np.asarray(zmp, dtype=float)
    context = PhysicsStance(physics, zmp)
    controller = stance_controller(physics, stance, config)
    tracker = hold.tracker(config.stance_tilt)
    monitor = PhaseMonitor(physics, held=tuple(tracker.targets))
    watch = NearFallWatch(physics, config)
    loop = _StabilizerLoop(controller, context, tracker, monitor, watch, config, max_time)
    end = run_stage(loop, loop.max_periods)
    fall = end.why if end.kind == "fault" else None
    if fall is None:
        tracker.command()
        steps = int(settle_s / physics.timestep)
        if rest is None:
            tracker.advance(monitor, steps)
        else:  # hold a control period at a time, until the robot is at rest
            period = config.control_period_steps
            for done in range(0, steps, period):
                tracker.advance(monitor, min(period, steps - done))
                if at_rest(physics, rest):
                    break
        monitor.sample_slip()
    failures = (
        []
        if controller.predicate.converged
        else [f"stabilize_{stance} did not converge in {max_time:.0f} s"]
    )
    if fall is not None:
        failures.append(fall)
    failures += stance_failures(physics, stance, zmp, config) + slip_failure(monitor.slip)
    failures = list(dict.fromkeys(failures))
    return Phase(
        f"stabilize {stance.replace('_', ' ')}",
        not failures,
        monitor.elapsed,
        theta1_error_rad=abs(physics.body_tilt() - config.stance_tilt),
        com_zmp_distance_m=float(np.linalg.norm(physics.com_ground() - zmp)),
        peak_torques_nm=monitor.peak_dict(),
        saturated_s=monitor.saturated_s,
        fell=physics.body_on_floor(),
        note="; ".join([*failures, watch.summary]).strip("; "),
        slip_m=monitor.slip,
        failures=failures,
    )
