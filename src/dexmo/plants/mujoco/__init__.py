"""The MuJoCo plant: Table I controllers (:mod:`dexmo.controllers`) on the simulated uBot-5.

* :mod:`~dexmo.plants.mujoco.tracker`: base motion realized by the wheels and arms, knuckles held;
* :mod:`~dexmo.plants.mujoco.stance`: the stance stabilizers (controllers 1-3);
* :mod:`~dexmo.plants.mujoco.motion`: the base motions (controllers 4-7);
* :mod:`~dexmo.plants.mujoco.endpoints`: raise and place endpoint (controllers 8-11);
* :mod:`~dexmo.plants.mujoco.checks`: does the posture a phase claims hold at its end;
* :mod:`~dexmo.plants.mujoco.plant`: :class:`MuJoCoPlant`, the knuckle-walking
  :class:`~dexmo.knuckle.plant.Plant` over all of them;
* :mod:`~dexmo.plants.mujoco.factory`: :class:`MuJoCoFactory`, one plant per seeded experiment;
* :mod:`~dexmo.plants.mujoco.config`: :class:`MuJoCoConfig`, this plant's settings.
"""

from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.endpoints import place_endpoint, raise_endpoint
from dexmo.plants.mujoco.factory import MuJoCoFactory
from dexmo.plants.mujoco.phase import Phase
from dexmo.plants.mujoco.stance import stabilize

__all__ = [
    "DEFAULT_MUJOCO",
    "MuJoCoConfig",
    "MuJoCoFactory",
    "Phase",
    "place_endpoint",
    "raise_endpoint",
    "stabilize",
]
