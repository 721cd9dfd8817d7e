import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dexmo.basis import NonFiniteError, ShapeError, Task, pseudoinverse, solve_tasks


def _random_task(rng: np.random.Generator, name: str, m: int, n: int) -> Task:
    return Task(name, rng.normal(size=m), rng.normal(size=(m, n)))


def test_one_level_is_the_pseudoinverse_step():
    rng = np.random.default_rng(0)
    task = _random_task(rng, "hold", 3, 7)
    step = solve_tasks([task], 7)
    np.testing.assert_allclose(step, np.linalg.pinv(task.jacobian) @ task.error, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 3), st.integers(1, 3))
def test_feasible_levels_are_met_by_the_minimum_norm_step(seed, m1, m2):
    rng = np.random.default_rng(seed)
    n = m1 + m2 + 3
    hold, move = _random_task(rng, "hold", m1, n), _random_task(rng, "move", m2, n)
    step = solve_tasks([hold, move], n)
    np.testing.assert_allclose(hold.jacobian @ step, hold.error, atol=1e-9)
    np.testing.assert_allclose(move.jacobian @ step, move.error, atol=1e-9)
    both = Task.stacked("both", [hold, move])
    np.testing.assert_allclose(step, np.linalg.pinv(both.jacobian) @ both.error, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000))
def test_a_conflicting_lower_level_never_changes_the_higher_one(seed):
    rng = np.random.default_rng(seed)
    n = 4
    hold = _random_task(rng, "hold", 3, n)
    alone = solve_tasks([hold], n)
    # three more rows than the one dof the hold leaves free: the levels conflict
    move = _random_task(rng, "move", 3, n)
    posture = rng.normal(size=n)
    step = solve_tasks([hold, move], n, posture=posture)
    np.testing.assert_allclose(hold.jacobian @ step, hold.error, atol=1e-9)
    # the lower level is met as far as the hold's nullspace allows: least squares there
    free = step - alone
    null = np.eye(n) - np.linalg.pinv(hold.jacobian) @ hold.jacobian
    best = np.linalg.pinv(move.jacobian @ null, rcond=1e-9) @ (move.error - move.jacobian @ alone)
    np.testing.assert_allclose(free, best, atol=1e-8)


def test_posture_moves_only_what_every_level_leaves_free():
    rng = np.random.default_rng(3)
    n = 6
    hold, move = _random_task(rng, "hold", 2, n), _random_task(rng, "move", 2, n)
    without = solve_tasks([hold, move], n)
    posture = rng.normal(size=n)
    with_posture = solve_tasks([hold, move], n, posture=posture)
    delta = with_posture - without
    assert np.linalg.norm(delta) > 1e-3  # two dofs are left free: it moves them
    np.testing.assert_allclose(hold.jacobian @ delta, 0.0, atol=1e-10)
    np.testing.assert_allclose(move.jacobian @ delta, 0.0, atol=1e-10)
    np.testing.assert_allclose(solve_tasks([], n, posture=posture), posture)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
def test_bad_tasks_are_named():
    with pytest.raises(ShapeError, match="task 'hold'"):
        Task("hold", np.zeros(3), np.zeros((2, 5)))
    with pytest.raises(ShapeError, match="task 'move'.*4 columns.*5 dofs"):
        solve_tasks([Task("move", np.zeros(1), np.zeros((1, 4)))], 5)
    with pytest.raises(NonFiniteError, match="task 'hold'"):
        solve_tasks([Task("hold", np.array([np.nan]), np.ones((1, 5)))], 5)
    with pytest.raises(ShapeError, match="posture"):
        solve_tasks([], 5, posture=np.zeros(4))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 7), st.floats(0.0, 0.5))
def test_damping_is_the_damped_least_squares_step_and_never_leaks_upward(seed, m, damping):
    rng = np.random.default_rng(seed)
    n = 11
    hold = Task("hold", rng.normal(size=6), rng.normal(size=(6, n)), damping)
    move = Task("move", rng.normal(size=m), rng.normal(size=(m, n)), damping)
    step = solve_tasks([hold], n)
    j = hold.jacobian
    expected = j.T @ np.linalg.solve(j @ j.T + damping**2 * np.eye(6), hold.error)
    np.testing.assert_allclose(step, expected, atol=1e-9)
    both = solve_tasks([hold, move], n)
    # the lower level stays below, to round-off of its own step's size
    assert np.abs(j @ (both - step)).max() <= 1e-10 * (1.0 + np.abs(both).max())


def test_an_ill_conditioned_level_takes_the_thresholded_svd_with_the_same_damping():
    rng = np.random.default_rng(5)
    j = rng.normal(size=(2, 5))
    j = np.vstack([j, j[0] + 1e-6 * rng.normal(size=5)])  # nearly dependent rows
    task = Task("hold", rng.normal(size=3), j, damping=0.1)
    step = solve_tasks([task], 5)
    np.testing.assert_allclose(step, pseudoinverse(j, damping=0.1) @ task.error, atol=1e-9)
    with pytest.raises(ValueError, match="task 'hold': damping"):
        Task("hold", task.error, j, damping=-1.0)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
def test_a_non_finite_jacobian_is_named_whichever_path_meets_it():
    j = np.ones((4, 6))
    j[2, 3] = np.inf
    with pytest.raises(NonFiniteError, match="task 'move'"):
        solve_tasks([Task("hold", np.zeros(2), np.eye(6)[:2]), Task("move", np.ones(4), j)], 6)
