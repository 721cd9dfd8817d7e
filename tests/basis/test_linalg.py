import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dexmo.basis.linalg import project_out, pseudoinverse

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
