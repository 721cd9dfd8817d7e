"""When a learned policy does what its task asks (Sec. IV-C, Fig. 8), in one place.

The paper reports steps to a fixed greedy policy; a policy that is fixed but does not walk (or
turn) is not a reproduction, whatever its step count. Each criterion reads the converged greedy
policy executed for 50 actions from the stable quadruped
(:data:`dexmo.learn.experiment.EVALUATION_ACTIONS`). The thresholds are set against what the
quasi-static plant allows, not against the paper, which gives no distances: under the default
rules its stance geometry lets a gait make 0.5 m (0.75 m with the concurrent 4-action gait) and
a rotate-in-place policy 1.06-1.39 rad in 50 actions; the thresholds were set under the earlier
rules (0.4-0.5 m, 0.7-0.9 rad) and are kept.
"""

from __future__ import annotations

WALK_MIN_FORWARD_M = 0.3
"""A forward (reverse) policy walks if its 50 greedy actions make at least this much net
progress along (against) the heading ..."""

WALK_MAX_TURN_RAD = 0.3
"""... turning no more than this either way over those 50 actions: a gait that turns is not a
forward gait. It was 1.0 rad until issue 27 measured, on held-out seeds 8353 and 9011, a
"forward" policy in physics that turned 0.80 rad (46 degrees) over 0.42 m and counted as a
success. The same criterion on both plants."""

TURN_MIN_RAD = 0.5
"""A rotate (ccw) policy turns if its 50 greedy actions rotate at least this much clockwise
(counter-clockwise) ..."""

TURN_MAX_DISPLACEMENT_M = 0.1
"""... while the axle ends at most this far from where it started (in place, Fig. 7)."""


def succeeded(task: str, forward_m: float, rotation_cw_rad: float, displacement_m: float) -> bool:
    """Did a greedy trace (net forward translation, net clockwise rotation and net displacement
    of the axle after 50 actions) do what ``task`` asks? (It missed no part of the criterion:
    :func:`shortfall`.)"""
    return shortfall(task, forward_m, rotation_cw_rad, displacement_m, numbers=False) == ""


def criterion(task: str) -> str:
    """The criterion of ``task`` in words, for reports."""
    if task in ("forward", "reverse"):
        return (
            f"at least {WALK_MIN_FORWARD_M} m {task} turning at most {WALK_MAX_TURN_RAD} rad "
            "in 50 greedy actions"
        )
    direction = "clockwise" if task == "rotate" else "counter-clockwise"
    return (
        f"at least {TURN_MIN_RAD} rad {direction} ending within {TURN_MAX_DISPLACEMENT_M} m "
        "of the start in 50 greedy actions"
    )


def shortfall(
    task: str,
    forward_m: float,
    rotation_cw_rad: float,
    displacement_m: float,
    *,
    numbers: bool = True,
) -> str:
    """Which part of ``task``'s criterion a trace missed, or ``""`` if it met it
    (:func:`succeeded`): with the trace's number (``"0.28 m forward (< 0.3)"``), or without
    (``"forward < 0.3 m"``, for counting failures by cause). The one statement of each task's
    criterion: each bound is written so that a NaN misses it."""
    missed: list[tuple[float, str, str]] = []
    if task in ("forward", "reverse"):
        progress = (1.0 if task == "forward" else -1.0) * forward_m
        if not progress >= WALK_MIN_FORWARD_M:
            missed.append(
                (progress, f"m {task} (< {WALK_MIN_FORWARD_M})", f"{task} < {WALK_MIN_FORWARD_M} m")
            )
        if not abs(rotation_cw_rad) <= WALK_MAX_TURN_RAD:
            turn = abs(rotation_cw_rad)
            missed.append(
                (turn, f"rad turned (> {WALK_MAX_TURN_RAD})", f"turn > {WALK_MAX_TURN_RAD} rad")
            )
    elif task in ("rotate", "ccw"):
        turn = (1.0 if task == "rotate" else -1.0) * rotation_cw_rad
        if not turn >= TURN_MIN_RAD:
            missed.append((turn, f"rad {task} (< {TURN_MIN_RAD})", f"{task} < {TURN_MIN_RAD} rad"))
        if not displacement_m <= TURN_MAX_DISPLACEMENT_M:
            limit = TURN_MAX_DISPLACEMENT_M
            missed.append((displacement_m, f"m drift (> {limit})", f"drift > {limit} m"))
    else:
        raise ValueError(f"unknown task {task!r}: expected forward, reverse, rotate or ccw")
    if numbers:
        return "; ".join(f"{value:.2f} {what}" for value, what, _ in missed)
    return "; ".join(cause for _, _, cause in missed)
