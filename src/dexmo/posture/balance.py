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

Where the actuators apply each torque late (a variation's control delay, issue 31), the LQR
is designed with a heavier torque weight, until the delay costs at most 45 degrees of phase at
its fastest closed-loop pole (:func:`delay_margin_gain`). Tried and dropped: the full-gain LQR
acting on the state predicted through the delay (a Smith-style predictor); at the full design
the wheels' 290 rad/s pole still made the torques chatter at the drive's limit 66 % of the time,
and with the delay-margin design it only added tilt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg

from dexmo.posture.pushup_physics import CONTROL_PERIOD_STEPS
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

BALANCE_POINT_TAU_S = 0.1
"""Time constant (s) of the low-pass through which :meth:`BalanceController.track_balance_point`
follows the balance point: the sensed COM carries 3 mm of noise at a level-1 variation, 0.01 rad
of tilt at the COM's 0.3 m height."""


def balance_point_tilt(physics: UBotPhysics) -> float:
    """The body tilt (rad) at which the sensed COM would lie over the axle: the tilt now, less
    the angle the COM makes with the vertical through the axle, along the heading. With the arms
    reaching forward for a brace it is about -0.09 rad (the body leans back to carry them);
    balancing about 0 instead, the LQR rolls on towards an equilibrium it never reaches."""
    com_xy = physics.sensors.com_ground()
    axle = physics.axle_position()
    heading = physics.heading()
    ahead = (com_xy[0] - axle[0]) * math.cos(heading) + (com_xy[1] - axle[1]) * math.sin(heading)
    return physics.body_tilt() - math.atan2(float(ahead), float(physics.com()[2] - axle[2]))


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


@lru_cache(maxsize=64)
def _lqr_gain(model: PendulumModel, torque_limit: float) -> np.ndarray:
    a, b = model.linear_system()
    q = np.diag(STATE_WEIGHTS)
    r = np.array([[1.0 / (2.0 * torque_limit) ** 2]])
    p = scipy.linalg.solve_continuous_are(a, b, q, r)
    gain: np.ndarray = np.linalg.solve(r, b.T @ p)
    return gain


DELAY_PHASE_BUDGET = math.pi / 4
"""The phase (rad) a delay may cost at the closed loop's fastest pole: a 45-degree margin."""


def fastest_pole(model: PendulumModel, design_limit: float) -> float:
    """|lambda| (rad/s) of the fastest closed-loop pole of the LQR designed for
    ``design_limit`` (its ``R`` is ``1 / (2 design_limit)^2``)."""
    a, b = model.linear_system()
    return float(np.max(np.abs(np.linalg.eigvals(a - b @ _lqr_gain(model, design_limit)))))


def delay_margin_gain(model: PendulumModel, torque_limit: float, delay_s: float) -> np.ndarray:
    """The LQR gain for wheels that apply each torque ``delay_s`` late: designed as for
    :func:`lqr_gain`, with its torque weight raised (the design limit halved) until the delay
    costs at most :data:`DELAY_PHASE_BUDGET` at the fastest closed-loop pole. At the full
    design that pole is the wheels' own at 290 rad/s, which a 20 ms delay turns into a
    limit cycle of torques saturating 84 % of the time (the nominal robot balancing still);
    at 38 rad/s none saturates, and the 40 N push tilts it 0.077 rad (0.075 undelayed)."""
    if not delay_s > 0.0:
        raise ValueError(f"delay_margin_gain: delay_s must be positive, got {delay_s}")
    limit, budget = torque_limit, DELAY_PHASE_BUDGET / delay_s
    for _ in range(20):
        if fastest_pole(model, limit) <= budget:
            return lqr_gain(model, limit)
        limit /= 2.0
    raise ValueError(
        f"delay_margin_gain: no LQR design keeps a {delay_s * 1000:.0f} ms delay within "
        f"{DELAY_PHASE_BUDGET:.2f} rad at its fastest pole"
    )


class BalanceController:
    """Upright balance: wheel torques from the LQR (its delay-margin design where the wheels
    apply torques late), arms and trunk held by their servos."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.model = pendulum_from_physics(physics)
        self.torque_limit = physics.params.torques.wheel
        delay_s = physics.delay_steps * physics.timestep
        self.gain = (
            delay_margin_gain(self.model, self.torque_limit, delay_s)
            if delay_s > 0.0
            else lqr_gain(self.model, self.torque_limit)
        )
        self._gain_row = tuple(float(k) for k in self.gain[0])
        self._gyro = int(physics.model.sensor("imu_gyro").adr[0])
        m = physics.model
        wheels = ("left_wheel", "right_wheel")
        self._wheel_q = tuple(int(m.jnt_qposadr[m.joint(j).id]) for j in wheels)
        self._wheel_v = tuple(int(m.jnt_dofadr[m.joint(j).id]) for j in wheels)
        self.x_ref = 0.0
        self.tilt_ref = 0.0
        """The tilt the LQR balances about (rad): 0, upright, unless it tracks the balance point
        (:meth:`track_balance_point`)."""
        self._tracking = False
        self._steps = 0

    def track_balance_point(self, dt: float) -> None:
        """Move :attr:`tilt_ref` towards :func:`balance_point_tilt` (a first-order low-pass of
        time constant :data:`BALANCE_POINT_TAU_S`, ``dt`` after the last call; the first call
        jumps to it). Call once per control period while the arms move the COM."""
        target = balance_point_tilt(self.physics)
        if not self._tracking:
            self.tilt_ref, self._tracking = target, True
            return
        self.tilt_ref += min(1.0, dt / BALANCE_POINT_TAU_S) * (target - self.tilt_ref)

    def apply_at_balance_point(self) -> float:
        """:meth:`apply`, tracking the balance point once a control period
        (:data:`~dexmo.posture.pushup_physics.CONTROL_PERIOD_STEPS` calls). Call it every
        physics step while the arms move the COM: withdrawing them to balance, reaching
        forward for the brace."""
        if self._steps % CONTROL_PERIOD_STEPS == 0:
            self.track_balance_point(CONTROL_PERIOD_STEPS * self.physics.timestep)
        self._steps += 1
        return self.apply()

    def state(self) -> np.ndarray:
        """(x, theta - tilt_ref, x_dot, theta_dot) of the wheeled inverted pendulum."""
        return np.array(self._state())

    def _state(self) -> tuple[float, float, float, float]:
        """The state the gain acts on: the tilt is measured from :attr:`tilt_ref`, the axle
        travel from :attr:`x_ref`."""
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
            theta - self.tilt_ref,
            float(r * (wheel_rate + theta_dot)),
            theta_dot,
        )

    def apply(self) -> float:
        """Set the wheel torques for this step, u = -K x (scalar arithmetic: it runs every
        physics step); return the total torque commanded."""
        k = self._gain_row
        x = self._state()
        total = -(k[0] * x[0] + k[1] * x[1] + k[2] * x[2] + k[3] * x[3])
        limit = 2 * self.torque_limit
        total = max(-limit, min(limit, total))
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
