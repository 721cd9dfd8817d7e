"""Gymnasium environments. Importing this package registers ``dexmo/KnuckleWalk-v1``, truncated
after :data:`~dexmo.learn.experiment.EPISODE_LENGTH` (25) steps like dexmo's learning protocol
(``gymnasium.make(..., max_episode_steps=-1)`` for one continuing episode)."""

from gymnasium.envs.registration import register

from dexmo.envs.knuckle_walk import KnuckleWalkEnv
from dexmo.learn.experiment import EPISODE_LENGTH

register(
    id="dexmo/KnuckleWalk-v1",
    entry_point="dexmo.envs.knuckle_walk:KnuckleWalkEnv",
    max_episode_steps=EPISODE_LENGTH,
)

__all__ = ["KnuckleWalkEnv"]
