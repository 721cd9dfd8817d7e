import imageio.v2 as imageio
import numpy as np
import pytest

from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose
from dexmo.ubot.render import (
    Camera,
    RenderingUnavailable,
    RenderRequestError,
    VideoRecorder,
    render_png,
)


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
        video = VideoRecorder(physics, tmp_path / "q.mp4", fps=20, width=96, height=64)
    except RenderingUnavailable as exc:
        pytest.skip(str(exc))
    for _ in range(250):  # 0.5 s
        video.maybe_capture()
        physics.step()
    assert not (tmp_path / "q.mp4").exists()  # streamed into a temporary file until closed
    path = video.close()
    assert video.frames_written == 10
    assert path.stat().st_size > 1000
    reader = imageio.get_reader(path)
    assert reader.count_frames() == 10
    assert np.asarray(reader.get_data(0)).shape == (64, 96, 3)
    assert video.thumbnails[0].shape == (32, 48, 3)
    assert [p.name for p in tmp_path.iterdir()] == ["q.mp4"]


def _recorder_over_an_earlier_file(physics, target):
    """A small recorder of ``physics`` aimed at ``target``, which holds an earlier run's bytes
    (skips without rendering)."""
    target.write_bytes(b"earlier run")
    try:
        return VideoRecorder(physics, target, fps=20, width=96, height=64)
    except RenderingUnavailable as exc:
        pytest.skip(str(exc))


def test_an_aborted_video_leaves_an_earlier_file_alone(tmp_path):
    physics = UBotPhysics()
    target = tmp_path / "old.mp4"
    video = _recorder_over_an_earlier_file(physics, target)
    video.maybe_capture()
    video.abort()
    assert target.read_bytes() == b"earlier run"
    assert [p.name for p in tmp_path.iterdir()] == ["old.mp4"]


@pytest.mark.parametrize(
    ("camera", "width", "height", "message"),
    [
        ("top", 64, 48, "unknown camera 'top'; the model has: "),
        ("side", 100000, 48, "does not fit the model's offscreen framebuffer (1280 x 720"),
    ],
)
def test_bad_render_requests_say_what_is_wrong(camera, width, height, message):
    with pytest.raises(RenderRequestError) as err:
        Camera(UBotPhysics(), camera, width, height)
    assert message in str(err.value)


def test_a_video_cut_short_is_not_taken_for_a_whole_one(tmp_path):
    from dexmo.ubot.render import _complete_mp4

    physics = UBotPhysics()
    try:
        video = VideoRecorder(physics, tmp_path / "v.mp4", fps=20, width=96, height=64)
    except RenderingUnavailable as exc:
        pytest.skip(str(exc))
    for _ in range(100):
        video.maybe_capture()
        physics.step()
    path = video.close()
    assert _complete_mp4(path)
    data = path.read_bytes()
    for cut in (len(data) - 1, len(data) // 2, 7):
        (tmp_path / "cut.mp4").write_bytes(data[:cut])
        assert not _complete_mp4(tmp_path / "cut.mp4"), cut


def test_a_frame_the_encoder_cannot_write_stops_the_recording_and_close_names_the_file(
    tmp_path, monkeypatch
):
    import errno

    from dexmo.atomic import WriteError

    physics = UBotPhysics()
    target = tmp_path / "v.mp4"
    video = _recorder_over_an_earlier_file(physics, target)

    def full(_frame):
        raise OSError(errno.ENOSPC, "No space left on device\n\nFFMPEG COMMAND: ...")

    monkeypatch.setattr(video._writer, "append_data", full)
    for _ in range(50):
        video.maybe_capture()  # the run goes on: no exception here
        physics.step()
    assert video.frames_written == 0 and isinstance(video.error, WriteError)
    with pytest.raises(WriteError, match=r"v\.mp4: No space left on device$"):
        video.close()
    assert target.read_bytes() == b"earlier run"
    assert [p.name for p in tmp_path.iterdir()] == ["v.mp4"]
