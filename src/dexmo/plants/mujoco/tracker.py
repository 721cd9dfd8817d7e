"""Stance tracking on the MuJoCo uBot-5: the base moves, the knuckles stay put.

A postural controller (a stabilizer, a motion) commands the base; :class:`StanceTracker` turns
that into wheel position references (differential drive) and arm joint references that keep
every loaded knuckle at its world contact. The hold is a priority stack of tasks over the whole
body, the base pose and both arms, solved by :func:`dexmo.basis.solve_tasks` once per Newton
iteration (issue 30):

    posture ◁ (base motion, carried knuckle) ◁ hold the loaded knuckles

each task an error and a Jacobian, as mink writes one; the posture step is joint-limit avoidance
and, during a raise, manipulability ascent. No nullspace step is written here: the basis does
it.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from functools import partial

import mujoco
import numpy as np

from dexmo.basis import Task, solve_tasks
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
IK_DAMPING = 0.01
"""Damping lambda (m) of the ``move`` level's step (damped least squares): it bounds the gain of
a direction with singular value s at s / (s^2 + lambda^2) <= 50, near a singular arm posture,
and costs little elsewhere (0.25 % of a step at s = 0.2, so one Newton iteration still meets
:data:`IK_TOLERANCE` for the sub-millimetre moves of a control period: 1.24 solves a period,
against 1.9 at the per-arm IK's lambda^2 = 1e-3). Random valid actions, seeds 0-9, 150 each:
14 faults in 1500 (the per-arm IK of e3f4ec0: 12; undamped: 9)."""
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


def _root_body(model: mujoco.MjModel) -> int:
    """The body of the model's free joint, checked to own dofs 0-5 (the whole-body solve
    reads the base's Jacobian columns there)."""
    free = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if len(free) != 1 or model.jnt_dofadr[free[0]] != 0:
        raise ValueError("the stance hold needs one free joint, the base, at dofs 0-5")
    return int(model.jnt_bodyid[free[0]])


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
    root_body: int
    """The body of the free joint (the base), whose dofs 0-5 come first."""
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
            _root_body(model),
            bounds,
            {s: (b[2].tolist(), b[3].tolist()) for s, b in bounds.items()},
            {s: (b[0].tolist(), b[1].tolist()) for s, b in bounds.items()},
        )


@dataclass(frozen=True)
class _StackLayout:
    """The whole-body solve's tasks for one set of held and carried knuckles, allocated once per
    tracker: each knuckle's 3 rows are views into its level's error and Jacobian, which every
    iteration overwrites (the columns of other arms stay zero)."""

    n: int
    columns: dict[str, slice]
    """Each solved arm's joint columns (after the base's 3, when the base is solved)."""
    rows: dict[str, tuple[np.ndarray, np.ndarray]]
    """Each knuckle's error and Jacobian rows."""
    move: Task
    levels: list[Task]

    @classmethod
    def of(cls, held: list[str], carried: list[str], body: bool) -> _StackLayout:
        nb = 3 if body else 0  # the base's dofs, first
        solved = held + carried
        n = nb + 4 * len(solved)
        columns = {s: slice(nb + 4 * k, nb + 4 + 4 * k) for k, s in enumerate(solved)}
        hold_error, hold_jacobian = np.zeros(3 * len(held)), np.zeros((3 * len(held), n))
        move_error = np.zeros(3 * len(carried) + nb)
        move_jacobian = np.zeros((3 * len(carried) + nb, n))
        if body:
            move_jacobian[-3:, :3] = np.eye(3)
        rows: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for k, side in enumerate(held):
            rows[side] = (hold_error[3 * k : 3 * k + 3], hold_jacobian[3 * k : 3 * k + 3])
        for k, side in enumerate(carried):
            rows[side] = (move_error[3 * k : 3 * k + 3], move_jacobian[3 * k : 3 * k + 3])
        move = Task("move", move_error, move_jacobian, IK_DAMPING)
        levels = ([Task("hold", hold_error, hold_jacobian)] if held else []) + [move]
        return cls(n, columns, rows, move, levels)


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
        self._yaw = np.zeros(4)
        self._pitch = np.array([math.cos(tilt / 2), 0.0, math.sin(tilt / 2), 0.0])
        self._solved: dict[str, bytes] = {}
        self._stacks: dict[tuple[tuple[str, ...], tuple[str, ...], bool], _StackLayout] = {}
        self.sag: dict[str, np.ndarray] = {}
        self.moving: set[str] = set()
        """Arms whose knuckle target a controller moves (raise, place): not holding a contact."""
        self.maximize_manipulability: dict[str, float] = {}
        """Per arm, the gain of the raise controller's nullspace objective (empty: none)."""
        loads = physics.sensors.support_forces()
        self.targets = {
            s: physics.knuckle_position(s)
            for s in SIDES
            if loads.get(f"{s}_knuckle", 0) > DEFAULT_MUJOCO.support_load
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
        """The whole-body hold, one prioritized solve per Newton iteration
        (:func:`dexmo.basis.solve_tasks`) over the base pose (x, y, heading: the wheels) and
        the arm joints of every knuckle with a target:

        1. ``hold``: each loaded knuckle at its world contact (superior);
        2. ``move``: the base at the desired pose, integrated from the commands (so measurement
           errors do not creep in), and a knuckle that a raise or place carries at its target,
           damped (:data:`IK_DAMPING`);
        3. posture, in the nullspace of both (the first iteration only): joint-limit avoidance
           (:data:`LIMIT_GAIN`) and the raise's manipulability ascent.

        Where the arms can follow, the base ends at the desired pose and each arm at its Newton
        solution; where a held arm cannot (its joints clipped at their range), the hold wins
        and the base yields: the wheels are sent where the solve left the base
        (:meth:`_yield_base`). A period in which neither the desired pose nor a held knuckle's
        target moved (a raise, a place) solves the carried arm alone: the base and the held
        arms keep their references, as the solve would leave them."""
        sides = list(self.targets)
        if not sides:
            return
        held = [s for s in sides if s not in self.moving]
        key = self._body_key(held)
        body = self._solved.get("body") != key
        self._solved["body"] = key
        carried = [s for s in sides if s in self.moving or s in self.maximize_manipulability]
        if not body:
            held = []
            # a manipulability objective climbs every period; a carried knuckle only if moved
            carried = [
                s
                for s in carried
                if s in self.maximize_manipulability
                or self._solved.get(s) != self.targets[s].tobytes()
            ]
            if not carried:
                return  # nothing moved: keep the references, without nullspace drift
        solved = held + carried  # disjoint: a carried knuckle is moving, a held one is not
        p, m, d, layout = self.physics, self.physics.model, self.scratch, self._layout
        d.qpos[:] = p.data.qpos
        # the trunk at its reference, not its measured twist: following the twist that a
        # one-arm stance's yaw torque gives the trunk (0.17 rad on the old 10 N m drive) made the
        # stance arm's references jump 0.7 rad when the carried knuckle landed
        d.qpos[layout.trunk_qpos] = p.data.ctrl[layout.trunk_ctrl]
        base = self.desired.copy()
        self._pose_base(base)
        for side in sides:
            d.qpos[layout.qpos_index[side]] = self.arm_q[side]
        layout_key = (tuple(held), tuple(carried), body)
        stack = self._stacks.get(layout_key)
        if stack is None:
            stack = self._stacks[layout_key] = _StackLayout.of(held, carried, body)
        n, columns, rows = stack.n, stack.columns, stack.rows
        move_error = stack.move.error
        posture = self._posture(solved, columns, n)
        q = {s: self.arm_q[s].copy() for s in solved}
        jac, sites, targets = self._jac, self.site, self.targets
        tolerance = IK_TOLERANCE**2
        for _ in range(IK_ITERATIONS):
            if body:
                self._pose_base(base)
            for side in solved:
                d.qpos[layout.qpos_index[side]] = q[side]
            mujoco.mj_kinematics(m, d)
            worst = 0.0
            for side in solved:
                error = rows[side][0]
                np.subtract(targets[side], d.site_xpos[sites[side]], out=error)
                ex, ey, ez = error.tolist()
                worst = max(worst, ex * ex + ey * ey + ez * ez)
            if body:
                bx, by, bh = (self.desired - base).tolist()
                move_error[-3:] = (bx, by, bh)
                worst = max(worst, bx * bx + by * by + bh * bh)
            if posture is None and worst < tolerance:
                break
            mujoco.mj_comPos(m, d)  # Jacobians need com-based quantities, not just poses
            yaw_axis = d.xmat[layout.root_body].reshape(3, 3)[2]  # world z in the body frame
            for side in solved:
                mujoco.mj_jacSite(m, d, jac, None, sites[side])
                block = rows[side][1]
                if body:
                    block[:, 0:2] = jac[:, 0:2]
                    block[:, 2] = jac[:, 3:6] @ yaw_axis
                block[:, columns[side]] = jac[:, layout.dof_index[side]]
            step = solve_tasks(stack.levels, n, posture=posture)
            posture = None
            if body:
                base += step[:3]
            for side in solved:
                lo, hi = layout.bounds[side][:2]
                updated = q[side] + step[columns[side]]
                q[side] = np.minimum(np.maximum(updated, lo, out=updated), hi, out=updated)
        for side in solved:
            self.arm_q[side] = q[side]
        for side in carried:
            self._solved[side] = self.targets[side].tobytes()
        if body:
            self._yield_base(base)
            self._solved["body"] = self._body_key(held)  # the desired pose may have yielded

    def _body_key(self, held: list[str]) -> bytes:
        """What the base and the held arms' solve depends on: the desired pose and the held
        knuckles' targets, as their exact bytes."""
        return self.desired.tobytes() + b"".join(self.targets[s].tobytes() for s in held)

    def _pose_base(self, base: np.ndarray) -> None:
        """Put the scratch body at planar pose ``base`` (x, y, heading), at the stance tilt."""
        d = self.scratch
        d.qpos[0], d.qpos[1] = base[0], base[1]
        heading = float(base[2])
        yaw = self._yaw
        yaw[0], yaw[3] = math.cos(heading / 2), math.sin(heading / 2)
        mujoco.mju_mulQuat(d.qpos[3:7], yaw, self._pitch)  # the tilt's, set once

    def _posture(self, sides: list[str], columns: dict[str, slice], n: int) -> np.ndarray | None:
        """The posture step (None: nothing to do): per arm, the push out of the
        :data:`LIMIT_MARGIN` band and the raise's manipulability ascent, at the scratch pose.
        Most periods no joint is in the band: a scalar test first, then the push only if one
        is."""
        posture: np.ndarray | None = None
        for side in sides:
            q = self.arm_q[side]
            band_lo, band_hi = self._layout.band[side]
            q_list = q.tolist()
            bias = None
            if any(map(operator.lt, q_list, band_lo)) or any(map(operator.gt, q_list, band_hi)):
                inner_lo, inner_hi = self._layout.bounds[side][2:]
                bias = LIMIT_GAIN * (np.maximum(0.0, inner_lo - q) - np.maximum(0.0, q - inner_hi))
            gain = self.maximize_manipulability.get(side)
            if gain is not None:
                ascent = gain * manipulability_gradient(partial(self._jacobian, side), q)
                self.scratch.qpos[self._layout.qpos_index[side]] = q
                bias = ascent if bias is None else bias + ascent
            if bias is not None and bias.any():
                if posture is None:
                    posture = np.zeros(n)
                posture[columns[side]] = bias
        return posture

    def _yield_base(self, base: np.ndarray) -> None:
        """Where the hold moved the base off the desired pose, send the wheels there too (the
        base motion is inferior to the hold) and take it as the desired pose."""
        offset = base - self.desired
        if not offset.any():
            return
        h = float(self.desired[2])
        forward = float(offset[0]) * math.cos(h) + float(offset[1]) * math.sin(h)
        turn = float(offset[2])
        half = self.track / 2.0
        self.wheels.ref["left"] += (forward - turn * half) / self.r
        self.wheels.ref["right"] += (forward + turn * half) / self.r
        self.desired[:] = base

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
