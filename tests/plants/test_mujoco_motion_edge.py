"""A motion's edge stop (dexmo.plants.mujoco.motion): within ``minimum_margin`` of the stance's
polygon a motion stops, but one that starts nearer may run while it comes no nearer than it
started (issue 27: converged tripods 2.4 cm from their edge stalled every rotation)."""

import numpy as np

from dexmo.plants.mujoco.config import DEFAULT_MUJOCO
from dexmo.plants.mujoco.motion import EDGE_SLACK, _MotionLoop
from dexmo.ubot.physics import PARTS

# a left tripod: the wheels on the axle, the knuckle 0.3 m ahead
CONTACTS = {"left_wheel": (-0.15, 0.0), "right_wheel": (0.15, 0.0), "left_knuckle": (-0.08, 0.3)}


class _Robot:
    """What a motion loop reads: the COM, the floor contacts, the time step."""

    timestep = 0.002

    def __init__(self) -> None:
        self.com = np.zeros(2)
        self.sensors = self

    def com_ground(self) -> np.ndarray:
        return self.com.copy()

    def contact_arrays(self):
        codes = np.array([PARTS.index(p) for p in CONTACTS])
        points = np.array([[x, y, 0.0] for x, y in CONTACTS.values()])
        return codes, points, np.full(len(CONTACTS), 50.0)


class _Tracker:
    def __init__(self, robot: _Robot) -> None:
        self.physics = robot

    def joint_limit_distance(self) -> float:
        return 1.0


class _Monitor:
    elapsed = 0.0


def _loop(robot: _Robot) -> _MotionLoop:
    """A clockwise rotation subject to the tripod, its ZMP where the COM starts."""
    return _MotionLoop(
        ("rotate_clockwise",),
        "left_tripod",
        robot.com.copy(),
        _Tracker(robot),  # type: ignore[arg-type]
        _Monitor(),  # type: ignore[arg-type]
        None,  # type: ignore[arg-type]
        DEFAULT_MUJOCO,
        (0, -1),
    )


def _at_margin(robot: _Robot, margin: float) -> None:
    """Put the COM ``margin`` inside the left-wheel-to-knuckle edge, 0.1 m ahead of the axle."""
    from dexmo.ubot.support import stability_margin

    points = [np.array(p) for p in CONTACTS.values()]
    x = -0.2
    while stability_margin(np.array([x, 0.1]), points) < margin:
        x += 1e-5
    robot.com = np.array([x, 0.1])


def test_a_motion_that_starts_inside_its_margin_runs_while_it_moves_away_from_the_edge():
    robot = _Robot()
    start = DEFAULT_MUJOCO.minimum_margin - 0.004
    _at_margin(robot, start)
    loop = _loop(robot)
    assert loop.update() is None  # not stopped where it starts
    _at_margin(robot, start + 0.002)  # away from the edge
    assert loop.update() is None
    _at_margin(robot, start - EDGE_SLACK - 0.0005)  # nearer than it started
    end = loop.update()
    assert end is not None and end.kind == "stopped" and "edge" in end.why


def test_a_motion_that_starts_outside_its_margin_stops_at_it():
    robot = _Robot()
    _at_margin(robot, DEFAULT_MUJOCO.minimum_margin + 0.01)
    loop = _loop(robot)
    assert loop.update() is None
    _at_margin(robot, DEFAULT_MUJOCO.minimum_margin - 0.0005)
    end = loop.update()
    assert end is not None and end.kind == "stopped" and "edge" in end.why
