import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dexmo.ubot.support import nearest_safe_point, stability_margin

TRIANGLE = [np.array(p) for p in ((-0.15, 0.0), (0.15, 0.0), (-0.19, 0.38))]


def test_a_point_already_safe_is_its_own_nearest_safe_point():
    p = np.array([-0.05, 0.12])
    assert stability_margin(p, TRIANGLE) > 0.02
    np.testing.assert_array_equal(nearest_safe_point(p, TRIANGLE, 0.02), p)


def test_an_unsafe_point_moves_onto_the_shrunk_edge():
    p = np.array([0.05, 0.135])  # near the edge from the right wheel to the knuckle
    q = nearest_safe_point(p, TRIANGLE, 0.02)
    assert stability_margin(q, TRIANGLE) == pytest.approx(0.02)
    # it moved along the edge's inward normal: no nearer point has the margin
    assert np.linalg.norm(q - p) == pytest.approx(0.02 - stability_margin(p, TRIANGLE))


def test_beyond_a_vertex_the_nearest_safe_point_is_the_shrunk_vertex():
    q = nearest_safe_point(np.array([0.5, -0.3]), TRIANGLE, 0.02)
    assert stability_margin(q, TRIANGLE) == pytest.approx(0.02)
    assert q[1] == pytest.approx(0.02)  # on the moved wheel-to-wheel edge too


def test_a_support_too_small_for_the_margin_is_refused():
    with pytest.raises(ValueError, match="0.5 m from its edges"):
        nearest_safe_point(np.zeros(2), TRIANGLE, 0.5)
    with pytest.raises(ValueError, match="2 distinct points"):
        nearest_safe_point(np.zeros(2), TRIANGLE[:2], 0.01)


@settings(max_examples=200, deadline=None)
@given(
    x=st.floats(-0.6, 0.6),
    y=st.floats(-0.4, 0.8),
    margin=st.floats(0.0, 0.05),
)
def test_nearest_safe_point_has_the_margin_and_is_nearest(x, y, margin):
    p = np.array([x, y])
    q = nearest_safe_point(p, TRIANGLE, margin)
    assert stability_margin(q, TRIANGLE) >= margin - 1e-9
    # no sampled point with the margin is nearer
    rng = np.random.default_rng(0)
    for c in rng.uniform([-0.2, 0.0], [0.2, 0.4], size=(300, 2)):
        if stability_margin(c, TRIANGLE) >= margin:
            assert np.linalg.norm(c - p) >= np.linalg.norm(q - p) - 1e-9
