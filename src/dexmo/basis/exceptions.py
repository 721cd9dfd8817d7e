"""Errors raised by :mod:`dexmo.basis`; each message names the controller and resource at fault."""

from __future__ import annotations


class BasisError(Exception):
    """Base class of every control-basis error."""


class ShapeError(BasisError, ValueError):
    """An array handed to a potential, resource or controller has the wrong shape."""


class NonFiniteError(BasisError, ValueError):
    """A sensor value, reference or Jacobian contains NaN or infinity."""


class UnknownResourceError(BasisError, KeyError):
    """A controller asked a resource for something it does not provide."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0]) if self.args else super().__str__()


class InvalidParameterError(BasisError, ValueError):
    """A gain, threshold or other parameter is outside its valid range."""


class CompositionError(BasisError, ValueError):
    """Controllers cannot be composed as asked (e.g. the same controller twice in one stack)."""
