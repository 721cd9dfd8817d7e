import imageio.v2 as imageio
import numpy as np
import pytest

from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose
from dexmo.ubot.render import RenderingUnavailable, VideoRecorder, render_png


def test_png_shows_the_robot(tmp_path):
    physics = UBotPhysics()
    pose(physics, "quadruped")
    try:
        path = render_png(physics, tmp_path / "q.png", width=160, height=120)
    except RenderingUnavailable as exc:  # the message itself is the feature under test
        assert "MUJOCO_GL" in str(exc)
        pytest.skip(str(exc))
    image = imageio.imread(path)
    assert image.shape == (120, 160, 3)
    assert image.std() > 10  # not a blank frame


def test_mp4_has_the_frames(tmp_path):
    physics = UBotPhysics()
    pose(physics, "quadruped")
    try:
        video = VideoRecorder(physics, fps=20, width=96, height=64)
    except RenderingUnavailable as exc:
        pytest.skip(str(exc))
    for _ in range(250):  # 0.5 s
        video.maybe_capture()
        physics.step()
    path = video.save(tmp_path / "q.mp4")
    assert len(video.frames) == 10
    assert path.stat().st_size > 1000
    assert np.asarray(video.frames[0]).shape == (64, 96, 3)
