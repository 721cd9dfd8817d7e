"""The Menagerie smoke test as a function: simulate the scene under pseudo-random controls."""

from __future__ import annotations

import numpy as np

from dexmo.ubot.physics import UBotPhysics


def random_control_rollout(seconds: float = 1.0, seed: int = 0) -> dict[str, object]:
    """Run ``seconds`` of uniformly random controls (resampled every 50 ms) from the default pose;
    report MuJoCo warnings and whether the state stayed finite."""
    physics = UBotPhysics()
    rng = np.random.default_rng(seed)
    lo, hi = physics.control_ranges().T
    steps = int(round(seconds / physics.timestep))
    hold = max(1, int(round(0.05 / physics.timestep)))
    finite = True
    import mujoco

    for k in range(steps):
        if k % hold == 0:
            physics.data.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(physics.model, physics.data)
        if not (np.isfinite(physics.data.qpos).all() and np.isfinite(physics.data.qvel).all()):
            finite = False
            break
    return {
        "warnings": physics.warning_count(),
        "warning_kinds": physics.warnings(),
        "finite": finite,
        "simulated_s": physics.time,
    }
