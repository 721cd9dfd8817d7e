"""``--plant`` and ``--reel-kg``: which plant an experiment runs on, checked before any work."""

from __future__ import annotations

from typing import TYPE_CHECKING

from dexmo.cli.choices import PLANTS
from dexmo.cli.limits import check_reel
from dexmo.cli.paths import fail

if TYPE_CHECKING:
    from dexmo.knuckle.plant import PlantFactory
    from dexmo.knuckle.transitions import TransitionRules


def check_plant(plant: str, reel_kg: float) -> None:
    """``plant`` must be one of :data:`PLANTS`; a reel only hangs on the simulated robot."""
    if plant not in PLANTS:
        raise fail(f"--plant {plant!r}: choose one of {', '.join(PLANTS)}")
    check_reel(reel_kg)
    if reel_kg and plant != "mujoco":
        raise fail(
            f"--reel-kg {reel_kg:g}: the reel needs --plant mujoco (the {plant} plant has no mass)"
        )


def plant_factory(plant: str, rules: TransitionRules, reel_kg: float = 0.0) -> PlantFactory:
    """The :class:`~dexmo.knuckle.plant.PlantFactory` of a checked ``--plant``."""
    check_plant(plant, reel_kg)
    if plant == "mujoco":
        from dexmo.plants.mujoco import MuJoCoFactory

        return MuJoCoFactory(reel_kg=reel_kg, rules=rules)
    from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticFactory

    return QuasiStaticFactory(QuasiStaticConfig(rules=rules))
