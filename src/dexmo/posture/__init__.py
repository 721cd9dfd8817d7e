"""Postural stability control (Sec. III): the push-up on the closed chain and in MuJoCo, LQR
balancing, the Fig. 2 graph, and the tour as a route over the stance and endpoint controllers
of :mod:`dexmo.plants.mujoco`."""

from importlib import import_module
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "DOCUMENTED_PUSH_N": "balance",
    "BalanceController": "balance",
    "balance": "balance",
    "lqr_gain": "balance",
    "PostureFault": "endpoints",
    "raise_endpoints": "endpoints",
    "posture_path": "graph",
    "transition_graph": "graph",
    "QUADRUPED_TILT": "pushup",
    "SET_DOWN_TILT": "pushup",
    "VERTICAL_TILT": "pushup",
    "KinematicArm": "pushup",
    "PushupSample": "pushup",
    "pushup_controller": "pushup",
    "run_kinematic_pushup": "pushup",
    "arms_to_pushup": "pushup_physics",
    "run_pushup": "pushup_physics",
    "edge_runners": "tour",
    "run_route": "tour",
    "run_tour": "tour",
    "tour_summary": "tour",
}
"""Each flat name and its module. They are imported on first use (PEP 562), so importing
``dexmo.posture.graph`` or ``dexmo.posture.pushup`` does not import MuJoCo or SciPy."""


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'dexmo.posture' has no attribute {name!r}")
    value = getattr(import_module(f"dexmo.posture.{module}"), name)
    globals()[name] = value
    return value


if TYPE_CHECKING:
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
    "posture_path",
    "pushup_controller",
    "raise_endpoints",
    "run_kinematic_pushup",
    "run_pushup",
    "run_route",
    "run_tour",
    "tour_summary",
    "transition_graph",
]
