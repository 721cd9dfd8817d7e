"""Stance tracking on the MuJoCo uBot-5: the base moves, the knuckles stay put.

A postural controller (a stabilizer, a motion) commands the base; :class:`StanceTracker` turns
that into wheel position references (differential drive) and arm joint references that keep
every loaded knuckle at its world contact, by damped least-squares inverse kinematics of the
desired body pose with joint-limit avoidance in the arm's nullspace.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from functools import partial

import mujoco
import numpy as np

from dexmo.controllers import manipulability_gradient
from dexmo.knuckle.vocabulary import SIDES
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO
from dexmo.plants.mujoco.phase import PhaseMonitor
from dexmo.plants.mujoco.wheels import WheelServo
from dexmo.ubot.mjcf import ARM_JOINTS
from dexmo.ubot.physics import UBotPhysics

LIMIT_MARGIN = 0.3
"""The arm IK keeps each joint this far (rad) inside its range where it can (below)."""
LIMIT_GAIN = 0.5
"""Fraction of the intrusion into the :data:`LIMIT_MARGIN` band that the IK's nullspace step
removes per control period. Without it the fourth arm DOF drifts freely: after the right tripod
the right elbow sat on its -0.3 rad stop, the IK asked for -1.3 rad, and the next quadruped
stabilization failed on 14 of 100 seeds (0 of those 100 with it; chosen on seeds 100-139 from
0.2 and 0.5)."""
SAG_GAIN = 0.1
"""Sag compensation: while one arm alone holds its knuckle (a tripod), its references gain
this fraction of the measured joint error (IK solution minus measured angle) per control period,
an integral action that removes the position servos' steady deflection under load. Without it
the stance arm of a tripod gave way when the other knuckle was raised: the body pitched 0.026
rad nose-down and the COM moved 0.5 cm forward, out of the stance's 3 cm allowance. With it,
0.005 rad and 0.2 cm (seed 0). Not applied while two arms share the load: against the floor the
two would fight (a knuckle slid 7 cm in the tour's quadruped)."""
SAG_LIMIT = 0.15
"""Largest sag compensation of a joint (rad)."""
SAG_DECAY = 0.05
"""Fraction of the sag compensation released per control period while it is not applied."""
IK_ITERATIONS = 20
IK_DAMPING = 1e-3
IK_TOLERANCE = 1e-5
"""The arm IK stops when each held knuckle is this close (m) to its target."""


@dataclass
class _References:
    """What a tracker last commanded, and the simulation time it commanded it at."""

    time: float
    wheels: dict[str, float]
    desired: np.ndarray
    arm_q: dict[str, np.ndarray]
    targets: dict[str, np.ndarray]
    sag: dict[str, np.ndarray]

    def copy(self) -> _References:
        return _References(
            self.time,
            dict(self.wheels),
            self.desired.copy(),
            {s: q.copy() for s, q in self.arm_q.items()},
            {s: t.copy() for s, t in self.targets.items()},
            {s: o.copy() for s, o in self.sag.items()},
        )


def _span(indices: list[int]) -> slice | np.ndarray:
    """``indices`` as a slice when they are consecutive (a view, cheaper to read and write than
    fancy indexing), else as an index array."""
    if indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return np.array(indices)


@dataclass(frozen=True)
class _ArmLayout:
    """What every tracker of one simulated robot needs of its model, looked up once: the arms'
    qpos, dof and actuator indices, their joint ranges and :data:`LIMIT_MARGIN` bands, and the
    scratch data the IK poses the desired body in. The trackers of a robot run one after
    another, and each solve writes the scratch's whole qpos before it reads anything, so they
    share one (an ``MjData`` costs more to make than a control period's IK)."""

    model: mujoco.MjModel
    scratch: mujoco.MjData
    qpos_index: dict[str, slice | np.ndarray]
    dof_index: dict[str, slice | np.ndarray]
    actuator_index: dict[str, slice | np.ndarray]
    site: dict[str, int]
    trunk_qpos: int
    trunk_ctrl: int
    bounds: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
    """Per arm: the joint ranges' lower and upper ends and the band's inner edges."""
    band: dict[str, tuple[list[float], list[float]]]
    """The band's inner edges as Python floats, for a scalar test."""
    limits: dict[str, tuple[list[float], list[float]]]
    """The joint ranges' ends as Python floats."""

    @classmethod
    def of(cls, model: mujoco.MjModel) -> _ArmLayout:
        joints = {s: [model.joint(f"{s}_{j}").id for j in ARM_JOINTS] for s in SIDES}
        ranges = {s: model.jnt_range[ids] for s, ids in joints.items()}
        bounds = {
            s: (r[:, 0].copy(), r[:, 1].copy(), r[:, 0] + LIMIT_MARGIN, r[:, 1] - LIMIT_MARGIN)
            for s, r in ranges.items()
        }
        return cls(
            model,
            mujoco.MjData(model),
            {s: _span([int(model.jnt_qposadr[i]) for i in ids]) for s, ids in joints.items()},
            {s: _span([int(model.jnt_dofadr[i]) for i in ids]) for s, ids in joints.items()},
            {s: _span([model.actuator(f"{s}_{j}").id for j in ARM_JOINTS]) for s in SIDES},
            {s: model.site(f"{s}_knuckle").id for s in SIDES},
            int(model.jnt_qposadr[model.joint("trunk_rotation").id]),
            int(model.actuator("trunk_rotation").id),
            bounds,
            {s: (b[2].tolist(), b[3].tolist()) for s, b in bounds.items()},
            {s: (b[0].tolist(), b[1].tolist()) for s, b in bounds.items()},
        )


class StanceHold:
    """One simulated robot as its stance trackers see it: its arms' model layout, looked up
    once, and the servo references the last tracker left, which the next one takes over
    (:class:`StanceTracker`). Whoever runs the robot's controllers one after another (a plant,
    the postural tour) owns one per robot; nothing is kept in module state."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.layout = _ArmLayout.of(physics.model)
        self.references: _References | None = None
        """What the tracker that stepped the robot last commanded, and when."""

    def tracker(self, tilt: float = DEFAULT_MUJOCO.stance_tilt) -> StanceTracker:
        """A tracker of this robot's stance at body tilt ``tilt``."""
        return StanceTracker(self, tilt)

    def save(self) -> _References | None:
        """A copy of the last tracker's references, to be restored with a MuJoCo state snapshot
        (:meth:`restore`), so that a reset robot's next tracker starts as it did the first
        time."""
        return None if self.references is None else self.references.copy()

    def restore(self, saved: _References | None) -> None:
        """Put back references saved by :meth:`save` (after restoring the state)."""
        self.references = None if saved is None else saved.copy()


class StanceTracker:
    """A desired planar base pose -> wheel references, and arm IK that holds the loaded knuckles
    at their world contacts ("a change in y_z can be translated into position changes in each
    wheel and corresponding changes in each endpoint position", Sec. III-B).

    The desired pose is integrated from the commands, not reset to the measured pose: the arms'
    position servos hold the body against gravity through the offset between their references
    and the measured joints, and an IK solved at the measured pose would remove it (tried: the
    body sags and every tour fails). The IK keeps the body at the stance tilt for the same
    reason. What keeps the integration honest is the IK's joint-limit avoidance (below).

    For the same reason a tracker that takes over from the one that stepped the robot last (the
    next controller of an action, the next action) starts from its references, not from the
    measured wheel and joint angles: restarting from the measurement drops the servos' holding
    torques at once, and in a tripod the robot rocked onto its raised side (a wheel off the
    floor, the heading 0.08 rad off) at the start of every place. After anything else has
    stepped the robot, a tracker starts from the measurement."""

    def __init__(self, hold: StanceHold, tilt: float = DEFAULT_MUJOCO.stance_tilt) -> None:
        physics = self.physics = hold.physics
        self.tilt = tilt
        layout = hold.layout
        self.scratch = layout.scratch
        self.r = physics.params.wheel_radius
        self.track = physics.params.track_width
        self.wheels = WheelServo(physics)
        self.arm_q = {s: physics.data.qpos[layout.qpos_index[s]].copy() for s in SIDES}
        self.site = layout.site
        self._layout = layout
        self._jac = np.zeros((3, physics.model.nv))
        self._damping = IK_DAMPING * np.eye(3)
        self._y = np.empty(3)
        self._yaw = np.zeros(4)
        self._pitch = np.zeros(4)
        self._solved: dict[str, bytes] = {}
        self.sag: dict[str, np.ndarray] = {}
        self.moving: set[str] = set()
        """Arms whose knuckle target a controller moves (raise, place): not holding a contact."""
        self.maximize_manipulability: dict[str, float] = {}
        """Per arm, the gain of the raise controller's nullspace objective (empty: none)."""
        self.targets = {
            s: physics.knuckle_position(s)
            for s in SIDES
            if physics.support_forces().get(f"{s}_knuckle", 0) > DEFAULT_MUJOCO.support_load
        }
        # axle-midpoint position of the free joint's origin, and heading
        self.desired = np.array([physics.data.qpos[0], physics.data.qpos[1], physics.heading()])
        last = hold.references
        if last is not None and last.time == physics.data.time:
            self.wheels.ref = dict(last.wheels)
            self.desired = last.desired.copy()
            self.arm_q = {s: q.copy() for s, q in last.arm_q.items()}
            self.sag = {s: o.copy() for s, o in last.sag.items()}
            for side in self.targets:
                if side in last.targets:
                    self.targets[side] = last.targets[side].copy()
        # this tracker's live references, left for the one that takes over (class docstring)
        now = float(physics.data.time)
        self._references = _References(
            now, self.wheels.ref, self.desired, self.arm_q, self.targets, self.sag
        )
        hold.references = self._references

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
        p, m, d, layout = self.physics, self.physics.model, self.scratch, self._layout
        d.qpos[:] = p.data.qpos
        d.qpos[0], d.qpos[1] = self.desired[0], self.desired[1]
        # the trunk at its reference, not its measured twist: following the twist that a
        # one-arm stance's yaw torque gives the trunk (0.17 rad on the old 10 N m drive) made the
        # stance arm's references jump 0.7 rad when the carried knuckle landed
        d.qpos[layout.trunk_qpos] = p.data.ctrl[layout.trunk_ctrl]
        heading = float(self.desired[2])
        # the desired body: moved and turned, at the stance's body tilt (the arms hold it there)
        yaw, pitch = self._yaw, self._pitch
        yaw[0], yaw[3] = math.cos(heading / 2), math.sin(heading / 2)
        pitch[0], pitch[2] = math.cos(self.tilt / 2), math.sin(self.tilt / 2)
        mujoco.mju_mulQuat(d.qpos[3:7], yaw, pitch)
        jac, qpos, site_xpos = self._jac, d.qpos, d.site_xpos
        kinematics, com_pos, jac_site = mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_jacSite
        maximum, minimum, tolerance = np.maximum, np.minimum, IK_TOLERANCE**2
        for side, target in self.targets.items():
            key = self.desired.tobytes() + target.tobytes()  # the exact values, cheaply
            if side not in self.maximize_manipulability and self._solved.get(side) == key:
                continue  # nothing moved: keep the references, without nullspace drift
            self._solved[side] = key
            adrs, dofs, site = layout.qpos_index[side], layout.dof_index[side], self.site[side]
            q = self.arm_q[side]
            lo, hi, inner_lo, inner_hi = layout.bounds[side]
            qpos[adrs] = q
            # joint-limit avoidance in the nullspace of the knuckle task: the arm's fourth DOF
            # moves joints out of the LIMIT_MARGIN band without moving the knuckle (to first
            # order); the Newton steps below then stay inside the joint ranges. Most periods
            # no joint is in the band: a scalar test first, then the bias only if one is
            bias = None
            band_lo, band_hi = layout.band[side]
            q_list = q.tolist()
            if any(map(operator.lt, q_list, band_lo)) or any(map(operator.gt, q_list, band_hi)):
                bias = LIMIT_GAIN * (maximum(0.0, inner_lo - q) - maximum(0.0, q - inner_hi))
            gain = self.maximize_manipulability.get(side)
            if gain is not None:
                ascent = gain * manipulability_gradient(partial(self._jacobian, side), q)
                bias = ascent if bias is None else bias + ascent
            if bias is not None and bias.any():
                j = self._jacobian(side, q)
                qpos[adrs] = minimum(maximum(q + bias - j.T @ self._solve(j, j @ bias), lo), hi)
            knuckle = site_xpos[site]  # a view: each mj_kinematics refreshes it
            for _ in range(IK_ITERATIONS):
                kinematics(m, d)
                error = target - knuckle
                # |error|^2 in Python floats (a BLAS dot costs 2 us here); its rounding can
                # differ from the dot's in the last bit, which moves the stop by that much
                ex, ey, ez = error.tolist()
                if ex * ex + ey * ey + ez * ez < tolerance:
                    break
                # a Newton step, the Jacobian at this iterate. The arm is redundant (4 joints, a
                # 3-D knuckle), so the iteration decides which solution it ends at: keeping the
                # first Jacobian for the whole solve (a chord method) was faster, but its
                # postures made a rotate gait's raise fall in physics (README, on-line learning)
                com_pos(m, d)  # Jacobians need com-based quantities, not just poses
                jac_site(m, d, jac, None, site)
                j = jac[:, dofs]
                # damped least squares, dq = J^T (J J^T + lambda I)^-1 e, clipped in place
                step = qpos[adrs] + j.T @ self._solve(j, error)
                qpos[adrs] = minimum(maximum(step, lo, out=step), hi, out=step)
            self.arm_q[side] = qpos[adrs].copy()

    def _solve(self, j: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """``(J J^T + lambda I)^-1 rhs`` for the 3 x 3 system, by MuJoCo's Cholesky (no NumPy
        linalg call overhead): with ``J^T`` in front, the damped pseudoinverse applied."""
        a = j @ j.T
        a += self._damping
        mujoco.mju_cholFactor(a, 0.0)
        y = self._y  # overwritten here, read by the caller before the next solve
        mujoco.mju_cholSolve(y, a, rhs)  # rhs: a fresh (contiguous) array at both callers
        return y

    def joint_limit_distance(self) -> float:
        """How close (rad) any held arm's joint reference is to its range (inf: none held)."""
        closest = float("inf")
        for side in self.targets:
            lo, hi = self._layout.limits[side]
            for q, a, b in zip(self.arm_q[side].tolist(), lo, hi, strict=True):
                closest = min(closest, q - a, b - q)
        return closest

    def _jacobian(self, side: str, q: np.ndarray) -> np.ndarray:
        """The ``side`` knuckle's 3 x 4 position Jacobian over its arm joints at ``q`` (the
        scratch body's current pose)."""
        m, d = self.physics.model, self.scratch
        d.qpos[self._layout.qpos_index[side]] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_jacSite(m, d, self._jac, None, self.site[side])
        result: np.ndarray = self._jac[:, self._layout.dof_index[side]].copy()
        return result

    def command(self) -> None:
        """Send the arm references, each with its sag compensation (:data:`SAG_GAIN`)."""
        p = self.physics
        held = [s for s in self.targets if s not in self.moving]
        for side, q in self.arm_q.items():
            offset = self.sag.get(side)
            if held == [side]:
                measured = p.data.qpos[self._layout.qpos_index[side]]
                offset = self.sag.setdefault(side, np.zeros(len(ARM_JOINTS)))
                offset += SAG_GAIN * (q - measured)
                np.clip(offset, -SAG_LIMIT, SAG_LIMIT, out=offset)
            elif offset is not None:
                offset *= 1.0 - SAG_DECAY  # shared or no load: release the compensation
            if offset is not None:
                q = q + offset
            p.data.ctrl[self._layout.actuator_index[side]] = q

    def advance(self, monitor: PhaseMonitor, steps: int = 1) -> None:
        """``steps`` physics steps with the wheels tracking their references, each step's
        |actuator force| in the ``monitor``'s peaks."""
        self.wheels.apply()
        monitor.advance(steps)
        self._references.time = self.physics.data.time

    def run(self, seconds: float) -> None:
        """Send the references and hold them for ``seconds``."""
        self.command()
        self.wheels.apply()
        self.physics.step(int(seconds / self.physics.timestep))
        self._references.time = self.physics.data.time
