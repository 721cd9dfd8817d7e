from dexmo.posture.graph import transition_graph
from dexmo.posture.tour import N_PHASES, TOUR_ROUTE, edge_runners, run_tour, tour_summary

SEEDS = range(10)


def test_every_edge_of_fig2_is_bound_to_physics_and_on_the_tour():
    edges = set(transition_graph().edges)
    assert set(edge_runners()) == edges
    assert set(zip(TOUR_ROUTE, TOUR_ROUTE[1:], strict=False)) == edges


def test_every_edge_succeeds_from_ten_seeded_initial_conditions():
    for seed in SEEDS:
        summary = tour_summary(run_tour(seed))
        phases = summary["phases"]
        assert summary["success"], (seed, [(p["name"], p["success"]) for p in phases])
        assert len(phases) == N_PHASES
        assert not any(p["fell"] for p in phases)
        names = [p["name"] for p in phases]
        for expected in (
            "stabilize left tripod",
            "raise right endpoint",
            "place right endpoint",
            "stabilize right tripod",
            "raise left endpoint",
            "upright balancing (LQR, 5 s, push)",
            "set-down (theta1_ref = pi/2)",
        ):
            assert expected in names
        balance = phases[names.index("upright balancing (LQR, 5 s, push)")]
        assert "push 40 N" in balance["note"]
        for phase in phases:
            if phase["name"].startswith("stabilize"):
                assert phase["com_zmp_distance_m"] < 0.02


def test_same_seed_same_tour():
    assert tour_summary(run_tour(5)) == tour_summary(run_tour(5))
