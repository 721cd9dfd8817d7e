"""Knuckle walking as an MDP (Sec. IV): Tables I-III, allowable actions, validity, reachability,
the transition model, and the :class:`Plant` protocol that the plants of :mod:`dexmo.plants`
implement. No MuJoCo imports in this package, and no plant."""

from dexmo.knuckle.actions import Action, State, allowable_actions
from dexmo.knuckle.exceptions import (
    InvalidActionError,
    KnuckleError,
    PlantFault,
    StanceLost,
    TableError,
    UnknownControllerError,
)
from dexmo.knuckle.plant import Plant, StepResult
from dexmo.knuckle.reachability import KnuckleMDP, Transition
from dexmo.knuckle.tables import CONTROLLERS, DESCRIPTIONS, KnuckleTables, controller_id
from dexmo.knuckle.transitions import (
    BASE_RELATIVE_RULES,
    DEFAULT_RULES,
    PAPER_COUNT_RULES,
    RULE_SETS,
    STABLE_QUADRUPED,
    TransitionRules,
    get_rules,
)
from dexmo.knuckle.validity import is_valid, why_invalid

__all__ = [
    "BASE_RELATIVE_RULES",
    "CONTROLLERS",
    "DEFAULT_RULES",
    "DESCRIPTIONS",
    "PAPER_COUNT_RULES",
    "RULE_SETS",
    "STABLE_QUADRUPED",
    "Action",
    "InvalidActionError",
    "KnuckleError",
    "KnuckleMDP",
    "KnuckleTables",
    "Plant",
    "PlantFault",
    "StanceLost",
    "State",
    "StepResult",
    "TableError",
    "Transition",
    "TransitionRules",
    "UnknownControllerError",
    "allowable_actions",
    "controller_id",
    "get_rules",
    "is_valid",
    "why_invalid",
]
