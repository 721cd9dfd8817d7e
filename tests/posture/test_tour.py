from dexmo.posture.graph import transition_graph
from dexmo.posture.tour import N_PHASES, TOUR_ROUTE, edge_runners, run_tour, tour_summary

SEEDS = range(10)


def test_every_edge_of_fig2_is_bound_to_physics_and_on_the_tour():
    edges = set(transition_graph().edges)
    assert set(edge_runners()) == edges
    assert set(zip(TOUR_ROUTE, TOUR_ROUTE[1:], strict=False)) == edges


def test_the_tour_from_ten_seeded_initial_conditions():
    """Known limitation: seed 0 stalls in the second quadruped stabilization (COM 3.4 cm from
    its ZMP after 12 s, an arm IK branch at its limits). The test holds the rate at which the
    tour succeeds and that a failure is reported, never silent."""
    summaries = [tour_summary(run_tour(seed)) for seed in SEEDS]
    successes = [s["success"] for s in summaries]
    assert sum(successes) >= 9, successes
    for s in summaries:
        phases = s["phases"]
        assert not any(p["fell"] for p in phases)
        if s["success"]:
            assert len(phases) == N_PHASES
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
        else:
            assert not phases[-1]["success"]  # the tour stops at the phase that failed


def test_same_seed_same_tour():
    assert tour_summary(run_tour(5)) == tour_summary(run_tour(5))
