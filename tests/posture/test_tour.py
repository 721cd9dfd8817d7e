import pytest

from dexmo.posture.tour import run_tour, tour_summary


@pytest.mark.parametrize("seed", range(10))
def test_the_tour_succeeds_from_seeded_initial_conditions(seed):
    summary = tour_summary(run_tour(seed))
    assert summary["success"], [(p["name"], p["success"]) for p in summary["phases"]]
    names = [p["name"] for p in summary["phases"]]
    assert names[1].startswith("push-up to quadruped")
    for expected in (
        "stabilize left tripod",
        "raise and replace right endpoint",
        "stabilize right tripod",
        "raise and replace left endpoint",
        "upright balancing (LQR, 5 s, push)",
        "set-down (theta1_ref = pi/2)",
    ):
        assert expected in names
    assert not any(p["fell"] for p in summary["phases"])
    balance = summary["phases"][names.index("upright balancing (LQR, 5 s, push)")]
    assert "push 40 N" in balance["note"]
    for phase in summary["phases"]:
        if phase["name"].startswith("stabilize"):
            assert phase["com_zmp_distance_m"] < 0.02


def test_same_seed_same_tour():
    a = tour_summary(run_tour(5))
    b = tour_summary(run_tour(5))
    assert a == b
