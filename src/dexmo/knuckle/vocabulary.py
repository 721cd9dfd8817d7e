"""Stances and sides, declared once (Table I, Fig. 4): every layer above reads them here.

A *side* is an arm, ``"left"`` or ``"right"`` (:data:`SIDES`, the robot's own naming); where
geometry needs a sign it is :data:`SIDE_SIGN` (the base frame of Fig. 4 has ``x`` to the robot's
right). A *stance* is one of Table I's stabilized postures, named as its controller is
(``stabilize_<stance>``), and supported by the wheels and the knuckles of
:data:`STANCE_SIDES`.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from dexmo.knuckle.tables import (
    LEFT_TRIPOD,
    PLACE_LEFT,
    PLACE_RIGHT,
    QUADRUPED,
    RAISE_LEFT,
    RAISE_RIGHT,
    RIGHT_TRIPOD,
)
from dexmo.ubot.params import SIDES

__all__ = [
    "LEFT",
    "PLACE_OF",
    "RAISE_OF",
    "RIGHT",
    "SIDES",
    "SIDE_OF",
    "SIDE_OF_SIGN",
    "SIDE_SIGN",
    "STANCES",
    "STANCE_ID",
    "STANCE_OF",
    "STANCE_SIDES",
    "TRIPOD_OF",
]

LEFT, RIGHT = -1, +1
"""The sides' signs in the base frame of Fig. 4 (``x`` to the robot's right)."""

SIDE_SIGN: Mapping[str, int] = MappingProxyType({"left": LEFT, "right": RIGHT})
SIDE_OF_SIGN: Mapping[int, str] = MappingProxyType({v: k for k, v in SIDE_SIGN.items()})

STANCES = ("quadruped", "left_tripod", "right_tripod")
"""The stances of Table I's stabilizers 1-3, in that order."""

STANCE_OF: Mapping[int, str] = MappingProxyType(
    dict(zip((QUADRUPED, LEFT_TRIPOD, RIGHT_TRIPOD), STANCES, strict=True))
)
"""Table I's stabilizer id -> the stance it stabilizes."""

STANCE_ID: Mapping[str, int] = MappingProxyType({v: k for k, v in STANCE_OF.items()})

STANCE_SIDES: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {"quadruped": SIDES, "left_tripod": ("left",), "right_tripod": ("right",)}
)
"""The knuckles that, with both wheels, support each stance."""

SIDE_OF: Mapping[int, str] = MappingProxyType(
    {RAISE_LEFT: "left", PLACE_LEFT: "left", RAISE_RIGHT: "right", PLACE_RIGHT: "right"}
)
"""Table I's raise and place ids -> the side whose endpoint they move."""

RAISE_OF: Mapping[str, int] = MappingProxyType({"left": RAISE_LEFT, "right": RAISE_RIGHT})
PLACE_OF: Mapping[str, int] = MappingProxyType({"left": PLACE_LEFT, "right": PLACE_RIGHT})

TRIPOD_OF: Mapping[str, str] = MappingProxyType(
    {side: next(s for s, k in STANCE_SIDES.items() if k == (side,)) for side in SIDES}
)
"""The tripod a knuckle placed on ``side`` forms (Sec. IV-B): the stance it supports alone."""
