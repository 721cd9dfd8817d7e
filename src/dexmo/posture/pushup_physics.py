r"""The push-up of Sec. III-A executed on the MuJoCo uBot-5.

As on the real robot, the controller measures :math:`\theta_2, \theta_3` with the joint encoders
and determines :math:`\theta_1, \theta_4, l_4` from the closed-chain relations
(:func:`dexmo.ubot.sagittal.closed_chain`); the stack ``shoulder ◁ forelimb`` of
:mod:`dexmo.posture.pushup` turns them into arm reference updates, and the wheel references
follow the change in :math:`l_4` so that wheels and arms do not fight through ground friction
(the knuckles stay put, the axle moves by :math:`-\Delta l_4`). Both arms get the same sagittal
references; all other joints hold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dexmo.basis import delay_compensated_gain
from dexmo.knuckle.vocabulary import SIDES
from dexmo.plants.mujoco.phase import KnuckleSlip, PhaseMonitor
from dexmo.plants.mujoco.wheels import WheelServo
from dexmo.posture.pushup import pushup_controller
from dexmo.ubot.physics import UBotPhysics, wrap_angle
from dexmo.ubot.sagittal import SagittalPose, arm_angles_for, closed_chain

CONTROL_PERIOD_STEPS = 10
"""Physics steps per control update (20 ms at the model's 2 ms timestep)."""

PUSHUP_GAIN = 0.5
"""Descent gain of the push-up stack per control period, with the actuators applying each
command at once (the nominal robot; a delay scales it, :mod:`dexmo.basis.delay`)."""

MAX_JOINT_RATE = 0.8
"""Largest arm reference rate (rad/s); the update is scaled down uniformly to respect it."""


@dataclass
class PushupRun:
    theta1_ref: float
    success: bool
    duration_s: float
    final_theta1_error_rad: float
    worst_forelimb_deviation_rad: float
    peak_torques_nm: dict[str, float]
    fell: bool
    samples: list[tuple[float, float, float]] = field(default_factory=list)
    """(time, measured theta1, measured theta4) at every control update."""
    slip_m: float = 0.0
    """Largest slide of a loaded knuckle over its contact (:class:`KnuckleSlip`)."""


class _Encoders:
    """The closed-chain estimate from the encoders (the push-up controller's context)."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.pose: SagittalPose = self.read()

    def read(self) -> SagittalPose:
        p = self.physics
        left, right = SIDES
        theta2 = (p.shoulder_angle(left) + p.shoulder_angle(right)) / 2.0
        theta3 = (p.elbow_angle(left) + p.elbow_angle(right)) / 2.0
        self.pose = closed_chain(theta2, theta3, p.params)
        return self.pose


class _Servos:
    """Sagittal arm references (both arms alike) and wheel references."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        self.shoulder = float(np.mean([physics.joint_angle(f"{s}_shoulder_pitch") for s in SIDES]))
        self.elbow = float(np.mean([physics.joint_angle(f"{s}_elbow") for s in SIDES]))
        self.wheels = WheelServo(physics)
        self.wheel = self.wheels.ref
        m = physics.model
        self._shoulders = [m.actuator(f"{s}_shoulder_pitch").id for s in SIDES]
        self._elbows = [m.actuator(f"{s}_elbow").id for s in SIDES]

    def command_arms(self) -> None:
        ctrl = self.physics.data.ctrl
        for act in self._shoulders:
            ctrl[act] = self.shoulder
        for act in self._elbows:
            ctrl[act] = self.elbow

    def hold_wheels(self) -> None:
        """Send the wheel references (the wheel actuators' position mode)."""
        self.wheels.apply()


def _body_contact(physics: UBotPhysics) -> bool:
    return physics.body_on_floor()


def pushup_arm_targets(physics: UBotPhysics) -> tuple[float, float]:
    """Shoulder-pitch and elbow angles of the push-up configuration at the current body tilt:
    forelimbs vertical, knuckles on the floor. The shoulder angle q = pi - theta2 is wrapped to
    (-pi, pi]: from prone the shoulder turns backwards, over the top."""
    theta2, theta3 = arm_angles_for(physics.body_tilt(), math.pi / 2, physics.params)
    return wrap_angle(math.pi - theta2), theta3


def arms_to_pushup(
    physics: UBotPhysics, duration: float = 1.5, offsets: tuple[float, float] = (0.0, 0.0)
) -> dict[str, float]:
    """From prone, swing both arms up and over into the push-up configuration (plus
    ``offsets`` on the shoulder and elbow targets), then settle 0.3 s. Returns peak torques."""
    servos = _Servos(physics)
    target_shoulder, target_elbow = pushup_arm_targets(physics)
    target_shoulder += offsets[0]
    target_elbow += offsets[1]
    start_s, start_e = servos.shoulder, servos.elbow
    steps = int(duration / physics.timestep)
    monitor = PhaseMonitor(physics)
    servos.hold_wheels()
    for k in range(steps):
        a = 0.5 - 0.5 * math.cos(math.pi * (k + 1) / steps)
        servos.shoulder = start_s + a * (target_shoulder - start_s)
        servos.elbow = start_e + a * (target_elbow - start_e)
        servos.command_arms()
        monitor.advance()
    monitor.advance(int(0.3 / physics.timestep))  # settle at the targets
    return monitor.peak_dict()


def run_pushup(
    physics: UBotPhysics,
    theta1_ref: float,
    *,
    reversed_priority: bool = False,
    max_time: float = 8.0,
    tolerance: float = 0.02,
) -> PushupRun:
    """Run the push-up stack in physics until theta1 is within ``tolerance`` of the reference and
    both objectives have converged, or ``max_time`` passes."""
    # commands that act late need a smaller step (dexmo.basis.delay): at 0.5 with a level-1
    # robot's 20 ms delay the squaring push-up did not converge within 8 s on 12 of 30
    # randomized robots (seeds 7000-7029); at 0.25 it took 0.7-0.8 s
    gain = delay_compensated_gain(PUSHUP_GAIN, physics.delay_steps / CONTROL_PERIOD_STEPS)
    stack = pushup_controller(
        theta1_ref, gain=gain, reversed_priority=reversed_priority, phi_tolerance=1e-5
    )
    encoders = _Encoders(physics)
    servos = _Servos(physics)
    start = physics.time
    worst = 0.0
    monitor = PhaseMonitor(physics)
    samples = []
    r = physics.params.wheel_radius
    dt = CONTROL_PERIOD_STEPS * physics.timestep
    success = fell = False
    slip = KnuckleSlip(physics)
    while physics.time - start < max_time:
        pose = encoders.read()
        d2, d3 = stack.update(encoders)  # Eq. (2), every predicate stepped
        scale = max(abs(d2), abs(d3)) / (MAX_JOINT_RATE * dt)
        if scale > 1.0:
            d2, d3 = d2 / scale, d3 / scale
        servos.shoulder -= d2  # q = pi - theta2
        servos.elbow += d3
        d_l4 = pose.dl4_dtheta2 * d2 + pose.dl4_dtheta3 * d3
        d_theta1 = pose.dtheta1_dtheta2 * d2 + pose.dtheta1_dtheta3 * d3
        for w in SIDES:  # axle moves by -d_l4 with the knuckles fixed: x = r (q_w + theta1)
            servos.wheel[w] += -d_l4 / r - d_theta1
        servos.command_arms()
        servos.hold_wheels()
        monitor.advance(CONTROL_PERIOD_STEPS)
        slip.sample()
        theta1 = physics.body_tilt()
        theta4 = physics.forelimb_attitude("left")
        samples.append((physics.time - start, theta1, theta4))
        worst = max(worst, abs(theta4 - math.pi / 2))
        if theta1_ref < 1.4 and _body_contact(physics) and physics.time - start > 1.0:
            fell = True
            break
        converged = all(c.predicate.converged for c in stack.levels)
        if converged and abs(theta1 - theta1_ref) < tolerance:
            success = True
            break
    peaks = monitor.peak_dict()
    return PushupRun(
        theta1_ref,
        success,
        physics.time - start,
        abs(physics.body_tilt() - theta1_ref),
        worst,
        peaks,
        fell,
        samples,
        slip.slip,
    )
