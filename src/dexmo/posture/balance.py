r"""LQR balancing of the upright uBot-5 on its wheels (Sec. III-C).

The sagittal dynamics are linearised as a wheeled inverted pendulum whose parameters are read off
the MuJoCo model in the upright posture (body mass :math:`M`, COM distance :math:`l` above the
axle, body pitch inertia :math:`I` about the COM, wheel mass :math:`m_w` and inertia :math:`I_w`,
radius :math:`r`). With :math:`x` the axle travel and :math:`\theta` the body tilt,

.. math::
   \begin{bmatrix} M + m_w + I_w/r^2 & M l \\ M l & I + M l^2 \end{bmatrix}
   \begin{bmatrix} \ddot x \\ \ddot\theta \end{bmatrix}
   = \begin{bmatrix} 0 \\ M g l\,\theta \end{bmatrix}
   + \begin{bmatrix} 1/r \\ -1 \end{bmatrix}\tau,

where :math:`\tau` is the total wheel torque (the motors push the wheels forward and the body
back). The gain :math:`K` of :math:`\tau = -K s`, :math:`s = (x, \theta, \dot x, \dot\theta)`,
comes from ``scipy.linalg.solve_continuous_are``. A small differential term damps yaw.

Where the actuators apply each command late (a variation's control delay, issue 31), the gain
acts on the state predicted at the time the command will act: the measured state rolled forward
through the delay by the discretized linear model and the commands already sent (a predictor
for input delay, Smith's principle in state space). Without a delay it is the measured state.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg

from dexmo.ubot.params import UBotParameters
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose

GRAVITY = 9.81

STATE_WEIGHTS = (10.0, 200.0, 5.0, 10.0)
"""LQR state weights on (x [m], theta [rad], x_dot [m/s], theta_dot [rad/s])."""

DOCUMENTED_PUSH_N = 40.0
"""The push the balancing robot must survive: 40 N on the upper trunk for 0.1 s (4 N s)."""

YAW_DAMPING = 0.5
"""Differential wheel torque per rad/s of yaw rate (N m s)."""


@dataclass(frozen=True)
class PendulumModel:
    body_mass: float
    com_height: float
    body_inertia: float
    wheel_mass: float
    wheel_inertia: float
    wheel_radius: float

    def linear_system(self) -> tuple[np.ndarray, np.ndarray]:
        """Continuous-time (A, B) of the linearised wheeled inverted pendulum."""
        m, length, i = self.body_mass, self.com_height, self.body_inertia
        r = self.wheel_radius
        mass = np.array(
            [
                [m + self.wheel_mass + self.wheel_inertia / r**2, m * length],
                [m * length, i + m * length * length],
            ]
        )
        inv = np.linalg.inv(mass)
        a = np.zeros((4, 4))
        a[0, 2] = a[1, 3] = 1.0
        a[2:, 1] = inv @ np.array([0.0, m * GRAVITY * length])
        b = np.zeros((4, 1))
        b[2:, 0] = inv @ np.array([1.0 / r, -1.0])
        return a, b


def pendulum_from_physics(physics: UBotPhysics) -> PendulumModel:
    """Read the pendulum parameters off a copy of the MuJoCo model posed upright (the given
    physics is not touched). The copy is compiled once per set of robot parameters: the tour
    starts a balance controller several times."""
    return _upright_pendulum(physics.params)


@lru_cache(maxsize=8)
def _upright_pendulum(params: UBotParameters) -> PendulumModel:
    physics = UBotPhysics(params)
    pose(physics, "upright")
    m, d = physics.model, physics.data
    wheels = {m.body("left_wheel").id, m.body("right_wheel").id}
    bodies = [b for b in range(1, m.nbody) if b not in wheels]
    masses = m.body_mass[bodies]
    com = (masses[:, None] * d.xipos[bodies]).sum(axis=0) / masses.sum()
    axle = physics.axle_position()
    inertia = 0.0
    for b in bodies:
        rot = d.ximat[b].reshape(3, 3)
        inertia += (rot @ np.diag(m.body_inertia[b]) @ rot.T)[1, 1]
        dx, dz = d.xipos[b][0] - com[0], d.xipos[b][2] - com[2]
        inertia += m.body_mass[b] * (dx * dx + dz * dz)
    wheel_inertia = 0.0
    for b in wheels:
        rot = d.ximat[b].reshape(3, 3)
        wheel_inertia += (rot @ np.diag(m.body_inertia[b]) @ rot.T)[1, 1]
    wheel_inertia += float(
        sum(m.dof_armature[m.jnt_dofadr[m.joint(j).id]] for j in ("left_wheel", "right_wheel"))
    )
    return PendulumModel(
        body_mass=float(masses.sum()),
        com_height=float(com[2] - axle[2]),
        body_inertia=float(inertia),
        wheel_mass=float(sum(m.body_mass[b] for b in wheels)),
        wheel_inertia=wheel_inertia,
        wheel_radius=physics.params.wheel_radius,
    )


def lqr_gain(model: PendulumModel, torque_limit: float) -> np.ndarray:
    """K of the LQR (scipy's continuous algebraic Riccati solver), a new array each call."""
    return _lqr_gain(model, torque_limit).copy()


@lru_cache(maxsize=8)
def _lqr_gain(model: PendulumModel, torque_limit: float) -> np.ndarray:
    a, b = model.linear_system()
    q = np.diag(STATE_WEIGHTS)
    r = np.array([[1.0 / (2.0 * torque_limit) ** 2]])
    p = scipy.linalg.solve_continuous_are(a, b, q, r)
    gain: np.ndarray = np.linalg.solve(r, b.T @ p)
    return gain


def delay_predictor(
    model: PendulumModel, timestep: float, delay_steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """``(P, G)`` with which the state ``delay_steps`` physics steps ahead is
    ``P @ s + G @ u``: ``s`` the state now, ``u`` the total wheel torques already sent and
    still to act, oldest first (zero-order hold over each ``timestep``)."""
    if delay_steps < 1:
        raise ValueError(f"delay_predictor: delay_steps must be >= 1, got {delay_steps}")
    a, b = model.linear_system()
    block = np.zeros((5, 5))
    block[:4, :4], block[:4, 4:] = a * timestep, b * timestep
    step = scipy.linalg.expm(block)
    phi, gamma = step[:4, :4], step[:4, 4]
    powers = [np.eye(4)]
    for _ in range(delay_steps):
        powers.append(phi @ powers[-1])
    # s[k+d] = phi^d s[k] + sum_j phi^(d-1-j) gamma u[k+j], u[k+j] sent d steps before it acts
    inputs = np.column_stack([powers[delay_steps - 1 - j] @ gamma for j in range(delay_steps)])
    return powers[delay_steps], inputs


class BalanceController:
    """Upright balance: wheel torques from the LQR, arms and trunk held by their servos
    (through a predictor of the state where the actuators apply commands late)."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.model = pendulum_from_physics(physics)
        self.torque_limit = physics.params.torques.wheel
        self.gain = lqr_gain(self.model, self.torque_limit)
        self._gain_row = tuple(float(k) for k in self.gain[0])
        self._gyro = int(physics.model.sensor("imu_gyro").adr[0])
        m = physics.model
        wheels = ("left_wheel", "right_wheel")
        self._wheel_q = tuple(int(m.jnt_qposadr[m.joint(j).id]) for j in wheels)
        self._wheel_v = tuple(int(m.jnt_dofadr[m.joint(j).id]) for j in wheels)
        self.x_ref = 0.0
        delay = physics.delay_steps
        self._predictor = (
            delay_predictor(self.model, physics.timestep, delay) if delay > 0 else None
        )
        self._sent: deque[float] = deque([0.0] * delay, maxlen=max(delay, 1))

    def state(self) -> np.ndarray:
        """(x, theta, x_dot, theta_dot) of the wheeled inverted pendulum."""
        return np.array(self._state())

    def _state(self) -> tuple[float, float, float, float]:
        p, d = self.physics, self.physics.data
        theta = p.body_tilt()
        theta_dot = float(d.sensordata[self._gyro + 1])
        (ql, qr), (vl, vr) = self._wheel_q, self._wheel_v
        qpos, qvel = d.qpos, d.qvel
        wheels = (qpos[ql] + qpos[qr]) / 2.0
        wheel_rate = (qvel[vl] + qvel[vr]) / 2.0
        r = self.model.wheel_radius
        return (
            float(r * (wheels + theta) - self.x_ref),
            theta,
            float(r * (wheel_rate + theta_dot)),
            theta_dot,
        )

    def apply(self) -> float:
        """Set the wheel torques for this step, u = -K x (scalar arithmetic: it runs every
        physics step); return the total torque commanded."""
        k = self._gain_row
        x = self._state()
        if self._predictor is not None:
            phi, inputs = self._predictor
            x = tuple(phi @ np.array(x) + inputs @ np.array(self._sent))
        total = -(k[0] * x[0] + k[1] * x[1] + k[2] * x[2] + k[3] * x[3])
        limit = 2 * self.torque_limit
        total = max(-limit, min(limit, total))
        if self._predictor is not None:
            self._sent.append(total)
        diff = -YAW_DAMPING * float(self.physics.data.sensordata[self._gyro + 2])
        self.physics.drive_wheels(total / 2 - diff, total / 2 + diff)
        return total


def balance(
    physics: UBotPhysics,
    seconds: float,
    *,
    push_newton: float = 0.0,
    push_at: float = 1.0,
    push_duration: float = 0.1,
) -> dict[str, float]:
    """Balance upright for ``seconds``, optionally pushing the trunk forward with
    ``push_newton`` N for ``push_duration`` s at ``push_at`` s. Reports the worst tilt and
    whether the robot stayed up (no contact but the wheels)."""
    controller = BalanceController(physics)
    pose(physics, "upright")
    trunk = physics.model.body("upper_body").id
    worst = 0.0
    fell = False
    peak = 0.0
    for _ in range(int(seconds / physics.timestep)):
        t = physics.time
        physics.data.xfrc_applied[trunk, 0] = (
            push_newton if push_at <= t < push_at + push_duration else 0.0
        )
        peak = max(peak, abs(controller.apply()))
        physics.step()
        worst = max(worst, abs(physics.body_tilt()))
        parts = set(physics.support_forces())
        if parts - {"left_wheel", "right_wheel"}:
            fell = True
            break
    physics.data.xfrc_applied[trunk] = 0.0
    return {
        "worst_tilt_rad": worst,
        "fell": fell,
        "final_tilt_rad": physics.body_tilt(),
        "peak_wheel_torque_nm": peak,
        "duration_s": physics.time,
    }
