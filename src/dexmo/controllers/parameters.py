"""The numbers the Table I controllers share, each defined once (Sec. III-B, IV-B).

Both plants read these: the quasi-static plant (:mod:`dexmo.plants.quasistatic`) and the MuJoCo
plant (:mod:`dexmo.plants.mujoco`). Where the two plants need different values for the same
role (the stabilizer tolerance: geometry converges exactly, measured physics does not), both
values are here, named for the plant, with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ControlParameters:
    """Named parameters of the Table I controllers and the push-up."""

    allowable_distance: float = 0.03
    """Sec. IV-B: a motion converges when the COM projection strays this far from the active
    stance's ZMP (3 cm)."""
    stance_tilt: float = math.pi / 6
    """Body tilt theta_1 of the quadruped and tripods (Sec. III-C)."""
    stance_tilt_bound: float = 0.1
    """A stance holds only while its body tilt is within this (rad) of :attr:`stance_tilt`."""
    stabilizer_tolerance: float = 0.015
    """MuJoCo plant: a stabilizer has converged when the measured |COM - ZMP| is below this
    (m). Contact forces and servo compliance keep the measured COM moving by about 5 mm."""
    geometric_stabilizer_tolerance: float = 1e-3
    """Quasi-static plant: the same predicate on exact geometry (m); ten times the snap grid."""
    minimum_margin: float = 0.01
    """A motion also stops before the COM comes this close (m) to the edge of the active
    stance's own support polygon, so that its free endpoint can still be lifted."""
    mujoco_minimum_margin: float = 0.025
    """MuJoCo plant: the same stopping rule, deeper. A tripod whose COM a rotation had brought
    1.2 cm from its edge tipped when its free knuckle was raised (the stance's margin fell to
    0.3 cm and the COM left its allowance; seed 0, the quasi-static plant's rotate gait); from
    2 cm it holds. 2.5 cm leaves room for the raise's few millimetres."""
    zmp_margin: float = 0.02
    """Quasi-static plant: a stance's ZMP is the point nearest the COM this far (m) inside its
    support polygon (:mod:`dexmo.plants.quasistatic.plant`)."""
    mujoco_zmp_margin: float = 0.04
    """MuJoCo plant: the same rule as :attr:`zmp_margin`, deeper, for the compliance of a real
    body: with the registered ZMP 2 cm inside a tripod the stabilizer converges (within its
    1.5 cm tolerance) with the COM only 1.4 cm inside, and raising the free knuckle from there
    tipped the robot (seed 0). 4 cm was chosen from 2, 3 and 4 cm on seed 0's forward gait.
    (It was 8 cm, nearly the tripod's 9.6 cm incircle, before the trunk drive was stiffened and
    the arm IK stopped following the trunk's measured twist; the stabilizer then turned the base
    0.3 rad, which stretched the stance arm to its singularity.)"""
    place_lateral: float = 0.08
    """MuJoCo plant: lateral distance (m) from the body mid-plane at which a place controller
    puts its knuckle (:func:`~dexmo.controllers.place_endpoint.place_target`). The quadruped's
    knuckles sit under the shoulders, 0.19 m out, outside the 0.15 m wheel contacts: a tripod
    over one of them holds the COM only 1.5-2 cm inside its support polygon, and raising the
    other knuckle from there tipped the robot. Placed 0.08 m out, inside the wheel track, the
    tripod a place forms holds the COM 6-7 cm inside (seed 0) and the learned forward gait walks
    in physics. Chosen from 0.08 and 0.10 on seed 0; the knuckles stay 0.16 m apart. The
    quasi-static plant keeps the shoulder line
    (:attr:`dexmo.plants.quasistatic.QuasiStaticConfig.place_lateral` says why)."""
    raised_height: float = 0.08
    """How high (m) a raised endpoint's knuckle is lifted above its floor contact."""
    support_load: float = 1.0
    """A contact supports the robot when it carries more than this normal force (N)."""
    control_period_steps: int = 10
    """MuJoCo plant: physics steps per control update (20 ms at the model's 2 ms timestep)."""
    max_base_speed: float = 0.05
    """MuJoCo plant: largest commanded base speed (m/s) of a stabilizer or motion."""
    max_turn_rate: float = 0.25
    """MuJoCo plant: largest commanded turning rate (rad/s) of a stabilizer or motion."""

    def __post_init__(self) -> None:
        for name in (
            "allowable_distance",
            "stabilizer_tolerance",
            "geometric_stabilizer_tolerance",
            "raised_height",
            "max_base_speed",
            "max_turn_rate",
        ):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"ControlParameters.{name} must be positive")
        if self.stabilizer_tolerance >= self.allowable_distance:
            raise ValueError(
                "ControlParameters: stabilizer_tolerance must be below allowable_distance, or "
                "a converged stance would already count as moved"
            )


DEFAULT_CONTROL = ControlParameters()
