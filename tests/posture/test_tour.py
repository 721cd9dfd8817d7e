import pytest

from dexmo.posture.tour import run_tour, tour_summary


@pytest.mark.parametrize("seed", range(10))
def test_the_tour_succeeds_from_seeded_initial_conditions(seed):
    summary = tour_summary(run_tour(seed))
    assert summary["success"], [(p["name"], p["success"]) for p in summary["phases"]]
    names = [p["name"] for p in summary["phases"]]
    assert names[1].startswith("push-up to quadruped") and names[3].startswith("upright balancing")
    assert not any(p["fell"] for p in summary["phases"])
    balance = summary["phases"][3]
    assert "push 40 N" in balance["note"]


def test_same_seed_same_tour():
    a = tour_summary(run_tour(5))
    b = tour_summary(run_tour(5))
    assert a == b
