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
