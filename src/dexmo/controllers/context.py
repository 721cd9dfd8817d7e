"""What a plant must expose for the Table I controllers to run on it (Sec. III-B, IV-B).

Everything is in the base frame of Fig. 4 (:mod:`dexmo.controllers.frames`): origin at the axle
midpoint, ``x`` to the robot's right, ``y`` forward. The quasi-static plant computes these from
its geometry, the MuJoCo plant measures them.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class StanceContext(Protocol):
    """What a stance stabilizer reads: sigma_com and sigma_zmp of Sec. III-B."""

    def com_base(self) -> np.ndarray:
        """COM projection on the floor, base frame (m)."""

    def zmp_base(self) -> np.ndarray:
        """The active stance's registered ZMP, base frame (m)."""


class ArmContext(Protocol):
    """What an endpoint controller reads for one arm."""

    def endpoint_jacobian(self, side: str) -> np.ndarray:
        """3 x n Jacobian of the knuckle's world position in the arm's n joints."""
