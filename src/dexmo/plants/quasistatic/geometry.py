"""Ground-plane geometry of Fig. 4, derived from the one uBot-5 parameter set.

Support polygons and stability margins live in :mod:`dexmo.ubot.support` (re-exported here; the
margin memoised, :func:`stability_margin`).

Base frame (the paper's Fig. 4 axes): origin at the axle midpoint, ``x`` to the robot's right,
``y`` forward. Headings are counter-clockwise from the world ``X`` axis.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from dexmo.ubot import support as _support
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
from dexmo.ubot.sagittal import arm_angles_for, closed_chain, open_chain
from dexmo.ubot.support import convex_hull

__all__ = ["StanceGeometry", "convex_hull", "stability_margin"]

QUADRUPED_TILT = math.pi / 6
"""Body tilt of the knuckle-walking quadruped (Sec. III-C)."""

REACH_MARGIN = 1.0
"""Fraction of the geometric maximum reach the plant allows an endpoint."""

MARGIN_MEMO_SIZE = 1 << 16
"""Most stability margins :func:`stability_margin` remembers (then it starts afresh)."""


def stability_margin(point: np.ndarray, support: list[np.ndarray]) -> float:
    """:func:`dexmo.ubot.support.stability_margin`, memoised on the exact coordinates.

    A quasi-static episode asks for the same polygon and point again and again (learning the
    forward task: 9,602 margins, 3,128 distinct), and the margin is a pure function of the
    floats it reads, so a remembered one is the same number."""
    return _margin((tuple(point.tolist()), *[tuple(p.tolist()) for p in support]))


@functools.lru_cache(maxsize=MARGIN_MEMO_SIZE)
def _margin(key: tuple[tuple[float, ...], ...]) -> float:
    point, *support = key
    return _support.stability_margin(np.array(point), [np.array(p) for p in support])


LATERAL_RANGE = 0.10
"""How far (m) a knuckle may stray sideways from its arm's shoulder line: keeps the two
knuckles apart and clear of the wheels (the shoulder roll joint allows more)."""

FRONT_CLEARANCE = 0.03
"""How far (m) behind the shoulder's ground projection a knuckle may go: in knuckle walking the
forelimbs stay roughly under or ahead of the shoulders."""


@dataclass(frozen=True)
class StanceGeometry:
    """Where things are in the base frame during knuckle walking (metres)."""

    track_width: float
    com_forward: float
    """COM projection ahead of the axle, fixed in the base frame (Sec. III-B's assumption)."""
    shoulder_forward: float
    shoulder_offset: float
    endpoint_forward: float
    """Nominal l4 of the quadruped at body tilt pi/6 with a vertical forelimb."""
    reach_max: float
    reach_min: float
    com_height: float = 0.0
    """COM height above the floor (m): where gravity is tilted (a ramp), the weight's line meets
    the floor this far times the tilt from the COM's floor projection."""
    arm_length: float = 0.0
    """``REACH_MARGIN (l2 + l3)``: the reach of a knuckle on a raised surface (:meth:`reach`)."""
    shoulder_height: float = 0.0
    """Height of the shoulder above a floor knuckle's centre (m)."""
    lateral_range: float = LATERAL_RANGE
    front_clearance: float = FRONT_CLEARANCE

    @classmethod
    def from_parameters(
        cls, params: UBotParameters = DEFAULT_PARAMETERS, tilt: float = QUADRUPED_TILT
    ) -> StanceGeometry:
        t2, t3 = arm_angles_for(tilt, math.pi / 2, params)
        pose = closed_chain(t2, t3, params)
        (ax, _), (ex, _), (px, _) = open_chain(pose.theta1, t2, t3, params)
        arm = params.shoulder_mass * ax + params.upper_arm_mass * (ax + ex) / 2
        arm += params.forearm_mass * (ex + px) / 2
        trunk = params.trunk_mass * params.trunk_com_height * math.sin(tilt)
        head = params.head_mass * (params.trunk_height + params.head_radius) * math.sin(tilt)
        com = (trunk + head + 2.0 * arm) / params.total_mass
        (_, az), (_, ez), (_, pz) = open_chain(pose.theta1, t2, t3, params)
        arm_z = params.shoulder_mass * az + params.upper_arm_mass * (az + ez) / 2
        arm_z += params.forearm_mass * (ez + pz) / 2
        trunk_z = params.trunk_mass * params.trunk_com_height * math.cos(tilt)
        head_z = params.head_mass * (params.trunk_height + params.head_radius) * math.cos(tilt)
        com_z = params.wheel_radius + (trunk_z + head_z + 2.0 * arm_z) / params.total_mass
        shoulder_height = params.l1 * math.cos(tilt) + params.knuckle_drop
        reach = math.sqrt((params.l2 + params.l3) ** 2 - shoulder_height**2)
        return cls(
            track_width=params.track_width,
            com_forward=com,
            shoulder_forward=ax,
            shoulder_offset=params.shoulder_offset,
            endpoint_forward=pose.l4,
            reach_max=REACH_MARGIN * reach,
            reach_min=0.05,
            com_height=com_z,
            arm_length=REACH_MARGIN * (params.l2 + params.l3),
            shoulder_height=shoulder_height,
        )

    def reach(self, height: float) -> float:
        """Largest horizontal reach (m) of a knuckle standing ``height`` m above the floor (a
        block, a platform): the shoulder is that much nearer it. :attr:`reach_max` on the
        floor."""
        if height == 0.0:
            return self.reach_max
        drop = self.shoulder_height - height
        return math.sqrt(max(self.arm_length**2 - drop**2, 0.0))

    @functools.cached_property
    def com(self) -> np.ndarray:
        """COM projection in the base frame (read-only: the plant asks for it constantly)."""
        return _frozen([0.0, self.com_forward])

    def wheel(self, side: int) -> np.ndarray:
        """Wheel contact; ``side`` -1 left, +1 right (read-only)."""
        return self._wheels[side]

    @functools.cached_property
    def _wheels(self) -> dict[int, np.ndarray]:
        return {side: _frozen([side * self.track_width / 2.0, 0.0]) for side in (-1, 1)}

    def shoulder(self, side: int) -> np.ndarray:
        return np.array([side * self.shoulder_offset, self.shoulder_forward])

    def nominal_endpoint(self, side: int) -> np.ndarray:
        return np.array([side * self.shoulder_offset, self.endpoint_forward])

    def in_workspace(self, side: int, point: np.ndarray, height: float = 0.0) -> bool:
        """Can the ``side`` arm hold its knuckle on the ground at ``point`` (base frame),
        ``height`` m above the floor?"""
        # scalar arithmetic: this is the plant's innermost test
        dx = float(point[0]) - side * self.shoulder_offset
        dy = float(point[1]) - self.shoulder_forward
        dist = math.hypot(dx, dy)
        return (
            self.reach_min <= dist <= (self.reach_max if height == 0.0 else self.reach(height))
            and abs(dx) <= self.lateral_range
            and dy >= -self.front_clearance
        )

    def clamp_to_workspace(self, side: int, point: np.ndarray, height: float = 0.0) -> np.ndarray:
        """The nearest point (approximately) of the arm's workspace on ground ``height`` m
        above the floor."""
        shoulder = self.shoulder(side)
        p = np.array(point, dtype=float)
        p[0] = np.clip(p[0], shoulder[0] - self.lateral_range, shoulder[0] + self.lateral_range)
        p[1] = max(p[1], shoulder[1] - self.front_clearance)
        offset = p - shoulder
        dist = float(np.hypot(*offset))
        reach = self.reach(height)
        if dist > reach:
            p = shoulder + offset * (reach / dist)
        return p


def _frozen(values: list[float]) -> np.ndarray:
    array = np.array(values)
    array.setflags(write=False)
    return array
