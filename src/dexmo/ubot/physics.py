"""The MuJoCo uBot-5 with accessors in the paper's words (dm_control style).

:class:`UBotPhysics` owns the ``MjModel``/``MjData`` pair and every MuJoCo call the rest of dexmo
needs: ``physics.body_tilt()`` is theta_1 of Fig. 3, ``physics.zmp(...)`` the ZMP of Sec. III-B.
Call :meth:`UBotPhysics.forward` (or step) before reading accessors after changing ``qpos``.

The paper's variables are MuJoCo sensors (``ubot5.xml``, ``scene.xml``): the body axes, the
COM, the axle and knuckle sites, and per support part the net floor-contact wrench. MuJoCo
fills them in C in its sensor stage; an accessor reads ``sensordata`` (one ``tolist()`` per
simulation state, shared by every accessor) and does a few scalar operations. Like MuJoCo's
``xmat``, ``subtree_com`` and contacts, they describe the state at which the last step computed
its forces; joint angles come from ``qpos`` as before.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import mujoco
import numpy as np

from dexmo.ubot.mjcf import ACTUATED_JOINTS, WHEEL_SERVO_GAINS, robot_xml, scene_xml
from dexmo.ubot.params import DEFAULT_PARAMETERS, SIDES, UBotParameters
from dexmo.ubot.sensing import NoisySensors, Sensors
from dexmo.ubot.support import gravity_frame
from dexmo.ubot.terrain import FLAT, Terrain
from dexmo.ubot.variation import PhysicsVariation

WHEELS = ("left_wheel", "right_wheel")
KNUCKLES = ("left_knuckle", "right_knuckle")
QUADRUPED_SUPPORT = (*WHEELS, *KNUCKLES)
LEFT_TRIPOD_SUPPORT = (*WHEELS, "left_knuckle")
RIGHT_TRIPOD_SUPPORT = (*WHEELS, "right_knuckle")

PARTS = (*QUADRUPED_SUPPORT, "body")
"""Contact parts: the four support geoms by name; every other robot geom touching the floor (the
trunk, head or an arm link) is ``"body"``."""


_TAU = 2.0 * math.pi
_NONE = (0.0, 0.0, 0.0)
"""The wrench of a part with no floor contact."""
UNLOADED_N = 1e-9
"""A normal force (N) at or below which a part, a stance or the body carries no load."""


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to (-pi, pi]."""
    wrapped = math.remainder(angle, _TAU)
    return math.pi if wrapped == -math.pi else wrapped


class PhysicsError(RuntimeError):
    """A physics fault: NaN or diverging state, or a MuJoCo warning during a step."""


@dataclass(frozen=True)
class Contact:
    """One robot-floor contact: which part, where, and its normal force (N)."""

    part: str
    position: np.ndarray
    normal_force: float


def load_model(
    params: UBotParameters = DEFAULT_PARAMETERS, reel_kg: float = 0.0, terrain: Terrain = FLAT
) -> mujoco.MjModel:
    """Compile ``scene.xml`` with the robot written from ``params`` (and the inertial reel
    carrying ``reel_kg``, :func:`dexmo.ubot.mjcf.reel_gravcomp`) on ``terrain``
    (:mod:`dexmo.ubot.terrain`): a model of its own, which the caller may change (a copy of the
    one compiled model per parameter set, reel and terrain)."""
    return copy.copy(_compiled_model(params, reel_kg, terrain))


@lru_cache(maxsize=8)
def _compiled_model(params: UBotParameters, reel_kg: float, terrain: Terrain) -> mujoco.MjModel:
    """The compiled model, never handed out itself: ``copy.copy`` of an ``MjModel`` copies all
    of it (``mj_copyModel``), a tenth of the cost of compiling the XML again."""
    xml = robot_xml(params, reel_kg).encode()
    from dexmo.ubot.posing import first_contacts  # it poses a robot of this module

    contacts = None if terrain.flat else first_contacts(params)
    model = mujoco.MjModel.from_xml_string(scene_xml(terrain, contacts), assets={"ubot5.xml": xml})
    if terrain.slope_rad != 0.0:
        model.opt.gravity[:] = terrain.gravity(float(np.linalg.norm(model.opt.gravity)))
    return model


Point2 = tuple[float, float]
BaseFrame = tuple[Point2, Point2]
"""``(origin, forward)``: a floor point and a unit vector (:meth:`UBotPhysics.base_frame`)."""


class PaperVariables(NamedTuple):
    """Every variable of Fig. 3 and Sec. III-B at one simulation state, as plain floats
    (:meth:`UBotPhysics.paper_variables`). Per-side values are ``(left, right)``."""

    theta1: float
    """Body tilt from vertical, positive leaning forward."""
    theta2: Point2
    """Shoulder angle (body axis to upper arm)."""
    theta3: Point2
    """Elbow angle (upper arm to forelimb)."""
    theta4: Point2
    """Forelimb attitude, pi/2 vertical."""
    l4: Point2
    """Horizontal axle-to-knuckle distance along the heading (m)."""
    com: tuple[float, float, float]
    """Whole-robot centre of mass (world, m); its ground projection is ``com[:2]``."""
    support_forces: tuple[float, float, float, float]
    """Normal force on each part of :data:`QUADRUPED_SUPPORT` (N)."""
    zmp_quadruped: Point2 | None
    """ZMP of the four-point stance (world x, y); None when unloaded."""
    zmp_left_tripod: Point2 | None
    zmp_right_tripod: Point2 | None


class UBotPhysics:
    """MuJoCo model and data of the uBot-5 scene, with named accessors."""

    def __init__(
        self,
        params: UBotParameters = DEFAULT_PARAMETERS,
        reel_kg: float = 0.0,
        terrain: Terrain = FLAT,
    ) -> None:
        self.params = params
        self.reel_kg = reel_kg
        """Weight (kg) the inertial reel of Fig. 9 carries; 0: no reel."""
        self.terrain = terrain
        """The ground under the robot (:mod:`dexmo.ubot.terrain`): the floor and any block,
        platform or wall, which all count as floor contacts here."""
        self.model = load_model(params, reel_kg, terrain)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._root = m.body("lower_body").id
        self._ground = frozenset(
            g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_contype[g] != 0
        )
        """The ground's geoms: the world body's colliding ones."""
        from dexmo.ubot.posing import first_contacts

        self._terrain_contacts = None if terrain.flat else first_contacts(params)
        self._gravity_lean: tuple[float, float] | None = None
        self._qadr = {j: int(m.jnt_qposadr[m.joint(j).id]) for j in ACTUATED_JOINTS}
        self._act = {j: m.actuator(j).id for j in ACTUATED_JOINTS}
        body_code = PARTS.index("body")
        self._geom_part = np.full(m.ngeom, body_code, dtype=int)
        for code, name in enumerate(QUADRUPED_SUPPORT):
            self._geom_part[m.geom(name).id] = code
        for g in self._ground:
            self._geom_part[g] = -1
        self._geom_part_list: list[int] = self._geom_part.tolist()
        self._stamp = 0
        self._warning_counts = self.data.warning.number  # a live view of MuJoCo's counters
        # the same memory as a memoryview: any() over 8 ints in C, a tenth of ndarray.any()
        self._warning_memory = memoryview(self._warning_counts)
        self._contact_key: tuple[float, int, int, int] | None = None
        self._contact_cache: tuple[np.ndarray, np.ndarray, np.ndarray] = (
            np.zeros(0, dtype=int),
            np.zeros((0, 3)),
            np.zeros(0),
        )
        self.variation: PhysicsVariation | None = None
        """The randomized robot and floor (:meth:`vary`); None: the nominal ones."""
        self.sensors: Sensors = self
        """What the controllers read (:mod:`dexmo.ubot.sensing`): this physics, exactly,
        unless a variation gives the estimates noise."""
        self.delay_steps = 0
        """Physics steps between a command written into ``data.ctrl`` and the actuators
        applying it (a variation's control delay; 0: at once)."""
        self._ctrl_queue: deque[tuple[np.ndarray, bool]] = deque()
        """With a delay, each command written, with the wheels' mode it was written in."""
        self.on_step: Callable[[UBotPhysics], None] | None = None
        """Called after every physics step when set (a video recorder, a probe); None: steps
        run in batches without Python in between."""
        self._wheel_act = [self._act[w] for w in WHEELS]
        self._wheel_body = {w: m.body(w).id for w in WHEELS}
        self._wheel_servo = False  # as loaded: torque motors
        self._applied_servo = False  # the mode the actuators apply now (later, with a delay)
        self._force = self.data.actuator_force
        # sensors only report, and none of this model's keeps a history (delay, interval): a
        # batch of steps computes them in its last step alone, where they are read (step())
        stateful = m.sensor_delay.any() or m.sensor_interval.any() or m.sensor_history.any()
        self._batch_sensor_skip = 0 if stateful else int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        self._init_sensors()
        mujoco.mj_forward(m, self.data)

    def _init_sensors(self) -> None:
        m = self.model

        def adr(name: str) -> int:
            return int(m.sensor(name).adr[0])

        # Two contiguous blocks of sensordata, each read with one tolist() per simulation
        # state: the paper's variables (ubot5.xml) and the floor contacts (scene.xml).
        # Addresses below are relative to their block.
        sd = self.data.sensordata  # views stay valid as long as self.data lives
        lo = adr("body_x_axis")
        hi = adr(f"{SIDES[-1]}_knuckle_pos") + 3
        self._paper_view = sd[lo:hi]
        self._qpos = self.data.qpos
        self._x_axis = adr("body_x_axis") - lo
        self._z_axis = adr("body_z_axis") - lo
        self._com_adr = adr("com") - lo
        self._axle_adr = adr("axle_pos") - lo
        self._knuckle_adr = {side: adr(f"{side}_knuckle_pos") - lo for side in SIDES}
        # joint angles are read from qpos, the state now, as the encoders give it (a
        # jointpos sensor holds the value at the last force computation, one step earlier)
        self._shoulder_q = {side: self._qadr[f"{side}_shoulder_pitch"] for side in SIDES}
        self._elbow_q = {side: self._qadr[f"{side}_elbow"] for side in SIDES}
        left, right = (
            (self._shoulder_q[side], self._elbow_q[side], self._knuckle_adr[side]) for side in SIDES
        )
        self._side_adr = (left, right)
        # contact sensors "found force(3) torque(3) pos(3)": one per support part, then the
        # whole robot; the "body" part is the robot minus the support parts
        clo = adr(f"{QUADRUPED_SUPPORT[0]}_contact")
        robot = m.sensor("robot_contact")
        self._contact_view = sd[clo : int(robot.adr[0]) + int(robot.dim[0])]
        self._contact_adr = [adr(f"{part}_contact") - clo for part in QUADRUPED_SUPPORT]
        self._robot_adr = int(robot.adr[0]) - clo
        # a contact sensor's data: found (a), force (a+1..a+3), torque (a+4..a+6), pos
        # (a+7..a+9); what a wrench is read from: found, force z, pos x, torque y, pos y,
        # torque x, per support part, then for the whole robot
        *self._wrench_adr, self._robot_wrench_adr = [
            (a, a + 3, a + 7, a + 5, a + 8, a + 4) for a in [*self._contact_adr, self._robot_adr]
        ]
        self._read_time = math.nan
        self._read_stamp = -1
        self._readings: list[float] = []
        self._heading = self._tilt = 0.0
        self._base_frame: BaseFrame | None = None
        self._contact_time = math.nan
        self._contact_stamp = -1
        self._contacts: list[float] = []
        self._wrench: list[tuple[float, float, float]] = []
        self._zmp_parts: dict[tuple[str, ...], tuple[int, ...]] = {}

    # --- stepping -------------------------------------------------------------------------
    def vary(self, variation: PhysicsVariation) -> None:
        """Make this robot and floor the randomized ones of ``variation``
        (:mod:`dexmo.ubot.variation`): its model is this physics' own copy. Call it before the
        robot is posed."""
        variation.apply(self.model, self.data)
        self.variation = variation
        noise = variation.estimate_noise
        self.sensors = self if noise.exact else NoisySensors(self, noise, variation.seed)
        self.delay_steps = int(round(variation.delay_s / self.timestep))
        self.forward()

    def forward(self) -> None:
        """Recompute the derived quantities of a state set from outside (a reset, a pose); a
        delayed actuation starts afresh from the commands now in ``data.ctrl``."""
        mujoco.mj_forward(self.model, self.data)
        self._stamp += 1
        self._ctrl_queue.clear()
        self._apply_wheel_mode(self._wheel_servo)

    def state_key(self) -> tuple[float, int]:
        """Changes whenever the physics state does (a step or :meth:`forward`)."""
        return (float(self.data.time), self._stamp)

    def step(self, n: int = 1, peaks: np.ndarray | None = None) -> None:
        """Advance ``n`` steps; raise :class:`PhysicsError` if MuJoCo counted a warning. With
        ``peaks`` (one value per actuator) every step's |actuator force| is folded into it in
        place, as a running maximum; without, and without an :attr:`on_step` hook, the first
        ``n - 1`` steps are one ``mj_step`` call.

        MuJoCo checks every step, in C, that qpos, qvel and qacc are finite and not huge; if
        one is not it counts a warning (``mjWARN_BADQPOS``/``BADQVEL``/``BADQACC``) and resets
        the state, so NaN, divergence and the other warnings (a full contact buffer, say) are
        all read here from MuJoCo's own counters: one read of a live view of them per call, a
        microsecond, instead of summing the state. The counters accumulate, so a fault inside
        a batch of steps is reported at its end. A reported warning's counters are cleared.

        Sensors feed nothing back into the dynamics, and nothing reads them inside a batch:
        without a hook, a batch's steps but its last run with MuJoCo's sensor stage disabled
        (``mjDSBL_SENSOR``; 10-15 % of a step here: the contact sensors, the subtree COM and
        the accelerometer's post-constraint pass). The trajectory, and the sensor values after
        the batch, are bit for bit those of a batch that computes them at every step
        (tested)."""
        if peaks is None:
            self._run(n, None)
        elif n > 0:
            # each step's forces are copied into a row (a copy is a fifth of the cost of
            # folding them in) and folded into the peaks once after the batch
            forces = np.empty((n, self.model.nu))
            self._run(n, forces)
            np.maximum(peaks, np.abs(forces).max(axis=0), out=peaks)
        self._raise_warnings()

    def record_steps(self, forces: np.ndarray) -> None:
        """Advance ``len(forces)`` steps as :meth:`step` does, writing each step's actuator
        forces into its row of ``forces`` (``n x nu``) instead of folding them into peaks:
        for a caller that folds many batches' rows at once
        (:class:`dexmo.plants.mujoco.phase.PhaseMonitor`). Raises :class:`PhysicsError` as
        :meth:`step` does, after every row is written."""
        if forces.ndim != 2 or forces.shape[1] != self.model.nu:
            raise ValueError(
                f"record_steps: forces must be n x {self.model.nu} (actuators), got {forces.shape}"
            )
        self._run(forces.shape[0], forces)
        self._raise_warnings()

    def _run(self, n: int, forces: np.ndarray | None) -> None:
        """``n`` steps, each one's actuator forces into a row of ``forces`` (if given). With an
        :attr:`on_step` hook, one ``mj_step`` at a time, the hook after each; without, all but
        the last run without MuJoCo's sensor stage (:meth:`step`), and without forces the
        first ``n - 1`` are one ``mj_step`` call."""
        m, d = self.model, self.data
        force, step, hook = self._force, mujoco.mj_step, self.on_step
        if self.delay_steps > 0:
            self._run_delayed(n, forces)
            return
        if hook is not None:
            for k in range(n):
                step(m, d)
                if forces is not None:
                    forces[k] = force
                hook(self)
            return
        if n < 2:
            if n == 1:
                step(m, d)
                if forces is not None:
                    forces[0] = force
            return
        opt = m.opt
        flags = opt.disableflags
        opt.disableflags = flags | self._batch_sensor_skip
        try:
            if forces is None:
                step(m, d, nstep=n - 1)
            else:
                for k in range(n - 1):
                    step(m, d)
                    forces[k] = force
        finally:
            opt.disableflags = flags
        step(m, d)
        if forces is not None:
            forces[n - 1] = force

    def _run_delayed(self, n: int, forces: np.ndarray | None) -> None:
        """:meth:`_run` with every step applying the command of :attr:`delay_steps` steps
        before (the oldest one, until that many have been written since :meth:`forward`);
        ``data.ctrl`` keeps the latest command, as a controller wrote it. A command reaches the
        wheels in the mode it was written in (torque or angle): a switch of mode is delayed
        with its commands, or the wheels would read the last torques as angles (or angles as
        torques) until the delay has passed."""
        m, d, queue, delay = self.model, self.data, self._ctrl_queue, self.delay_steps
        for k in range(n):
            commanded = d.ctrl.copy()
            queue.append((commanded, self._wheel_servo))
            while len(queue) > delay + 1:
                queue.popleft()
            applied, servo = queue[0]
            if servo != self._applied_servo:
                self._apply_wheel_mode(servo)
            d.ctrl[:] = applied
            mujoco.mj_step(m, d)
            d.ctrl[:] = commanded
            if forces is not None:
                forces[k] = self._force
            if self.on_step is not None:
                self.on_step(self)

    def _raise_warnings(self) -> None:
        """Raise :class:`PhysicsError` if MuJoCo counted a warning since the last report."""
        if any(self._warning_memory):
            kinds = self.warnings()
            self._warning_counts[:] = 0  # reported once: the next fault is reported afresh
            raise PhysicsError(
                f"MuJoCo warning at t={self.data.time:.3f} s: {kinds} (a bad qpos, qvel or qacc "
                "means NaN or divergence; MuJoCo has reset the state)"
            )

    def warning_count(self) -> int:
        return int(self.data.warning.number.sum())

    def warnings(self) -> dict[str, int]:
        return {
            mujoco.mjtWarning(i).name: int(w.number)
            for i, w in enumerate(self.data.warning)
            if w.number
        }

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    # --- joints and controls --------------------------------------------------------------
    def joint_angle(self, joint: str) -> float:
        return float(self.data.qpos[self._qadr[joint]])

    def set_joint_angle(self, joint: str, value: float) -> None:
        self.data.qpos[self._qadr[joint]] = value

    def set_control(self, actuator: str, value: float) -> None:
        self.data.ctrl[self._act[actuator]] = value

    def control_ranges(self) -> np.ndarray:
        """(nu, 2): each actuator's control range, or for one whose control is not limited
        (the wheels, whose control is a torque or an angle by mode) its force range."""
        m = self.model
        limited = m.actuator_ctrllimited.astype(bool)[:, None]
        ranges: np.ndarray = np.where(limited, m.actuator_ctrlrange, m.actuator_forcerange)
        return ranges

    # --- the wheels: torque motors or position servos (Sec. III-A) ------------------------
    def drive_wheels(self, left: float, right: float) -> None:
        """Command wheel torques (N m, limited to the drive's torque by MuJoCo): the actuators'
        torque mode, which balancing uses."""
        if self._wheel_servo:
            self._set_wheel_mode(servo=False)
        ctrl, (a, b) = self.data.ctrl, self._wheel_act
        ctrl[a] = left
        ctrl[b] = right

    def hold_wheels(self, left: float, right: float) -> None:
        """Make the wheels track these angles (rad): the actuators' position mode, a PD servo
        (:data:`dexmo.ubot.mjcf.WHEEL_SERVO_GAINS`) that MuJoCo computes at every step, limited
        to the drive's torque. Used while the knuckles share the load, so that wheels and arms
        do not fight through ground friction."""
        if not self._wheel_servo:
            self._set_wheel_mode(servo=True)
        ctrl, (a, b) = self.data.ctrl, self._wheel_act
        ctrl[a] = left
        ctrl[b] = right

    @property
    def wheels_held(self) -> bool:
        """Whether the wheels are in position mode (:meth:`hold_wheels`)."""
        return self._wheel_servo

    def _set_wheel_mode(self, servo: bool) -> None:
        """Command the wheels' mode; the actuators take it now, or with a delay
        (:meth:`_run_delayed`) together with the first command written in it."""
        self._wheel_servo = servo
        if self.delay_steps == 0:
            self._apply_wheel_mode(servo)

    def _apply_wheel_mode(self, servo: bool) -> None:
        kp, kd = WHEEL_SERVO_GAINS if servo else (1.0, 0.0)
        m = self.model
        for act in self._wheel_act:
            m.actuator_gainprm[act, 0] = kp
            m.actuator_biasprm[act, :3] = (0.0, -kp, -kd) if servo else (0.0, 0.0, 0.0)
        self._applied_servo = servo

    # --- sensor readings -------------------------------------------------------------------
    def _fresh(self) -> list[float]:
        """``sensordata`` as floats, read once per simulation state (time and forward count)."""
        time = self.data.time  # a property of the binding: read once
        if time != self._read_time or self._stamp != self._read_stamp:
            self._read_paper(time)
        return self._readings

    def _read_paper(self, time: float) -> None:
        """Read the paper's block of ``sensordata`` at simulation time ``time`` (:meth:`_fresh`)."""
        self._read_time = time
        self._read_stamp = self._stamp
        s = self._readings = self._paper_view.tolist()
        x, z = self._x_axis, self._z_axis
        # heading: yaw of the body's forward axis on the floor (the body axis itself when the
        # body lies flat); tilt: theta_1 of Fig. 3
        flat = abs(s[z + 2]) > 0.5
        h = math.atan2(s[x + 1], s[x]) if flat else math.atan2(s[z + 1], s[z])
        self._heading = h
        self._tilt = math.atan2(s[z] * math.cos(h) + s[z + 1] * math.sin(h), s[z + 2])
        self._base_frame = None

    # --- the paper's variables (Fig. 3) ---------------------------------------------------
    def heading(self) -> float:
        """Yaw of the body's forward axis on the floor (rad, ccw from world x); when the body
        lies flat the body axis itself points forward."""
        self._fresh()
        return self._heading

    def base_frame(self) -> BaseFrame:
        """The base frame of Fig. 4 on the floor: ``((x, y) of the axle midpoint, (cos, sin) of
        the heading)``, the ``(origin, forward)`` pair that
        :func:`dexmo.controllers.frames.to_base` takes, as floats; one tuple per simulation
        state (a stabilizer reads it three times a step)."""
        s = self._fresh()
        frame = self._base_frame
        if frame is None:
            a, h = self._axle_adr, self._heading
            frame = self._base_frame = ((s[a], s[a + 1]), (math.cos(h), math.sin(h)))
        return frame

    def body_tilt(self) -> float:
        """theta_1: attitude of the body axis relative to vertical, positive leaning forward."""
        self._fresh()
        return self._tilt

    def shoulder_angle(self, side: str = "left") -> float:
        """theta_2 of Fig. 3 (body axis to upper arm), wrapped to (-pi, pi]."""
        return wrap_angle(math.pi - self._qpos[self._shoulder_q[side]])

    def elbow_angle(self, side: str = "left") -> float:
        """theta_3 of Fig. 3 (upper arm to forelimb)."""
        return float(self._qpos[self._elbow_q[side]])

    def forelimb_attitude(self, side: str = "left") -> float:
        """theta_4 = 3 pi / 2 - (theta_1 + theta_2 + theta_3): pi/2 is a vertical forelimb."""
        self._fresh()
        q = self._qpos
        theta2 = wrap_angle(math.pi - q[self._shoulder_q[side]])
        return 1.5 * math.pi - (self._tilt + theta2 + float(q[self._elbow_q[side]]))

    def endpoint_axle_distance(self, side: str = "left") -> float:
        """l_4: horizontal distance along the heading from the axle to the knuckle contact."""
        s = self._fresh()
        h = self._heading
        k, a = self._knuckle_adr[side], self._axle_adr
        return (s[k] - s[a]) * math.cos(h) + (s[k + 1] - s[a + 1]) * math.sin(h)

    def knuckle_position(self, side: str = "left") -> np.ndarray:
        a = self._knuckle_adr[side]
        s = self._fresh()
        return np.array((s[a], s[a + 1], s[a + 2]))

    def axle_position(self) -> np.ndarray:
        a = self._axle_adr
        s = self._fresh()
        return np.array((s[a], s[a + 1], s[a + 2]))

    def wheel_height(self, wheel: str) -> float:
        """Height (m) of the ``wheel``'s axle (``left_wheel`` or ``right_wheel``) above the
        floor."""
        return float(self.data.xpos[self._wheel_body[wheel], 2])

    # --- mass and contacts ----------------------------------------------------------------
    def com(self) -> np.ndarray:
        """Whole-robot centre of mass (world)."""
        a = self._com_adr
        s = self._fresh()
        return np.array((s[a], s[a + 1], s[a + 2]))

    @property
    def com_sigma_m(self) -> float:
        """The exact COM's standard deviation: 0 (:class:`~dexmo.ubot.sensing.Sensors`)."""
        return 0.0

    def com_ground(self) -> np.ndarray:
        """COM projected on the floor (x, y): along the floor's normal (the paper's flat-floor
        assumption), or, with :attr:`balance_along_gravity`, along gravity, where the weight's
        line meets the floor (the two differ where gravity is tilted: a ramp)."""
        a = self._com_adr
        s = self._fresh()
        if self._gravity_lean is None:
            return np.array((s[a], s[a + 1]))
        lx, ly = self._gravity_lean
        z = s[a + 2]
        return np.array((s[a] + z * lx, s[a + 1] + z * ly))

    @property
    def balance_along_gravity(self) -> bool:
        """Does :meth:`com_ground` project the COM along gravity (the moment-residual
        stabilizer's view, :mod:`dexmo.controllers.moment_residual`)? False: along the floor
        normal. The same on a floor under level gravity."""
        return self._gravity_lean is not None

    @balance_along_gravity.setter
    def balance_along_gravity(self, value: bool) -> None:
        g = self.model.opt.gravity
        tilted = bool(g[0] != 0.0 or g[1] != 0.0)
        # the floor offset per metre of height of the weight's line: g_xy / -g_z
        self._gravity_lean = (
            (float(g[0]) / -float(g[2]), float(g[1]) / -float(g[2])) if value and tilted else None
        )

    def gravity_frame(self) -> np.ndarray:
        """The rotation from world to a frame whose z points against gravity (identity under
        level gravity), x as near world x as it can be."""
        g = np.asarray(self.model.opt.gravity, dtype=float)
        return gravity_frame(-g)

    def ground_height(self, x: float, y: float) -> float:
        """Height (m) of the ground's top under world ``(x, y)`` above the floor: a block's or a
        platform's (:meth:`dexmo.ubot.terrain.Terrain.surface_height`), else 0."""
        if self._terrain_contacts is None:
            return 0.0
        return self.terrain.surface_height(x, y, self._terrain_contacts)

    def knuckle_height(self, side: str) -> float:
        """Height (m) of the ``side`` knuckle's centre above the ground under it
        (:meth:`ground_height`): its knuckle radius when it rests on the floor or a block."""
        k = self.knuckle_position(side)
        return float(k[2]) - self.ground_height(float(k[0]), float(k[1]))

    def clear_of_edges(self, point: np.ndarray, clearance: float) -> np.ndarray:
        """World floor ``point`` moved off any raised surface's edge by ``clearance``
        (:meth:`dexmo.ubot.terrain.Terrain.clear_of_edges`); itself on the flat floor."""
        if self._terrain_contacts is None:
            return point
        x, y = self.terrain.clear_of_edges(
            float(point[0]), float(point[1]), clearance, self._terrain_contacts
        )
        return np.array([x, y])

    def ground_contact_frames(
        self,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Robot-ground contacts with their frames: part codes (as :meth:`contact_arrays`),
        positions (n x 3), unit normals pointing into the robot (n x 3), friction coefficients
        and normal forces (N)."""
        codes, positions, forces = self.contact_arrays()
        d = self.data
        normals, friction = [], []
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom[i, 0]), int(d.contact.geom[i, 1])
            if g1 in self._ground or g2 in self._ground:
                n = d.contact.frame[i, :3]  # from geom1 to geom2
                normals.append(n if g1 in self._ground else -n)
                friction.append(float(d.contact.friction[i, 0]))
        return (
            codes,
            positions,
            np.array(normals).reshape(-1, 3),
            np.array(friction),
            forces,
        )

    def total_mass(self) -> float:
        return float(self.model.body_subtreemass[self._root])

    def contact_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Robot-floor contacts as arrays: part codes (indices into :data:`PARTS`), positions
        (n x 3) and normal forces (N), computed once per simulation state. With elliptic cones
        the first constraint row of a contact is its normal force, the value
        ``mj_contactForce`` returns first (:meth:`contact_force_check` compares the two)."""
        d = self.data
        key = (d.time, d.ncon, d.nefc, self._stamp)
        if key == self._contact_key:
            return self._contact_cache
        n = d.ncon
        if n == 0:
            result = (np.zeros(0, dtype=int), np.zeros((0, 3)), np.zeros(0))
        else:
            # the contact list is short (a few to a few dozen): a loop over Python ints and
            # floats costs a fifth of the NumPy masks and fancy indexing it replaces
            contact = d.contact
            ground, part_of = self._ground, self._geom_part_list
            efc = d.efc_force
            last = efc.shape[0] - 1  # -1: no constraint rows at all
            rows, parts, forces = [], [], []
            for i, ((g1, g2), a) in enumerate(
                zip(contact.geom.tolist(), contact.efc_address.tolist(), strict=True)
            ):
                if g1 in ground or g2 in ground:
                    rows.append(i)
                    parts.append(part_of[g2 if g1 in ground else g1])
                    # no active constraint yet (a contact within its margin): no force
                    forces.append(abs(float(efc[min(a, last)])) if a >= 0 and last >= 0 else 0.0)
            result = (np.array(parts, dtype=int), contact.pos[rows], np.array(forces))
        self._contact_key = key
        self._contact_cache = result
        return result

    def contacts(self) -> list[Contact]:
        """Every robot-floor contact with its normal force."""
        parts, positions, forces = self.contact_arrays()
        return [
            Contact(PARTS[k], p.copy(), float(f))
            for k, p, f in zip(parts, positions, forces, strict=True)
        ]

    def contact_force_check(self) -> float:
        """Largest difference (N) between :meth:`contact_arrays` and ``mj_contactForce``."""
        _, _, fast = self.contact_arrays()
        slow = []
        force = np.zeros(6)
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            if c.geom1 in self._ground or c.geom2 in self._ground:
                mujoco.mj_contactForce(self.model, self.data, i, force)
                slow.append(abs(force[0]))
        return float(np.max(np.abs(fast - np.asarray(slow)))) if slow else 0.0

    def _fresh_contacts(self) -> list[float]:
        """The contact block of ``sensordata`` (as :meth:`_fresh`), with the support parts'
        wrenches (:meth:`_wrenches`) derived from it."""
        time = self.data.time
        if time != self._contact_time or self._stamp != self._contact_stamp:
            self._read_contacts(time)
        return self._contacts

    def _read_contacts(self, time: float) -> None:
        """Read the contact block at simulation time ``time`` (:meth:`_fresh_contacts`)."""
        self._contact_time = time
        self._contact_stamp = self._stamp
        c = self._contacts = self._contact_view.tolist()
        wrench = []
        for found, fz_adr, px, ty, py, tx in self._wrench_adr:
            fz = c[fz_adr] if c[found] else 0.0
            wrench.append((fz, c[px] * fz - c[ty], c[py] * fz + c[tx]))
        self._wrench = wrench

    def _found(self) -> list[int]:
        """Number of floor contacts per part of :data:`PARTS` (contact sensors)."""
        c = self._fresh_contacts()
        counts = [int(c[a]) for a in self._contact_adr]
        counts.append(int(c[self._robot_adr]) - sum(counts))
        return counts

    def body_on_floor(self) -> bool:
        """Is any robot part other than the wheels and knuckles touching the floor?"""
        return self._found()[-1] > 0

    def support_forces(self) -> dict[str, float]:
        """Total normal force per contact part (N), for the parts touching the floor."""
        wrenches = [*self._wrenches(), self._body_wrench()]
        return {PARTS[k]: max(wrenches[k][0], 0.0) for k, n in enumerate(self._found()) if n > 0}

    def support_force(self, part: str) -> float:
        """Normal force (N) of one support part's floor contacts (``left_wheel``,
        ``right_wheel``, ``left_knuckle``, ``right_knuckle``): :meth:`support_forces` for one
        part, without building the dict (per-step monitors call it)."""
        return self._wrenches()[QUADRUPED_SUPPORT.index(part)][0]

    def _wrenches(self) -> list[tuple[float, float, float]]:
        """Per support part (:data:`QUADRUPED_SUPPORT`): (normal force, x * force, y * force)
        of its floor contacts.

        A contact sensor gives the net force F and torque T of a part's contacts about a point
        P (their wrench-weighted centroid). The point of the floor plane through P about which
        the horizontal torque vanishes is the centre of pressure,
        ``x = P_x - T_y / F_z``, ``y = P_y + T_x / F_z``. It is ``sum p_i f_iz / sum f_iz``
        exactly when the contacts lie in one plane; MuJoCo's contact points sit at their
        penetration depths, which shifts it by ``sum (z_i - P_z) f_ix / F_z``: under 2 mm
        even under random control (tested; 1.5 mm seen), against the stabilizers' 1.5 cm."""
        self._fresh_contacts()
        return self._wrench

    def _body_wrench(self) -> tuple[float, float, float]:
        """:meth:`_wrenches` of the "body" part: the whole robot minus the support parts."""
        c = self._fresh_contacts()
        found, fz_adr, px, ty, py, tx = self._robot_wrench_adr
        if not c[found]:
            return _NONE
        fz = c[fz_adr]
        f, x, y = fz, c[px] * fz - c[ty], c[py] * fz + c[tx]
        for part_f, part_x, part_y in self._wrench:
            f, x, y = f - part_f, x - part_x, y - part_y
        return (f, x, y) if f > UNLOADED_N else _NONE

    def zmp(self, support: tuple[str, ...] = QUADRUPED_SUPPORT) -> np.ndarray | None:
        """Sec. III-B: sum p_i f_iz / sum f_iz over the floor contacts of the parts in
        ``support`` (names from :data:`PARTS`); ``None`` if they carry no load."""
        self._fresh_contacts()
        plan = self._zmp_parts.get(support)
        if plan is None:
            plan = self._zmp_parts[support] = tuple(
                k for k, part in enumerate(PARTS) if part in support
            )
        wrench = self._wrench
        f = mx = my = 0.0
        for k in plan:
            fz, x, y = wrench[k] if k < len(wrench) else self._body_wrench()
            f += fz
            mx += x
            my += y
        if f <= UNLOADED_N:
            return None
        return np.array((mx / f, my / f))

    def paper_variables(self) -> PaperVariables:
        """All of Fig. 3 and the ZMPs of the paper's three stances in one read: what a
        controller running at every physics step should call (see ``benchmarks/sim.py``).
        The same values as the accessors one by one (tested), in scalar arithmetic inline."""
        time, stamp = self.data.time, self._stamp  # both blocks' freshness, read once
        if time != self._read_time or stamp != self._read_stamp:
            self._read_paper(time)
        if time != self._contact_time or stamp != self._contact_stamp:
            self._read_contacts(time)
        s = self._readings
        tilt, h = self._tilt, self._heading
        ch, sh = math.cos(h), math.sin(h)
        a = self._axle_adr
        ax, ay = s[a], s[a + 1]
        qpos = self._qpos
        left, right = self._side_adr
        # theta2 = wrap(pi - q_shoulder), theta3 = q_elbow, theta4 = 3 pi / 2 - sum, l4
        l2 = math.remainder(math.pi - qpos[left[0]], _TAU)
        r2 = math.remainder(math.pi - qpos[right[0]], _TAU)
        if l2 == -math.pi:
            l2 = math.pi
        if r2 == -math.pi:
            r2 = math.pi
        l3 = float(qpos[left[1]])
        r3 = float(qpos[right[1]])
        lk, rk = left[2], right[2]
        (lw, lwx, lwy), (rw, rwx, rwy), (lf, lfx, lfy), (rf, rfx, rfy) = self._wrench
        wheels, wx, wy = lw + rw, lwx + rwx, lwy + rwy
        fq, fl, fr = wheels + lf + rf, wheels + lf, wheels + rf
        c = self._com_adr
        return PaperVariables(
            tilt,
            (l2, r2),
            (l3, r3),
            (1.5 * math.pi - (tilt + l2 + l3), 1.5 * math.pi - (tilt + r2 + r3)),
            (
                (s[lk] - ax) * ch + (s[lk + 1] - ay) * sh,
                (s[rk] - ax) * ch + (s[rk + 1] - ay) * sh,
            ),
            (s[c], s[c + 1], s[c + 2]),
            (lw, rw, lf, rf),
            # the three stances' centres of pressure (x, y); None when unloaded
            ((wx + lfx + rfx) / fq, (wy + lfy + rfy) / fq) if fq > UNLOADED_N else None,
            ((wx + lfx) / fl, (wy + lfy) / fl) if fl > UNLOADED_N else None,
            ((wx + rfx) / fr, (wy + rfy) / fr) if fr > UNLOADED_N else None,
        )

    def head_top_height(self) -> float:
        """Height of the top of the head above the floor (m): the robot's height when upright."""
        head = self.model.geom("head")
        return float(self.data.geom_xpos[head.id][2] + head.size[0])

    def min_floor_distance(self) -> float:
        """Smallest signed robot-floor contact distance (negative: interpenetration)."""
        dists = [
            float(self.data.contact[i].dist)
            for i in range(self.data.ncon)
            if self.data.contact[i].geom1 in self._ground
            or self.data.contact[i].geom2 in self._ground
        ]
        return min(dists) if dists else math.inf
