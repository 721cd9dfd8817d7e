"""A seeded, randomized uBot-5 and floor: what a held-out seed should vary (issue 31).

A nominal seed perturbs two arm set-points by 0.01 rad and tests almost nothing about the
physics. :class:`PhysicsVariation` draws, from a seed and a *level* (0: the nominal robot; 1:
the documented ranges of :class:`VariationRanges`; 1.5: half as wide again), the physics that
matters for knuckle walking and the postural tour:

* the friction of the knuckles, the wheels and the rest of the body on the floor;
* every link's mass (its inertia scaled with it) and the position of its centre of mass;
* each arm and trunk servo's stiffness (``kp``) and each arm joint's damping;
* the initial posture: an offset on every arm joint's first set-point;
* the floor's tilt, as gravity tilted by a roll and a pitch (the same physics as a tilted
  floor under a level world).

Each quantity is drawn uniformly within ``level`` times its range, by an RNG stream of its own
(``numpy.random.default_rng([seed, VARIATION_STREAM])``), so a seed's nominal noise is the same
with or without a variation, and the same seed and level give the same robot.
:meth:`PhysicsVariation.apply` writes it into a compiled ``MjModel`` (then ``mj_setConst``).

* noise on the COM, ZMP and contact-force estimates the controllers read
  (:mod:`dexmo.ubot.sensing`; drawn at run time, at every new physics state, by a stream of its
  own), and a delay between a command and the actuators applying it: one control period of the
  MuJoCo plant at level 1. Neither is random per seed: their sizes scale with the level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import mujoco
import numpy as np

from dexmo.ubot.mjcf import ARM_JOINTS
from dexmo.ubot.params import SIDES
from dexmo.ubot.sensing import EstimateNoise

VARIATION_STREAM = 31
"""The RNG stream of a variation (issue 31), apart from a seed's other draws."""


@dataclass(frozen=True)
class VariationRanges:
    """The documented ranges at level 1 (each a half-width: drawn uniformly within +-)."""

    friction: float = 0.30
    """Relative, on the knuckles', the wheels' and the body's floor friction each (nominal 0.9,
    1.0, 0.6): 0.63-1.17 on the knuckles. dexmo's guess, as the model README's friction is."""
    mass: float = 0.15
    """Relative, on every link's mass (issue 31)."""
    com_offset_m: float = 0.01
    """On each axis of every link's centre of mass (issue 31)."""
    servo_gain: float = 0.20
    """Relative, on every position servo's kp (issue 31)."""
    damping: float = 0.20
    """Relative, on every arm joint's damping (issue 31)."""
    posture_rad: float = 0.05
    """On every arm joint's first set-point (issue 31)."""
    floor_tilt_rad: float = math.radians(2.0)
    """On the floor's roll and its pitch each (issue 31)."""
    com_noise_m: float = 0.003
    """Standard deviation of the COM estimate's noise, per floor axis (m). dexmo's guess: the
    kinematic COM of a robot whose link masses are known to a few per cent, read through joint
    encoders, wanders by millimetres; the model error itself is ``com_offset_m``."""
    com_noise_tau_s: float = 0.1
    """Correlation time of the COM estimate's error (s), not scaled by the level: the error of
    a kinematic COM changes with the posture, over a tenth of a second, not at every step. With
    0 (white noise) the motions' stopping predicate, which extrapolates the COM's last step,
    stops a motion early: measured, the forward walks at level 1 succeed 10 % of the time
    (docs/robustness.md)."""
    zmp_noise_m: float = 0.005
    """Standard deviation of a ZMP estimate's noise, per floor axis (m). dexmo's guess: a
    centre of pressure from a few load cells, half a centimetre."""
    force_noise: float = 0.05
    """Relative standard deviation of each support's normal-force estimate. dexmo's guess: 5 %
    of a load cell's reading."""
    delay_s: float = 0.02
    """Between a command and the actuators applying it (s): one control period of the MuJoCo
    plant (``MuJoCoConfig.control_period_steps`` 10 x 2 ms; issue 31)."""


DEFAULT_RANGES = VariationRanges()

FRICTION_PARTS = ("knuckle", "wheel", "body")
"""The friction groups: the two knuckle geoms, the two wheel geoms, every other robot geom."""


MAX_LEVEL = 3.0
"""The widest randomization taken: three times the documented ranges."""


def check_level(level: float, name: str = "randomize") -> float:
    """``level``, or a :class:`ValueError` naming ``name`` when it is not in [0, MAX_LEVEL]."""
    if not (math.isfinite(level) and 0.0 <= level <= MAX_LEVEL):
        raise ValueError(f"{name} must be a level in [0, {MAX_LEVEL:g}], got {level}")
    return level


def _uniform(
    rng: np.random.Generator, half_width: float, size: int | tuple[int, int] | None = None
) -> Any:
    return rng.uniform(-half_width, half_width, size)


@dataclass(frozen=True)
class PhysicsVariation:
    """One randomized robot and floor (module docstring); build it with :meth:`sample`."""

    seed: int
    level: float
    friction_scale: MappingProxyType[str, float]
    """Per friction group (:data:`FRICTION_PARTS`), the factor on its sliding friction."""
    mass_scale: tuple[float, ...]
    """Per robot body (model order, the world body excluded), the factor on mass and inertia."""
    com_offset_m: tuple[tuple[float, float, float], ...]
    """Per robot body, the shift of its centre of mass (body frame, m)."""
    servo_gain_scale: MappingProxyType[str, float]
    """Per position servo (actuator name), the factor on its kp."""
    damping_scale: MappingProxyType[str, float]
    """Per arm joint (joint name), the factor on its damping."""
    posture_offset_rad: MappingProxyType[str, float]
    """Per arm joint (joint name), the offset on its first set-point (rad)."""
    floor_tilt_rad: tuple[float, float]
    """Roll and pitch of the floor (rad): gravity is tilted by them."""
    estimate_noise: EstimateNoise = EstimateNoise()
    """The noise on the estimates the controllers read (:mod:`dexmo.ubot.sensing`)."""
    delay_s: float = 0.0
    """Between a command and the actuators applying it (s)."""
    ranges: VariationRanges = field(default=DEFAULT_RANGES, repr=False)

    @classmethod
    def sample(
        cls,
        model: mujoco.MjModel,
        seed: int,
        level: float,
        ranges: VariationRanges = DEFAULT_RANGES,
    ) -> PhysicsVariation:
        """The variation of ``seed`` at ``level`` for the robot of ``model``."""
        check_level(level, "PhysicsVariation: level")
        if seed < 0:
            raise ValueError(f"PhysicsVariation: seed must be >= 0, got {seed}")
        rng = np.random.default_rng([seed, VARIATION_STREAM])
        bodies = model.nbody - 1  # every body but the world
        friction = {p: 1.0 + float(_uniform(rng, level * ranges.friction)) for p in FRICTION_PARTS}
        mass = 1.0 + _uniform(rng, level * ranges.mass, bodies)
        offsets = _uniform(rng, level * ranges.com_offset_m, (bodies, 3))
        joints = [f"{s}_{j}" for s in SIDES for j in ARM_JOINTS]
        servos = ["trunk_rotation", *joints]  # the position servos (the wheels are motors)
        gains = 1.0 + _uniform(rng, level * ranges.servo_gain, len(servos))
        damping = 1.0 + _uniform(rng, level * ranges.damping, len(joints))
        posture = _uniform(rng, level * ranges.posture_rad, len(joints))
        tilt = _uniform(rng, level * ranges.floor_tilt_rad, 2)
        return cls(
            seed,
            level,
            MappingProxyType(friction),
            tuple(float(v) for v in mass),
            tuple((float(a), float(b), float(c)) for a, b, c in offsets),
            MappingProxyType(dict(zip(servos, (float(g) for g in gains), strict=True))),
            MappingProxyType(dict(zip(joints, (float(d) for d in damping), strict=True))),
            MappingProxyType(dict(zip(joints, (float(q) for q in posture), strict=True))),
            (float(tilt[0]), float(tilt[1])),
            EstimateNoise(
                level * ranges.com_noise_m,
                level * ranges.zmp_noise_m,
                level * ranges.force_noise,
                ranges.com_noise_tau_s,
            ),
            level * ranges.delay_s,
            ranges,
        )

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write this variation into ``model`` (compiled for the same robot), then recompute
        the constants that depend on it (``mj_setConst``)."""
        if len(self.mass_scale) != model.nbody - 1:
            raise ValueError(
                f"PhysicsVariation: drawn for {len(self.mass_scale)} bodies, the model has "
                f"{model.nbody - 1}"
            )
        floor = model.geom("floor").id
        special = {
            model.geom(f"{s}_{part}").id: part for s in SIDES for part in ("knuckle", "wheel")
        }
        for g in range(model.ngeom):
            if g != floor and model.geom_bodyid[g] != 0:
                model.geom_friction[g, 0] *= self.friction_scale[special.get(g, "body")]
        for b, (scale, offset) in enumerate(
            zip(self.mass_scale, self.com_offset_m, strict=True), start=1
        ):
            model.body_mass[b] *= scale
            model.body_inertia[b] *= scale
            model.body_ipos[b] += offset
        for name, scale in self.servo_gain_scale.items():
            k = model.actuator(name).id
            model.actuator_gainprm[k, 0] *= scale
            model.actuator_biasprm[k, 1] *= scale
        for name, scale in self.damping_scale.items():
            model.dof_damping[model.jnt_dofadr[model.joint(name).id]] *= scale
        roll, pitch = self.floor_tilt_rad
        g = model.opt.gravity
        weight = float(np.linalg.norm(g))
        pitch += math.atan2(-float(g[0]), -float(g[2]))  # a ramp's slope (dexmo.ubot.terrain)
        # gravity in the world of a floor tilted by roll (about x), then pitch (about y)
        model.opt.gravity[:] = (
            -weight * math.sin(pitch) * math.cos(roll),
            weight * math.sin(roll),
            -weight * math.cos(pitch) * math.cos(roll),
        )
        mujoco.mj_setConst(model, data)

    def to_dict(self) -> dict[str, Any]:
        """The drawn values, for a run's JSON."""
        return {
            "seed": self.seed,
            "level": self.level,
            "friction_scale": dict(self.friction_scale),
            "mass_scale_range": [min(self.mass_scale), max(self.mass_scale)],
            "com_offset_max_m": max(max(abs(v) for v in o) for o in self.com_offset_m),
            "servo_gain_scale_range": [
                min(self.servo_gain_scale.values()),
                max(self.servo_gain_scale.values()),
            ],
            "posture_offset_max_rad": max(abs(v) for v in self.posture_offset_rad.values()),
            "floor_tilt_deg": [math.degrees(v) for v in self.floor_tilt_rad],
            "com_noise_m": self.estimate_noise.com_m,
            "zmp_noise_m": self.estimate_noise.zmp_m,
            "force_noise": self.estimate_noise.force,
            "delay_s": self.delay_s,
        }
