r"""Tripod excursions in physics (Sec. III-B): stabilize a tripod, raise the free endpoint,
replace it, and stabilize the quadruped again, on the MuJoCo uBot-5.

The stabilizer is the paper's: :math:`\phi_T = |\sigma_{com} - \sigma_{zmp}|^2` over
:math:`\tau = (y_z, \alpha)` with the Jacobian :math:`J_3`, the ZMP registered when the stabilizer
starts and held world-fixed (the paper's assumption), the COM measured.

**Which ZMP.** The stance's ZMP is taken with equal load shares over its support contacts (the
centroid of the measured contact points), as in the quasi-static plant. Using the measured-force
ZMP of the tripod's contacts as the reference instead (re-measured every control step) was tried:
with MuJoCo's rigid contacts the load split of a four-point stance is erratic and no tour
succeeded (0 of 10 seeds). The measured-force ZMP is still what the tour reports
(:meth:`dexmo.ubot.physics.UBotPhysics.zmp`). Its output moves a
*desired base pose*; the wheels track it (differential drive), and the arms hold the knuckles at
their world contacts by inverse kinematics of the desired pose ("a change in y_z can be translated
into position changes in each wheel and corresponding changes in each endpoint position").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.posture.wheels import WheelServo
from dexmo.ubot.mjcf import ARM_JOINTS
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.support import stability_margin

SIDES = ("left", "right")
CONTROL_PERIOD_STEPS = 10
MAX_BASE_SPEED = 0.05
"""Largest commanded base speed (m/s) and, in rad/s, turning rate of the stabilizer."""
MAX_TURN_RATE = 0.25
STABILIZER_TOLERANCE = 0.015
"""A stabilizer in physics has converged when |COM - ZMP| is below this (m)."""
LIMIT_MARGIN = 0.3
"""The arm IK keeps each joint this far (rad) inside its range where it can (below)."""
LIMIT_GAIN = 0.5
"""Fraction of the intrusion into the :data:`LIMIT_MARGIN` band that the IK's nullspace step
removes per control period. Without it the fourth arm DOF drifts freely: after the right tripod
the right elbow sat on its -0.3 rad stop, the IK asked for -1.3 rad, and the next quadruped
stabilization failed on 14 of 100 seeds (0 of those 100 with it; chosen on seeds 100-139 from
0.2 and 0.5)."""
IK_ITERATIONS = 20
IK_DAMPING = 1e-3
IK_TOLERANCE = 1e-5
"""The arm IK stops when each held knuckle is this close (m) to its target."""


@dataclass
class TripodPhase:
    name: str
    success: bool
    duration_s: float
    com_zmp_distance_m: float
    fell: bool
    note: str = ""
    peak_torques_nm: dict[str, float] = field(default_factory=dict)


def _track_peaks(physics: UBotPhysics, peaks: np.ndarray) -> None:
    np.maximum(peaks, np.abs(physics.data.actuator_force), out=peaks)


def _peak_dict(physics: UBotPhysics, peaks: np.ndarray) -> dict[str, float]:
    return {physics.model.actuator(i).name: float(v) for i, v in enumerate(peaks)}


class _BaseTracker:
    """Desired planar base pose -> wheel references and arm IK holding the knuckles."""

    def __init__(self, physics: UBotPhysics, tilt: float = math.pi / 6) -> None:
        self.physics = physics
        self.tilt = tilt
        m = physics.model
        self.scratch = mujoco.MjData(m)
        self.r = physics.params.wheel_radius
        self.track = physics.params.track_width
        self.wheels = WheelServo(physics)
        self.arm_q = {
            s: np.array([physics.joint_angle(f"{s}_{j}") for j in ARM_JOINTS]) for s in SIDES
        }
        self.arm_dofs = {
            s: [int(m.jnt_dofadr[m.joint(f"{s}_{j}").id]) for j in ARM_JOINTS] for s in SIDES
        }
        self.arm_qpos = {
            s: [int(m.jnt_qposadr[m.joint(f"{s}_{j}").id]) for j in ARM_JOINTS] for s in SIDES
        }
        self.site = {s: m.site(f"{s}_knuckle").id for s in SIDES}
        self._arm_qpos_idx = {s: np.array(self.arm_qpos[s]) for s in SIDES}
        self._arm_dof_idx = {s: np.array(self.arm_dofs[s]) for s in SIDES}
        self._jac = np.zeros((3, m.nv))
        self._damping = IK_DAMPING * np.eye(3)
        self._range = {s: m.jnt_range[[m.joint(f"{s}_{j}").id for j in ARM_JOINTS]] for s in SIDES}
        self.targets = {
            s: physics.knuckle_position(s)
            for s in SIDES
            if physics.support_forces().get(f"{s}_knuckle", 0) > 1.0
        }
        # axle-midpoint position of the free joint's origin, and heading
        self.desired = np.array([physics.data.qpos[0], physics.data.qpos[1], physics.heading()])

    def move_base(self, forward: float, turn: float) -> None:
        """Roll the desired base ``forward`` metres and turn it ``turn`` rad (ccw)."""
        half = self.track / 2.0
        self.wheels.ref["left"] += (forward - turn * half) / self.r
        self.wheels.ref["right"] += (forward + turn * half) / self.r
        h = self.desired[2]
        self.desired += np.array([forward * math.cos(h), forward * math.sin(h), turn])
        self._solve_arms()

    def _solve_arms(self) -> None:
        """IK: the arm angles that keep each held knuckle at its world point with the body at
        the desired pose (integrated from the commands, so measurement errors do not creep in)."""
        p, m, d = self.physics, self.physics.model, self.scratch
        d.qpos[:] = p.data.qpos
        d.qpos[0], d.qpos[1] = self.desired[0], self.desired[1]
        heading = float(self.desired[2])
        # the desired body: moved and turned, at the stance's body tilt (the arms hold it there)
        yaw = np.array([math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)])
        pitch = np.array([math.cos(self.tilt / 2), 0.0, math.sin(self.tilt / 2), 0.0])
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, yaw, pitch)
        d.qpos[3:7] = quat
        jac = self._jac
        for side, target in self.targets.items():
            adrs, dofs, site = self._arm_qpos_idx[side], self._arm_dof_idx[side], self.site[side]
            q = self.arm_q[side]
            lo, hi = self._range[side][:, 0], self._range[side][:, 1]
            d.qpos[adrs] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, jac, None, site)
            j = jac[:, dofs]
            # joint-limit avoidance in the nullspace of the knuckle task: the arm's fourth DOF
            # moves joints out of the LIMIT_MARGIN band without moving the knuckle (to first
            # order); the Newton steps below then stay inside the joint ranges
            pinv = j.T @ np.linalg.inv(j @ j.T + self._damping)
            inner_lo, inner_hi = lo + LIMIT_MARGIN, hi - LIMIT_MARGIN
            bias = LIMIT_GAIN * (np.maximum(0.0, inner_lo - q) - np.maximum(0.0, q - inner_hi))
            d.qpos[adrs] = np.clip(q + bias - pinv @ (j @ bias), lo, hi)
            for _ in range(IK_ITERATIONS):
                mujoco.mj_kinematics(m, d)
                error = target - d.site_xpos[site]
                if float(error @ error) < IK_TOLERANCE**2:
                    break
                mujoco.mj_comPos(m, d)  # Jacobians need com-based quantities, not just poses
                mujoco.mj_jacSite(m, d, jac, None, site)
                j = jac[:, dofs]
                # damped least squares, dq = J^T (J J^T + lambda I)^-1 e, the 3 x 3 system solved
                # by MuJoCo's Cholesky (no NumPy linalg call overhead)
                a = j @ j.T + self._damping
                mujoco.mju_cholFactor(a, 0.0)
                y = np.empty(3)
                mujoco.mju_cholSolve(y, a, error)
                d.qpos[adrs] = np.clip(d.qpos[adrs] + j.T @ y, lo, hi)
            self.arm_q[side] = d.qpos[adrs].copy()

    def command(self) -> None:
        p = self.physics
        for side, q in self.arm_q.items():
            for joint, value in zip(ARM_JOINTS, q, strict=True):
                p.set_control(f"{side}_{joint}", float(value))

    def wheel_pd(self) -> None:
        self.wheels.apply()

    def advance(self, peaks: np.ndarray) -> None:
        """One physics step with the wheel servo, recording peak actuator torques."""
        self.wheel_pd()
        self.physics.step()
        _track_peaks(self.physics, peaks)

    def run(self, seconds: float) -> None:
        self.command()
        for _ in range(int(seconds / self.physics.timestep)):
            self.wheel_pd()
            self.physics.step()


SUPPORT = {
    "quadruped": ("left_knuckle", "right_knuckle"),
    "left_tripod": ("left_knuckle",),
    "right_tripod": ("right_knuckle",),
}


def _contact_points(physics: UBotPhysics, knuckles: tuple[str, ...]) -> list[np.ndarray]:
    from dexmo.ubot.physics import PARTS

    parts, positions, forces = physics.contact_arrays()
    wanted = {"left_wheel", "right_wheel", *knuckles}
    points: dict[str, list[np.ndarray]] = {}
    for k, pos, f in zip(parts, positions, forces, strict=True):
        if PARTS[k] in wanted and f > 1e-6:
            points.setdefault(PARTS[k], []).append(pos[:2])
    # one point per supporting part (a wheel touches the floor at several contact points)
    return [np.mean(p, axis=0) for p in points.values()]


def stabilize(physics: UBotPhysics, stance: str, max_time: float = 12.0) -> TripodPhase:
    """Run the stance's stabilizer until |COM - ZMP| < tolerance (or time out)."""
    contacts = _contact_points(physics, SUPPORT[stance])
    zmp = np.mean(contacts, axis=0)  # equal load shares over the stance's contacts, world-fixed
    tracker = _BaseTracker(physics)
    base = ControlResource("base", ("y_z", "alpha"))

    def com_base(p: UBotPhysics) -> np.ndarray:
        return _to_base(p, p.com_ground())

    def zmp_base(p: UBotPhysics) -> np.ndarray:
        return _to_base(p, zmp)

    def zmp_sensitivity(p: UBotPhysics) -> np.ndarray:
        z = zmp_base(p)
        rho, alpha = math.hypot(z[0], z[1]), math.atan2(z[1], z[0])
        return np.array([[0.0, -rho * math.sin(alpha)], [1.0, rho * math.cos(alpha)]])

    controller = Controller(
        f"stabilize_{stance}",
        QuadraticPotential(),
        SensorResource("com", 2, com_base, {"base": lambda p: np.zeros((2, 2))}),
        base,
        SensorResource("zmp", 2, zmp_base, {"base": zmp_sensitivity}),
        gain=0.5,
        predicate=ConvergencePredicate(phi_tolerance=STABILIZER_TOLERANCE**2, rate_tolerance=0.0),
    )
    start = physics.time
    dt = CONTROL_PERIOD_STEPS * physics.timestep
    fell = False
    peaks = np.zeros(physics.model.nu)
    while physics.time - start < max_time:
        out = controller.step(physics)
        if controller.predicate.converged:
            break
        dy, dalpha = out.delta_tau
        scale = max(abs(dy) / (MAX_BASE_SPEED * dt), abs(dalpha) / (MAX_TURN_RATE * dt), 1.0)
        tracker.move_base(-dy / scale, -dalpha / scale)
        tracker.command()
        for _ in range(CONTROL_PERIOD_STEPS):
            tracker.advance(peaks)
        if physics.body_on_floor():
            fell = True
            break
    tracker.run(0.3)
    error = float(np.linalg.norm(physics.com_ground() - zmp))
    return TripodPhase(
        f"stabilize {stance.replace('_', ' ')}",
        controller.predicate.converged and not fell,
        physics.time - start,
        error,
        fell,
        peak_torques_nm=_peak_dict(physics, peaks),
    )


def _to_base(physics: UBotPhysics, point: np.ndarray) -> np.ndarray:
    """World ground point -> base frame (x right, y forward) about the axle midpoint."""
    h = physics.heading()
    d = point - physics.axle_position()[:2]
    forward = np.array([math.cos(h), math.sin(h)])
    right = np.array([math.sin(h), -math.cos(h)])
    return np.array([d @ right, d @ forward])


LIFT = 0.08
"""How high (m) a raised knuckle is lifted above the floor contact."""

HOLD_S = 1.0
"""How long a raised endpoint is held up before it is replaced."""

MOVE_S = 0.6
"""Duration of a knuckle's lift or descent (s)."""


def _knuckle_move(
    physics: UBotPhysics, side: str, rise: float, hold: float, name: str
) -> TripodPhase:
    """Move the ``side`` knuckle straight up by ``rise`` m (down if negative) by inverse
    kinematics, then hold ``hold`` s, while the other knuckles stay at their contacts."""
    tracker = _BaseTracker(physics)
    start_point = physics.knuckle_position(side)
    start = physics.time
    fell = False
    peaks = np.zeros(physics.model.nu)
    move = int(MOVE_S / physics.timestep)
    for k in range(move + int(hold / physics.timestep)):
        if k % CONTROL_PERIOD_STEPS == 0:
            a = min(1.0, (k + CONTROL_PERIOD_STEPS) / move)
            tracker.targets[side] = start_point + np.array(
                [0.0, 0.0, rise * (0.5 - 0.5 * math.cos(math.pi * a))]
            )
            tracker.move_base(0.0, 0.0)
            tracker.command()
        tracker.advance(peaks)
        if physics.body_on_floor():
            fell = True
            break
    zmp = physics.zmp()
    distance = float("nan") if zmp is None else float(np.linalg.norm(physics.com_ground() - zmp))
    return TripodPhase(
        name,
        not fell,
        physics.time - start,
        distance,
        fell,
        peak_torques_nm=_peak_dict(physics, peaks),
    )


def raise_endpoint(physics: UBotPhysics, side: str, hold: float = HOLD_S) -> TripodPhase:
    """Lift the ``side`` knuckle off the floor, guarded by the remaining support polygon."""
    others = _contact_points(physics, tuple(f"{s}_knuckle" for s in SIDES if s != side))
    margin = stability_margin(physics.com_ground(), others)
    name = f"raise {side} endpoint"
    if margin < 0.0:
        return TripodPhase(
            name,
            False,
            0.0,
            float("nan"),
            False,
            f"refused: COM {-margin * 100:.1f} cm outside the remaining support",
        )
    phase = _knuckle_move(physics, side, LIFT, hold, name)
    height = float(physics.knuckle_position(side)[2])
    phase.success = phase.success and height > physics.params.knuckle_radius + 0.02
    phase.note = f"support margin {margin * 100:.1f} cm; knuckle centre {height:.3f} m up"
    return phase


def place_endpoint(physics: UBotPhysics, side: str) -> TripodPhase:
    """Put the raised ``side`` knuckle back on the floor."""
    drop = float(physics.knuckle_position(side)[2]) - physics.params.knuckle_radius
    # aim 5 mm below the floor so that the knuckle takes load again
    phase = _knuckle_move(physics, side, -(drop + 0.005), 0.3, f"place {side} endpoint")
    phase.success = phase.success and physics.support_forces().get(f"{side}_knuckle", 0.0) > 1.0
    return phase
