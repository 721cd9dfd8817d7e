"""Offscreen rendering of the uBot-5 to PNG and MP4 (``mujoco.Renderer``).

Shadows and reflections are off for speed. Without an OpenGL backend the renderer cannot be
created; :class:`RenderingUnavailable` then says what to set, instead of a crash.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import mujoco
import numpy as np

from dexmo.ubot.physics import UBotPhysics


class RenderingUnavailable(RuntimeError):
    """No OpenGL context could be made for offscreen rendering."""


class Camera:
    """An offscreen renderer bound to one physics and one named camera."""

    def __init__(
        self, physics: UBotPhysics, camera: str = "side", width: int = 640, height: int = 480
    ) -> None:
        self.physics = physics
        self.camera = camera
        try:
            self.renderer = mujoco.Renderer(physics.model, height, width)
        except Exception as exc:  # the GL backends raise a variety of types
            raise RenderingUnavailable(
                "offscreen rendering needs an OpenGL backend: install EGL (libegl1, Mesa) and set "
                "MUJOCO_GL=egl, or set MUJOCO_GL=osmesa; MuJoCo said: "
                f"{type(exc).__name__}: {exc}"
            ) from exc

    def frame(self) -> np.ndarray:
        """An RGB image of the current state."""
        self.renderer.update_scene(self.physics.data, camera=self.camera)
        flags = self.renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        image: np.ndarray = self.renderer.render()
        return image

    def close(self) -> None:
        self.renderer.close()


def render_png(
    physics: UBotPhysics, path: Path, camera: str = "side", width: int = 640, height: int = 480
) -> Path:
    """Write one frame of the current state to ``path``."""
    cam = Camera(physics, camera, width, height)
    try:
        image = cam.frame()
    finally:
        cam.close()
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(path, image)
    return path


class VideoRecorder:
    """Collect frames at a fixed rate of simulated time and write an MP4 (H.264 via ffmpeg)."""

    def __init__(
        self,
        physics: UBotPhysics,
        fps: int = 30,
        camera: str = "track",
        width: int = 480,
        height: int = 360,
    ) -> None:
        self.camera = Camera(physics, camera, width, height)
        self.fps = fps
        self.frames: list[np.ndarray] = []
        self._next = 0.0

    def maybe_capture(self) -> None:
        """Capture a frame if simulated time has reached the next frame time."""
        t = self.camera.physics.time
        if t + 1e-9 >= self._next:
            self.frames.append(self.camera.frame())
            self._next = t + 1.0 / self.fps

    def save(self, path: Path) -> Path:
        path.parent.mkdir(parents=True, exist_ok=True)
        frames: list[Any] = list(self.frames)
        imageio.mimwrite(path, frames, fps=self.fps, codec="libx264", macro_block_size=8)
        self.camera.close()
        return path
