"""The numbers the Table I controllers share, each defined once (Sec. III-B, IV-B).

Both plants read these: the quasi-static plant (:mod:`dexmo.plants.quasistatic`) and the MuJoCo
plant (:mod:`dexmo.plants.mujoco`). Where the two plants need different values for the same
role (the stabilizer tolerance: geometry converges exactly, measured physics does not), each
value is in its plant's config, with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ControlParameters:
    """The numbers of the Table I controllers that both plants use, each defined once. A
    plant's own settings (tolerances and margins measured physics needs, control rates) are in
    its config: :class:`dexmo.plants.quasistatic.QuasiStaticConfig` and
    :class:`dexmo.plants.mujoco.MuJoCoConfig`, whose shared fields default to these."""

    allowable_distance: float = 0.03
    """Sec. IV-B: a motion converges when the COM projection strays this far from the active
    stance's ZMP (3 cm)."""
    stance_tilt: float = math.pi / 6
    """Body tilt theta_1 of the quadruped and tripods (Sec. III-C)."""
    raised_height: float = 0.08
    """How high (m) a raised endpoint's knuckle is lifted above its floor contact."""
    place_tolerance: float = 0.03
    """A place that leaves its knuckle farther than this (m) from its COM = ZMP target has not
    converged: its bit reads 0, and it is counted (``place_misses`` of a learning run). Places
    typically end 0.6-1.9 cm off in physics; issue 27's fall followed one 9.9 cm off. The
    quasi-static plant's places land on target."""

    def __post_init__(self) -> None:
        for name in ("allowable_distance", "raised_height", "place_tolerance"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"ControlParameters.{name} must be positive")


DEFAULT_CONTROL = ControlParameters()
