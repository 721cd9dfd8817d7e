"""Recording the postural tour: an MP4 streamed frame by frame, and a Fig. 5 style strip."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dexmo.posture.tour import run_tour, tour_summary
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.terrain import FLAT, Terrain


def record_tour(
    seed: int,
    video: Path,
    fps: int = 25,
    strip: Path | None = None,
    strip_frames: int = 6,
    reel_kg: float = 0.0,
    randomize: float = 0.0,
    terrain: Terrain = FLAT,
) -> dict[str, Any]:
    """Run the tour while recording an MP4 (and, optionally, a Fig. 5 style strip of frames).
    A file that cannot be written (a full disk) leaves its target as it was and is named in the
    summary's ``write_error``; the tour's numbers are kept."""
    import imageio.v2 as imageio

    from dexmo.atomic import WriteError, atomic_path
    from dexmo.ubot.render import VideoRecorder

    recorder: dict[str, VideoRecorder] = {}

    def capture(physics: UBotPhysics) -> None:
        if "r" not in recorder:
            recorder["r"] = VideoRecorder(
                physics, video, fps=fps, camera="track", width=480, height=360
            )
        recorder["r"].maybe_capture()

    try:
        summary = tour_summary(
            run_tour(seed, on_step=capture, reel_kg=reel_kg, randomize=randomize, terrain=terrain)
        )
    except BaseException:
        if "r" in recorder:
            recorder["r"].abort()
        raise
    if "r" in recorder:
        thumbnails = recorder["r"].thumbnails
        try:
            if strip is not None and thumbnails:
                picks = np.linspace(0, len(thumbnails) - 1, strip_frames).round().astype(int)
                with atomic_path(strip) as tmp:
                    imageio.imwrite(tmp, np.concatenate([thumbnails[i] for i in picks], axis=1))
            recorder["r"].close()
        except WriteError as exc:  # the tour ran: keep its numbers, say what was not written
            recorder["r"].abort()
            summary["write_error"] = str(exc)
    return summary
