"""Learn the forward knuckle-walking gait with sb3-contrib's MaskablePPO, no wrapper needed.

``KnuckleWalkEnv.action_masks()`` follows sb3-contrib's convention, so MaskablePPO only ever
samples actions that Table III allows. Install the optional extra first::

    pip install 'dexmo[sb3]'          # sb3-contrib, stable-baselines3 and PyTorch
    python examples/maskable_ppo.py --steps 20000 --seed 0

It prints the greedy policy's progress over 50 actions from the stable quadruped, the same
evaluation as ``dexmo learn`` (dexmo.learn.success).
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np
from sb3_contrib import MaskablePPO

import dexmo.envs  # noqa: F401  (registers dexmo/KnuckleWalk-v1)
from dexmo.learn.success import succeeded


def evaluate(model: MaskablePPO, task: str, actions: int = 50) -> tuple[float, float, float]:
    """Forward translation (m), clockwise rotation (rad) and axle displacement (m) of the
    deterministic policy over ``actions`` actions from the stable quadruped."""
    env = gym.make("dexmo/KnuckleWalk-v1", task=task, max_episode_steps=-1)
    obs, info = env.reset(seed=0)
    start = np.array(info["pose"][:2])
    forward = rotation = 0.0
    for _ in range(actions):
        masks = env.get_wrapper_attr("action_masks")()
        action, _ = model.predict(obs, action_masks=masks, deterministic=True)
        obs, _, _, _, info = env.step(int(action))
        forward += info["forward"]
        rotation += info["rotation_cw"]
    return forward, rotation, float(np.hypot(*(np.array(info["pose"][:2]) - start)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="forward")
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    env = gym.make("dexmo/KnuckleWalk-v1", task=args.task)
    model = MaskablePPO("MlpPolicy", env, seed=args.seed, verbose=0)
    model.learn(total_timesteps=args.steps)
    forward, rotation, displacement = evaluate(model, args.task)
    ok = succeeded(args.task, forward, rotation, displacement)
    print(
        f"{args.task}, {args.steps} steps, seed {args.seed}: {forward:+.3f} m, "
        f"{rotation:+.3f} rad in 50 greedy actions; {'succeeds' if ok else 'does not succeed'}"
    )


if __name__ == "__main__":
    main()
