r"""Tasks, as mink writes them: an error and a Jacobian; a priority stack of them, one solve.

A task asks for a step :math:`\Delta q` of the stack's dofs with :math:`J\,\Delta q = e`: its
*error* :math:`e` (what it wants to change, already scaled by its gain) and its *Jacobian*
:math:`J = \partial(\text{task})/\partial q`. :class:`Task` holds the pair for one solve; a plant
builds its tasks from what it reads each control period.

:func:`solve_tasks` solves levels by strict priority (the ◁ of Sec. II, Eq. 2, cascaded), in the
recursive form that also corrects each level for what the levels above it already did
(Siciliano & Slotine, ICAR 1991):

.. math::

    \Delta q_1 = J_1^{\#} e_1, \qquad N_1 = I - J_1^{\#} J_1, \\
    \Delta q_k = \Delta q_{k-1} + (J_k N_{k-1})^{\#}(e_k - J_k \Delta q_{k-1}), \qquad
    N_k = N_{k-1} - (J_k N_{k-1})^{\#}(J_k N_{k-1}),

and a *posture* step :math:`g` (a joint-space gradient with no task of its own: joint-limit
avoidance, manipulability ascent) last, in the nullspace of every level: :math:`\Delta q
\mathrel{+}= N_n g`. Where the levels are jointly feasible this is the minimum-norm step that
meets them all; where they conflict, a lower level gets only what the higher ones leave free,
and no level changes a higher one's error to first order (tested).

:class:`~dexmo.basis.composition.PriorityStack` composes :class:`~dexmo.basis.controller.Controller`
objects in the paper's own form (each level's update :math:`N_{k-1}\Delta\tau_k`, computed from
its potential); tasks are the lighter form for a whole-body hold that a plant re-linearizes
every iteration. The levels above are held as orthonormal rows :math:`B` (:math:`N = I - B^TB`),
as :class:`~dexmo.basis.linalg.NullspaceBasis` holds them, with the thresholds of
:func:`~dexmo.basis.linalg.pseudoinverse`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dexmo.basis.exceptions import NonFiniteError, ShapeError
from dexmo.basis.linalg import (
    DEFAULT_ATOL,
    DEFAULT_RCOND,
    WELL_CONDITIONED,
    FloatArray,
    _inverse_cholesky,
)


@dataclass(frozen=True)
class Task:
    """One task for one solve: ``jacobian @ dq`` should equal ``error``."""

    name: str
    error: FloatArray
    """:math:`e` (m rows), gain applied."""
    jacobian: FloatArray
    """:math:`J` (m x n) in the stack's dofs."""

    def __post_init__(self) -> None:
        e, j = np.asarray(self.error), np.asarray(self.jacobian)
        if e.ndim != 1 or j.ndim != 2 or j.shape[0] != e.shape[0]:
            raise ShapeError(
                f"task {self.name!r}: error {e.shape} and Jacobian {j.shape} do not match "
                "(expected (m,) and (m, n))"
            )

    @staticmethod
    def stacked(name: str, tasks: Sequence[Task]) -> Task:
        """Several tasks of equal priority as one level (their rows stacked)."""
        return Task(
            name,
            np.concatenate([t.error for t in tasks]),
            np.vstack([t.jacobian for t in tasks]),
        )


def solve_tasks(
    levels: Sequence[Task],
    n: int,
    *,
    posture: FloatArray | None = None,
    rcond: float = DEFAULT_RCOND,
    atol: float = DEFAULT_ATOL,
) -> FloatArray:
    """The prioritized step of ``levels`` (highest first) over ``n`` dofs, with ``posture`` in
    the nullspace of them all (module docstring). Raises :class:`ShapeError` naming the task
    whose Jacobian does not have ``n`` columns, and :class:`NonFiniteError` naming a task with a
    non-finite error or Jacobian."""
    step = np.zeros(n)
    basis: FloatArray | None = None  # orthonormal rows spanning every level above: N = I - B^T B
    for task in levels:
        if task.jacobian.shape[1] != n:
            raise ShapeError(
                f"task {task.name!r}: Jacobian has {task.jacobian.shape[1]} columns, the stack "
                f"has {n} dofs"
            )
        if not (np.all(np.isfinite(task.error)) and np.all(np.isfinite(task.jacobian))):
            raise NonFiniteError(f"task {task.name!r}: non-finite error or Jacobian")
        j = task.jacobian
        if j.shape[0] == 0:
            continue
        jn = j if basis is None else j - (j @ basis.T) @ basis  # J N
        residual = task.error - j @ step
        lengths2 = np.einsum("ij,ij->i", j, j).tolist()
        correction, rows = _least_norm(jn, lengths2, residual, rcond, atol)
        step += correction
        if rows.shape[0]:
            basis = rows if basis is None else np.vstack((basis, rows))
    if posture is not None:
        g = np.asarray(posture, dtype=float)
        if g.shape != (n,):
            raise ShapeError(f"posture step has shape {g.shape}, the stack has {n} dofs")
        step += g if basis is None else g - basis.T @ (basis @ g)
    return step


def _least_norm(
    jn: FloatArray, lengths2: list[float], residual: FloatArray, rcond: float, atol: float
) -> tuple[FloatArray, FloatArray]:
    r""":math:`(JN)^{\#} r` and orthonormal rows spanning the row space of :math:`JN`.

    The common case, :math:`JN` of full row rank with every row keeping at least
    :data:`~dexmo.basis.linalg.WELL_CONDITIONED` of its squared length (``lengths2``, of
    :math:`J`'s rows) after the rows before it, takes the Cholesky factor of
    :math:`G = JN(JN)^T = LL^T`: the rows :math:`W = L^{-1}JN` are orthonormal and the step is
    :math:`W^T L^{-1} r` (the pivot test of :class:`~dexmo.basis.linalg.NullspaceBasis`).
    Otherwise the thresholded SVD of :func:`~dexmo.basis.linalg.pseudoinverse` decides the
    rank."""
    m = jn.shape[0]
    bounds = [max(WELL_CONDITIONED * n2, atol * atol) for n2 in lengths2]
    gram = jn @ jn.T
    if m <= 3:  # closed form, in Python floats
        inverse = _inverse_cholesky(gram.tolist(), bounds)
        if inverse is not None:
            l_inv = np.array(inverse)
            rows: FloatArray = l_inv @ jn
            return rows.T @ (l_inv @ residual), rows
    else:
        try:
            factor = np.linalg.cholesky(gram)
        except np.linalg.LinAlgError:
            factor = None
        if factor is not None and all(
            d * d > b for d, b in zip(np.diag(factor).tolist(), bounds, strict=True)
        ):
            solved = np.linalg.solve(factor, np.column_stack((jn, residual)))
            rows = solved[:, :-1]
            return rows.T @ solved[:, -1], rows
    u, sigma, vt = np.linalg.svd(jn, full_matrices=False)
    keep = sigma > max(rcond * float(sigma[0]), atol)
    correction: FloatArray = vt[keep].T @ ((u[:, keep].T @ residual) / sigma[keep])
    return correction, vt[keep]
