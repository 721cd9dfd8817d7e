r"""Prioritized composition: the "subject-to" operator ◁ (Sec. II, Eq. 2).

:math:`c_{inf} \triangleleft c_{sup}` runs :math:`c_{inf}` in the nullspace of :math:`c_{sup}`,

.. math:: \Delta\tau = \Delta\tau_{sup} + [I - J_{sup}^{\#}J_{sup}]\,\Delta\tau_{inf},

and a cascade :math:`c_n \triangleleft \cdots \triangleleft c_2 \triangleleft c_1` projects each
level into the common nullspace of every level above it,
:math:`\Delta\tau = \sum_k N_{k-1}\Delta\tau_k` with :math:`N_0 = I` and
:math:`N_k = N_{k-1} - (J_k N_{k-1})^{\#}(J_k N_{k-1})`. Each :math:`N_k` is an exact orthogonal
projector (thresholded pseudoinverse), so no level changes any higher level's objective to first
order.

In code the operator is spelled ``inferior << superior`` (or ``inferior.subject_to(superior)``),
and printed as the paper prints it: ``"shoulder ◁ forelimb"``. ``c3 << c2 << c1`` is the cascade
:math:`c_3 \triangleleft c_2 \triangleleft c_1`.

Projectors are built from each controller's *task Jacobian*: the residual Jacobian
:math:`\partial e/\partial\tau` of a sum-of-squares potential. The gradient of a squared error,
:math:`J = 2e^T\partial e/\partial\tau`, vanishes at the minimum; a projector built from it would
open the full space to the inferior exactly when the superior has converged and let it undo the
superior. The residual Jacobian does not vanish there, and its nullspace is the same as that of
:math:`J` wherever :math:`e \ne 0` for a scalar residual. For potentials without a residual the
gradient row is used, and the projector opens only at an exact critical point.

Controllers may drive different control resources; the stack acts on the ordered union of their
dofs, embedding each controller's Jacobian in it (a dof a controller does not drive has a zero
column).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dexmo.basis.controller import Controller, ControllerOutput
from dexmo.basis.exceptions import CompositionError
from dexmo.basis.linalg import DEFAULT_ATOL, FloatArray, NullspaceBasis, project_out

SUBJECT_TO = "◁"
"""How the operator is printed everywhere (the paper's triangle)."""


@dataclass(frozen=True)
class LevelPlan:
    """One level of a built composition."""

    output: ControllerOutput
    projector: FloatArray
    """:math:`N_{k-1}`: the nullspace of every level above this one (identity at the top)."""
    contribution: FloatArray
    r""":math:`N_{k-1}\Delta\tau_k` in the stack's dofs."""


@dataclass(frozen=True)
class CompositionPlan:
    """A composition built for one context, inspectable before it is applied."""

    dofs: tuple[str, ...]
    levels: tuple[LevelPlan, ...]
    delta_tau: FloatArray
    nullspace: FloatArray
    """Projector onto what is left free after every level."""

    def describe(self) -> str:
        """A human-readable table: per level its name, phi, and the norm of its contribution."""
        lines = [f"dofs: {', '.join(self.dofs)}"]
        for rank, level in enumerate(self.levels, start=1):
            out = level.output
            lines.append(
                f"  {rank}. {out.name:<24} phi={out.phi:.3e}  "
                f"|contribution|={np.linalg.norm(level.contribution):.3e}  "
                f"free dofs before={round(float(np.trace(level.projector)))}"
            )
        lines.append(f"  delta_tau = {np.array2string(self.delta_tau, precision=5)}")
        return "\n".join(lines)


def prioritized_update(
    deltas: Sequence[FloatArray],
    task_jacobians: Sequence[FloatArray],
    *,
    atol: float = DEFAULT_ATOL,
    remaining_nullspace: bool = True,
) -> tuple[FloatArray, list[FloatArray]]:
    r"""The numeric core of Eq. (2) cascaded: :math:`\sum_k N_{k-1}\Delta\tau_k`.

    ``deltas[k]`` and ``task_jacobians[k]`` belong to level *k*, highest priority first, all in
    the same dofs. Returns the total update and the projectors :math:`N_0, \dots, N_n`; the
    last, :math:`N_n` (what every level leaves free), only with ``remaining_nullspace``.
    """
    n = deltas[0].shape[0]
    projector = np.eye(n)
    total = deltas[0].copy()
    projectors = [projector]
    for k in range(1, len(deltas)):
        projector = project_out(projector, task_jacobians[k - 1], atol=atol)
        projectors.append(projector)
        total += projector @ deltas[k]
    if remaining_nullspace:
        projectors.append(project_out(projector, task_jacobians[-1], atol=atol))
    return total, projectors


class PriorityStack:
    """Controllers composed by strict priority, highest first in :attr:`levels`."""

    def __init__(self, levels: Sequence[Controller]) -> None:
        if not levels:
            raise CompositionError("a priority stack needs at least one controller")
        names = [c.name for c in levels]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise CompositionError(
                f"controller(s) {duplicates} appear more than once in {' ◁ '.join(reversed(names))}"
            )
        self.levels: tuple[Controller, ...] = tuple(levels)
        dofs: list[str] = []
        for controller in self.levels:
            dofs.extend(d for d in controller.dofs if d not in dofs)
        self.dofs: tuple[str, ...] = tuple(dofs)
        self._shared = all(c.dofs == self.dofs for c in self.levels)
        index = {d: i for i, d in enumerate(self.dofs)}
        self._columns = [np.array([index[d] for d in c.dofs]) for c in self.levels]

    @classmethod
    def of(cls, controller: Controller) -> PriorityStack:
        return cls([controller])

    def subject_to(self, superior: Controller | PriorityStack) -> PriorityStack:
        """``self ◁ superior``: every level of ``superior`` ranks above every level of ``self``."""
        above = superior.levels if isinstance(superior, PriorityStack) else (superior,)
        return PriorityStack([*above, *self.levels])

    def __lshift__(self, superior: Controller | PriorityStack) -> PriorityStack:
        return self.subject_to(superior)

    def __str__(self) -> str:
        return f" {SUBJECT_TO} ".join(c.name for c in reversed(self.levels))

    def __repr__(self) -> str:
        return f"PriorityStack({self})"

    def __len__(self) -> int:
        return len(self.levels)

    def _embed(
        self, k: int, vector: FloatArray, matrix: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        if self._shared:
            return vector, matrix
        cols = self._columns[k]
        v = np.zeros(len(self.dofs))
        v[cols] = vector
        m = np.zeros((matrix.shape[0], len(self.dofs)))
        m[:, cols] = matrix
        return v, m

    def plan(self, context: Any, *, observe: bool = False) -> CompositionPlan:
        """Evaluate every level and build the composition; ``observe`` also steps predicates."""
        outputs = [c.step(context) if observe else c.evaluate(context) for c in self.levels]
        deltas, tasks = [], []
        for k, out in enumerate(outputs):
            delta, task = self._embed(k, out.delta_tau, out.task_jacobian)
            deltas.append(delta)
            tasks.append(task)
        total, projectors = prioritized_update(deltas, tasks)
        levels = tuple(
            LevelPlan(out, projectors[k], projectors[k] @ deltas[k])
            for k, out in enumerate(outputs)
        )
        return CompositionPlan(self.dofs, levels, total, projectors[-1])

    def update(self, context: Any) -> FloatArray:
        """One control step: step every predicate and return :math:`\\Delta\\tau` (stack dofs).

        The same update as ``plan(context, observe=True).delta_tau`` (tested), by a faster path:
        the nullspace of the levels above is held as orthonormal rows
        (:class:`~dexmo.basis.linalg.NullspaceBasis`) rather than as an explicit projector,
        and no per-level plan is built. A level below a full span (the levels above it fix
        every dof) would be projected to zero: only its :math:`\\phi` is read, to step its
        predicate (:meth:`Controller.observe`), so its Jacobian is neither computed nor
        checked."""
        n = len(self.dofs)
        nullspace = NullspaceBasis(n)
        total: FloatArray | None = None
        first = None
        last = len(self.levels) - 1
        for k, controller in enumerate(self.levels):
            if nullspace.rank == n:
                controller.observe(context)
                continue
            delta, task = controller.step_terms(context)
            if not self._shared:
                delta, task = self._embed(k, delta, task)
            if total is None:
                # the top level's own array: never written to (the first sum makes a new one)
                total = first = delta
            elif total is first:
                total = total + nullspace.project(delta)
            else:
                total += nullspace.project(delta)
            if k < last:
                nullspace.add(task)
        assert total is not None  # a stack has at least one level
        return total


def subject_to(
    inferior: Controller | PriorityStack, superior: Controller | PriorityStack
) -> PriorityStack:
    """Functional spelling of ``inferior ◁ superior``."""
    stack = inferior if isinstance(inferior, PriorityStack) else PriorityStack.of(inferior)
    return stack.subject_to(superior)
