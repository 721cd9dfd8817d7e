"""Gymnasium environments. Importing this package registers ``dexmo/KnuckleWalk-v0``."""

from gymnasium.envs.registration import register

from dexmo.envs.knuckle_walk import KnuckleWalkEnv

register(id="dexmo/KnuckleWalk-v0", entry_point="dexmo.envs.knuckle_walk:KnuckleWalkEnv")

__all__ = ["KnuckleWalkEnv"]
