import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dexmo.basis import (
    Controller,
    ControlResource,
    FunctionPotential,
    InvalidParameterError,
    NonFiniteError,
    PredicateValue,
    QuadraticPotential,
    SensorResource,
    ShapeError,
    UnknownResourceError,
)
from tests.basis.helpers import control, linear_controller

elements = st.floats(-2, 2, allow_nan=False)


def test_jacobian_is_chain_rule_and_matches_finite_differences():
    q = control(3)
    # nonlinear sensor: sigma = [sin q0 + q1 q2, q2^2]
    sensor = SensorResource(
        "nl",
        2,
        lambda t: [math.sin(t[0]) + t[1] * t[2], t[2] ** 2],
        {"q": lambda t: [[math.cos(t[0]), t[2], t[1]], [0.0, 0.0, 2 * t[2]]]},
    )
    c = Controller("nl", QuadraticPotential(), sensor, q, [0.3, -0.2])
    tau = np.array([0.4, -0.7, 1.1])
    out = c.evaluate(tau)
    numeric = np.zeros(3)
    for i in range(3):
        d = np.zeros(3)
        d[i] = 1e-6
        numeric[i] = (c.evaluate(tau + d).phi - c.evaluate(tau - d).phi) / 2e-6
    np.testing.assert_allclose(out.jacobian[0], numeric, atol=1e-6)


def test_jacobian_includes_a_sensed_reference():
    q = control(2)
    sensor = SensorResource("s", 1, lambda t: [t[0]], {"q": lambda t: [[1.0, 0.0]]})
    ref = SensorResource("r", 1, lambda t: [2 * t[1]], {"q": lambda t: [[0.0, 2.0]]})
    c = Controller("track", QuadraticPotential(), sensor, q, ref)
    tau = np.array([0.5, 1.0])
    out = c.evaluate(tau)
    e = 2.0 - 0.5
    np.testing.assert_allclose(out.jacobian[0], [-2 * e, 4 * e])


@given(st.integers(1, 4), st.integers(1, 6), st.data())
def test_update_descends_a_convex_quadratic_under_small_gain(m, n, data):
    # The update is a Newton step of phi towards zero (Sec. II), so the objective must be
    # attainable: full row rank, m <= n.
    assume(m <= n)
    a = data.draw(arrays(float, (m, n), elements=elements))
    sv = np.linalg.svd(a, compute_uv=False)
    assume(sv[-1] > 0.1)
    # Along -grad(phi) with step k phi/|grad|^2, phi decreases whenever k < 4/kappa(A)^4
    # (kappa: condition number); one row (kappa = 1) allows any k < 2.
    gain = min(1.0, 2.0 / (sv[0] / sv[-1]) ** 4)
    b = data.draw(arrays(float, m, elements=elements))
    ref = data.draw(arrays(float, m, elements=elements))
    tau = data.draw(arrays(float, n, elements=elements))
    c = linear_controller("lin", a, b, ref, control(n), gain=gain)
    phi0 = c.evaluate(tau).phi
    for _ in range(30):
        out = c.evaluate(tau)
        tau = tau + out.delta_tau
        assert c.evaluate(tau).phi <= out.phi + 1e-9
    assert c.evaluate(tau).phi <= phi0 + 1e-12


@given(st.integers(1, 3), st.integers(1, 5), st.data())
def test_step_terms_is_evaluate_bit_for_bit_and_eq_of_sec_ii(m, n, data):
    # step_terms (a composition's hot path) forms no gradient row and takes a scalar sensor's
    # e^T e as a product: the update and task Jacobian must still be evaluate()'s exactly, and
    # evaluate()'s the textbook -k J^T phi / (J J^T) with J = 2 e^T de/dtau
    a = data.draw(arrays(float, (m, n), elements=elements))
    b = data.draw(arrays(float, m, elements=elements))
    ref = data.draw(arrays(float, m, elements=elements))
    tau = data.draw(arrays(float, n, elements=elements))
    c = linear_controller("lin", a, b, ref, control(n), gain=0.7)
    out = c.evaluate(tau)
    delta, task = c.step_terms(tau)
    np.testing.assert_array_equal(delta, out.delta_tau)
    np.testing.assert_array_equal(task, out.task_jacobian)
    e = ref - (a @ tau + b)
    jac = 2.0 * e @ -a
    assert out.phi == pytest.approx(float(e @ e), rel=1e-12, abs=1e-300)
    np.testing.assert_allclose(out.jacobian[0], jac, rtol=1e-12, atol=1e-12)
    norm2 = float(jac @ jac)
    expected = np.zeros(n) if norm2 <= 1e-20 else -0.7 * float(e @ e) * jac / norm2
    np.testing.assert_allclose(delta, expected, rtol=1e-9, atol=1e-12)


def test_first_order_change_of_phi_is_minus_gain_phi():
    a = np.array([[1.0, 2.0, -1.0]])
    c = linear_controller("lin", a, np.zeros(1), np.array([3.0]), control(3), gain=0.7)
    out = c.evaluate(np.zeros(3))
    assert float((out.jacobian @ out.delta_tau)[0]) == pytest.approx(-0.7 * out.phi)


def test_function_potential_controller_descends():
    q = control(2)
    sensor = SensorResource("s", 2, lambda t: t, {"q": lambda t: np.eye(2)})
    quartic = FunctionPotential(
        lambda s, r: float(np.sum((s - r) ** 4)), lambda s, r: (4 * (s - r) ** 3, -4 * (s - r) ** 3)
    )
    c = Controller("quartic", quartic, sensor, q, [1.0, -1.0], gain=0.5)
    tau = np.zeros(2)
    phis = []
    for _ in range(20):
        out = c.step(tau)
        phis.append(out.phi)
        tau = tau + out.delta_tau
    assert phis[-1] < 0.05 * phis[0]
    np.testing.assert_array_equal(out.task_jacobian, out.jacobian)


def test_step_drives_the_predicate_to_converged():
    c = linear_controller("lin", np.eye(2), np.zeros(2), np.array([1.0, 2.0]), control(2))
    assert c.state is PredicateValue.UNKNOWN
    tau = np.zeros(2)
    out = c.step(tau)
    assert c.state is PredicateValue.UNCONVERGED
    for _ in range(40):
        tau = tau + out.delta_tau
        out = c.step(tau)
    assert c.state is PredicateValue.CONVERGED


# --- bad input -------------------------------------------------------------------------------


def test_negative_gain_names_controller():
    with pytest.raises(InvalidParameterError, match="controller 'lin'.*gain"):
        linear_controller("lin", np.eye(2), np.zeros(2), np.zeros(2), control(2), gain=-1.0)


def test_nan_sensor_value_names_controller_and_resource():
    q = control(2)
    sensor = SensorResource(
        "wrist_angle", 1, lambda t: [float("nan")], {"q": lambda t: [[1.0, 0.0]]}
    )
    c = Controller("wrist", QuadraticPotential(), sensor, q, [0.0])
    with pytest.raises(NonFiniteError, match="controller 'wrist'.*sensor resource 'wrist_angle'"):
        c.evaluate(np.zeros(2))


def test_inf_in_sensitivity_is_rejected():
    q = control(2)
    sensor = SensorResource("s", 1, lambda t: [0.0], {"q": lambda t: [[math.inf, 0.0]]})
    c = Controller("c", QuadraticPotential(), sensor, q, [1.0])
    with pytest.raises(NonFiniteError, match="'s'"):
        c.evaluate(np.zeros(2))


def test_shape_mismatch_of_read_value():
    q = control(2)
    sensor = SensorResource("pair", 2, lambda t: [1.0, 2.0, 3.0], {"q": lambda t: np.eye(2)})
    c = Controller("c", QuadraticPotential(), sensor, q, [0.0, 0.0])
    with pytest.raises(ShapeError, match=r"controller 'c'.*'pair'.*\(3,\).*\(2,\)"):
        c.evaluate(np.zeros(2))


def test_shape_mismatch_of_sensitivity():
    q = control(3)
    sensor = SensorResource("pair", 2, lambda t: [1.0, 2.0], {"q": lambda t: np.eye(2)})
    c = Controller("c", QuadraticPotential(), sensor, q, [0.0, 0.0])
    with pytest.raises(ShapeError, match=r"'pair'.*control resource 'q'.*\(2, 2\).*\(2, 3\)"):
        c.evaluate(np.zeros(3))


def test_reference_dimension_mismatch():
    q = control(2)
    sensor = SensorResource("pair", 2, lambda t: t, {"q": lambda t: np.eye(2)})
    with pytest.raises(ShapeError, match="controller 'c'.*dimension 3.*'pair' has 2"):
        Controller("c", QuadraticPotential(), sensor, q, [0.0, 0.0, 0.0])


def test_resource_the_controller_does_not_have():
    sensor = SensorResource("elbow", 1, lambda t: [t[0]], {"arm": lambda t: [[1.0, 0.0]]})
    wheels = ControlResource("wheels", ("left", "right"))
    c = Controller("c", QuadraticPotential(), sensor, wheels, [0.0])
    with pytest.raises(UnknownResourceError, match="controller 'c'.*'elbow'.*'wheels'.*arm"):
        c.evaluate(np.zeros(2))


def test_control_resource_validation():
    with pytest.raises(ShapeError, match="'empty'"):
        ControlResource("empty", ())
    with pytest.raises(ShapeError, match="repeats"):
        ControlResource("dup", ("a", "a"))
