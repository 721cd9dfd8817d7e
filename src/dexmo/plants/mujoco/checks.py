"""End-of-phase checks: a phase succeeds only if the posture it claims holds when it ends.

* a **stance** (quadruped, left or right tripod) holds when its wheels and knuckles are all
  loaded, the body tilt is within ``stance_tilt_bound`` of ``stance_tilt``, the COM lies within
  ``allowable_distance`` of the stance's ZMP (its predicate's bit), and, for a tripod, inside
  the tripod's support polygon;
* a **near-fall** is a failure whatever the phase claims: the trunk, head or an arm link on the
  floor, a wheel off the floor while the robot stands on its knuckles, or the body tilting
  toward upright (below ``stance_tilt - NEAR_UPRIGHT``) with the LQR off;
* knuckles that are meant to stay put may slide at most :data:`SLIP_LIMIT`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from dexmo.knuckle.vocabulary import STANCE_SIDES
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.support import stability_margin

SLIP_LIMIT = 0.02
"""Largest slide (m) of a held knuckle during one phase."""

NEAR_UPRIGHT = 0.3
"""A knuckle stance whose body tilt falls this far (rad) below the stance tilt is tipping toward
upright with the LQR off: one step from a fall backwards."""

WHEEL_LIFT = 0.005
"""A wheel whose axle is this much (m) higher than its radius above the floor is lifted."""

WHEEL_TIP = 0.03
"""A wheel lifted this high (m) means the robot is tipping over."""

WHEEL_LIFT_PERSIST_S = 1.0
"""A wheel that stays lifted this long (s) means the stance has failed."""


def near_fall(physics: UBotPhysics, config: MuJoCoConfig = DEFAULT_MUJOCO) -> str | None:
    """Why the robot, standing on its knuckles with the LQR off, is falling or about to, judged
    on this instant (None if it is not): part of the body on the floor, a wheel lifted more than
    :data:`WHEEL_LIFT`, or the body tilting toward upright."""
    lifted = [w for w in ("left_wheel", "right_wheel") if wheel_lift(physics, w) > WHEEL_LIFT]
    if lifted and not physics.body_on_floor():
        return f"near-fall: {' and '.join(lifted)} off the floor"
    return _body_down_or_tipping(physics, config)


def _body_down_or_tipping(physics: UBotPhysics, config: MuJoCoConfig) -> str | None:
    """The near-falls that end a phase at once: part of the body on the floor, or the body
    tipping toward upright."""
    if physics.body_on_floor():
        return "near-fall: the trunk, head or an arm link touches the floor"
    tilt = physics.body_tilt()
    if tilt < config.stance_tilt - NEAR_UPRIGHT:
        return (
            f"near-fall: body tilt {tilt:.2f} rad, tipping toward upright with the LQR off "
            f"(stance tilt {config.stance_tilt:.2f})"
        )
    return None


class NearFallWatch:
    """Watches a knuckle phase once per control period. A body contact or a body tipping toward
    upright ends the phase at once; a lifted wheel only if it stays lifted
    :data:`WHEEL_LIFT_PERSIST_S` or rises above :data:`WHEEL_TIP` (a tip-over). Transient lifts
    happen: re-stabilizing the quadruped after a tripod excursion lifts a wheel by up to 19 mm
    for up to 0.7 s (seeds 100-102) and the stance recovers; they are counted and reported."""

    def __init__(self, physics: UBotPhysics, config: MuJoCoConfig = DEFAULT_MUJOCO) -> None:
        self.physics = physics
        self.config = config
        self.lifted_since: float | None = None
        self.worst_lift = 0.0
        self.lifted_s = 0.0
        self._last = physics.time

    def check(self) -> str | None:
        p = self.physics
        now, dt = p.time, p.time - self._last
        self._last = now
        lift = max(wheel_lift(p, "left_wheel"), wheel_lift(p, "right_wheel"))
        self.worst_lift = max(self.worst_lift, lift)
        if lift > WHEEL_LIFT:
            self.lifted_s += dt
            if self.lifted_since is None:
                self.lifted_since = now
        else:
            self.lifted_since = None
        if lift > WHEEL_TIP:
            return f"near-fall: a wheel {lift * 1000:.0f} mm off the floor (tipping over)"
        if self.lifted_since is not None and now - self.lifted_since > WHEEL_LIFT_PERSIST_S:
            return f"near-fall: a wheel off the floor for {now - self.lifted_since:.1f} s"
        return _body_down_or_tipping(p, self.config)

    @property
    def summary(self) -> str:
        if self.worst_lift <= WHEEL_LIFT:
            return ""
        return (
            f"a wheel lifted up to {self.worst_lift * 1000:.0f} mm ({self.lifted_s:.2f} s in all)"
        )


def stance_failures(
    physics: UBotPhysics,
    stance: str,
    zmp: np.ndarray | None,
    config: MuJoCoConfig = DEFAULT_MUJOCO,
) -> list[str]:
    """Each way in which ``stance`` does not hold now (empty: it holds). ``zmp`` is the stance's
    registered ZMP (world floor point); ``None`` skips the COM checks."""
    failures = []
    fall = near_fall(physics, config)
    if fall is not None:
        failures.append(fall)
    forces = physics.support_forces()
    knuckles = STANCE_SIDES[stance]
    parts = ("left_wheel", "right_wheel", *(f"{s}_knuckle" for s in knuckles))
    unloaded = [p for p in parts if forces.get(p, 0.0) <= config.support_load]
    if unloaded:
        failures.append(f"{stance}: {', '.join(unloaded)} not loaded")
    tilt = physics.body_tilt()
    if abs(tilt - config.stance_tilt) > config.stance_tilt_bound:
        failures.append(
            f"{stance}: body tilt {tilt:.3f} rad is more than {config.stance_tilt_bound} rad "
            f"from {config.stance_tilt:.3f}"
        )
    if zmp is not None:
        com = physics.com_ground()
        distance = float(np.linalg.norm(com - zmp))
        if distance > config.allowable_distance:
            failures.append(
                f"{stance}: COM {distance * 100:.1f} cm from its ZMP "
                f"(allowed {config.allowable_distance * 100:.0f} cm)"
            )
        if stance != "quadruped":
            polygon = _support_points(physics, parts)
            if len(polygon) == 3 and stability_margin(com, polygon) < 0.0:
                failures.append(f"{stance}: COM outside the tripod's support polygon")
    return failures


def wheel_lift(physics: UBotPhysics, wheel: str) -> float:
    """Height (m) of the ``wheel``'s lowest point above the floor (0 when it stands on it)."""
    return physics.wheel_height(wheel) - physics.params.wheel_radius


def slip_failure(slip: float) -> list[str]:
    if slip > SLIP_LIMIT:
        return [f"a held knuckle slid {slip * 100:.1f} cm (limit {SLIP_LIMIT * 100:.0f} cm)"]
    return []


def _support_points(physics: UBotPhysics, parts: Sequence[str]) -> list[np.ndarray]:
    from dexmo.plants.mujoco.stance import contact_points

    return contact_points(physics, tuple(parts))
