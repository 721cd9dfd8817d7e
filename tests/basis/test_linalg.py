import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dexmo.basis.linalg import NullspaceBasis, project_out, pseudoinverse

finite = st.floats(-5, 5, allow_nan=False, allow_infinity=False)


@given(st.integers(1, 4), st.integers(1, 6), st.data())
def test_pseudoinverse_matches_numpy_for_well_conditioned(m, n, data):
    j = data.draw(arrays(float, (m, n), elements=finite))
    s = np.linalg.svd(j, compute_uv=False)
    assume(s[0] > 1e-3 and s[-1] > 1e-6 * s[0])
    ours = pseudoinverse(j)
    ref = np.linalg.pinv(j, rcond=1e-9)
    np.testing.assert_allclose(ours, ref, atol=1e-8)


def test_zero_row_has_zero_pseudoinverse():
    assert not pseudoinverse(np.zeros((1, 3))).any()
    assert not pseudoinverse(np.zeros((2, 3))).any()


def test_damping_bounds_the_inverse_of_tiny_rows():
    j = np.array([[1e-4, 0.0]])
    assert np.linalg.norm(pseudoinverse(j)) > 1e3
    assert np.linalg.norm(pseudoinverse(j, damping=0.1)) < 1e-1


def test_rank_deficient_matrix_thresholded():
    j = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]])  # rank 1
    pinv = pseudoinverse(j)
    np.testing.assert_allclose(j @ pinv @ j, j, atol=1e-10)
    np.testing.assert_allclose(pinv, np.linalg.pinv(j), atol=1e-10)


@given(st.integers(2, 6), st.data())
def test_project_out_is_a_projector_orthogonal_to_the_rows(n, data):
    rows = data.draw(st.integers(1, n - 1))
    j = data.draw(arrays(float, (rows, n), elements=finite))
    p = project_out(np.eye(n), j)
    np.testing.assert_allclose(p @ p, p, atol=1e-8)
    np.testing.assert_allclose(p, p.T, atol=1e-8)
    np.testing.assert_allclose(j @ p, 0.0, atol=1e-7 * max(1.0, np.abs(j).max()))


def _row_by_row(n, blocks):
    basis = NullspaceBasis(n)
    for block in blocks:
        for row in block:
            basis.add(row[None, :])
    return basis


def _projector(basis, n):
    return np.stack([basis.project(e) for e in np.eye(n)], axis=1)


@given(st.integers(2, 9), st.data())
def test_nullspace_basis_blocks_equal_gram_schmidt_row_by_row(n, data):
    # a block of rows goes in at once (Cholesky QR) when it is well conditioned, else row by
    # row: either way the same span, orthonormal rows and the projector project_out builds
    sizes = data.draw(st.lists(st.integers(1, 4), min_size=1, max_size=4))
    blocks = [data.draw(arrays(float, (k, n), elements=finite)) for k in sizes]
    block_wise = NullspaceBasis(n)
    projector = np.eye(n)
    for block in blocks:
        block_wise.add(block)
        projector = project_out(projector, block)
    rows = _row_by_row(n, blocks)
    assume(abs(np.trace(projector) - (n - rows.rank)) < 1e-6)  # rank decided alike
    assert block_wise.rank == rows.rank
    q = block_wise._rows[: block_wise.rank]
    np.testing.assert_allclose(q @ q.T, np.eye(block_wise.rank), atol=1e-9)
    np.testing.assert_allclose(_projector(block_wise, n), projector, atol=1e-8)
    np.testing.assert_allclose(_projector(block_wise, n), _projector(rows, n), atol=1e-8)


def test_nullspace_basis_takes_a_well_conditioned_block_at_once():
    rng = np.random.default_rng(3)
    basis = NullspaceBasis(11)
    basis.add(rng.normal(size=(3, 11)))
    block = rng.normal(size=(3, 11))
    assert basis._add_well_conditioned(block)
    assert basis.rank == 6
    q = basis._rows[:6]
    np.testing.assert_allclose(q @ q.T, np.eye(6), atol=1e-12)
    # the span now holds the block: projecting its rows leaves nothing
    np.testing.assert_allclose([basis.project(r) for r in block], 0.0, atol=1e-12)


def test_nullspace_basis_adds_a_nearly_dependent_block_row_by_row():
    rng = np.random.default_rng(4)
    a = rng.normal(size=11)
    b = rng.normal(size=11)
    nearly = np.stack([a, b, a + b + 1e-7 * rng.normal(size=11)])
    basis = NullspaceBasis(11)
    assert not basis._add_well_conditioned(nearly)  # its third row keeps 1e-8 of its length
    assert basis.rank == 0  # and nothing was added
    basis.add(nearly)
    assert basis.rank == 3  # above the rank threshold: row by row keeps it
    dependent = np.stack([a, b, a + b])
    exact = NullspaceBasis(11)
    exact.add(dependent)
    assert exact.rank == 2
