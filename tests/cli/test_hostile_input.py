"""Inputs the CLI accepts must not crash it, and nothing already computed may be lost: reels the
robot cannot stand under, policy files that are not policies, a full disk, an unknown
MUJOCO_GL, SIGTERM, two runs into one directory, an ASCII terminal (issue 33, F1-F9)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from dexmo.cli import app
from dexmo.ubot.params import DEFAULT_PARAMETERS
from tests.cli.helpers import finished_reproduction, flat

runner = CliRunner()
LIMIT = DEFAULT_PARAMETERS.max_standing_reel
DEXMO = [str(Path(sys.executable).with_name("dexmo"))]
"""The console script a user runs (its ``main`` sets up the output streams)."""


def refused(result, code=2):
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    return flat(result.output)


# --- F1: a reel the robot cannot stand under -------------------------------------------------
@pytest.mark.parametrize(
    "command",
    [
        ["walk", "--actions", "3"],
        ["learn", "--plant", "mujoco", "--runs", "1"],
        ["sweep", "--plant", "mujoco", "--runs", "1"],
        ["torques"],
    ],
)
@pytest.mark.parametrize("reel", ["10.5", "12"])
def test_a_reel_the_robot_cannot_stand_under_is_refused_naming_the_limit(command, reel, tmp_path):
    extra = ["--out", str(tmp_path / "s.csv")] if command[0] == "sweep" else []
    text = refused(runner.invoke(app, [*command, "--reel-kg", reel, *extra]))
    assert f"only under a reel of 0 to {LIMIT:g} kg" in text
    assert not (tmp_path / "s.csv").exists()


@pytest.mark.parametrize("reel", ["nan", "19", "-1"])
def test_a_reel_that_is_no_weight_is_refused(reel):
    text = refused(runner.invoke(app, ["walk", "--reel-kg", reel]))
    assert "--reel-kg" in text


def test_the_limit_is_measured_the_robot_stands_at_it_and_not_above(tmp_path):
    from dexmo.knuckle.exceptions import PlantFault
    from dexmo.knuckle.reachability import KnuckleMDP
    from dexmo.plants.mujoco.plant import MuJoCoPlant

    actions = {a.label: a for a in KnuckleMDP().actions}
    plant = MuJoCoPlant(307, reel_kg=LIMIT)  # a seed the limit was not chosen on
    for stance in ("1", "2", "3"):
        plant.reset()
        assert plant.execute(actions[stance]).state[int(stance) - 1] == 1
    # past it (the check lifted), the start is a clear PlantFault, never a ValueError
    lifted = DEFAULT_PARAMETERS.with_changes(max_standing_reel=DEFAULT_PARAMETERS.total_mass)
    for reel in (11.5, 12.0):
        with pytest.raises(PlantFault, match="initial quadruped does not"):
            MuJoCoPlant(0, params=lifted, reel_kg=reel)


def test_the_environment_and_the_factory_refuse_such_a_reel():
    import gymnasium as gym

    import dexmo.envs  # noqa: F401
    from dexmo.plants.mujoco import MuJoCoFactory

    with pytest.raises(ValueError, match=f"0 to {LIMIT:g} kg"):
        gym.make("dexmo/KnuckleWalk-v1", plant="mujoco", reel_kg=15.0)
    with pytest.raises(ValueError, match="reel_kg 11: the robot stands"):
        MuJoCoFactory(reel_kg=11.0)


def test_the_tour_takes_any_reel_below_the_robots_mass():
    text = refused(runner.invoke(app, ["tour", "--reel-kg", "19"]))
    assert "below the robot's 19 kg" in text


# --- F2-F4: policy files --------------------------------------------------------------------
def policy(**changes):
    data = {
        "format": "dexmo-policy/1",
        "task": "forward",
        "plant": "quasistatic",
        "concurrency": True,
        "rules": "stepping",
        "seed": 0,
        "policy": {"10000000000": "4"},
    }
    data.update(changes)
    return json.dumps(data)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (bytes(range(256)) * 8, "not UTF-8 text (byte 0x80 at offset 128)"),
        ("{'tâche': 1}".encode("latin-1"), "not UTF-8 text (byte 0xe2"),
        (b"[" * 200_000 + b"]" * 200_000, "nested too deep"),
        (policy(task="bogus").encode(), "entry 'task' 'bogus' is not a task"),
        (policy(concurrency="yes").encode(), "'concurrency' must be a JSON boolean"),
        (policy(seed=True).encode(), "'seed' must be a JSON integer"),
        (policy(seed=-4).encode(), "'seed' must be >= 0"),
        (policy(rules="sideways").encode(), "entry 'rules': unknown"),
        (policy(plant="").encode(), "entry 'plant' is empty"),
        (policy(policy={}).encode(), "the policy names no state"),
        (policy(policy=[1]).encode(), "'policy' must be an object"),
        (policy(policy={"10000000000": 4}).encode(), "action 4 is not one of"),
        (json.dumps({"format": "dexmo-policy/1"}).encode(), "missing entries: task, plant"),
    ],
)
def test_a_policy_file_that_is_not_a_policy_is_refused(tmp_path, content, message):
    path = tmp_path / "p.json"
    path.write_bytes(content)
    text = refused(runner.invoke(app, ["walk", "--plant", "quasistatic", "--policy", str(path)]))
    assert str(path) in text and message in text


def test_a_policy_read_stops_at_its_size_limit():
    from dexmo.learn.policy_file import MAX_BYTES

    start = time.monotonic()
    result = runner.invoke(app, ["walk", "--plant", "quasistatic", "--policy", "/dev/zero"])
    text = refused(result)
    assert f"larger than the {MAX_BYTES // 1024} KiB a policy file may have" in text
    assert time.monotonic() - start < 10  # read MAX_BYTES + 1, not the endless file


def test_the_text_output_says_how_many_actions_the_policy_did_not_cover(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(policy())  # names only one state
    result = runner.invoke(
        app, ["walk", "--plant", "quasistatic", "--policy", str(path), "--actions", "6"]
    )
    assert result.exit_code in (0, 1), result.output
    assert "policy: 5 of the 6 actions were taken in states the policy does not name" in (
        result.output
    )


# --- F5: a full disk ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("command", "target"),
    [
        (["learn", "--runs", "1", "--save-policy"], "p.json"),
        (["sweep", "--runs", "1", "--out"], "s.csv"),
        (["render", "--out"], "a.png"),
        (["figures", "--out"], "figs"),
        (["tour", "--video"], "t.mp4"),
        (["reproduce", "--out"], "repro"),
    ],
)
def test_a_disk_that_is_full_already_is_refused_before_any_work(small_disk, command, target):
    disk = small_disk(0)  # an empty file can still be made there, a byte not
    text = refused(runner.invoke(app, [*command, str(disk / target)]))
    assert "not writable (No space left on device)" in text
    assert [p.name for p in disk.iterdir() if not p.name.startswith(".filler")] == []


@pytest.fixture
def fills_during(monkeypatch):
    """``fills_during(module, name, fill)``: the disk fills up (``fill()``) as soon as the
    function ``module.name`` has returned: after the checks, before the results are written."""

    def patch(module, name, fill):
        real = getattr(module, name)

        def then_full(*args, **kwargs):
            value = real(*args, **kwargs)
            fill()
            return value

        monkeypatch.setattr(module, name, then_full)

    return patch


def test_learn_prints_its_numbers_before_a_policy_file_fails_on_a_full_disk(
    small_disk, fills_during
):
    import dexmo.learn.runner as runner_module

    disk = small_disk(8)
    fills_during(runner_module, "run_experiments", small_disk)
    result = runner.invoke(
        app, ["learn", "--runs", "1", "--json", "--save-policy", str(disk / "p.json")]
    )
    assert result.exit_code == 1, result.output
    assert json.loads(result.stdout)["convergence_steps"]  # the summary came first
    assert f"error: {disk / 'p.json'}: No space left on device" in result.stderr
    assert [p.name for p in disk.iterdir() if not p.name.startswith(".filler")] == []


def test_a_sweep_that_cannot_write_its_csv_keeps_the_rows_in_its_journal(small_disk):
    disk = small_disk(1)  # room for the journal, not for the CSV beside it
    out = disk / "s.csv"
    result = runner.invoke(app, ["sweep", "--runs", "2", "--out", str(out)])
    assert result.exit_code == 1, result.output
    assert json.loads(result.stdout)["runs_finished"] == 2
    assert f"error: {out}: No space left on device" in result.stderr
    journals = list(disk.glob(".s.csv.*.partial.csv"))
    assert len(journals) == 1 and journals[0].name in result.stderr
    rows = journals[0].read_text().splitlines()
    assert rows[0].startswith("plant,task,seed") and len(rows) == 3
    assert not out.exists()


def test_a_sweep_whose_disk_fills_before_its_first_row_returns_the_rows(small_disk, fills_during):
    import importlib

    sweep_module = importlib.import_module("dexmo.learn.sweep")  # dexmo.learn.sweep: a function
    disk = small_disk(8)
    fills_during(sweep_module, "check_inputs", small_disk)  # full once the checks have passed
    with pytest.raises(sweep_module.SweepWriteError, match="no file holds the rows") as caught:
        sweep_module.sweep("forward", 2, 0, disk / "s.csv")
    assert [row["seed"] for row in caught.value.summary["row_data"]] == [0, 1]
    assert [p.name for p in disk.iterdir() if not p.name.startswith(".filler")] == []


def test_figures_on_a_disk_that_fills_leave_no_empty_directory(small_disk, fills_during):
    import dexmo.report.figures as figures

    disk = small_disk(8)
    fills_during(figures, "learn_all", small_disk)
    result = runner.invoke(app, ["figures", "--out", str(disk / "figs")])
    assert result.exit_code == 1, result.output
    assert "No space left on device" in result.output and "Traceback" not in result.output
    assert not (disk / "figs").exists()


def test_a_walk_whose_video_fails_reports_the_walk_then_the_video(small_disk, fills_during):
    import dexmo.ubot.render as render

    disk = small_disk(8)
    fills_during(render, "VideoRecorder", small_disk)  # the recorder started, then full
    video = disk / "w.mp4"
    result = runner.invoke(app, ["walk", "--actions", "2", "--json", "--video", str(video)])
    if result.exit_code == 3:
        pytest.skip("no OpenGL backend here")
    assert result.exit_code == 1, result.output
    assert len(json.loads(result.stdout)["actions"]) == 2  # the walk is reported
    assert f"error: {video}:" in result.stderr
    assert not video.exists()


# --- F6: an unknown MUJOCO_GL ---------------------------------------------------------------
def run_dexmo(*args, timeout=120, **env):
    return subprocess.run(
        [*DEXMO, *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, **env},
    )


def test_simulations_run_under_any_mujoco_gl_and_rendering_names_the_valid_values(tmp_path):
    model = run_dexmo("model", "--json", MUJOCO_GL="nonsense")
    assert model.returncode == 0, model.stderr
    assert json.loads(model.stdout)["actuated_dof"] == 11
    walk = run_dexmo("walk", "--actions", "2", "--json", MUJOCO_GL="nonsense")
    assert walk.returncode in (0, 1), walk.stderr
    assert len(json.loads(walk.stdout)["actions"]) == 2
    render = run_dexmo("render", "--out", str(tmp_path / "a.png"), MUJOCO_GL="nonsense")
    assert render.returncode == 3, render.stderr
    assert "MUJOCO_GL='nonsense' is not a backend MuJoCo knows" in render.stderr
    assert "egl, osmesa, glx, glfw" in render.stderr and "Traceback" not in render.stderr


def start_dexmo(*args):
    """``dexmo ARGS`` started in the background, its output piped as text."""
    return subprocess.Popen(
        [*DEXMO, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


# --- F7: SIGTERM and SIGHUP -----------------------------------------------------------------
def children(pid):
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        found += [int(c) for c in (task / "children").read_text().split()]
    return found


def gone(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    return state == "Z"  # ended, not yet reaped by its (new) parent


def wait_for(predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return False


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_ends_a_reproduction_like_ctrl_c_and_leaves_nothing(tmp_path, sig):
    out = tmp_path / "repro"
    out.mkdir()
    (out / "results.json").write_text('{"files": ["results.json"]}')
    proc = start_dexmo("reproduce", "--quick", "--out", str(out))
    assert wait_for(lambda: any(p.name.startswith(".dexmo-build.") for p in out.iterdir()))
    time.sleep(1.0)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, stdout + stderr
    assert f"interrupted by {sig.name}" in stdout and "earlier results are kept" in stdout
    assert "interrupted" not in stderr  # said once, by the command that handled it
    assert sorted(p.name for p in out.iterdir()) == ["results.json"]


def test_sigterm_ends_a_sweep_and_its_workers_keeping_finished_rows(tmp_path):
    out = tmp_path / "s.csv"
    proc = start_dexmo("sweep", "--runs", "3", "--steps", "1000000", "--out", str(out))
    assert wait_for(lambda: len(children(proc.pid)) >= 2)
    time.sleep(1.0)  # both workers and the resource tracker started, the runs under way
    workers = children(proc.pid)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 143, stderr
    assert "interrupted before any run finished" in stderr
    assert wait_for(lambda: all(gone(w) for w in workers), timeout=15)  # no run left going
    assert list(tmp_path.iterdir()) == []


def test_sigterm_ends_learning_with_a_message(tmp_path):
    proc = start_dexmo("learn", "--runs", "1", "--steps", "1000000", "--json")
    time.sleep(3.0)
    proc.send_signal(signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 143, stderr
    assert "interrupted: the runs were stopped, nothing was written" in stderr
    assert stdout == "" and "Traceback" not in stderr


def test_builds_that_killed_runs_left_are_removed_at_the_next_start(tmp_path, monkeypatch):
    import dexmo.cli.reproduce_cmd as cmd

    out = tmp_path / "r"
    for stale in (".dexmo-build.r.abc123", ".r.building-x1y2"):
        (out / stale).mkdir(parents=True)
        (out / stale / "tour.mp4").write_bytes(b"partial")
    (out / ".user-notes").mkdir()  # hidden, but not a build: kept

    monkeypatch.setattr(cmd, "run_reproduction", finished_reproduction)
    result = runner.invoke(app, ["reproduce", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "removed 2 unfinished build(s)" in result.output
    assert sorted(p.name for p in out.iterdir()) == [
        ".user-notes",
        "report.html",
        "results.json",
        "results.md",
    ]


# --- F8: two runs into one directory --------------------------------------------------------
def test_a_second_reproduction_into_the_same_directory_refuses(tmp_path, monkeypatch):
    import dexmo.cli.reproduce_cmd as cmd

    out = tmp_path / "r"
    out.mkdir()

    def never(*_args, **_kwargs):
        raise AssertionError("the second run started")

    monkeypatch.setattr(cmd, "run_reproduction", never)
    with cmd.output_lock(out):
        text = refused(runner.invoke(app, ["reproduce", "--out", str(out)]))
    assert f"another dexmo reproduce is writing there (pid {os.getpid()}" in text
    assert list(out.iterdir()) == []  # the holder removed its lock; the refused run wrote nothing


def test_a_killed_run_releases_its_lock(tmp_path):
    import dexmo.cli.reproduce_cmd as cmd

    out = tmp_path / "r"
    out.mkdir()
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from pathlib import Path; import dexmo.cli.reproduce_cmd as c\n"
            "with c.output_lock(Path(sys.argv[1])):\n print('held', flush=True); time.sleep(60)",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert holder.stdout.readline().strip() == "held"
    with pytest.raises(typer.Exit), cmd.output_lock(out):
        pass
    holder.kill()
    holder.wait()
    with cmd.output_lock(out):  # the kernel let go of a killed holder's lock
        assert (out / cmd.LOCK_NAME).read_text().startswith(f"pid {os.getpid()}")


# --- F9 and smaller cases -------------------------------------------------------------------
@pytest.mark.parametrize(
    "command", [["learn", "--help"], ["demo", "--help"], ["demo", "pushup", "--help"]]
)
def test_help_prints_under_an_ascii_terminal(command):
    done = run_dexmo(*command, PYTHONIOENCODING="ascii", COLUMNS="200")
    assert done.returncode == 0, done.stderr
    assert "UnicodeEncodeError" not in done.stderr
    if command == ["demo", "pushup", "--help"]:
        assert "c(eps2^2) <| c(eps1^2)" in done.stdout  # the subject-to operator, in ASCII


@pytest.mark.parametrize("command", [["learn"], ["sweep"]])
@pytest.mark.parametrize("steps", [str(10**23), "1000001"])
def test_step_counts_beyond_the_bound_are_refused(command, steps):
    text = refused(runner.invoke(app, [*command, "--steps", steps]))
    assert "Invalid value for '--steps'" in text and "1000000" in text


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"plant": None}, TypeError, "plant must be 'quasistatic' or 'mujoco'"),
        ({"plant": 42}, TypeError, "got 42"),
        ({"concurrency": "no"}, TypeError, "concurrency must be True or False, got 'no'"),
        ({"task": 3}, TypeError, "task must be a string"),
        ({"reel_kg": "5"}, TypeError, "reel_kg must be a number"),
        ({"reel_kg": float("nan")}, ValueError, "reel_kg must be finite"),
    ],
)
def test_environment_arguments_are_checked_by_type(kwargs, error, message):
    import gymnasium as gym

    import dexmo.envs  # noqa: F401

    with pytest.raises(error, match=message):
        gym.make("dexmo/KnuckleWalk-v1", **kwargs)


def test_a_render_mode_that_is_not_a_string_is_named():
    from dexmo.envs.knuckle_walk import KnuckleWalkEnv

    with pytest.raises(TypeError, match="render_mode must be a string or None, got 1"):
        KnuckleWalkEnv(render_mode=1)  # type: ignore[arg-type]


def test_a_signal_that_lands_in_an_import_is_still_an_interruption():
    from dexmo.cli.paths import Terminated, interrupted_exit_code, interruption

    try:
        try:
            raise Terminated(signal.SIGTERM)
        except Terminated as exc:
            raise ImportError("initialization failed") from exc  # what a C extension does
    except ImportError as wrapped:
        stop = interruption(wrapped)
    assert isinstance(stop, Terminated) and interrupted_exit_code(stop) == 143
    assert interruption(ValueError("no signal")) is None


def test_a_handled_interruption_is_reported_once_and_an_unhandled_one_by_name(tmp_path):
    from dexmo.cli.paths import interruption

    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise RuntimeError("handled") from None
    except RuntimeError as handled:
        assert interruption(handled) is None
    # a walk has no interrupt handling of its own: SIGTERM ends it with 143 and one message
    proc = start_dexmo("walk", "--actions", "10000", "--json")
    time.sleep(4.0)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 143, stderr
    assert stderr.count("interrupted by SIGTERM") == 1 and "Traceback" not in stderr


def test_torques_print_their_numbers_before_the_files_fail(small_disk, fills_during):
    import dexmo.analysis.gait as gait

    disk = small_disk(8)
    fills_during(gait, "analyze_gait", small_disk)
    result = runner.invoke(app, ["torques", "--cycles", "2", "--json", "--out", str(disk / "t")])
    assert result.exit_code == 1, result.output
    assert json.loads(result.stdout)["cycles"] == 2
    assert f"error: {disk / 't' / 'torques.json'}: No space left on device" in result.stderr
