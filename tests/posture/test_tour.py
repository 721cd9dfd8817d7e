import pytest

from dexmo.plants.mujoco.checks import SLIP_LIMIT
from dexmo.posture.graph import transition_graph
from dexmo.posture.tour import (
    N_PHASES,
    TOUR_PHASES,
    TOUR_ROUTE,
    edge_runners,
    run_tour,
    tour_summary,
)

TUNING_SEEDS = range(10)
UNSEEN_SEEDS = range(300, 310)
"""A CI-sized sample of seeds no tuning used (the 100-seed run is ``benchmarks/tour.py``)."""
MAX_SELF_PENETRATION = 0.005
FORELIMB_BOUND = 0.08
"""The README's bound on |theta4 - pi/2| for push-ups that start with the forelimb vertical."""
VERTICAL_START_PUSHUPS = (
    "push-up to quadruped (theta1_ref = pi/6)",
    "push-up to vertical (theta1_ref = 0)",
    "set-down (theta1_ref = pi/2)",
)


def test_every_edge_of_fig2_is_bound_to_physics_and_on_the_tour():
    edges = set(transition_graph().edges)
    assert set(edge_runners()) == edges
    assert set(zip(TOUR_ROUTE, TOUR_ROUTE[1:], strict=False)) == edges
    assert len(TOUR_PHASES) == N_PHASES


def _self_penetration_probe():
    worst = [0.0]

    def probe(physics):
        d = physics.data
        floor = physics.model.geom("floor").id
        for i in range(d.ncon):
            c = d.contact[i]
            if floor not in (c.geom1, c.geom2):
                worst[0] = max(worst[0], -float(c.dist))

    return probe, worst


@pytest.mark.parametrize("seed", [*TUNING_SEEDS, *UNSEEN_SEEDS])
def test_every_phase_holds_from_seeded_initial_conditions(seed):
    probe, worst = _self_penetration_probe()
    summary = tour_summary(run_tour(seed, on_step=probe))
    phases = summary["phases"]
    assert summary["success"], (seed, [(p["name"], p["note"]) for p in phases if not p["success"]])
    assert [p["name"] for p in phases] == list(TOUR_PHASES)
    assert summary["skipped"] == []
    assert not any(p["fell"] for p in phases)
    for phase in phases:
        assert phase["failures"] == []
        if phase["slip_m"] is not None and phase["name"] != SQUARING:
            assert phase["slip_m"] <= SLIP_LIMIT, phase["name"]  # judged in every phase
        if phase["name"] in VERTICAL_START_PUSHUPS:
            assert phase["worst_forelimb_deviation_rad"] <= FORELIMB_BOUND, phase["name"]
        if phase["name"].startswith("stabilize"):
            assert phase["com_zmp_distance_m"] < 0.02
    balance = phases[TOUR_PHASES.index("upright balancing (LQR, 5 s, push)")]
    assert "push 40 N" in balance["note"]
    assert worst[0] <= MAX_SELF_PENETRATION  # arms collide with the wheels and trunk


SQUARING = "square the quadruped (theta1_ref = pi/6)"
"""The one phase whose knuckle slip is reported, not judged (dexmo.posture.tour says why)."""


def test_a_push_up_that_slides_a_knuckle_past_the_limit_fails(monkeypatch):
    from dexmo.posture import phases
    from dexmo.posture.pushup_physics import PushupRun

    def sliding(_physics, ref):
        return PushupRun(ref, True, 1.0, 0.0, 0.0, {}, False, slip_m=SLIP_LIMIT + 0.005)

    monkeypatch.setattr(phases, "run_pushup", sliding)
    monkeypatch.setattr(phases, "com_zmp_distance", lambda _physics: None)
    judged = phases.pushup_phase("push-up", None, 0.5)
    assert not judged.success
    assert judged.failures == ["a held knuckle slid 2.5 cm (limit 2 cm)"]
    reported = phases.pushup_phase(SQUARING, None, 0.5, judge_slip=False)
    assert reported.success and reported.slip_m == pytest.approx(SLIP_LIMIT + 0.005)


def test_a_failed_phase_lists_the_phases_that_did_not_run():
    summary = tour_summary(run_tour(0, push_newton=400.0))
    names = [p["name"] for p in summary["phases"]]
    assert not summary["success"]
    assert names[-1] == "upright balancing (LQR, 5 s, push)"
    assert not summary["phases"][-1]["success"]
    assert summary["skipped"] == list(TOUR_PHASES[len(names) :])
    assert summary["skipped"][0] == "four-point brace, LQR off"


def test_same_seed_same_tour():
    assert tour_summary(run_tour(5)) == tour_summary(run_tour(5))


BRACE = "four-point brace, LQR off"
BALANCING = "upright balancing (LQR, 5 s, push)"


def _phase(phases, name):
    return next(p for p in phases if p.name == name)


def test_the_brace_sets_a_randomized_robot_down_at_rest_without_sliding():
    """Tuning robot 7001 at level 1 (noisy estimates, 20 ms of delay): the brace that lowered its
    arms under the upright LQR touched down rolling at 0.16 m/s and slid a knuckle 2.9 cm. It
    now hovers, comes to rest about the balance point, and lowers each knuckle until it bears."""
    phases = run_tour(7001, randomize=1.0)
    brace = _phase(phases, BRACE)
    assert brace.success, brace.note
    speed = float(brace.note.split(" at ")[1].split(" m/s")[0])
    assert abs(speed) < 0.05
    assert brace.slip_m < 0.25 * SLIP_LIMIT
    assert tour_summary(phases)["success"]


def test_withdrawing_the_arms_about_the_balance_point_lifts_both_knuckles(monkeypatch):
    """Tuning robot 7014 at level 1: withdrawing the arms under the upright LQR left the COM
    ahead of the axle while the arms still reached forward, one knuckle kept the robot's
    weight, its arm saturated and never lifted; about the balance point both lift."""
    from dexmo.posture.balance import BalanceController

    assert _phase(run_tour(7014, randomize=1.0), BALANCING).success
    monkeypatch.setattr(BalanceController, "track_balance_point", lambda self, dt: None)
    upright = _phase(run_tour(7014, randomize=1.0), BALANCING)
    assert not upright.success and upright.fell  # a knuckle on the floor
