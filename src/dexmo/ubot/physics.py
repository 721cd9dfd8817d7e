"""The MuJoCo uBot-5 with accessors in the paper's words (dm_control style).

:class:`UBotPhysics` owns the ``MjModel``/``MjData`` pair and every MuJoCo call the rest of dexmo
needs: ``physics.body_tilt()`` is theta_1 of Fig. 3, ``physics.zmp(...)`` the ZMP of Sec. III-B.
Call :meth:`UBotPhysics.forward` (or step) before reading accessors after changing ``qpos``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from dexmo.ubot.mjcf import ACTUATED_JOINTS, SCENE, SIDES, robot_xml
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters

WHEELS = ("left_wheel", "right_wheel")
KNUCKLES = ("left_knuckle", "right_knuckle")
QUADRUPED_SUPPORT = (*WHEELS, *KNUCKLES)
LEFT_TRIPOD_SUPPORT = (*WHEELS, "left_knuckle")
RIGHT_TRIPOD_SUPPORT = (*WHEELS, "right_knuckle")

PARTS = (*QUADRUPED_SUPPORT, "body")
"""Contact parts: the four support geoms by name; every other robot geom touching the floor (the
trunk, head or an arm link) is ``"body"``."""


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to (-pi, pi]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


class PhysicsError(RuntimeError):
    """A physics fault: NaN or diverging state, or a MuJoCo warning during a step."""


@dataclass(frozen=True)
class Contact:
    """One robot-floor contact: which part, where, and its normal force (N)."""

    part: str
    position: np.ndarray
    normal_force: float


def load_model(params: UBotParameters = DEFAULT_PARAMETERS) -> mujoco.MjModel:
    """Compile ``scene.xml`` with the robot written from ``params``."""
    return mujoco.MjModel.from_xml_string(SCENE, assets={"ubot5.xml": robot_xml(params).encode()})


class UBotPhysics:
    """MuJoCo model and data of the uBot-5 scene, with named accessors."""

    def __init__(self, params: UBotParameters = DEFAULT_PARAMETERS) -> None:
        self.params = params
        self.model = load_model(params)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._root = m.body("lower_body").id
        self._floor = m.geom("floor").id
        self._qadr = {j: int(m.jnt_qposadr[m.joint(j).id]) for j in ACTUATED_JOINTS}
        self._act = {j: m.actuator(j).id for j in ACTUATED_JOINTS}
        body_code = PARTS.index("body")
        self._geom_part = np.full(m.ngeom, body_code, dtype=int)
        for code, name in enumerate(QUADRUPED_SUPPORT):
            self._geom_part[m.geom(name).id] = code
        self._geom_part[self._floor] = -1
        self._axle = m.site("axle").id
        self._stamp = 0
        self._warnings_seen = 0
        self._contact_key: tuple[float, int, int, int] | None = None
        self._contact_cache: tuple[np.ndarray, np.ndarray, np.ndarray] = (
            np.zeros(0, dtype=int),
            np.zeros((0, 3)),
            np.zeros(0),
        )
        self._support_lut: dict[tuple[str, ...], np.ndarray] = {}
        self._knuckle_site = {side: m.site(f"{side}_knuckle").id for side in SIDES}
        mujoco.mj_forward(m, self.data)

    # --- stepping -------------------------------------------------------------------------
    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)
        self._stamp += 1

    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps; raise :class:`PhysicsError` on NaN, divergence or a MuJoCo
        warning (MuJoCo itself resets a diverging state and counts a warning)."""
        m, d = self.model, self.data
        for _ in range(n):
            mujoco.mj_step(m, d)
        if not math.isfinite(float(d.qvel.sum()) + float(d.qpos.sum())):
            raise PhysicsError(f"non-finite state at t={d.time:.3f} s")
        count = self.warning_count()
        if count > self._warnings_seen:
            self._warnings_seen = count
            raise PhysicsError(f"MuJoCo warning at t={d.time:.3f} s: {self.warnings()}")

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

    # --- the paper's variables (Fig. 3) ---------------------------------------------------
    def _root_rotation(self) -> np.ndarray:
        return self.data.xmat[self._root].reshape(3, 3)

    def heading(self) -> float:
        """Yaw of the body's forward axis on the floor (rad, ccw from world x); when the body
        lies flat the body axis itself points forward."""
        r = self.data.xmat[self._root]
        # columns of the 3x3 row-major matrix: x axis = r[0], r[3], r[6]; z axis = r[2], r[5], r[8]
        if abs(r[8]) > 0.5:
            return math.atan2(r[3], r[0])
        return math.atan2(r[5], r[2])

    def body_tilt(self) -> float:
        """theta_1: attitude of the body axis relative to vertical, positive leaning forward."""
        r = self.data.xmat[self._root]
        h = self.heading()
        return math.atan2(r[2] * math.cos(h) + r[5] * math.sin(h), r[8])

    def shoulder_angle(self, side: str = "left") -> float:
        """theta_2 of Fig. 3 (body axis to upper arm), wrapped to (-pi, pi]."""
        return wrap_angle(math.pi - self.joint_angle(f"{side}_shoulder_pitch"))

    def elbow_angle(self, side: str = "left") -> float:
        """theta_3 of Fig. 3 (upper arm to forelimb)."""
        return self.joint_angle(f"{side}_elbow")

    def forelimb_attitude(self, side: str = "left") -> float:
        """theta_4 = 3 pi / 2 - (theta_1 + theta_2 + theta_3): pi/2 is a vertical forelimb."""
        return 1.5 * math.pi - (
            self.body_tilt() + self.shoulder_angle(side) + self.elbow_angle(side)
        )

    def knuckle_position(self, side: str = "left") -> np.ndarray:
        return self.data.site_xpos[self._knuckle_site[side]].copy()

    def axle_position(self) -> np.ndarray:
        return self.data.site_xpos[self._axle].copy()

    def endpoint_axle_distance(self, side: str = "left") -> float:
        """l_4: horizontal distance along the heading from the axle to the knuckle contact."""
        h = self.heading()
        d = self.knuckle_position(side) - self.axle_position()
        return float(d[0] * math.cos(h) + d[1] * math.sin(h))

    # --- mass and contacts ----------------------------------------------------------------
    def com(self) -> np.ndarray:
        """Whole-robot centre of mass (world)."""
        return self.data.subtree_com[self._root].copy()

    def com_ground(self) -> np.ndarray:
        """COM projected on the floor (x, y)."""
        return self.com()[:2]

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
            contact = d.contact
            geoms = contact.geom
            floor = self._floor
            rows = np.flatnonzero((geoms[:, 0] == floor) | (geoms[:, 1] == floor))
            other = geoms[rows, 0] + geoms[rows, 1] - floor
            efc = d.efc_force
            address = contact.efc_address[rows]
            if efc.shape[0] == 0:  # contacts within margin, no active constraint yet
                forces = np.zeros(rows.shape[0])
            else:
                forces = np.abs(efc[np.clip(address, 0, efc.shape[0] - 1)]) * (address >= 0)
            result = (self._geom_part[other], contact.pos[rows], forces)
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
            if self._floor in (c.geom1, c.geom2):
                mujoco.mj_contactForce(self.model, self.data, i, force)
                slow.append(abs(force[0]))
        return float(np.max(np.abs(fast - np.asarray(slow)))) if slow else 0.0

    def body_on_floor(self) -> bool:
        """Is any robot part other than the wheels and knuckles touching the floor?"""
        parts, _, _ = self.contact_arrays()
        return bool((parts == len(PARTS) - 1).any())

    def support_forces(self) -> dict[str, float]:
        """Total normal force per contact part (N)."""
        parts, _, forces = self.contact_arrays()
        return {PARTS[k]: float(forces[parts == k].sum()) for k in np.unique(parts)}

    def zmp(self, support: tuple[str, ...] = QUADRUPED_SUPPORT) -> np.ndarray | None:
        """Sec. III-B: sum p_i f_iz / sum f_iz over the contacts of ``support``; ``None`` if they
        carry no load."""
        parts, positions, forces = self.contact_arrays()
        lut = self._support_lut.get(support)
        if lut is None:
            lut = self._support_lut[support] = np.array([p in support for p in PARTS])
        weights = forces * lut[parts]
        total = float(weights.sum())
        if total <= 1e-9:
            return None
        result: np.ndarray = weights @ positions[:, :2] / total
        return result

    def head_top_height(self) -> float:
        """Height of the top of the head above the floor (m): the robot's height when upright."""
        head = self.model.geom("head")
        return float(self.data.geom_xpos[head.id][2] + head.size[0])

    def min_floor_distance(self) -> float:
        """Smallest signed robot-floor contact distance (negative: interpenetration)."""
        dists = [
            float(self.data.contact[i].dist)
            for i in range(self.data.ncon)
            if self._floor in (self.data.contact[i].geom1, self.data.contact[i].geom2)
        ]
        return min(dists) if dists else math.inf
