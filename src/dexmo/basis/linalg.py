r"""Small, fast linear algebra for the control basis: pseudoinverses and nullspace projectors.

The paper's update (Sec. II) is :math:`\Delta\tau = J^{\#}\phi` and its composition (Eq. 2) needs
the projector :math:`N = I - J^{\#}J`. Two numerical choices are made here and documented once:

* **Thresholded pseudoinverse** (:func:`pseudoinverse`): singular values below
  ``rcond * max(sigma)`` (and below the absolute floor ``atol``) are treated as zero. This keeps
  :math:`N` an exact orthogonal projector, so a lower-priority controller cannot change a
  higher-priority objective to first order, even for rank-deficient Jacobians.
* **Damped update** (``damping`` :math:`\lambda`): the *update* may use the damped least-squares
  inverse :math:`J^T(JJ^T + \lambda^2 I)^{-1}`, which bounds :math:`\|\Delta\tau\|` for
  ill-conditioned :math:`J`. The projector is never damped, because a damped "projector" leaks
  :math:`\lambda^2 (JJ^T+\lambda^2)^{-1} J` into the superior task.

Single-row Jacobians (one scalar potential, the common case in the paper) take a closed form
:math:`J^{\#} = J^T / (J J^T)` that avoids an SVD.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

DEFAULT_RCOND = 1e-9
"""Relative singular-value threshold of :func:`pseudoinverse`."""

DEFAULT_ATOL = 1e-10
"""Absolute singular-value floor of :func:`pseudoinverse`: smaller rows count as rank zero."""


def pseudoinverse(
    jacobian: FloatArray,
    *,
    rcond: float = DEFAULT_RCOND,
    atol: float = DEFAULT_ATOL,
    damping: float = 0.0,
) -> FloatArray:
    r"""Return the (thresholded, optionally damped) Moore-Penrose pseudoinverse of ``jacobian``.

    With ``damping`` :math:`\lambda > 0`, retained singular values :math:`s` are inverted as
    :math:`s / (s^2 + \lambda^2)` instead of :math:`1/s`.
    """
    m, n = jacobian.shape
    if m == 1:
        row = jacobian[0]
        norm2 = float(row @ row)
        if norm2 <= atol * atol:
            return np.zeros((n, 1))
        single: FloatArray = (row / (norm2 + damping * damping)).reshape(n, 1)
        return single
    u, s, vt = np.linalg.svd(jacobian, full_matrices=False)
    if s.size == 0:
        return np.zeros((n, m))
    keep = s > max(rcond * s[0], atol)
    inv = np.zeros_like(s)
    inv[keep] = s[keep] / (s[keep] ** 2 + damping * damping)
    result: FloatArray = (vt.T * inv) @ u.T
    return result


def project_out(
    projector: FloatArray,
    jacobian: FloatArray,
    *,
    atol: float = DEFAULT_ATOL,
    rcond: float = DEFAULT_RCOND,
) -> FloatArray:
    r"""Shrink the nullspace projector ``projector`` by the row space of ``jacobian``.

    Returns :math:`N' = N - (JN)^{\#}(JN)`, the orthogonal projector onto the part of
    :math:`\mathrm{range}(N)` that ``jacobian`` does not see. Cascading it builds the projector
    onto the common nullspace of every superior controller (Sec. II, :math:`c_n \triangleleft
    \cdots \triangleleft c_1`).
    """
    jn = jacobian @ projector
    floor = atol
    if jn.shape[0] == 1:
        row = jn[0]
        norm2 = float(row @ row)
        if norm2 <= floor * floor:
            return projector
        return _clean_projector(projector - np.outer(row, row) / norm2)
    return _clean_projector(projector - pseudoinverse(jn, rcond=rcond, atol=floor) @ jn)


def _clean_projector(projector: FloatArray) -> FloatArray:
    """The orthogonal projector nearest ``projector``: its eigenvalues rounded to 0 or 1.

    After an ill-conditioned step (a singular value near the threshold) the computed projector
    is off by about eps / sigma_min (1e-9 for sigma_min = 5e-8): left alone, the error grows
    with every level of a cascade, until a row that the exact projector annihilates keeps a
    remainder long enough to count (found by hypothesis: a five-level stack whose fourth level
    then moved what the exact nullspace, and :class:`NullspaceBasis`, leave still)."""
    symmetric = 0.5 * (projector + projector.T)
    values, vectors = np.linalg.eigh(symmetric)
    kept = vectors[:, values > 0.5]
    result: FloatArray = kept @ kept.T
    return result


class NullspaceBasis:
    r"""The nullspace projector :math:`N = I - Q^TQ` of a cascade of task Jacobians, held as the
    orthonormal rows :math:`Q` that span their row spaces (the fast path of
    :meth:`dexmo.basis.PriorityStack.update`).

    :meth:`add` orthogonalizes each new row against :math:`Q` by classical Gram-Schmidt, a second
    pass only when the first cancelled more than half the row ("twice is enough"), and keeps
    what is left if it is longer than ``max(atol, rcond * |row|)``: the thresholds of
    :func:`pseudoinverse`, so :math:`N` equals what :func:`project_out` builds to round-off.
    :meth:`project` applies :math:`N` with two small matrix-vector products: no
    :math:`n \times n` matrix and no SVD.
    """

    def __init__(self, n: int, *, atol: float = DEFAULT_ATOL, rcond: float = DEFAULT_RCOND):
        self._rows = np.empty((n, n))
        self.rank = 0
        self.atol = atol
        self.rcond = rcond

    def add(self, rows: FloatArray) -> None:
        """Extend the span by ``rows`` (a task Jacobian).

        The block is first orthogonalized against the rows already held in one product, then
        row by row against the rows this block adds (equal to classical Gram-Schmidt against
        all of them in exact arithmetic, since the two sets are orthogonal). A full span
        (rank n) takes nothing more."""
        n = self._rows.shape[0]
        start = self.rank
        if start == n:
            return
        if rows.shape[0] == 1:
            lengths = [math.sqrt(float(rows[0] @ rows[0]))]
        else:
            lengths = np.sqrt(np.einsum("ij,ij->i", rows, rows)).tolist()
        if start:
            held = self._rows[:start]
            rows = rows - (rows @ held.T) @ held
        for j, length in enumerate(lengths):
            if length <= self.atol:
                continue
            m = self.rank
            if m == n:
                return
            r = rows[j]
            if m > start:
                new = self._rows[start:m]
                r = r - (r @ new.T) @ new
            norm = math.sqrt(float(r @ r))
            if m and norm < 0.5 * length:
                q = self._rows[:m]
                r = r - (r @ q.T) @ q
                norm = math.sqrt(float(r @ r))
            if norm <= max(self.atol, self.rcond * length):
                continue
            self._rows[m] = r / norm
            self.rank = m + 1

    def project(self, vector: FloatArray) -> FloatArray:
        """:math:`N v`."""
        if self.rank == 0:
            return vector
        if self.rank == self._rows.shape[0]:
            return np.zeros_like(vector)
        q = self._rows[: self.rank]
        result: FloatArray = vector - (vector @ q.T) @ q
        return result
