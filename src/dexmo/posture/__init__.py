"""Postural stability control (Sec. III): the push-up on the closed chain and in MuJoCo, ZMP
stabilizers and endpoint controllers for the tripods, LQR balancing, the Fig. 2 graph and tour."""

from dexmo.posture.balance import DOCUMENTED_PUSH_N, BalanceController, balance, lqr_gain
from dexmo.posture.endpoints import PostureFault, raise_endpoints
from dexmo.posture.graph import posture_path, transition_graph
from dexmo.posture.pushup import (
    QUADRUPED_TILT,
    SET_DOWN_TILT,
    VERTICAL_TILT,
    KinematicArm,
    PushupSample,
    pushup_controller,
    run_kinematic_pushup,
)
from dexmo.posture.pushup_physics import arms_to_pushup, run_pushup
from dexmo.posture.tour import edge_runners, run_route, run_tour, tour_summary
from dexmo.posture.tripod_physics import place_endpoint, raise_endpoint, stabilize

__all__ = [
    "DOCUMENTED_PUSH_N",
    "QUADRUPED_TILT",
    "SET_DOWN_TILT",
    "VERTICAL_TILT",
    "BalanceController",
    "KinematicArm",
    "PostureFault",
    "PushupSample",
    "arms_to_pushup",
    "balance",
    "edge_runners",
    "lqr_gain",
    "place_endpoint",
    "posture_path",
    "pushup_controller",
    "raise_endpoint",
    "raise_endpoints",
    "run_kinematic_pushup",
    "run_pushup",
    "run_route",
    "run_tour",
    "stabilize",
    "tour_summary",
    "transition_graph",
]
