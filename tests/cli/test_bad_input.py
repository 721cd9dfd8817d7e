"""Bad input gets a clear message and exit 2 before any work starts, with no traceback."""

import pytest
from typer.testing import CliRunner

from dexmo.cli import app
from tests.cli.helpers import finished_reproduction, flat

runner = CliRunner()


@pytest.mark.parametrize(
    "command",
    [
        ["learn"],
        ["tour"],
        ["model"],
        ["figures"],
        ["reproduce"],
        ["sweep"],
    ],
)
def test_a_negative_seed_is_refused_before_any_work(command, tmp_path):
    out = tmp_path / "rows.csv"
    extra = ["--out", str(out)] if command == ["sweep"] else []
    result = runner.invoke(app, [*command, "--seed", "-1", *extra])
    assert result.exit_code == 2, result.output
    text = flat(result.output)
    assert "Invalid value for '--seed'" in text
    # the bound in typer's words (< 0.29: "x>=0"; from 0.29, through pydantic: "greater than ...")
    assert "x>=0" in text or "greater than or equal to 0" in text
    assert "Traceback" not in result.output
    assert not out.exists()  # sweep wrote no header-only CSV


@pytest.mark.parametrize("command", [["learn"], ["sweep"]])
@pytest.mark.parametrize("runs", ["-3", "0", str(10**23)])
def test_run_counts_out_of_range_are_refused(command, runs):
    result = runner.invoke(app, [*command, "--runs", runs])
    assert result.exit_code == 2, result.output
    text = flat(result.output)
    assert "Invalid value for '--runs'" in text
    assert "0/-3" not in text and "Traceback" not in result.output


@pytest.fixture
def read_only_dir(tmp_path):
    """A directory this process cannot write into: mode 0500, or sysfs for root (CI runs as
    root, which a mode does not stop)."""
    import os
    from pathlib import Path

    if os.geteuid() == 0:
        yield Path("/sys")
        return
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    yield d
    d.chmod(0o700)


def no_traceback(result):
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    return flat(result.output)


@pytest.mark.parametrize(
    ("name", "message"),
    [("picture", "must end in .png"), ("dir", "is a directory"), ("x.jpg", "must end in .png")],
)
def test_render_out_is_checked(tmp_path, name, message):
    (tmp_path / "dir").mkdir()
    result = runner.invoke(app, ["render", "--out", str(tmp_path / name)])
    assert message in no_traceback(result)
    assert not (tmp_path / name).is_file()


def test_render_into_a_file_in_the_way(tmp_path):
    (tmp_path / "blocker").write_text("")
    result = runner.invoke(app, ["render", "--out", str(tmp_path / "blocker" / "a.png")])
    assert "a file is in the way" in no_traceback(result)


@pytest.mark.parametrize(
    ("command", "option", "name"),
    [
        (["render"], "--out", "a.png"),
        (["tour"], "--video", "a.mp4"),
        (["figures"], "--out", "figs"),
        (["reproduce"], "--out", "repro"),
        (["sweep", "--runs", "1"], "--out", "a.csv"),
    ],
)
def test_a_read_only_directory_is_refused(read_only_dir, command, option, name):
    result = runner.invoke(app, [*command, option, str(read_only_dir / name)])
    text = no_traceback(result)
    assert "not writable" in text or "Permission denied" in text


def test_render_camera_and_size_are_checked(tmp_path):
    out = str(tmp_path / "a.png")
    text = no_traceback(runner.invoke(app, ["render", "--out", out, "--camera", "top"]))
    assert "unknown camera 'top'; the model has:" in text and "side" in text
    text = no_traceback(runner.invoke(app, ["render", "--out", out, "--width", "100000"]))
    assert "offscreen framebuffer (1280 x 720" in text and "OpenGL" not in text


@pytest.mark.parametrize(
    ("name", "message"), [("movie", "must end in .mp4"), ("dir", "is a directory")]
)
def test_tour_video_is_checked_before_any_simulation(tmp_path, name, message, monkeypatch):
    import dexmo.posture.tour as tour
    import dexmo.posture.tour_video as tour_video

    def never(*_args, **_kwargs):
        raise AssertionError("the tour ran before the output path was checked")

    monkeypatch.setattr(tour, "run_tour", never)
    monkeypatch.setattr(tour_video, "record_tour", never)
    (tmp_path / "dir").mkdir()
    result = runner.invoke(app, ["tour", "--video", str(tmp_path / name)])
    assert message in no_traceback(result)


def test_figures_out_must_be_a_directory(tmp_path):
    blocker = tmp_path / "f.txt"
    blocker.write_text("keep me")
    result = runner.invoke(app, ["figures", "--out", str(blocker)])
    assert "is a file; give a directory" in no_traceback(result)
    assert blocker.read_text() == "keep me"


def test_sweep_out_a_directory(tmp_path):
    result = runner.invoke(app, ["sweep", "--out", str(tmp_path), "--runs", "1"])
    assert "is a directory" in no_traceback(result)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e308", "2"])
def test_pushup_reference_must_be_a_tilt(value):
    result = runner.invoke(app, ["demo", "pushup", "--theta1-ref", value])
    assert "is not a body tilt" in no_traceback(result)


def test_reproduce_interrupted_leaves_the_earlier_run_alone(tmp_path, monkeypatch):
    import dexmo.cli.reproduce_cmd as cmd

    out = tmp_path / "repro"
    out.mkdir()
    (out / "results.json").write_text('{"files": ["report.html", "results.json"]}')
    (out / "report.html").write_text("earlier report")

    def interrupted(build, **_kwargs):
        (build / "fig8_gait_comparison.png").write_bytes(b"new figure")
        raise KeyboardInterrupt

    monkeypatch.setattr(cmd, "run_reproduction", interrupted)
    result = runner.invoke(app, ["reproduce", "--out", str(out)])
    assert result.exit_code == 130
    assert "interrupted" in result.output and "earlier results are kept" in result.output
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "results.json"]
    assert (out / "report.html").read_text() == "earlier report"


def test_reproduce_replaces_the_earlier_run_whole(tmp_path, monkeypatch):
    import json

    import dexmo.cli.reproduce_cmd as cmd

    out = tmp_path / "repro"
    out.mkdir()
    (out / "results.json").write_text('{"files": ["tour.mp4", "results.json"]}')
    (out / "tour.mp4").write_bytes(b"old video")
    (out / "notes.txt").write_text("the user's own file")

    monkeypatch.setattr(cmd, "run_reproduction", finished_reproduction)
    result = runner.invoke(app, ["reproduce", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == [
        "notes.txt",
        "report.html",
        "results.json",
        "results.md",
    ]
    assert json.loads((out / "results.json").read_text())["files"] == [
        "report.html",
        "results.md",
        "results.json",
    ]
    assert (out / "results.md").read_text().startswith("# Reproduction results")


def test_reproduce_out_a_file(tmp_path):
    target = tmp_path / "r"
    target.write_text("")
    assert "is a file" in no_traceback(runner.invoke(app, ["reproduce", "--out", str(target)]))


def test_sweep_on_an_address_that_is_not_ray_fails_within_seconds(tmp_path, not_ray_address):
    import time

    out = tmp_path / "s.csv"
    out.write_text("earlier rows\n")
    start = time.monotonic()
    result = runner.invoke(
        app, ["sweep", "--backend", "ray", "--address", not_ray_address, "--out", str(out)]
    )
    assert time.monotonic() - start < 20  # the probe gives up after 10 s
    text = no_traceback(result)
    assert f"Ray address {not_ray_address}" in text
    assert out.read_text() == "earlier rows\n"  # nothing lost


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--backend", "slurm"], "unknown backend 'slurm'"),
        (["--address", "10.0.0.1:6379"], "--address 10.0.0.1:6379 needs --backend ray"),
        (["--backend", "ray", "--address", "127.0.0.1:1"], "Ray address 127.0.0.1:1 does not"),
    ],
)
def test_reproduce_backend_is_checked_before_any_work(tmp_path, monkeypatch, args, message):
    import dexmo.cli.reproduce_cmd as cmd

    def never(*_args, **_kwargs):
        raise AssertionError("the reproduction started")

    monkeypatch.setattr(cmd, "run_reproduction", never)
    if "ray" in args:
        pytest.importorskip("ray")
    result = runner.invoke(app, ["reproduce", "--out", str(tmp_path / "r"), *args])
    assert result.exit_code == 2
    assert message in no_traceback(result)
