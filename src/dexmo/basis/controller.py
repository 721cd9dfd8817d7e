r"""Closed-loop controllers :math:`c(\phi, \sigma, \tau)` (Sec. II).

A :class:`Controller` binds one potential :math:`\phi`, a sensor resource :math:`\sigma` (and a
reference :math:`\sigma_{ref}`, constant or sensed) and a control resource :math:`\tau`. At each
step it forms the error Jacobian by the chain rule,

.. math:: J = \frac{\partial\phi}{\partial\tau}
   = \frac{\partial\phi}{\partial\sigma}\frac{\partial\sigma}{\partial\tau}
   + \frac{\partial\phi}{\partial\sigma_{ref}}\frac{\partial\sigma_{ref}}{\partial\tau},

and the reference update of Sec. II with a gain :math:`k`, :math:`\Delta\tau = -k\,J^{\#}\phi`.
To first order :math:`\phi` changes by :math:`J\Delta\tau = -k\phi`, so :math:`0 < k < 2`
descends :math:`\phi`; for a quadratic potential :math:`k = 1` halves the residual per step.
(The paper writes :math:`J^{\#}\phi` and leaves the sign to the error convention; here
:math:`\Delta\tau` always points downhill.)

The update is a Newton step of :math:`\phi` towards *zero*: it assumes the objective is
attainable, as every objective in the paper is (a reference angle, COM = ZMP). For a potential
whose minimum lies above zero the step :math:`k\phi/\|J\|` grows as :math:`J \to 0` near that
minimum; give such a controller damping (``damping`` > 0) or a potential whose minimum is zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from dexmo.basis.exceptions import InvalidParameterError, NonFiniteError, ShapeError
from dexmo.basis.linalg import DEFAULT_ATOL, FloatArray, pseudoinverse
from dexmo.basis.potentials import Potential
from dexmo.basis.predicate import ConvergencePredicate, PredicateValue
from dexmo.basis.resources import ConstantResource, ControlResource, SensorResource

if TYPE_CHECKING:
    from dexmo.basis.composition import PriorityStack


_Terms = tuple[float, FloatArray, FloatArray, "FloatArray | None", FloatArray, FloatArray]
"""What :meth:`Controller._terms` computes (its docstring)."""


@dataclass(frozen=True)
class ControllerOutput:
    r"""Everything one controller computed in one step, for inspection and composition.

    ``task_jacobian`` is the matrix whose nullspace an inferior controller is projected into:
    :math:`\partial e/\partial\tau` for a sum-of-squares potential (well defined at the
    minimum, where :math:`J = 2e^T\partial e/\partial\tau` vanishes), otherwise :math:`J`.
    """

    name: str
    dofs: tuple[str, ...]
    phi: float
    sigma: FloatArray
    reference: FloatArray
    jacobian: FloatArray
    task_jacobian: FloatArray
    delta_tau: FloatArray


class Controller:
    r"""A controller :math:`c(\phi, \sigma, \tau)` with its convergence predicate.

    Parameters
    ----------
    name:
        Used in error messages and in the printed composition (``"c2 ◁ c1"``).
    potential, sensor, control:
        :math:`\phi`, :math:`\sigma` and :math:`\tau`.
    reference:
        :math:`\sigma_{ref}`: a sensor resource, or an array wrapped as a constant.
    gain:
        :math:`k > 0` in :math:`\Delta\tau = -k J^{\#}\phi`.
    damping:
        Damped-least-squares :math:`\lambda \ge 0` of the update's pseudoinverse
        (see :mod:`dexmo.basis.linalg`).
    predicate:
        Judges convergence from successive :math:`\phi`; a default one if omitted.
    """

    def __init__(
        self,
        name: str,
        potential: Potential,
        sensor: SensorResource,
        control: ControlResource,
        reference: SensorResource | ArrayLike,
        *,
        gain: float = 1.0,
        damping: float = 0.0,
        predicate: ConvergencePredicate | None = None,
    ) -> None:
        if not gain > 0.0 or not np.isfinite(gain):
            raise InvalidParameterError(f"controller {name!r}: gain must be > 0, got {gain}")
        if not damping >= 0.0 or not np.isfinite(damping):
            raise InvalidParameterError(f"controller {name!r}: damping must be >= 0, got {damping}")
        if not isinstance(reference, SensorResource):
            reference = ConstantResource(f"{name}.reference", reference)
        if reference.dimension != sensor.dimension:
            raise ShapeError(
                f"controller {name!r}: reference {reference.name!r} has dimension "
                f"{reference.dimension}, sensor resource {sensor.name!r} has {sensor.dimension}"
            )
        self.name = name
        self.potential = potential
        self.sensor = sensor
        self.control = control
        self.reference = reference
        self.gain = float(gain)
        self.damping = float(damping)
        self.predicate = predicate if predicate is not None else ConvergencePredicate()

    def __repr__(self) -> str:
        parts = (repr(self.name), self.potential.name, self.sensor.name, self.control.name)
        return f"Controller({', '.join(parts)})"

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.control.dofs

    def evaluate(self, context: Any) -> ControllerOutput:
        """Compute :math:`\\phi`, :math:`J` and :math:`\\Delta\\tau`; the predicate is untouched.

        The resources' values are checked for shape as they are read; finiteness is checked
        once, on scalars of the result (a NaN or infinity in any resource reaches
        :math:`\\phi` or :math:`|J|^2`), and only then resource by resource, so the error still
        names the resource that read it."""
        phi, sigma, reference, gradient, task, delta = self._terms(context, gradient=True)
        assert gradient is not None
        jacobian = gradient.reshape(1, -1)
        return ControllerOutput(self.name, self.dofs, phi, sigma, reference, jacobian, task, delta)

    def _terms(self, context: Any, *, gradient: bool) -> _Terms:
        """``(phi, sigma, reference, J as a vector, task_jacobian, delta_tau)``, checked finite;
        without ``gradient`` (a composition's hot path) J of a sum-of-squares potential is
        not formed and its slot is None."""
        terms, check = self._compute(context, check_finite=False, gradient=gradient)
        if not math.isfinite(check):
            self._compute(context, check_finite=True, gradient=gradient)  # names the resource
            raise NonFiniteError(
                f"controller {self.name!r}: non-finite update (phi = {terms[0]}) from finite "
                "resource values: the potential or its Jacobian overflowed"
            )
        return terms

    def _compute(self, context: Any, *, check_finite: bool, gradient: bool) -> tuple[_Terms, float]:
        """The terms of :meth:`_terms` and a scalar that is finite iff every term is."""
        name = self.name
        sensor, reference_resource, control = self.sensor, self.reference, self.control
        sigma = sensor.value(context, owner=name, check_finite=check_finite)
        reference = reference_resource.value(context, owner=name, check_finite=check_finite)
        s_sens = sensor.sensitivity(context, control, owner=name, check_finite=check_finite)
        r_sens = reference_resource.sensitivity(
            context, control, owner=name, check_finite=check_finite
        )
        potential = self.potential
        residual = potential.residual(sigma, reference)
        task: FloatArray | None = None
        if residual is not None:
            task = potential.residual_control_jacobian(sigma, reference, s_sens, r_sens)
        if residual is not None and task is not None:
            # phi = e^T e and J = 2 e^T de/dtau: the pseudoinverse of the single row J in closed
            # form (dexmo.basis.linalg), fused into the update -k J# phi. A non-finite value in
            # e or de/dtau makes phi or |J|^2 non-finite (0 * inf is NaN), so their sum is the
            # check.
            if residual.shape[0] == 1:
                # one residual (a scalar sensor): e^T e and e^T de/dtau as products of the
                # scalar e, the same roundings as the dot products they stand for
                e = float(residual[0])
                phi = e * e
                half_gradient = e * task[0]
            else:
                phi = float(residual @ residual)
                half_gradient = residual @ task
            norm2 = 4.0 * float(half_gradient @ half_gradient)
            full = 2.0 * half_gradient if gradient else None
            check = phi + norm2
            if not math.isfinite(check):  # reported by the caller; compute nothing more
                return (phi, sigma, reference, full, task, half_gradient), check
            if norm2 <= DEFAULT_ATOL * DEFAULT_ATOL:
                delta = np.zeros(half_gradient.shape[0])
            else:
                scale = -2.0 * self.gain * phi / (norm2 + self.damping * self.damping)
                delta = scale * half_gradient
            return (phi, sigma, reference, full, task, delta), check
        phi = potential.value(sigma, reference)
        grad = potential.gradient(sigma, reference)
        row = grad.wrt_sensor @ s_sens + grad.wrt_reference @ r_sens
        jacobian = row.reshape(1, -1)
        delta = -self.gain * phi * pseudoinverse(jacobian, damping=self.damping)[:, 0]
        return (phi, sigma, reference, row, jacobian, delta), phi + float(delta.sum()) + float(
            row.sum()
        )

    def step(self, context: Any) -> ControllerOutput:
        """Evaluate and feed :math:`\\phi` to the convergence predicate."""
        out = self.evaluate(context)
        self.predicate.observe(out.phi)
        return out

    def step_terms(self, context: Any) -> tuple[FloatArray, FloatArray]:
        """:meth:`step` for a composition's hot path: feed the predicate and return only
        ``(delta_tau, task_jacobian)``, without building a :class:`ControllerOutput`."""
        terms = self._terms(context, gradient=False)
        self.predicate.observe(terms[0])
        return terms[5], terms[4]

    def observe(self, context: Any) -> float:
        """Feed the predicate :math:`\\phi` alone and return it: no Jacobian, no update. What a
        composition does for a level with no nullspace left to act in (its update would be
        projected to zero), whose convergence still forms the learning state."""
        name = self.name
        sigma = self.sensor.value(context, owner=name)
        reference = self.reference.value(context, owner=name)
        phi = float(self.potential.value(sigma, reference))
        if not math.isfinite(phi):
            raise NonFiniteError(f"controller {name!r}: non-finite phi = {phi}")
        self.predicate.observe(phi)
        return phi

    @property
    def state(self) -> PredicateValue:
        """The current four-valued predicate (``X``, ``-``, ``0``, ``1``)."""
        return self.predicate.value

    def subject_to(self, superior: Controller | PriorityStack) -> PriorityStack:
        """``self ◁ superior`` (Eq. 2): run ``self`` in the nullspace of ``superior``."""
        from dexmo.basis.composition import PriorityStack

        return PriorityStack.of(self).subject_to(superior)

    def __lshift__(self, superior: Controller | PriorityStack) -> PriorityStack:
        """``inferior << superior`` is the paper's ``c_inf ◁ c_sup``."""
        return self.subject_to(superior)
