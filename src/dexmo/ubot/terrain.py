"""Terrain under the uBot-5 (issue 32): the flat floor of the paper, a block under a knuckle, a
raised platform ahead, a ramp, or a wall beside the robot.

A :class:`Terrain` is parsed from the command line's ``--terrain`` (``flat``, ``block:H``,
``platform:H``, ``ramp:DEG``, ``wall:D``) and placed relative to where the nominal quadruped's
knuckles first touch the floor (:func:`dexmo.ubot.posing.first_contacts`; the quasi-static
plant's own, :mod:`dexmo.plants.quasistatic.ground`), in the world frame of a robot that starts at
the origin heading along +x (its left is +y). This module is pure (no MuJoCo):

* ``block:H``: a 12 x 12 cm box H m high, centred under the left knuckle's first contact;
* ``platform:H``: a raised floor H m high that starts 0.15 m ahead of the knuckles' first
  contacts and runs 3 m on; the wheels stay on the lower floor;
* ``ramp:DEG``: the floor inclined DEG degrees along the heading, positive uphill. It is written
  as gravity tilted by DEG about the robot's left axis, the same physics as an inclined floor
  under level gravity (as :mod:`dexmo.ubot.variation` tilts the floor), so every floor height
  the controllers assume stays zero;
* ``wall:D``: a vertical wall whose face is D m to the left of the body's mid-plane.

The geoms belong to the world body and collide like the floor: every robot contact with them is
a contact with the ground (:meth:`dexmo.ubot.physics.UBotPhysics.contact_arrays`). Their sizes
are in ``src/dexmo/ubot/README.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

KINDS = ("flat", "block", "platform", "ramp", "wall")
"""The terrains, as ``--terrain`` names them."""

LIMITS = {
    "block": (0.0, 0.15, "m"),
    "platform": (0.0, 0.15, "m"),
    "ramp": (-15.0, 15.0, "deg"),
    "wall": (0.2, 1.5, "m"),
}
"""The values each terrain accepts, exclusive of the lower bound for heights (a 0 m block is the
flat floor), inclusive otherwise: a knuckle raised 7 cm cannot climb more than a few cm, but a
taller block still makes a test scene."""

BLOCK_HALF_SIDE = 0.06
"""Half the side (m) of the block's square top: a knuckle ball (2.5 cm) placed within 3.5 cm of
the first contact stays on it."""

PLATFORM_GAP = 0.15
"""How far (m) ahead of the knuckles' first contacts the platform starts (issue 32)."""

PLATFORM_LENGTH, PLATFORM_HALF_WIDTH = 3.0, 1.5
"""The platform's extent (m): longer than any 50-action walk, wider than any turn."""

WALL_HALF_THICKNESS, WALL_HEIGHT, WALL_EXTENT = 0.025, 0.8, (-1.5, 3.0)
"""The wall (m): 5 cm thick, 80 cm high (above the trunk), from 1.5 m behind the axle to 3 m
ahead of it."""

EDGE_CLEARANCE = 0.01
"""How far (m) beyond its radius a place keeps the knuckle ball from a raised surface's edge
(a platform's, a block's), in both plants: set down on the edge, the ball rests on the corner
and takes no load (MuJoCo, platform:0.05, seed 6000: the gait raised and placed the same knuckle
20 times there)."""

TERRAIN_RGBA = "0.55 0.60 0.52 1"


@dataclass(frozen=True)
class Terrain:
    """One terrain: ``kind`` (one of :data:`KINDS`) and its ``value`` (H m, DEG or D m)."""

    kind: str = "flat"
    value: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown terrain {self.kind!r}: choose one of {', '.join(KINDS)}")
        if self.kind == "flat":
            if self.value != 0.0:
                raise ValueError(f"terrain 'flat' takes no value, got {self.value}")
            return
        low, high, unit = LIMITS[self.kind]
        inclusive_low = self.kind in ("ramp", "wall")
        ok = (low <= self.value if inclusive_low else low < self.value) and self.value <= high
        if not (math.isfinite(self.value) and ok):
            raise ValueError(
                f"terrain {self.kind}:{self.value:g}: the value must lie in "
                f"{'[' if inclusive_low else '('}{low:g}, {high:g}] {unit}"
            )

    @classmethod
    def parse(cls, text: str) -> Terrain:
        """``flat``, ``block:H``, ``platform:H``, ``ramp:DEG`` or ``wall:D``."""
        kind, sep, value = text.strip().partition(":")
        if kind == "flat" and not sep:
            return cls()
        if kind not in KINDS:
            raise ValueError(f"unknown terrain {text!r}: choose one of {', '.join(_FORMS)}")
        if not sep or not value:
            raise ValueError(f"terrain {text!r} needs a value: {_FORMS[KINDS.index(kind)]}")
        try:
            number = float(value)
        except ValueError:
            raise ValueError(f"terrain {text!r}: {value!r} is not a number") from None
        return cls(kind, number)

    @property
    def flat(self) -> bool:
        return self.kind == "flat"

    @property
    def spec(self) -> str:
        """The ``--terrain`` text that gives this terrain back."""
        return "flat" if self.flat else f"{self.kind}:{self.value:g}"

    @property
    def slope_rad(self) -> float:
        """The ramp's inclination along the heading (rad, positive uphill); 0 otherwise."""
        return math.radians(self.value) if self.kind == "ramp" else 0.0

    def gravity(self, weight: float) -> tuple[float, float, float]:
        """World gravity (m/s^2) of ``weight`` on this terrain: tilted back by the slope."""
        s = self.slope_rad
        return (-weight * math.sin(s), 0.0, -weight * math.cos(s))

    def geoms_xml(self, contacts: dict[str, tuple[float, float]]) -> str:
        """The MJCF geoms of this terrain (world body), placed from the knuckles' first
        ``contacts`` (world x, y per side)."""
        if self.kind == "block":
            x, y = contacts["left"]
            h = self.value / 2
            size = f"{BLOCK_HALF_SIDE:g} {BLOCK_HALF_SIDE:g} {h:g}"
            return _box("terrain_block", size, f"{x:.6g} {y:.6g} {h:g}")
        if self.kind == "platform":
            start = _platform_start(contacts)
            h = self.value / 2
            size = f"{PLATFORM_LENGTH / 2:g} {PLATFORM_HALF_WIDTH:g} {h:g}"
            return _box("terrain_platform", size, f"{start + PLATFORM_LENGTH / 2:.6g} 0 {h:g}")
        if self.kind == "wall":
            back, ahead = WALL_EXTENT
            y = self.value + WALL_HALF_THICKNESS
            size = f"{(ahead - back) / 2:g} {WALL_HALF_THICKNESS:g} {WALL_HEIGHT / 2:g}"
            pos = f"{(ahead + back) / 2:g} {y:g} {WALL_HEIGHT / 2:g}"
            return _box("terrain_wall", size, pos)
        return ""

    def wall_face(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The wall's face as a world point and its unit normal into the robot (None: no
        wall). A floor-frame point: the wall stands on the floor, whatever gravity does."""
        if self.kind != "wall":
            return None
        return np.array([0.0, self.value, 0.0]), np.array([0.0, -1.0, 0.0])

    def surface_height(self, x: float, y: float, contacts: dict[str, tuple[float, float]]) -> float:
        """Height (m) of the ground under world ``(x, y)`` in the floor's own frame (the ramp's
        floor is level in it), for the placement of :meth:`geoms_xml` from ``contacts``: the top
        of a block or platform where there is one, else 0. The wall has no top to stand on."""
        if self.kind == "block":
            cx, cy = contacts["left"]
            inside = abs(x - cx) <= BLOCK_HALF_SIDE and abs(y - cy) <= BLOCK_HALF_SIDE
            return self.value if inside else 0.0
        if self.kind == "platform":
            start = _platform_start(contacts)
            on = start <= x <= start + PLATFORM_LENGTH and abs(y) <= PLATFORM_HALF_WIDTH
            return self.value if on else 0.0
        return 0.0

    def clear_of_edges(
        self, x: float, y: float, clearance: float, contacts: dict[str, tuple[float, float]]
    ) -> tuple[float, float]:
        """World ``(x, y)`` moved, if it lies within ``clearance`` of a raised surface's edge,
        to ``clearance`` from that edge on whichever side it lies (a knuckle set down on an
        edge rests on the corner, on a slanted normal, and takes no load). Unchanged on the
        flat floor, a ramp or beside a wall."""
        if self.kind == "platform":
            start = _platform_start(contacts)
            x = _off_edge(x, start, clearance)
        elif self.kind == "block":
            cx, cy = contacts["left"]
            if abs(y - cy) <= BLOCK_HALF_SIDE + clearance:
                x = _off_edge(x, cx - BLOCK_HALF_SIDE, clearance)
                x = _off_edge(x, cx + BLOCK_HALF_SIDE, clearance)
            if abs(x - cx) <= BLOCK_HALF_SIDE + clearance:
                y = _off_edge(y, cy - BLOCK_HALF_SIDE, clearance)
                y = _off_edge(y, cy + BLOCK_HALF_SIDE, clearance)
        return x, y


def _platform_start(contacts: dict[str, tuple[float, float]]) -> float:
    """World x (m) where the platform starts: :data:`PLATFORM_GAP` ahead of the foremost first
    contact."""
    return max(x for x, _ in contacts.values()) + PLATFORM_GAP


def _off_edge(value: float, edge: float, clearance: float) -> float:
    """``value`` moved to ``clearance`` from ``edge`` on its own side, if it is closer."""
    if abs(value - edge) >= clearance:
        return value
    return edge + clearance if value >= edge else edge - clearance


_FORMS = ("flat", "block:H", "platform:H", "ramp:DEG", "wall:D")

FLAT = Terrain()


def _box(name: str, size: str, pos: str) -> str:
    return (
        f'    <geom name="{name}" type="box" size="{size}" pos="{pos}" rgba="{TERRAIN_RGBA}" '
        'contype="1" conaffinity="1"/>\n'
    )
