"""The control basis (Sec. II): potentials, resources, controllers, composition, predicates.

Robot-independent and pure NumPy. Typical use::

    from dexmo import basis
    forelimb = basis.Controller("forelimb", basis.QuadraticPotential(), theta4, arm, [pi / 2])
    shoulder = basis.Controller("shoulder", basis.QuadraticPotential(), theta1, arm, [0.0])
    pushup = shoulder << forelimb          # c(eps2^2) ◁ c(eps1^2), Sec. III-A
    plan = pushup.plan(context)            # inspect projectors and contributions
    delta_tau = pushup.update(context)     # apply
"""

from dexmo.basis.composition import (
    SUBJECT_TO,
    CompositionPlan,
    LevelPlan,
    PriorityStack,
    prioritized_update,
    subject_to,
)
from dexmo.basis.controller import Controller, ControllerOutput
from dexmo.basis.delay import delay_compensated_gain
from dexmo.basis.exceptions import (
    BasisError,
    CompositionError,
    InvalidParameterError,
    NonFiniteError,
    ShapeError,
    UnknownResourceError,
)
from dexmo.basis.linalg import pseudoinverse
from dexmo.basis.potentials import (
    FunctionPotential,
    Potential,
    PotentialGradient,
    QuadraticPotential,
    ResidualPotential,
)
from dexmo.basis.predicate import ConvergencePredicate, PredicateValue, state_bits
from dexmo.basis.resources import ConstantResource, ControlResource, SensorResource
from dexmo.basis.tasks import Task, solve_tasks

__all__ = [
    "SUBJECT_TO",
    "BasisError",
    "CompositionError",
    "CompositionPlan",
    "ConstantResource",
    "ControlResource",
    "Controller",
    "ControllerOutput",
    "ConvergencePredicate",
    "FunctionPotential",
    "InvalidParameterError",
    "LevelPlan",
    "NonFiniteError",
    "Potential",
    "PotentialGradient",
    "PredicateValue",
    "PriorityStack",
    "QuadraticPotential",
    "ResidualPotential",
    "SensorResource",
    "ShapeError",
    "Task",
    "UnknownResourceError",
    "delay_compensated_gain",
    "prioritized_update",
    "pseudoinverse",
    "solve_tasks",
    "state_bits",
    "subject_to",
]
