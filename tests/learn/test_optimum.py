"""The best gait on the quasi-static plant (dexmo.learn.optimum): a dynamic program over
configurations that is exact where the beam holds every configuration, a gait that replays to
its return, and the yardstick every learned policy is measured against."""

import json

import pytest

from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn import optimum as optimum_module
from dexmo.learn.experiment import run_policy
from dexmo.learn.optimum import (
    beam_search,
    find_cycle,
    optimal_return,
    optimality,
    optimum,
    replay,
    search,
)
from dexmo.learn.tasks import get_task
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant


def exhaustive_best(plant, mdp, task, horizon):
    """Every valid action sequence of ``horizon`` actions, tried one by one: the true optimum."""
    reward = get_task(task).reward

    def best(config, left):
        if left == 0:
            return 0.0
        values = []
        for k in mdp.valid_action_indices(plant.bits(config)):
            try:
                nxt, result = plant.outcome(config, mdp.actions[k])
            except PlantFault:
                continue
            values.append(reward(result) + best(nxt, left - 1))
        return max(values)

    plant.reset()
    return best(plant.configuration, horizon)


@pytest.mark.parametrize("task", ["forward", "rotate"])
def test_a_beam_wide_enough_is_the_exact_optimum(task):
    plant, mdp = QuasiStaticPlant(), KnuckleMDP()
    value, path, _ = beam_search(plant, mdp, task, horizon=4, width=10_000)
    assert value == pytest.approx(exhaustive_best(plant, mdp, task, 4), abs=1e-12)
    total, _, _ = replay(plant, mdp, task, path)
    assert total == pytest.approx(value, abs=1e-12)


def test_a_narrow_beam_is_a_lower_bound():
    plant, mdp = QuasiStaticPlant(), KnuckleMDP()
    narrow, _, _ = beam_search(plant, mdp, "forward", horizon=6, width=2)
    wide, _, _ = beam_search(plant, mdp, "forward", horizon=6, width=10_000)
    assert narrow <= wide + 1e-12


def test_the_forward_optimum_is_the_concurrent_gait_and_repeats_exactly():
    result = optimum("forward", horizon=20, width=100)
    assert result.cycle, "the best forward gait found repeats a configuration"
    assert sorted(result.cycle) == sorted(["4+8", "10", "4+9", "11"])
    plant, mdp = QuasiStaticPlant(), KnuckleMDP()
    labels = [a.label for a in mdp.actions]
    path = [labels.index(label) for label in result.actions]
    total, gain, configs = replay(plant, mdp, "forward", path)
    assert (total, gain) == (
        pytest.approx(result.optimal_return),
        pytest.approx(result.optimal_gain),
    )
    start, end = find_cycle(configs)
    assert configs[start] == configs[end] and start == result.cycle_start
    # without concurrency the gait is longer: fewer forward motions in the same actions
    single = optimum("forward", concurrency=False, horizon=20, width=100)
    assert single.optimal_gain < result.optimal_gain


def test_replay_refuses_an_action_invalid_where_it_runs():
    plant, mdp = QuasiStaticPlant(), KnuckleMDP()
    place_left = [a.label for a in mdp.actions].index("10")
    with pytest.raises(ValueError, match="10"):
        replay(plant, mdp, "forward", [place_left])


def test_an_unknown_task_is_refused_before_any_search():
    with pytest.raises(ValueError, match="unknown task 'sideways'"):
        optimum("sideways")


def test_the_yardstick_is_cached_on_disk_and_recomputed_when_unreadable(tmp_path, monkeypatch):
    monkeypatch.setenv("DEXMO_CACHE_DIR", str(tmp_path))
    search.cache_clear()
    first = optimal_return("forward", True, QuasiStaticConfig(), 6)
    files = list(tmp_path.glob("optimum-*.json"))
    assert len(files) == 1 and json.loads(files[0].read_text())["return"] == first
    search.cache_clear()

    def no_search(*args, **kwargs):
        raise AssertionError("searched again although the cache holds the answer")

    monkeypatch.setattr(optimum_module, "beam_search", no_search)
    assert optimal_return("forward", True, QuasiStaticConfig(), 6) == first
    search.cache_clear()
    files[0].write_text("{not json")
    monkeypatch.undo()
    monkeypatch.setenv("DEXMO_CACHE_DIR", str(tmp_path))
    assert optimal_return("forward", True, QuasiStaticConfig(), 6) == first
    search.cache_clear()


def test_optimality_is_the_greedy_return_over_the_optimum():
    plant, mdp = QuasiStaticPlant(), KnuckleMDP()
    result = optimum("forward", horizon=12, width=100)
    labels = [a.label for a in mdp.actions]
    plan = iter([labels.index(label) for label in result.actions])
    trace = run_policy(plant, mdp, lambda s, v: next(plan), 12, reward=get_task("forward").reward)
    assert optimality(trace.total_reward, result.optimal_return) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="must be positive"):
        optimality(1.0, -0.5)
