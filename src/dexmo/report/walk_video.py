"""Recording a walk of the MuJoCo plant: an MP4 streamed frame by frame while it runs."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from dexmo.ubot.physics import UBotPhysics


@contextmanager
def recording(physics: UBotPhysics, video: Path, fps: int = 25) -> Iterator[Callable[[], int]]:
    """Stream ``physics`` into ``video`` while the block runs (every ``physics.step`` may add a
    frame); yields a function that returns the frames written so far. On an error the partial
    file is removed and ``video`` is left as it was."""
    from dexmo.ubot.render import VideoRecorder

    recorder = VideoRecorder(physics, video, fps=fps, camera="track", width=480, height=360)
    previous = physics.on_step

    def capture(_physics: UBotPhysics) -> None:
        if previous is not None:
            previous(_physics)
        recorder.maybe_capture()

    physics.on_step = capture
    try:
        yield lambda: recorder.frames_written
    except BaseException:
        recorder.abort()
        raise
    finally:
        physics.on_step = previous
    recorder.close()
