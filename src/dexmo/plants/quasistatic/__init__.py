"""The quasi-static knuckle-walking plant (Fig. 4): ground-plane geometry, no dynamics, no
MuJoCo. :mod:`~dexmo.plants.quasistatic.plant` explains the model; one transition runs in
:mod:`~dexmo.plants.quasistatic.episode`; its parameters and configuration are in
:mod:`~dexmo.plants.quasistatic.config`; its geometry in
:mod:`~dexmo.plants.quasistatic.geometry`."""

from dexmo.knuckle.vocabulary import LEFT, RIGHT
from dexmo.plants.quasistatic.config import (
    SUPPORT_OF,
    Configuration,
    QuasiStaticConfig,
    support_zmp,
)
from dexmo.plants.quasistatic.factory import QuasiStaticFactory
from dexmo.plants.quasistatic.geometry import StanceGeometry
from dexmo.plants.quasistatic.plant import QuasiStaticPlant

__all__ = [
    "LEFT",
    "RIGHT",
    "SUPPORT_OF",
    "Configuration",
    "QuasiStaticConfig",
    "QuasiStaticFactory",
    "QuasiStaticPlant",
    "StanceGeometry",
    "support_zmp",
]
