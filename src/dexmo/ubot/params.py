"""The one parameter set of the simulated uBot-5.

Every physical number of the robot lives here, with its source or the reason for the estimate
(also tabulated in ``src/dexmo/ubot/README.md``). The sagittal kinematics and the quasi-static
knuckle-walking plant read this set (and the MuJoCo model will), so changing a value here changes
every consumer. Lengths in metres, masses in kilograms, torques in newton-metres, angles in
radians.

Published facts used: uBot-5 is an 11-DOF, two-wheeled, dynamically balancing mobile manipulator
with a rotating trunk and two 4-DOF arms (Sec. I); its body is much heavier than its arms
(Sec. III-B); an inertial reel removing 5 kg made knuckle walking feasible on the hardware
(Fig. 9). Everything else is an estimate, chosen so that the postures of Fig. 2 and 5 are
reachable: the quadruped at body tilt pi/6 with a vertical forelimb must reach the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

SIDES = ("left", "right")
"""The robot's two arms, left first: every name of a side-specific model element begins with
one (``left_elbow``, ``right_knuckle``), and Table I's left and right controllers follow it."""


@dataclass(frozen=True)
class ArmJointLimits:
    """Joint ranges of one arm (rad), in the joint conventions of :mod:`dexmo.ubot.sagittal`."""

    shoulder_pitch: tuple[float, float] = (-6.2, 0.6)
    """1.08 turns (was 1.67). The shoulder turns through the overhead position: from prone
    (0 rad, arms along the trunk) the arms swing backwards, up and over, into the push-up
    configuration and on to the quadruped (-4.74 rad) and the upright arms (-5.93 rad); the
    range is what the tour and the posed starts use (-5.95 to 0.35 rad) plus 0.25 rad. A stop
    at the overhead position would make the push-up from prone impossible."""
    shoulder_roll: tuple[float, float] = (-0.6, 0.6)
    upper_arm_rotation: tuple[float, float] = (-1.6, 1.6)
    elbow: tuple[float, float] = (-0.3, 2.8)


@dataclass(frozen=True)
class TorqueLimits:
    """Actuator torque limits (N m). Estimates for small DC gear motors; the torque analysis of
    the knuckle-walking gait compares its static torques against these."""

    wheel: float = 10.0
    trunk_rotation: float = 20.0
    shoulder_pitch: float = 16.0
    shoulder_roll: float = 10.0
    upper_arm_rotation: float = 5.0
    elbow: float = 8.0
    """The paper calls the elbow 'relatively weak' (Sec. III-A): lowest of the large arm joints."""


@dataclass(frozen=True)
class MotorRating:
    """One arm joint's drive (output side of the gearbox), for the thermal analysis of
    :mod:`dexmo.analysis.thermal`. Estimates: no uBot-5 motor data is published."""

    continuous_nm: float
    """Torque the drive can hold indefinitely: its winding then settles at the limit."""
    peak_nm: float
    """Largest torque it can give at all (the actuator's force limit in the model)."""
    thermal_time_constant_s: float


@dataclass(frozen=True)
class MotorModel:
    """How the drives heat (:mod:`dexmo.analysis.thermal`); their peak torques are
    :class:`TorqueLimits`. Estimates: no uBot-5 motor data is published."""

    continuous_fraction: float = 0.4
    """Continuous rating as a fraction of peak torque, every drive: small geared DC motors stall
    at 2.5-4 times their continuous torque; 0.4 is the middle of that range, not fitted to the
    paper's finding."""
    thermal_time_constant_s: float = 30.0
    """Winding time constant of the first-order thermal model (small DC motors: 10-40 s)."""
    ambient_c: float = 25.0
    winding_limit_c: float = 125.0
    """Winding temperature limit (deg C): class F insulation less a margin, as small DC motors
    are rated (Maxon RE: 125 deg C)."""


@dataclass(frozen=True)
class UBotParameters:
    """Geometry, masses, limits and contact properties of the uBot-5 (see module docstring)."""

    # --- sagittal geometry of Fig. 3 -------------------------------------------------------
    wheel_radius: float = 0.10
    """Estimate: wheels drawn at roughly a sixth of the upright height in Fig. 1."""
    l1: float = 0.36
    """Wheel axle to shoulder joint A along the body axis (Fig. 3). Estimate."""
    l2: float = 0.24
    """Shoulder to elbow (upper arm, Fig. 3). Estimate: arm reaches the floor at tilt pi/6."""
    l3: float = 0.26
    """Elbow to knuckle centre (forelimb, Fig. 3). Estimate, as l2."""
    knuckle_radius: float = 0.025
    """Ball-shaped endpoint that makes ground contact."""
    wheel_half_width: float = 0.012
    """Half the wheel's tread width. With the wheel contact at ``track_width / 2`` = 0.15 m and
    the arm's plane at ``shoulder_offset`` = 0.19 m, a 2.4 cm tread leaves the knuckle ball 3 mm
    and the forearm 8 mm of lateral clearance as the arm swings past the wheel (a 4 cm tread
    overlapped them by 5 mm, invisible while robot geoms did not collide with each other)."""
    upper_arm_radius: float = 0.025
    forearm_radius: float = 0.02
    """Capsule radii of the arm links (collision and inertia shape only; masses below)."""

    # --- ground-plane geometry of Fig. 4 ----------------------------------------------------
    track_width: float = 0.30
    """Distance between the two wheel-ground contacts. Estimate."""
    shoulder_offset: float = 0.19
    """Lateral distance of each shoulder from the body mid-plane (arms clear the wheels)."""

    # --- body ---------------------------------------------------------------------------------
    trunk_height: float = 0.48
    """Trunk length along the body axis, measured from the axle (top 0.12 m above shoulder)."""
    trunk_depth: float = 0.14
    """Trunk front-to-back thickness; in prone the trunk rests on the floor on this face."""
    trunk_width: float = 0.22
    head_radius: float = 0.07
    upright_height_target: float = 0.70
    """Published envelope: 60-75 cm tall upright (issue 4); the model is checked against it."""

    # --- masses (sum about 19 kg) ---------------------------------------------------------
    trunk_mass: float = 12.4
    """Batteries, computer and drive electronics sit in the trunk: body >> arms (Sec. III-B)."""
    trunk_com_height: float = 0.20
    """Trunk COM along the body axis above the axle. Low, battery-heavy base. Estimate."""
    trunk_rotation_height: float = 0.30
    """Height of the trunk-rotation joint above the axle: the upper trunk (shoulders, head)
    turns about the body axis above it."""
    upper_trunk_mass: float = 3.4
    """Part of ``trunk_mass`` that turns with the trunk-rotation joint."""
    head_mass: float = 1.0
    wheel_mass: float = 1.0
    shoulder_mass: float = 0.4
    upper_arm_mass: float = 0.8
    forearm_mass: float = 0.6
    reel_offload: float = 5.0
    """Fig. 9: the inertial reel reduced the effective mass by 5 kg (the analyses' default
    reel, ``--reel-kg 5``; the model carries no reel unless asked, :class:`UBotPhysics`)."""
    max_standing_reel: float = 10.0
    """The heaviest reel (kg) under which the simulated robot still stands on its knuckles: from
    every seed's settled quadruped the quadruped and both tripod stabilizers hold (measured,
    ``benchmarks/reel_limit.py``: 10.0 kg on seeds 0-299; 10.25 kg held on seeds 0-99 but not
    on one of 100-199; at 10.5 kg 2 of 25 quadrupeds fail; from 11.5 kg none stands). The
    knuckle-walking plant refuses a heavier reel up front. Measured for these parameters:
    change a mass and measure it again (the model README's row)."""

    # --- actuation, contact ---------------------------------------------------------------
    torques: TorqueLimits = field(default_factory=TorqueLimits)
    motors: MotorModel = field(default_factory=MotorModel)
    limits: ArmJointLimits = field(default_factory=ArmJointLimits)
    wheel_friction: float = 1.0
    """Rubber on a hard floor."""
    knuckle_friction: float = 0.9
    body_friction: float = 0.6

    @property
    def total_mass(self) -> float:
        arm = self.shoulder_mass + self.upper_arm_mass + self.forearm_mass
        return self.trunk_mass + self.head_mass + 2.0 * self.wheel_mass + 2.0 * arm

    def motor_rating(self, joint: str) -> MotorRating:
        """The drive of ``joint`` (``shoulder_pitch`` ... ``elbow``, with or without a side
        prefix): peak from :class:`TorqueLimits`, continuous from :class:`MotorModel`."""
        name = joint.removeprefix("left_").removeprefix("right_")
        peak = getattr(self.torques, name, None)
        if not isinstance(peak, float):
            raise KeyError(f"no drive named {joint!r}")
        m = self.motors
        return MotorRating(m.continuous_fraction * peak, peak, m.thermal_time_constant_s)

    def check_standing_reel(self, reel_kg: float, name: str = "reel_kg") -> None:
        """Raise :class:`ValueError`, naming the argument (``name``) and the limit, for a reel
        under which the robot cannot stand on its knuckles: ``reel_kg`` must be finite and in
        ``[0, max_standing_reel]``."""
        limit = self.max_standing_reel
        if not (math.isfinite(reel_kg) and 0.0 <= reel_kg <= limit):
            raise ValueError(
                f"{name} {reel_kg:g}: the robot stands on its knuckles only under a reel of 0 "
                f"to {limit:g} kg (the largest under which its quadruped and both tripods hold, "
                f"measured: max_standing_reel in src/dexmo/ubot/README.md)"
            )

    @property
    def arm_mass(self) -> float:
        return self.shoulder_mass + self.upper_arm_mass + self.forearm_mass

    @property
    def knuckle_drop(self) -> float:
        """Height of the axle above the knuckle centre when both touch the floor:
        ``wheel_radius - knuckle_radius``."""
        return self.wheel_radius - self.knuckle_radius

    def with_changes(self, **changes: object) -> UBotParameters:
        """A copy with some values changed, e.g. ``params.with_changes(l2=0.25)``."""
        return replace(self, **changes)  # type: ignore[arg-type]


DEFAULT_PARAMETERS = UBotParameters()
