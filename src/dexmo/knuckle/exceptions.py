"""Errors raised by :mod:`dexmo.knuckle`."""

from __future__ import annotations


class KnuckleError(Exception):
    """Base class of knuckle-walking errors."""


class TableError(KnuckleError, ValueError):
    """A controller table (Table I-III) is malformed; the message names the table and entry."""


class UnknownControllerError(KnuckleError, KeyError):
    """A controller name or id that Table I does not have."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else super().__str__()


class InvalidActionError(KnuckleError, ValueError):
    """An action is not allowable (Table II) or not executable from a state (Table III)."""


class PlantFault(KnuckleError, RuntimeError):
    """The plant left its safe envelope: a fall (COM outside the support polygon), an arm out of
    reach, or a state without a converged stability controller."""


class StanceLost(PlantFault):
    """An action left no stability controller converged while the robot still stands: no body
    contact, both wheels and at least one knuckle loaded, the COM inside the polygon of its
    loaded contacts (issue 27, item 4: a controller that did not converge, not a fall). The MDP
    has no valid action from a state without a converged stability controller (Sec. IV-B), so
    the episode ends here as after a fall; learners and evaluations count these among their
    falls, and report how many of them were stance losses."""
