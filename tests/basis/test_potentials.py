import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dexmo.basis import FunctionPotential, QuadraticPotential, ResidualPotential

vec = st.integers(1, 5).flatmap(
    lambda n: st.tuples(
        arrays(float, n, elements=st.floats(-3, 3)), arrays(float, n, elements=st.floats(-3, 3))
    )
)


def numeric_gradient(f, x, eps=1e-6):
    g = np.zeros_like(x)
    for i in range(x.size):
        d = np.zeros_like(x)
        d[i] = eps
        g[i] = (f(x + d) - f(x - d)) / (2 * eps)
    return g


@given(vec)
def test_quadratic_value_is_eq1(pair):
    sigma, ref = pair
    assert QuadraticPotential().value(sigma, ref) == pytest.approx(
        float((ref - sigma) @ (ref - sigma))
    )


@given(vec)
def test_quadratic_gradient_matches_finite_differences(pair):
    sigma, ref = pair
    pot = QuadraticPotential()
    grad = pot.gradient(sigma, ref)
    np.testing.assert_allclose(
        grad.wrt_sensor, numeric_gradient(lambda s: pot.value(s, ref), sigma), atol=1e-5
    )
    np.testing.assert_allclose(
        grad.wrt_reference, numeric_gradient(lambda r: pot.value(sigma, r), ref), atol=1e-5
    )


@given(vec)
def test_quadratic_residual_jacobians_match_finite_differences(pair):
    sigma, ref = pair
    pot = QuadraticPotential()
    de_ds, de_dr = pot.residual_jacobians(sigma, ref)
    for i in range(sigma.size):
        d = np.zeros_like(sigma)
        d[i] = 1e-6
        np.testing.assert_allclose(
            (pot.residual(sigma + d, ref) - pot.residual(sigma - d, ref)) / 2e-6,
            de_ds[:, i],
            atol=1e-6,
        )
        np.testing.assert_allclose(
            (pot.residual(sigma, ref + d) - pot.residual(sigma, ref - d)) / 2e-6,
            de_dr[:, i],
            atol=1e-6,
        )


class Huberish(ResidualPotential):
    """A user residual potential: e = tanh(ref - sigma)."""

    def residual(self, sigma, reference):
        return np.tanh(reference - sigma)

    def residual_jacobians(self, sigma, reference):
        d = 1.0 - np.tanh(reference - sigma) ** 2
        return -np.diag(d), np.diag(d)


@given(vec)
def test_residual_potential_derives_value_and_gradient(pair):
    sigma, ref = pair
    pot = Huberish()
    assert pot.value(sigma, ref) == pytest.approx(
        float(np.tanh(ref - sigma) @ np.tanh(ref - sigma))
    )
    np.testing.assert_allclose(
        pot.gradient(sigma, ref).wrt_sensor,
        numeric_gradient(lambda s: pot.value(s, ref), sigma),
        atol=1e-5,
    )


def test_function_potential_wraps_callables_without_residual():
    pot = FunctionPotential(
        lambda s, r: float(np.sum((s - r) ** 4)),
        lambda s, r: (4 * (s - r) ** 3, -4 * (s - r) ** 3),
        name="quartic",
    )
    s, r = np.array([1.0, 2.0]), np.array([0.5, 0.0])
    assert pot.value(s, r) == pytest.approx(0.5**4 + 2**4)
    np.testing.assert_allclose(
        pot.gradient(s, r).wrt_sensor, numeric_gradient(lambda x: pot.value(x, r), s), atol=1e-4
    )
    assert pot.residual(s, r) is None
