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

import math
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
    damping: float = 0.0
    r""":math:`\lambda` of this task's damped least-squares step (mink's ``lm_damping``): it
    bounds the step where the task's Jacobian, within what the levels above leave free, is
    ill-conditioned. The projectors are never damped."""

    def __post_init__(self) -> None:
        if not self.damping >= 0.0:
            raise ValueError(f"task {self.name!r}: damping must be >= 0, got {self.damping}")
        e, j = np.asarray(self.error), np.asarray(self.jacobian)
        if e.ndim != 1 or j.ndim != 2 or j.shape[0] != e.shape[0]:
            raise ShapeError(
                f"task {self.name!r}: error {e.shape} and Jacobian {j.shape} do not match "
                "(expected (m,) and (m, n))"
            )

    @staticmethod
    def stacked(name: str, tasks: Sequence[Task], damping: float = 0.0) -> Task:
        """Several tasks of equal priority as one level (their rows stacked)."""
        return Task(
            name,
            np.concatenate([t.error for t in tasks]),
            np.vstack([t.jacobian for t in tasks]),
            damping,
        )


def solve_tasks(
    levels: Sequence[Task],
    n: int,
    *,
    posture: FloatArray | None = None,
    rcond: float = DEFAULT_RCOND,
    atol: float = DEFAULT_ATOL,
) -> FloatArray:
    r"""The prioritized step of ``levels`` (highest first) over ``n`` dofs, with ``posture`` in
    the nullspace of them all (module docstring). A task's :attr:`Task.damping`
    :math:`\lambda` makes its step damped least squares, :math:`(JN)^T(JN(JN)^T +
    \lambda^2 I)^{-1}`, as :func:`~dexmo.basis.linalg.pseudoinverse` damps; the projectors are
    never damped, so no level leaks into the ones above. Raises :class:`ShapeError` naming the task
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
        j = task.jacobian
        if j.shape[0] == 0:
            continue
        jn = j if basis is None else j - (j @ basis.T) @ basis  # J N
        residual = task.error - j @ step
        lengths2 = None if basis is None else (j * j).sum(1).tolist()  # None: JN's own
        try:
            correction, rows = _least_norm(jn, lengths2, residual, task.damping, rcond, atol)
        except np.linalg.LinAlgError:
            if not (np.all(np.isfinite(task.error)) and np.all(np.isfinite(task.jacobian))):
                raise NonFiniteError(f"task {task.name!r}: non-finite error or Jacobian") from None
            raise
        step += correction
        if rows.shape[0]:
            basis = rows if basis is None else np.vstack((basis, rows))
    if posture is not None:
        g = np.asarray(posture, dtype=float)
        if g.shape != (n,):
            raise ShapeError(f"posture step has shape {g.shape}, the stack has {n} dofs")
        step += g if basis is None else g - basis.T @ (basis @ g)
    if not math.isfinite(float(step.sum())):
        # a non-finite input makes a non-finite step: name the task it came from
        for task in levels:
            if not (np.all(np.isfinite(task.error)) and np.all(np.isfinite(task.jacobian))):
                raise NonFiniteError(f"task {task.name!r}: non-finite error or Jacobian")
        raise NonFiniteError("solve_tasks: the step is not finite (a posture step, or overflow)")
    return step


def _least_norm(
    jn: FloatArray,
    lengths2: list[float] | None,
    residual: FloatArray,
    damping: float,
    rcond: float,
    atol: float,
) -> tuple[FloatArray, FloatArray]:
    r""":math:`(JN)^{\#} r` (damped by ``damping``) and orthonormal rows spanning the row space
    of :math:`JN`.

    The common case, :math:`JN` of full row rank with every row keeping at least
    :data:`~dexmo.basis.linalg.WELL_CONDITIONED` of its squared length (``lengths2``, of
    :math:`J`'s rows; None: those of :math:`JN`, which is :math:`J` at the top) after the rows
    before it (the pivot test of
    :class:`~dexmo.basis.linalg.NullspaceBasis`), is solved in closed form: the rows by block
    Cholesky QR, three at a time, and the step :math:`(JN)^T (G + \lambda^2 I)^{-1} r` with
    :math:`G = JN(JN)^T`. Otherwise the thresholded SVD of
    :func:`~dexmo.basis.linalg.pseudoinverse` decides the rank, with the same damping of the
    retained singular values (:math:`s / (s^2 + \lambda^2)`)."""
    m = jn.shape[0]
    floor = atol * atol
    lam2 = damping * damping
    if m <= 3:  # one block, in closed form: the Gram matrix once, as Python floats
        gram = (jn @ jn.T).tolist()
        if lengths2 is None:
            lengths2 = [gram[i][i] for i in range(m)]
        bounds = [max(WELL_CONDITIONED * n2, floor) for n2 in lengths2]
        inverse = _inverse_cholesky(gram, bounds)
        if inverse is not None:
            l_inv = np.array(inverse)
            rows: FloatArray = l_inv @ jn
            if lam2 == 0.0:
                return rows.T @ (l_inv @ residual), rows
            for i in range(m):
                gram[i][i] += lam2
            damped = np.array(_inverse_cholesky(gram, [0.0] * m))
            return jn.T @ (damped.T @ (damped @ residual)), rows
    else:  # block Cholesky QR, three rows at a time
        if lengths2 is None:
            lengths2 = (jn * jn).sum(1).tolist()
        bounds = [max(WELL_CONDITIONED * n2, floor) for n2 in lengths2]
        blocks: list[FloatArray] = []
        for start in range(0, m, 3):
            block = jn[start : start + 3]
            if blocks:
                held = blocks[0] if len(blocks) == 1 else np.vstack(blocks)
                block = block - (block @ held.T) @ held
            inverse = _inverse_cholesky((block @ block.T).tolist(), bounds[start : start + 3])
            if inverse is None:
                break
            blocks.append(np.array(inverse) @ block)
        else:
            rows = np.vstack(blocks)
            full = jn @ jn.T
            if lam2:
                full += lam2 * np.eye(m)
            return jn.T @ np.linalg.solve(full, residual), rows
    u, sigma, vt = np.linalg.svd(jn, full_matrices=False)
    keep = sigma > max(rcond * float(sigma[0]), atol)
    s = sigma[keep]
    correction: FloatArray = vt[keep].T @ ((u[:, keep].T @ residual) * (s / (s * s + damping**2)))
    return correction, vt[keep]
