r"""Potential functions :math:`\phi \in \Omega_\phi` (Sec. II).

A potential maps a sensor value :math:`\sigma` and a reference :math:`\sigma_{ref}` to a
non-negative scalar error and gives its gradients with respect to both. Potentials that are a
sum of squares, :math:`\phi = e^T e`, also expose the residual :math:`e` and its Jacobians; the
composition uses them to build nullspace projectors that stay well defined at the minimum, where
the gradient of a squared error vanishes (see :mod:`dexmo.basis.composition`).

Users add their own potential by subclassing :class:`Potential` (value and gradients) or
:class:`ResidualPotential` (just the residual and its Jacobians), or by wrapping two callables in
:class:`FunctionPotential`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dexmo.basis.linalg import FloatArray


@dataclass(frozen=True)
class PotentialGradient:
    r""":math:`\partial\phi/\partial\sigma` and :math:`\partial\phi/\partial\sigma_{ref}`."""

    wrt_sensor: FloatArray
    wrt_reference: FloatArray


class Potential(ABC):
    r"""A scalar navigation function :math:`\phi(\sigma_{ref}, \sigma) \ge 0`."""

    name: str = "potential"

    @abstractmethod
    def value(self, sigma: FloatArray, reference: FloatArray) -> float:
        r"""Return :math:`\phi(\sigma_{ref}, \sigma)`."""

    @abstractmethod
    def gradient(self, sigma: FloatArray, reference: FloatArray) -> PotentialGradient:
        r"""Return the gradients of :math:`\phi` with respect to :math:`\sigma` and
        :math:`\sigma_{ref}`."""

    def residual(self, sigma: FloatArray, reference: FloatArray) -> FloatArray | None:
        r"""Return :math:`e` with :math:`\phi = e^T e`, or ``None`` if :math:`\phi` is not a sum of
        squares."""
        return None

    def residual_jacobians(
        self, sigma: FloatArray, reference: FloatArray
    ) -> tuple[FloatArray, FloatArray] | None:
        r"""Return :math:`(\partial e/\partial\sigma, \partial e/\partial\sigma_{ref})`, or
        ``None``."""
        return None

    def residual_control_jacobian(
        self,
        sigma: FloatArray,
        reference: FloatArray,
        sensor_sensitivity: FloatArray,
        reference_sensitivity: FloatArray,
    ) -> FloatArray | None:
        r"""Chain rule :math:`\partial e/\partial\tau = \partial e/\partial\sigma\,
        \partial\sigma/\partial\tau + \partial e/\partial\sigma_{ref}\,
        \partial\sigma_{ref}/\partial\tau`; ``None`` without a residual."""
        jacs = self.residual_jacobians(sigma, reference)
        if jacs is None:
            return None
        result: FloatArray = jacs[0] @ sensor_sensitivity + jacs[1] @ reference_sensitivity
        return result


class ResidualPotential(Potential):
    r"""A sum-of-squares potential :math:`\phi = e^T e` defined by its residual :math:`e`.

    Subclasses implement :meth:`residual` and :meth:`residual_jacobians`; the value and gradient
    follow: :math:`\partial\phi/\partial x = 2 e^T \partial e/\partial x`.
    """

    @abstractmethod
    def residual(self, sigma: FloatArray, reference: FloatArray) -> FloatArray: ...

    @abstractmethod
    def residual_jacobians(
        self, sigma: FloatArray, reference: FloatArray
    ) -> tuple[FloatArray, FloatArray]: ...

    def value(self, sigma: FloatArray, reference: FloatArray) -> float:
        e = self.residual(sigma, reference)
        return float(e @ e)

    def gradient(self, sigma: FloatArray, reference: FloatArray) -> PotentialGradient:
        e = self.residual(sigma, reference)
        de_ds, de_dr = self.residual_jacobians(sigma, reference)
        return PotentialGradient(2.0 * e @ de_ds, 2.0 * e @ de_dr)


class QuadraticPotential(ResidualPotential):
    r"""Eq. (1): :math:`\phi(\sigma_{ref}, \sigma) = (\sigma_{ref}-\sigma)^T(\sigma_{ref}-\sigma)`.

    Residual :math:`e = \sigma_{ref} - \sigma`, so :math:`\partial e/\partial\sigma = -I` and
    :math:`\partial e/\partial\sigma_{ref} = I`.
    """

    name = "quadratic"

    def residual(self, sigma: FloatArray, reference: FloatArray) -> FloatArray:
        result: FloatArray = reference - sigma
        return result

    def residual_jacobians(
        self, sigma: FloatArray, reference: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        eye = np.eye(sigma.shape[0])
        return -eye, eye

    def residual_control_jacobian(
        self,
        sigma: FloatArray,
        reference: FloatArray,
        sensor_sensitivity: FloatArray,
        reference_sensitivity: FloatArray,
    ) -> FloatArray:
        result: FloatArray = reference_sensitivity - sensor_sensitivity
        return result

    def value(self, sigma: FloatArray, reference: FloatArray) -> float:
        e = reference - sigma
        return float(e @ e)

    def gradient(self, sigma: FloatArray, reference: FloatArray) -> PotentialGradient:
        e = reference - sigma
        return PotentialGradient(-2.0 * e, 2.0 * e)


class FunctionPotential(Potential):
    r"""A user potential from two callables.

    ``value(sigma, reference) -> float`` and ``gradient(sigma, reference) -> (dphi/dsigma,
    dphi/dreference)``. Without a residual the composition falls back to the gradient row for
    its nullspace projector, which opens at an exact critical point of :math:`\phi`.
    """

    def __init__(
        self,
        value: Callable[[FloatArray, FloatArray], float],
        gradient: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
        name: str = "function",
    ) -> None:
        self._value = value
        self._gradient = gradient
        self.name = name

    def value(self, sigma: FloatArray, reference: FloatArray) -> float:
        return float(self._value(sigma, reference))

    def gradient(self, sigma: FloatArray, reference: FloatArray) -> PotentialGradient:
        ds, dr = self._gradient(sigma, reference)
        return PotentialGradient(np.asarray(ds, dtype=float), np.asarray(dr, dtype=float))
