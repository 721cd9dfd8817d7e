"""The Table I controllers and the push-up, each defined once over a small context Protocol
(:mod:`dexmo.controllers.context`), MuJoCo-free: the quasi-static plant
(:mod:`dexmo.plants.quasistatic`) and the MuJoCo plant (:mod:`dexmo.plants.mujoco`) both run
them. Their shared numbers live in :mod:`dexmo.controllers.parameters`."""

from dexmo.controllers.context import ArmContext, StanceContext
from dexmo.controllers.frames import forward_axis, to_base, to_world
from dexmo.controllers.moment_residual import (
    STABILIZERS,
    SurfaceContact,
    balancing_forces,
    equilibrium_polygon,
    floor_balance_point,
    moment_residual,
    moment_residual_stabilizer,
    registered_balance_point,
    runs_moment_residual,
)
from dexmo.controllers.motion import (
    DIRECTION,
    MOTIONS,
    TABLE_I_MOTIONS,
    BaseMotion,
    MotionPredicate,
    check_definitions,
    motion_direction,
)
from dexmo.controllers.parameters import DEFAULT_CONTROL, ControlParameters
from dexmo.controllers.place_endpoint import place_target
from dexmo.controllers.pushup import pushup_controller
from dexmo.controllers.raise_endpoint import (
    height_controller,
    manipulability,
    manipulability_gradient,
    remaining_support_margin,
)
from dexmo.controllers.stabilizer import (
    STABILIZER_RESOURCE,
    limited_base_step,
    registered_zmp,
    stance_stabilizer,
    zmp_sensitivity,
)

__all__ = [
    "DEFAULT_CONTROL",
    "DIRECTION",
    "MOTIONS",
    "STABILIZERS",
    "STABILIZER_RESOURCE",
    "TABLE_I_MOTIONS",
    "ArmContext",
    "BaseMotion",
    "ControlParameters",
    "check_definitions",
    "MotionPredicate",
    "StanceContext",
    "SurfaceContact",
    "balancing_forces",
    "equilibrium_polygon",
    "floor_balance_point",
    "moment_residual",
    "moment_residual_stabilizer",
    "registered_balance_point",
    "runs_moment_residual",
    "forward_axis",
    "height_controller",
    "limited_base_step",
    "manipulability",
    "manipulability_gradient",
    "motion_direction",
    "place_target",
    "registered_zmp",
    "pushup_controller",
    "remaining_support_margin",
    "stance_stabilizer",
    "to_base",
    "to_world",
    "zmp_sensitivity",
]
