import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dexmo.basis import (
    CompositionError,
    Controller,
    ControlResource,
    NonFiniteError,
    PriorityStack,
    QuadraticPotential,
    SensorResource,
    prioritized_update,
    subject_to,
)
from dexmo.basis.linalg import DEFAULT_ATOL, DEFAULT_RCOND
from tests.basis.helpers import control, linear_controller

elements = st.floats(-2, 2, allow_nan=False)


def random_stack(data, depth: int, n: int):
    q = control(n)
    controllers = []
    for k in range(depth):
        m = data.draw(st.integers(1, 3), label=f"rows{k}")
        a = data.draw(arrays(float, (m, n), elements=elements), label=f"A{k}")
        b = data.draw(arrays(float, m, elements=elements), label=f"b{k}")
        ref = data.draw(arrays(float, m, elements=elements), label=f"ref{k}")
        controllers.append(linear_controller(f"c{k + 1}", a, b, ref, q, gain=1.0))
    return controllers


@given(st.integers(2, 6), st.data())
def test_inferior_never_changes_the_superior_to_first_order(n, data):
    sup, inf = random_stack(data, 2, n)
    tau = data.draw(arrays(float, n, elements=elements))
    stack = inf << sup
    plan = stack.plan(tau)
    alone = sup.evaluate(tau)
    # round-off: the projector is exact to machine precision, so what leaks scales with the
    # largest update it is applied to, the inferior's own (huge when its Jacobian is tiny)
    raw = inf.evaluate(tau).delta_tau
    tol = 1e-9 * max(1.0, float(np.abs(plan.delta_tau).max()), float(np.abs(raw).max()))
    # the superior's potential changes exactly as if it ran alone ...
    np.testing.assert_allclose(
        alone.jacobian @ plan.delta_tau,
        alone.jacobian @ alone.delta_tau,
        atol=tol * max(1.0, float(np.abs(alone.jacobian).max())),
    )
    # ... and so does its residual, even when that residual has several rows
    np.testing.assert_allclose(
        alone.task_jacobian @ plan.delta_tau, alone.task_jacobian @ alone.delta_tau, atol=tol * 10
    )


@given(st.integers(1, 5), st.integers(5, 11), st.data())
def test_cascades_of_any_depth_keep_every_higher_level_intact(depth, n, data):
    controllers = random_stack(data, depth, n)
    tau = data.draw(arrays(float, n, elements=elements))
    stack = PriorityStack(controllers)
    plan = stack.plan(tau)
    for k in range(depth):
        # the update restricted to levels 1..k+1 ...
        partial = PriorityStack(controllers[: k + 1]).plan(tau).delta_tau
        task = controllers[k].evaluate(tau).task_jacobian
        # exact up to round-off relative to the size of the update and of the row it is read
        # through, summed over its n terms (a 2 x ones row read 1.9e-9 through an update of
        # size 1: round-off, not a leak), and to the lower levels' own updates, which the
        # projectors act on (as in the two-level test above: a 1e-10 x ones row below a ones
        # row asks for 1.3e9, and its exact projection to zero leaves 6e-8, eps / 5 of it; 1e-14
        # of it is still 1e-5 of any real leak)
        raw = (
            max(float(np.abs(c.evaluate(tau).delta_tau).max()) for c in controllers[k + 1 :])
            if k + 1 < depth
            else 0.0
        )
        tol = n * max(1e-9 * max(1.0, float(np.abs(plan.delta_tau).max())), 1e-14 * raw)
        # ... is seen by level k+1 exactly as the full update is: lower levels are invisible
        np.testing.assert_allclose(
            task @ plan.delta_tau, task @ partial, atol=tol * max(1.0, float(np.abs(task).max()))
        )
        for j in range(k):
            above = controllers[j].evaluate(tau).task_jacobian
            np.testing.assert_allclose(
                above @ plan.levels[k].contribution,
                0.0,
                atol=tol * max(1.0, float(np.abs(above).max())),
            )


def test_the_operator_spelling_builds_the_paper_cascade():
    q = control(4)
    c1, c2, c3 = (
        linear_controller(f"c{i}", np.eye(4)[i - 1 : i], np.zeros(1), np.ones(1), q)
        for i in (1, 2, 3)
    )
    left = (c3 << c2) << c1
    right = c3 << (c2 << c1)
    assert [c.name for c in left.levels] == ["c1", "c2", "c3"]
    assert [c.name for c in right.levels] == ["c1", "c2", "c3"]
    assert str(left) == "c3 ◁ c2 ◁ c1"
    assert str(subject_to(c2, c1)) == "c2 ◁ c1"


def test_converged_superior_does_not_open_its_nullspace():
    """At the superior's minimum J_sup = 2 e dE = 0, but the inferior must still not move it."""
    q = control(2)
    sup = linear_controller("sup", np.array([[1.0, 1.0]]), np.zeros(1), np.array([0.0]), q)
    inf = linear_controller("inf", np.array([[1.0, 0.0]]), np.zeros(1), np.array([1.0]), q)
    tau = np.array([0.3, -0.3])  # sup exactly at its minimum
    plan = (inf << sup).plan(tau)
    assert plan.levels[0].output.phi == 0.0
    assert np.linalg.norm(plan.delta_tau) > 0.1  # the inferior still acts ...
    assert abs(plan.delta_tau[0] + plan.delta_tau[1]) < 1e-12  # ... along sup's nullspace only


def test_near_minimum_superior_stays_put_over_many_steps():
    q = control(2)
    sup = linear_controller("sup", np.array([[1.0, 1.0]]), np.zeros(1), np.array([0.0]), q)
    inf = linear_controller("inf", np.array([[1.0, 0.0]]), np.zeros(1), np.array([5.0]), q)
    tau = np.array([1e-9, 0.0])
    stack = inf << sup
    for _ in range(50):
        tau = tau + stack.update(tau)
    assert abs(tau[0] + tau[1]) < 1e-8
    assert tau[0] == pytest.approx(5.0, abs=1e-4)


def test_rank_deficient_superior_keeps_exact_priority():
    q = control(3)
    a = np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]])  # rank 1
    sup = linear_controller("sup", a, np.zeros(2), np.array([1.0, 2.0]), q)
    inf = linear_controller("inf", np.eye(3), np.zeros(3), np.array([3.0, -1.0, 2.0]), q)
    tau = np.zeros(3)
    plan = (inf << sup).plan(tau)
    np.testing.assert_allclose(a @ plan.levels[1].contribution, 0.0, atol=1e-12)
    assert round(float(np.trace(plan.levels[1].projector))) == 2


def test_ill_conditioned_update_is_bounded_by_damping():
    q = control(2)
    a = np.array([[1e-7, 0.0]])
    undamped = linear_controller("u", a, np.zeros(1), np.array([1.0]), q)
    sensor = SensorResource("s", 1, lambda t: a @ t, {"q": lambda t: a})
    damped = Controller("d", QuadraticPotential(), sensor, q, [1.0], damping=1e-3)
    assert np.linalg.norm(undamped.evaluate(np.zeros(2)).delta_tau) > 1e6
    assert np.linalg.norm(damped.evaluate(np.zeros(2)).delta_tau) < 1.0


def test_controllers_on_different_resources_compose_on_the_union():
    arm = ControlResource("arm", ("a1", "a2"))
    wheel = ControlResource("wheel", ("a2", "w"))
    s1 = SensorResource("x", 1, lambda t: [t[0] + t[1]], {"arm": lambda t: [[1.0, 1.0]]})
    s2 = SensorResource("y", 1, lambda t: [t[1] + t[2]], {"wheel": lambda t: [[1.0, 1.0]]})
    sup = Controller("sup", QuadraticPotential(), s1, arm, [1.0])
    inf = Controller("inf", QuadraticPotential(), s2, wheel, [2.0])
    stack = inf << sup
    assert stack.dofs == ("a1", "a2", "w")
    plan = stack.plan(np.zeros(3))
    np.testing.assert_allclose(
        np.array([1.0, 1.0, 0.0]) @ plan.levels[1].contribution, 0.0, atol=1e-12
    )
    assert "sup" in plan.describe() and "inf" in plan.describe()


def test_the_same_controller_twice_is_an_error():
    c = linear_controller("twice", np.eye(2), np.zeros(2), np.zeros(2), control(2))
    with pytest.raises(CompositionError, match="'twice'"):
        c << c


@given(st.integers(2, 4), st.data())
def test_core_matches_a_plain_numpy_eq2(n, data):
    j1 = data.draw(arrays(float, (1, n), elements=elements))
    j2 = data.draw(arrays(float, (1, n), elements=elements))
    assume(np.linalg.norm(j1) > 1e-3 and np.linalg.norm(j2) > 1e-3)
    d1 = data.draw(arrays(float, n, elements=elements))
    d2 = data.draw(arrays(float, n, elements=elements))
    total, _ = prioritized_update([d1, d2], [j1, j2])
    p1 = np.linalg.pinv(j1)
    np.testing.assert_allclose(total, d1 + (np.eye(n) - p1 @ j1) @ d2, atol=1e-9)


def test_a_tiny_inferior_inside_the_superior_row_space_leaks_only_round_off():
    # found by hypothesis: a converged rank-1 superior and an inferior whose Jacobian lies in
    # its row space at 1e-9 scale, so the inferior's own update is ~1e7
    q = control(2)
    sup = linear_controller("c1", np.ones((2, 2)), np.zeros(2), np.zeros(2), q, gain=1.0)
    tiny = np.full((1, 2), 3.51889031e-09)
    inf = linear_controller("c2", tiny, np.zeros(1), np.ones(1), q, gain=1.0)
    tau = np.zeros(2)
    raw = inf.evaluate(tau).delta_tau
    leak = sup.evaluate(tau).task_jacobian @ (inf << sup).plan(tau).delta_tau
    assert np.abs(raw).max() > 1e6
    assert np.abs(leak).max() <= 1e-9 * np.abs(raw).max()


@given(st.integers(1, 5), st.integers(1, 7), st.data())
def test_the_fast_update_is_the_planned_update(depth, n, data):
    # PriorityStack.update holds the nullspace as orthonormal rows; plan() builds explicit
    # projectors with thresholded pseudoinverses: the same update, to round-off
    stack = PriorityStack(random_stack(data, depth, n))
    tau = data.draw(arrays(float, n, elements=elements), label="tau")
    plan = stack.plan(tau)
    # where a projected row or singular value sits at the rank threshold, either decision is
    # right and the two paths may take different ones (diag(1, 1e-9) has rank 1 by the
    # pseudoinverse's relative threshold and 2 by Gram-Schmidt's per-row one): compare the
    # paths where the rank is unambiguous
    assume(not any(_rank_ambiguous(level) for level in plan.levels))
    fast = stack.update(tau)
    # round-off of either projector is relative to the largest update it is applied to (a tiny
    # Jacobian makes a huge one, see the test below)
    scale = 1.0 + max(float(np.abs(level.output.delta_tau).max()) for level in plan.levels)
    np.testing.assert_allclose(fast, plan.delta_tau, atol=1e-7 * scale, rtol=1e-7)


def _rank_ambiguous(level, margin=1e3):
    task = level.output.task_jacobian @ level.projector
    values = [*np.linalg.svd(task, compute_uv=False), *np.linalg.norm(task, axis=1)]
    top = max(values)
    scales = [
        DEFAULT_ATOL,
        DEFAULT_RCOND * top,
        *(DEFAULT_RCOND * np.linalg.norm(r) for r in level.output.task_jacobian),
    ]
    return any(t / margin < v < t * margin for v in values for t in scales if v > 0.0)


def test_the_fast_update_steps_every_predicate():
    stack = PriorityStack(random_stack_fixed())
    stack.update(np.zeros(3))
    assert all(c.predicate.samples == 1 for c in stack.levels)


def random_stack_fixed():
    q = control(3)
    rng = np.random.default_rng(0)
    return [
        linear_controller(f"c{k}", rng.normal(size=(2, 3)), np.zeros(2), np.ones(2), q)
        for k in range(3)
    ]


def test_a_level_below_a_full_span_is_only_observed():
    # the first level fixes both dofs: the second would be projected to zero, so update() reads
    # its phi for the predicate and never asks for its Jacobian
    q = control(2)
    top = linear_controller("top", np.eye(2), np.zeros(2), np.ones(2), q)
    asked = []
    sensor = SensorResource(
        "low", 1, lambda tau: tau[:1] * 3.0, {"q": lambda _tau: asked.append(1) or [[3.0, 0.0]]}
    )
    low = Controller("low", QuadraticPotential(), sensor, q, [1.0])
    stack = low << top
    tau = np.array([0.5, -0.25])
    planned = PriorityStack([top, low]).plan(tau)
    asked.clear()
    np.testing.assert_allclose(stack.update(tau), planned.delta_tau, atol=1e-12)
    assert asked == []
    assert low.predicate.samples == 1
    assert low.observe(tau) == pytest.approx(planned.levels[1].output.phi)
    assert asked == []


def test_an_observed_level_with_a_non_finite_phi_is_an_error():
    q = control(2)
    top = linear_controller("top", np.eye(2), np.zeros(2), np.ones(2), q)
    sensor = SensorResource("bad", 1, lambda tau: [math.nan], {"q": lambda _tau: [[1.0, 0.0]]})
    low = Controller("low", QuadraticPotential(), sensor, q, [1.0])
    with pytest.raises(NonFiniteError, match="controller 'low'.*sensor resource 'bad'"):
        (low << top).update(np.zeros(2))


def test_the_fast_update_writes_into_no_array_a_controller_returned():
    # the sum starts from the top level's update without a copy: it must not be written to
    class Cached(Controller):
        def step_terms(self, context):
            delta, task = super().step_terms(context)
            self.returned = delta
            return delta, task

    q = control(3)
    rng = np.random.default_rng(1)
    levels = [
        linear_controller(f"c{k}", rng.normal(size=(1, 3)), np.zeros(1), np.ones(1), q)
        for k in range(3)
    ]
    top = Cached("top", QuadraticPotential(), levels[0].sensor, q, [1.0])
    stack = PriorityStack([top, *levels[1:]])
    tau = np.array([0.3, -0.2, 0.1])
    total = stack.update(tau)
    assert total is not top.returned
    np.testing.assert_allclose(top.returned, stack.plan(tau).levels[0].contribution, atol=1e-12)


def test_a_tiny_row_parallel_to_its_superior_leaks_only_round_off():
    # hypothesis's find: the inferior's whole update (6.6e8, through a 1e-10 x ones row) lies
    # in the superior's row space; projected out, it leaves eps-sized round-off, nothing more
    q = control(5)
    ones = np.ones((1, 5))
    sup = linear_controller("c1", ones, np.zeros(1), np.zeros(1), q, gain=1.0)
    inf = linear_controller("c2", 1e-10 * ones, np.zeros(1), np.array([0.65625]), q, gain=1.0)
    tau = np.zeros(5)
    raw = float(np.abs(inf.evaluate(tau).delta_tau).max())
    assert raw > 1e8
    plan = PriorityStack([sup, inf]).plan(tau)
    assert abs(float((ones @ plan.delta_tau)[0])) <= 5 * 2.2e-16 * raw
    assert np.abs(plan.delta_tau).max() <= 5 * 2.2e-16 * raw  # nothing of it moves any dof
