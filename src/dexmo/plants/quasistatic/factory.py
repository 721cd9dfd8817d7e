"""Quasi-static plants for experiments (:class:`dexmo.knuckle.plant.PlantFactory`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

from dexmo.knuckle.transitions import TransitionRules
from dexmo.plants.quasistatic.config import QuasiStaticConfig
from dexmo.plants.quasistatic.plant import QuasiStaticPlant


@lru_cache(maxsize=8)
def _shared_plant(config: QuasiStaticConfig) -> QuasiStaticPlant:
    return QuasiStaticPlant(config=config)


@dataclass(frozen=True)
class QuasiStaticFactory:
    """The quasi-static plant has no random initial conditions: every seed gets the same plant,
    one per configuration in each process, so its transition memo is shared between
    experiments (results do not depend on it; every experiment starts with a reset)."""

    config: QuasiStaticConfig = field(default_factory=QuasiStaticConfig)
    name: str = "quasistatic"

    @property
    def rules(self) -> TransitionRules:
        return self.config.rules

    def __call__(self, seed: int) -> QuasiStaticPlant:
        if seed < 0:
            raise ValueError(f"QuasiStaticFactory: seed must be >= 0, got {seed}")
        return _shared_plant(self.config)
