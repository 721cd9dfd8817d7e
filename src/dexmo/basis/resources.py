r"""Sensor resources :math:`\Omega_\sigma` and control resources :math:`\Omega_\tau` (Sec. II).

A :class:`ControlResource` names the references a controller drives (joint positions, wheel
positions, or higher-level parameters such as the paper's :math:`(y_z, \alpha)` of Sec. III-B).
A :class:`SensorResource` reads :math:`\sigma` from a robot context and knows its sensitivity
:math:`\partial\sigma/\partial\tau` to the control resources it is wired to. The context is
whatever object the robot layer passes (a MuJoCo wrapper, a quasi-static plant state, a plain
array); the control basis never looks inside it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dexmo.basis.exceptions import NonFiniteError, ShapeError, UnknownResourceError
from dexmo.basis.linalg import FloatArray

Reader = Callable[[Any], ArrayLike]


def _prefix(owner: str, separator: str) -> str:
    """An error message's opening words naming the controller that read a resource, if any
    (built only when an error is raised: the reads are on every control step's path)."""
    return f"controller {owner!r}{separator}" if owner else ""


@dataclass(frozen=True)
class ControlResource:
    """A named set of control references, e.g. ``ControlResource("arm", ("theta2", "theta3"))``."""

    name: str
    dofs: tuple[str, ...]

    def __post_init__(self) -> None:
        if not self.dofs:
            raise ShapeError(f"control resource {self.name!r} has no degrees of freedom")
        if len(set(self.dofs)) != len(self.dofs):
            raise ShapeError(f"control resource {self.name!r} repeats a dof: {self.dofs}")

    @cached_property
    def dimension(self) -> int:
        return len(self.dofs)


class SensorResource:
    r"""A sensor value :math:`\sigma` with its sensitivities :math:`\partial\sigma/\partial\tau`.

    Parameters
    ----------
    name:
        Used in every error message.
    dimension:
        Length of :math:`\sigma`.
    read:
        ``read(context) -> sigma``.
    sensitivities:
        For each control-resource name, ``f(context) -> dsigma/dtau`` of shape
        ``(dimension, control.dimension)``.
    """

    def __init__(
        self,
        name: str,
        dimension: int,
        read: Reader,
        sensitivities: Mapping[str, Reader] | None = None,
    ) -> None:
        if dimension < 1:
            raise ShapeError(f"sensor resource {name!r}: dimension must be >= 1, got {dimension}")
        self.name = name
        self.dimension = dimension
        self._read = read
        self._sensitivities = dict(sensitivities or {})

    @property
    def controls(self) -> tuple[str, ...]:
        """Names of the control resources this sensor has a sensitivity for."""
        return tuple(self._sensitivities)

    def value(self, context: Any, *, owner: str = "", check_finite: bool = True) -> FloatArray:
        r"""Read :math:`\sigma`, checking its shape and (unless ``check_finite`` is false, for a
        caller that checks its own result) that it is finite."""
        sigma = np.asarray(self._read(context), dtype=float).reshape(-1)
        if sigma.shape != (self.dimension,):
            where = _prefix(owner, ", ")
            raise ShapeError(
                f"{where}sensor resource {self.name!r}: read a value of shape {sigma.shape}, "
                f"expected ({self.dimension},)"
            )
        if check_finite and not np.isfinite(sigma).all():
            where = _prefix(owner, ", ")
            raise NonFiniteError(
                f"{where}sensor resource {self.name!r}: non-finite value {sigma.tolist()}"
            )
        return sigma

    def sensitivity(
        self,
        context: Any,
        control: ControlResource,
        *,
        owner: str = "",
        check_finite: bool = True,
    ) -> FloatArray:
        r"""Return :math:`\partial\sigma/\partial\tau` for ``control`` (``check_finite`` as in
        :meth:`value`)."""
        fn = self._sensitivities.get(control.name)
        if fn is None:
            where = _prefix(owner, ": ")
            raise UnknownResourceError(
                f"{where}sensor resource {self.name!r} has no sensitivity to control resource "
                f"{control.name!r} (it knows {sorted(self._sensitivities) or 'none'})"
            )
        jac = np.asarray(fn(context), dtype=float)
        if jac.ndim == 1 and self.dimension == 1:
            jac = jac.reshape(1, -1)
        if jac.shape != (self.dimension, control.dimension):
            where = _prefix(owner, ": ")
            raise ShapeError(
                f"{where}sensitivity of sensor resource {self.name!r} to control resource "
                f"{control.name!r} has shape {jac.shape}, expected "
                f"({self.dimension}, {control.dimension})"
            )
        if check_finite and not np.isfinite(jac).all():
            where = _prefix(owner, ": ")
            raise NonFiniteError(
                f"{where}sensitivity of sensor resource {self.name!r} to {control.name!r} is "
                "not finite"
            )
        return jac


class ConstantResource(SensorResource):
    r"""A fixed reference :math:`\sigma_{ref}`, insensitive to every control resource."""

    def __init__(self, name: str, value: ArrayLike) -> None:
        arr = np.asarray(value, dtype=float).reshape(-1)
        if not np.all(np.isfinite(arr)):
            raise NonFiniteError(f"reference {name!r}: non-finite value {arr.tolist()}")
        self._constant = arr
        self._zeros: dict[int, FloatArray] = {}
        super().__init__(name, arr.shape[0], lambda _ctx: self._constant)

    def value(self, context: Any, *, owner: str = "", check_finite: bool = True) -> FloatArray:
        return self._constant

    def sensitivity(
        self,
        context: Any,
        control: ControlResource,
        *,
        owner: str = "",
        check_finite: bool = True,
    ) -> FloatArray:
        zeros = self._zeros.get(control.dimension)
        if zeros is None:
            zeros = self._zeros[control.dimension] = np.zeros((self.dimension, control.dimension))
        return zeros
