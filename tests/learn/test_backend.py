"""The local and Ray backends give the same results (dexmo.learn.backend), also on a two-node
Ray cluster, which is what ``dexmo reproduce --backend ray`` runs its physics learning on."""

import json

import pytest

from dexmo.learn.backend import check_backend, map_groups, map_in_order
from dexmo.learn.runner import run_configurations, run_experiments
from dexmo.learn.sweep import SweepError
from dexmo.plants.quasistatic import QuasiStaticFactory

CONFIGURATIONS = [("forward", True), ("rotate", False)]


def _square(x: int) -> int:
    return x * x


def test_local_map_keeps_the_jobs_order():
    jobs = list(range(7))
    for workers in (1, 3):
        done = []
        assert map_in_order(_square, jobs, workers=workers, on_done=done.append) == [
            x * x for x in jobs
        ]
        assert done == list(range(1, 8))  # a progress bar sees every job finish
    assert map_in_order(_square, [], workers=3) == []


def _negate(x: int) -> int:
    return -x


GROUPS = {
    ("a", 1): [(_square, 2), (_negate, 3)],
    ("b", 2): [],
    ("c", 3): [(_negate, 4), (_square, 5), (_square, 6)],
}


def test_groups_of_several_functions_are_mapped_at_once_and_split_back():
    for workers in (1, 2):
        finished = []
        out = map_groups(GROUPS, workers=workers, on_group=finished.append)
        assert out == {("a", 1): [4, -3], ("b", 2): [], ("c", 3): [-4, 25, 36]}
        assert finished == [("a", 1), ("b", 2), ("c", 3)]  # each once, in order
    assert map_groups({}) == {}


def test_bad_backends_are_refused_before_any_work():
    with pytest.raises(SweepError, match="unknown backend 'slurm'"):
        check_backend("slurm", None)
    with pytest.raises(SweepError, match="--address 1.2.3.4:6379 needs --backend ray"):
        check_backend("local", "1.2.3.4:6379")
    pytest.importorskip("ray")
    with pytest.raises(SweepError, match="does not answer"):
        check_backend("ray", "127.0.0.1:1")


def test_configurations_spread_over_workers_are_the_serial_experiments():
    plant = QuasiStaticFactory()
    spread = run_configurations(CONFIGURATIONS, 3, 5, plant=plant, workers=2)
    for (task, concurrency), summary in spread.items():
        serial = run_experiments(task, 3, 5, concurrency=concurrency, plant=plant)
        assert json.dumps(summary.to_dict()) == json.dumps(serial.to_dict())


@pytest.fixture(scope="module")
def two_node_cluster():
    ray = pytest.importorskip("ray")
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    cluster.add_node(num_cpus=1)
    ray.init(address=cluster.address, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_a_two_node_ray_cluster_gives_the_local_numbers(two_node_cluster):
    from dexmo.plants.mujoco import MuJoCoFactory

    assert len([n for n in two_node_cluster.nodes() if n["Alive"]]) == 2
    for plant, steps in ((QuasiStaticFactory(), None), (MuJoCoFactory(), 15)):
        local = run_configurations(CONFIGURATIONS, 2, 0, plant=plant, steps=steps, workers=2)
        runs = []
        on_ray = run_configurations(
            CONFIGURATIONS,
            2,
            0,
            plant=plant,
            steps=steps,
            backend="ray",
            workers=2,
            on_run=lambda k, total, seen=runs: seen.append((k, total)),
        )
        assert runs == [(k, 4) for k in range(1, 5)]
        for key in CONFIGURATIONS:
            assert json.dumps(on_ray[key].to_dict()) == json.dumps(local[key].to_dict())
    assert map_groups(GROUPS, backend="ray") == map_groups(GROUPS)
