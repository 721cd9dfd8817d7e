"""The quasi-static knuckle-walking plant (Fig. 4): ground-plane geometry, no dynamics, no
MuJoCo. See :mod:`dexmo.plants.quasistatic.plant`."""

from dexmo.controllers.parameters import LEFT, RIGHT
from dexmo.plants.quasistatic.geometry import StanceGeometry
from dexmo.plants.quasistatic.plant import (
    SUPPORT_OF,
    Configuration,
    QuasiStaticConfig,
    QuasiStaticPlant,
    support_zmp,
)

__all__ = [
    "LEFT",
    "RIGHT",
    "SUPPORT_OF",
    "Configuration",
    "QuasiStaticConfig",
    "QuasiStaticPlant",
    "StanceGeometry",
    "support_zmp",
]
