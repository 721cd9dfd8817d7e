"""Pictures and video of the MuJoCo uBot-5 for the report (Fig. 5 style strip, a clip)."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import POSTURES, pose
from dexmo.ubot.render import Camera, VideoRecorder


def posture_strip(path: Path, width: int = 320, height: int = 240) -> Path:
    """The named postures side by side, rendered from the side camera."""
    physics = UBotPhysics()
    camera = Camera(physics, "side", width, height)
    frames = []
    try:
        for name in POSTURES:
            pose(physics, name)
            frames.append(camera.frame())
    finally:
        camera.close()
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(path, np.concatenate(frames, axis=1))
    return path


def quadruped_clip(path: Path, seconds: float = 3.0) -> Path:
    """The quadruped posture held by the servos for ``seconds`` of simulated time."""
    physics = UBotPhysics()
    pose(physics, "quadruped")
    video = VideoRecorder(physics, fps=25, camera="side", width=480, height=360)
    for _ in range(int(seconds / physics.timestep)):
        video.maybe_capture()
        physics.step()
    return video.save(path)
