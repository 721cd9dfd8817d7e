"""The ground under the quasi-static plant (issue 32): a terrain of :mod:`dexmo.ubot.terrain` in
the plant's world frame, so that each contact's height and the direction of gravity enter the
geometry of Fig. 4.

The plant's world frame is the terrain's: the robot starts with its axle at the origin heading
along +x, its left +y (a base's right axis is ``(sin h, -cos h)``, its forward axis
``(cos h, sin h)``). The terrain is placed from where this plant's own quadruped first sets its
knuckles down (its nominal endpoints), as the MuJoCo scene places it from the posed robot's.

What the terrain changes here, and why nothing else:

* **heights**: a knuckle on a block or a platform stands that much nearer its shoulder and
  reaches further (:meth:`~dexmo.plants.quasistatic.geometry.StanceGeometry.reach`); a place is
  kept :data:`~dexmo.ubot.terrain.EDGE_CLEARANCE` beyond the knuckle's radius off a raised
  surface's edge, as in physics. Every contact's normal stays the floor's, so the region of
  static balance is the support polygon of the contacts' floor points: with vertical normals the
  friction couples that contacts at different heights could add are too weak to move it (the
  moment-residual region of Bretl & Lall equals the polygon on this plant's stances, tested);
* **gravity**: on a ramp the weight's line meets the floor ``com_height tan(slope)`` downhill of
  the COM's floor projection. That point, not the projection, must lie inside the support
  polygon: it is the robot's true balance (every fall this plant reports). The moment-residual
  stabilizer reads the COM along gravity; the paper's ZMP stabilizer, built for level contacts,
  reads its floor projection (:class:`~dexmo.plants.quasistatic.config.QuasiStaticConfig`'s
  ``stabilizer``).

Not modelled: the body's tilt as the knuckles rise, the swing's clearance over an edge (a raised
surface must be lower than the raised knuckle, checked in the config), and the wall (this plant
has no brace).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from dexmo.knuckle.vocabulary import LEFT, RIGHT
from dexmo.plants.quasistatic.geometry import StanceGeometry
from dexmo.ubot.params import UBotParameters
from dexmo.ubot.terrain import EDGE_CLEARANCE, Terrain

Pose = tuple[float, float, float]
"""World ``(x, y, heading)`` of the base (m, m, rad ccw from +x)."""


def to_world(pose: Pose, point: np.ndarray) -> np.ndarray:
    """The world floor point of ``point`` in the base frame of ``pose`` (x right, y forward):
    the base's right axis is ``(sin h, -cos h)`` and its forward axis ``(cos h, sin h)``."""
    x, y, h = pose
    px, py = float(point[0]), float(point[1])
    s, c = math.sin(h), math.cos(h)
    return np.array((x + (px * s + py * c), y + (px * -c + py * s)))


def from_world(pose: Pose, world: np.ndarray) -> np.ndarray:
    """The base-frame point (x right, y forward) of the world floor point ``world`` for a base
    at ``pose``: :func:`to_world`'s inverse."""
    x, y, h = pose
    dx, dy = float(world[0]) - x, float(world[1]) - y
    s, c = math.sin(h), math.cos(h)
    return np.array((dx * s - dy * c, dx * c + dy * s))


@dataclass(frozen=True)
class Ground:
    """A non-flat :class:`~dexmo.ubot.terrain.Terrain` as the quasi-static plant sees it."""

    terrain: Terrain
    first_contacts: tuple[tuple[str, float, float], ...]
    """World ``(side, x, y)`` of each knuckle where the plant's quadruped first sets it down."""
    com_height: float
    clearance: float
    """How far (m) a placed knuckle's centre keeps from a raised surface's edge."""

    @classmethod
    def of(cls, terrain: Terrain, geometry: StanceGeometry, params: UBotParameters) -> Ground:
        start: Pose = (0.0, 0.0, 0.0)
        rows = []
        for name, side in (("left", LEFT), ("right", RIGHT)):
            w = to_world(start, geometry.nominal_endpoint(side))
            rows.append((name, float(w[0]), float(w[1])))
        return cls(
            terrain, tuple(rows), geometry.com_height, params.knuckle_radius + EDGE_CLEARANCE
        )

    @functools.cached_property
    def _contacts(self) -> dict[str, tuple[float, float]]:
        # every ground height reads it: built once (a cached property writes the instance's
        # __dict__, which a frozen dataclass allows)
        return {name: (x, y) for name, x, y in self.first_contacts}

    def height(self, world: np.ndarray) -> float:
        """Height (m) of the ground's top under the world floor point (0 on the floor)."""
        return self.terrain.surface_height(float(world[0]), float(world[1]), self._contacts)

    def clear_of_edges(self, world: np.ndarray) -> np.ndarray:
        """``world`` moved :attr:`clearance` off any raised surface's edge."""
        x, y = self.terrain.clear_of_edges(
            float(world[0]), float(world[1]), self.clearance, self._contacts
        )
        return np.array((x, y))

    @property
    def tilted(self) -> bool:
        """Is gravity tilted against the floor (a ramp)?"""
        return self.terrain.slope_rad != 0.0

    def weight_offset(self, heading: float) -> np.ndarray:
        """Where the weight's line meets the floor relative to the COM's floor projection, in
        the base frame of a base heading ``heading`` (m): ``com_height`` times gravity's
        floor offset per metre of height, ``-tan(slope)`` along world +x (downhill)."""
        lean = -self.com_height * math.tan(self.terrain.slope_rad)
        return np.array((lean * math.sin(heading), lean * math.cos(heading)))

    def up(self, heading: float) -> np.ndarray:
        """The unit vector against gravity in the floor frame of a base heading ``heading``
        (x right, y forward, z the floor's normal)."""
        dx, dy = (self.weight_offset(heading) / self.com_height).tolist()
        up = np.array((-dx, -dy, 1.0))
        result: np.ndarray = up / float(np.linalg.norm(up))
        return result
