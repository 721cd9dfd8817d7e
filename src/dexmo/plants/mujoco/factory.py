"""MuJoCo plants for experiments (:class:`dexmo.knuckle.plant.PlantFactory`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from dexmo.knuckle.transitions import DEFAULT_RULES, TransitionRules
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.plant import MuJoCoPlant
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
from dexmo.ubot.terrain import FLAT, Terrain
from dexmo.ubot.variation import check_level


@dataclass(frozen=True)
class MuJoCoFactory:
    """A fresh :class:`~dexmo.plants.mujoco.plant.MuJoCoPlant` per experiment, its initial
    quadruped randomized by the experiment's seed, with the inertial reel of Fig. 9 carrying
    ``reel_kg`` (0: none)."""

    reel_kg: float = 0.0
    rules: TransitionRules = DEFAULT_RULES
    randomize: float = 0.0
    """The level of each seed's randomized robot and floor (:mod:`dexmo.ubot.variation`; 0:
    nominal, 1: the documented ranges)."""
    terrain: Terrain = FLAT
    """The ground under the robot (:mod:`dexmo.ubot.terrain`)."""
    params: UBotParameters = field(default=DEFAULT_PARAMETERS, repr=False)
    config: MuJoCoConfig = field(default=DEFAULT_MUJOCO, repr=False)
    name: str = "mujoco"

    def __post_init__(self) -> None:
        self.params.check_standing_reel(self.reel_kg)
        check_level(self.randomize)

    def __call__(self, seed: int) -> MuJoCoPlant:
        return MuJoCoPlant(
            seed,
            self.params,
            self.config,
            self.rules,
            self.reel_kg,
            randomize=self.randomize,
            terrain=self.terrain,
        )
