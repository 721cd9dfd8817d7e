"""Offscreen rendering of the uBot-5 to PNG and MP4 (``mujoco.Renderer``).

Shadows and reflections are off for speed. Without an OpenGL backend the renderer cannot be
created; :class:`RenderingUnavailable` then says what to set, instead of a crash. A camera the
model does not have, or an image larger than the model's offscreen framebuffer
(``<visual><global offwidth offheight>``, 1280 x 720), is a :class:`RenderRequestError` that
says so. Videos are streamed to the encoder frame by frame (memory does not grow with the
length of the video) into a temporary file that replaces the target only when complete.
"""

from __future__ import annotations

import errno
import os
from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import mujoco
import numpy as np

from dexmo import MUJOCO_GL_BACKENDS
from dexmo.atomic import WriteError, atomic_path, temporary_sibling
from dexmo.ubot.physics import UBotPhysics


class RenderingUnavailable(RuntimeError):
    """No OpenGL context could be made for offscreen rendering."""


class RenderRequestError(ValueError):
    """A camera the model does not have, or an image size its framebuffer cannot hold."""


def camera_names(model: Any) -> tuple[str, ...]:
    """The named cameras of ``model``."""
    return tuple(model.camera(i).name for i in range(model.ncam))


def check_request(model: Any, camera: str, width: int, height: int) -> None:
    """Raise :class:`RenderRequestError` naming what is wrong with a render request."""
    names = camera_names(model)
    if camera not in names:
        raise RenderRequestError(f"unknown camera {camera!r}; the model has: {', '.join(names)}")
    max_w, max_h = int(model.vis.global_.offwidth), int(model.vis.global_.offheight)
    if not (1 <= width <= max_w and 1 <= height <= max_h):
        raise RenderRequestError(
            f"image {width} x {height} does not fit the model's offscreen framebuffer "
            f"({max_w} x {max_h}, <visual><global offwidth offheight> in the MJCF): "
            f"ask for at most {max_w} x {max_h}"
        )


class Camera:
    """An offscreen renderer bound to one physics and one named camera."""

    def __init__(
        self, physics: UBotPhysics, camera: str = "side", width: int = 640, height: int = 480
    ) -> None:
        self.physics = physics
        self.camera = camera
        check_request(physics.model, camera, width, height)
        invalid = os.environ.get("DEXMO_INVALID_MUJOCO_GL")
        if invalid is not None:  # kept aside by dexmo/__init__.py: MuJoCo runs without OpenGL
            raise RenderingUnavailable(
                f"MUJOCO_GL={invalid!r} is not a backend MuJoCo knows: set MUJOCO_GL to one of "
                f"{', '.join(MUJOCO_GL_BACKENDS)} (egl renders without a display)"
            )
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
    with atomic_path(path) as tmp:
        imageio.imwrite(tmp, image)
    return path


class VideoRecorder:
    """Stream frames, at a fixed rate of simulated time, into an MP4 (H.264 via ffmpeg).

    Frames go to the encoder as they are captured, into a temporary file beside ``path``;
    :meth:`close` moves it over ``path``, :meth:`abort` deletes it. Every
    ``thumbnail_every_s`` of simulated time a half-size copy of the frame is kept in
    :attr:`thumbnails` (for a strip of stills), so memory stays small whatever the length."""

    def __init__(
        self,
        physics: UBotPhysics,
        path: Path,
        fps: int = 30,
        camera: str = "track",
        width: int = 480,
        height: int = 360,
        thumbnail_every_s: float = 0.5,
    ) -> None:
        self.camera = Camera(physics, camera, width, height)
        self.fps = fps
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._tmp = temporary_sibling(self.path)
        except OSError as exc:
            self.camera.close()
            raise WriteError(self.path, exc) from exc
        self._writer = imageio.get_writer(
            self._tmp, format="FFMPEG", fps=fps, codec="libx264", macro_block_size=8
        )
        self._finished = False
        self.error: WriteError | None = None
        """Why the video could not be written, once a frame failed (the run goes on without
        frames; :meth:`close` raises it)."""
        self.frames_written = 0
        self.thumbnails: list[np.ndarray] = []
        self._thumbnail_every = thumbnail_every_s
        self._next = 0.0
        self._next_thumbnail = 0.0

    def maybe_capture(self) -> None:
        """Capture a frame if simulated time has reached the next frame time (after a reset
        that put the clock back, at once)."""
        t = self.camera.physics.time
        if t + 1.0 / self.fps < self._next:  # the clock went back: a reset
            self._next = self._next_thumbnail = t
        if t + 1e-9 < self._next or self.error is not None:
            return
        frame = self.camera.frame()
        try:
            self._writer.append_data(frame)
        except OSError as exc:  # the encoder could not write (a full disk): stop recording
            self.error = WriteError(self.path, _first_line(exc))
            return
        self.frames_written += 1
        self._next = t + 1.0 / self.fps
        if t + 1e-9 >= self._next_thumbnail:
            self.thumbnails.append(frame[::2, ::2].copy())
            self._next_thumbnail = t + self._thumbnail_every

    def close(self) -> Path:
        """Finish the file and move it over :attr:`path`; a :class:`~dexmo.atomic.WriteError`
        (and :attr:`path` left as it was) if the encoder could not write it whole."""
        self._finish()
        if self.error is None and not _complete_mp4(self._tmp):
            self.error = WriteError(
                self.path, OSError(errno.EIO, "the encoder did not finish the file (disk full?)")
            )
        if self.error is not None:
            self._tmp.unlink(missing_ok=True)
            raise self.error
        try:
            os.replace(self._tmp, self.path)
        except OSError as exc:
            self._tmp.unlink(missing_ok=True)
            raise WriteError(self.path, exc) from exc
        return self.path

    def abort(self) -> None:
        """Stop without touching :attr:`path` (the temporary file is deleted); after
        :meth:`close`, only the deletion."""
        self._finish()
        self._tmp.unlink(missing_ok=True)

    def _finish(self) -> None:
        if not self._finished:
            self._finished = True
            self._writer.close()
            self.camera.close()


def _first_line(exc: OSError) -> OSError:
    """``exc`` with only the first line of its message (imageio appends ffmpeg's whole command
    line and log)."""
    text = (exc.strerror or str(exc)).strip().splitlines()
    return OSError(exc.errno or errno.EIO, text[0] if text else type(exc).__name__)


def _complete_mp4(path: Path) -> bool:
    """Is ``path`` an MP4 whose top-level boxes fill the file exactly and include ``moov``
    (which ffmpeg writes last)? A write cut short by a full disk leaves neither."""
    size = path.stat().st_size
    seen_moov = False
    with path.open("rb") as handle:
        offset = 0
        while offset < size:
            handle.seek(offset)
            header = handle.read(16)
            if len(header) < 8:
                return False
            length = int.from_bytes(header[:4], "big")
            if length == 1 and len(header) == 16:  # a 64-bit size follows the box type
                length = int.from_bytes(header[8:16], "big")
            if length < 8:
                return False
            seen_moov |= header[4:8] == b"moov"
            offset += length
    return seen_moov and offset == size
