"""``--plant``, ``--reel-kg``, ``--randomize``, ``--terrain`` and ``--stabilizer``: which
plant an experiment runs on, checked before any work."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from dexmo.cli.choices import PLANTS
from dexmo.cli.limits import check_reel
from dexmo.cli.paths import fail

if TYPE_CHECKING:
    from dexmo.knuckle.plant import PlantFactory
    from dexmo.knuckle.transitions import TransitionRules
    from dexmo.ubot.terrain import Terrain


def checked_rules(name: str) -> TransitionRules:
    """The named transition rules (``--rules``), or exit 2 naming the choices."""
    from dexmo.knuckle.transitions import get_rules

    try:
        return get_rules(name)
    except ValueError as exc:
        raise fail(str(exc)) from None


RANDOMIZE_HELP = (
    "Randomize each seed's robot and floor at this level (0: nominal; 1: the documented "
    "ranges of dexmo.ubot.variation; at most 3)."
)


def check_randomize(randomize: float) -> None:
    """``--randomize`` must be a level in [0, MAX_LEVEL] (exit 2 naming it otherwise)."""
    from dexmo.ubot.variation import check_level

    try:
        check_level(randomize, "--randomize")
    except ValueError as exc:
        raise fail(str(exc)) from None


TERRAIN_HELP = (
    "Ground under the robot: flat, block:H (a box H m high under the left knuckle), "
    "platform:H (a raised floor 0.15 m ahead), ramp:DEG (uphill along the heading) or "
    "wall:D (a wall D m to the left; MuJoCo plant only); dexmo.ubot.terrain."
)

STABILIZER_HELP = (
    "Stance stabilizer: auto (the paper's ZMP stabilizer on the flat floor, the moment-residual "
    "one elsewhere), zmp or moment-residual."
)


def checked_terrain(text: str, plant: str = "mujoco") -> Terrain:
    """The ``--terrain`` named by ``text``, or exit 2 naming what is wrong with it; on the
    quasi-static plant, only the terrains its geometry models
    (:class:`~dexmo.plants.quasistatic.QuasiStaticConfig`: no wall)."""
    from dexmo.ubot.terrain import Terrain

    try:
        terrain = Terrain.parse(text)
    except ValueError as exc:
        raise fail(f"--terrain: {exc}") from None
    if plant == "quasistatic" and not terrain.flat:
        from dexmo.plants.quasistatic import QuasiStaticConfig

        try:
            QuasiStaticConfig(terrain=terrain)
        except ValueError as exc:
            raise fail(f"--terrain {terrain.spec}: {exc}") from None
    return terrain


def checked_stabilizer(name: str) -> str:
    """The :attr:`~dexmo.plants.mujoco.config.MuJoCoConfig.stabilizer` that ``--stabilizer``
    names (``moment-residual`` is ``moment_residual``), or exit 2 naming the choices."""
    from dexmo.controllers import STABILIZERS

    value = name.replace("-", "_")
    if value not in STABILIZERS:
        choices = ", ".join(s.replace("_", "-") for s in STABILIZERS)
        raise fail(f"--stabilizer {name!r}: choose one of {choices}")
    return value


def check_plant(plant: str, reel_kg: float, randomize: float = 0.0) -> None:
    """``plant`` must be one of :data:`PLANTS`; a reel, or a randomized robot, only on the
    simulated robot."""
    if plant not in PLANTS:
        raise fail(f"--plant {plant!r}: choose one of {', '.join(PLANTS)}")
    check_reel(reel_kg)
    if reel_kg and plant != "mujoco":
        raise fail(
            f"--reel-kg {reel_kg:g}: the reel needs --plant mujoco (the {plant} plant has no mass)"
        )
    check_randomize(randomize)
    if randomize and plant != "mujoco":
        raise fail(
            f"--randomize {randomize:g}: randomized physics needs --plant mujoco (the {plant} "
            "plant has no friction or masses)"
        )


@dataclass(frozen=True)
class PlantChoice:
    """A checked ``--plant`` with its ``--reel-kg``, ``--randomize``, ``--terrain`` and
    ``--stabilizer`` (:func:`checked_plant`)."""

    plant: str
    reel_kg: float
    randomize: float
    terrain: Terrain
    stabilizer: str

    def factory(self, rules: TransitionRules) -> PlantFactory:
        """The :class:`~dexmo.knuckle.plant.PlantFactory` of this choice, under ``rules``."""
        if self.plant == "mujoco":
            from dexmo.plants.mujoco import MuJoCoConfig, MuJoCoFactory

            return MuJoCoFactory(
                reel_kg=self.reel_kg,
                rules=rules,
                randomize=self.randomize,
                terrain=self.terrain,
                config=MuJoCoConfig(stabilizer=self.stabilizer),
            )
        from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticFactory

        return QuasiStaticFactory(
            QuasiStaticConfig(rules=rules, terrain=self.terrain, stabilizer=self.stabilizer)
        )


def checked_plant(
    plant: str,
    reel_kg: float,
    randomize: float = 0.0,
    terrain: str = "flat",
    stabilizer: str = "auto",
) -> PlantChoice:
    """The plant the options name, each checked (:func:`check_plant`, :func:`checked_terrain`,
    :func:`checked_stabilizer`): exit 2 naming the first that is wrong."""
    check_plant(plant, reel_kg, randomize)
    return PlantChoice(
        plant, reel_kg, randomize, checked_terrain(terrain, plant), checked_stabilizer(stabilizer)
    )
