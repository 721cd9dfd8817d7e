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
        updated: FloatArray = projector - np.outer(row, row) / norm2
        original = jacobian[0]
        if norm2 >= WELL_CONDITIONED * float(original @ original):
            # the row keeps at least 1 % of its length in range(N): the update's rounding
            # error is about eps / 0.01, nothing for _clean_projector to repair
            return updated
        return _clean_projector(updated)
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


def _inverse_cholesky(g: list[list[float]], bounds: list[float]) -> list[list[float]] | None:
    """:math:`L^{-1}` of the Cholesky factor of the small Gram matrix ``g`` (:math:`g = LL^T`),
    or None if a pivot (a row's squared length left after the rows before it) is at or below
    its bound. Scalars: ``g`` is a task's few rows square (closed form up to three).
    """
    k = len(g)
    if k <= 3:
        p0 = g[0][0]
        if p0 <= bounds[0]:
            return None
        l00 = math.sqrt(p0)
        if k == 1:
            return [[1.0 / l00]]
        l10 = g[1][0] / l00
        p1 = g[1][1] - l10 * l10
        if p1 <= bounds[1]:
            return None
        l11 = math.sqrt(p1)
        i00, i11 = 1.0 / l00, 1.0 / l11
        i10 = -l10 * i00 * i11
        if k == 2:
            return [[i00, 0.0], [i10, i11]]
        l20 = g[2][0] / l00
        l21 = (g[2][1] - l20 * l10) / l11
        p2 = g[2][2] - l20 * l20 - l21 * l21
        if p2 <= bounds[2]:
            return None
        i22 = 1.0 / math.sqrt(p2)
        return [
            [i00, 0.0, 0.0],
            [i10, i11, 0.0],
            [-(l20 * i00 + l21 * i10) * i22, -l21 * i11 * i22, i22],
        ]
    low: list[list[float]] = []
    inverse: list[list[float]] = []
    for j in range(k):
        gj = g[j]
        lj: list[float] = []
        for i in range(j):
            li = low[i]
            acc = gj[i]
            for c in range(i):
                acc -= lj[c] * li[c]
            lj.append(acc / li[i])
        pivot = gj[j]
        for x in lj:
            pivot -= x * x
        if pivot <= bounds[j]:
            return None
        d = math.sqrt(pivot)
        lj.append(d)
        low.append(lj)
        # row j of L^-1: (e_j - sum_i L[j][i] row_i(L^-1)) / L[j][j]
        inv_j = [0.0] * k
        inv_j[j] = 1.0 / d
        for i in range(j):
            f = lj[i] / d
            for c, value in enumerate(inverse[i]):
                inv_j[c] -= f * value
        inverse.append(inv_j)
    return inverse


WELL_CONDITIONED = 1e-4
"""Smallest squared fraction of a row's length that :class:`NullspaceBasis` adds in a block
(below it, row by row with the exact thresholds)."""


class NullspaceBasis:
    r"""The nullspace projector :math:`N = I - Q^TQ` of a cascade of task Jacobians, held as the
    orthonormal rows :math:`Q` that span their row spaces (the fast path of
    :meth:`dexmo.basis.PriorityStack.update`).

    :meth:`add` orthogonalizes each new row against :math:`Q` by classical Gram-Schmidt, a second
    pass only when the first cancelled more than half the row ("twice is enough"), and keeps
    what is left if it is longer than ``max(atol, rcond * |row|)``: the thresholds of
    :func:`pseudoinverse`, so :math:`N` equals what :func:`project_out` builds to round-off
    (a block of rows that is far from those thresholds goes in at once, by Cholesky QR).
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

        A well-conditioned block of several rows is added at once
        (:meth:`_add_well_conditioned`). Otherwise the block is orthogonalized against the rows
        already held in one product, then row by row against the rows this block adds (equal
        to classical Gram-Schmidt against all of them in exact arithmetic, since the two sets
        are orthogonal), with the thresholds above. A full span (rank n) takes nothing more."""
        n = self._rows.shape[0]
        start = self.rank
        if start == n:
            return
        # a block: at most as many rows as there is room for; if those go in, either they are
        # all the rows or the span is full and the rest cannot add to it
        if rows.shape[0] > 1 and self._add_well_conditioned(rows[: n - start]):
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
            if m == 0:  # the first row: nothing to orthogonalize against, its length is known
                self._rows[0] = r / length
                self.rank = 1
                continue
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

    def _add_well_conditioned(self, rows: FloatArray) -> bool:
        r"""Add a block of rows at once by Cholesky QR, if every row keeps at least
        :data:`WELL_CONDITIONED` of its squared length after the ones before it (then the
        row-by-row thresholds keep all of them); otherwise add nothing and return False.

        With :math:`B` the block orthogonalized against the held rows and :math:`BB^T = LL^T`,
        the new rows are :math:`L^{-1}B`: Gram-Schmidt of :math:`B` in exact arithmetic. Under
        the pivot bound every row keeps at least 1 % of its length, so one orthogonalizing pass
        suffices (the new rows are orthogonal to the held ones to about :math:`10^4\epsilon`)
        and :math:`L^{-1}B` is orthonormal to about :math:`\epsilon\,\kappa(B)^2 \le 10^{-11}`:
        four small products instead of a few per row."""
        k = rows.shape[0]
        start = self.rank
        squares = (rows @ rows.T).tolist()
        lengths2 = [squares[j][j] for j in range(k)]
        if start:
            held = self._rows[:start]
            block = rows - (rows @ held.T) @ held
            g = (block @ block.T).tolist()
        else:
            block = rows
            g = squares
        bounds = [max(WELL_CONDITIONED * n2, self.atol * self.atol) for n2 in lengths2]
        inverse = _inverse_cholesky(g, bounds)
        if inverse is None:
            return False
        self._rows[start : start + k] = np.array(inverse) @ block
        self.rank = start + k
        return True

    def project(self, vector: FloatArray) -> FloatArray:
        """:math:`N v`."""
        if self.rank == 0:
            return vector
        if self.rank == self._rows.shape[0]:
            return np.zeros_like(vector)
        if self.rank == 1:
            q0 = self._rows[0]
            single: FloatArray = vector - float(vector @ q0) * q0
            return single
        q = self._rows[: self.rank]
        result: FloatArray = vector - (vector @ q.T) @ q
        return result
