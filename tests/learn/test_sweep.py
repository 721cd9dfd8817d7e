import json

import pytest

from dexmo.learn.sweep import SweepError, SweepInterrupted, check_ray_address, read_rows, sweep


def test_local_rows_are_one_per_seed_in_order(tmp_path):
    out = tmp_path / "s.csv"
    summary = sweep("forward", 3, 7, out, backend="local", workers=2)
    rows = read_rows(out)
    assert [int(r["seed"]) for r in rows] == [7, 8, 9]
    assert summary["runs_finished"] == 3
    assert (
        json.loads((tmp_path / "s.csv.summary.json").read_text())["paper_mean_convergence_steps"]
        == 282.1
    )


def test_ray_and_local_give_identical_rows(tmp_path):
    pytest.importorskip("ray")
    sweep("rotate", 3, 0, tmp_path / "local.csv", backend="local", workers=2)
    sweep("rotate", 3, 0, tmp_path / "ray.csv", backend="ray", workers=2)
    assert read_rows(tmp_path / "local.csv") == read_rows(tmp_path / "ray.csv")


def test_ctrl_c_keeps_the_finished_rows(tmp_path):
    out = tmp_path / "s.csv"
    seen = []

    def interrupt(row):
        seen.append(row)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterrupted, match="after 2 of 6"):
        sweep("forward", 6, 0, out, backend="local", workers=1, on_row=interrupt)
    assert len(read_rows(out)) == 2
    assert json.loads((tmp_path / "s.csv.summary.json").read_text())["runs_finished"] == 2


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"task": "fly"}, "unknown task"), ({"backend": "spark"}, "unknown backend")],
)
def test_bad_input(tmp_path, kwargs, message):
    args = {"task": "forward", "backend": "local"} | kwargs
    with pytest.raises(SweepError, match=message):
        sweep(args["task"], 2, 0, tmp_path / "s.csv", backend=args["backend"])


def test_unwritable_output(tmp_path):
    with pytest.raises(SweepError, match="does not exist"):
        sweep("forward", 2, 0, tmp_path / "missing" / "s.csv")


def test_ray_address_that_does_not_answer():
    with pytest.raises(SweepError, match="does not answer"):
        check_ray_address("127.0.0.1:1")
    with pytest.raises(SweepError, match="host:port"):
        check_ray_address("nonsense")


def test_a_failed_sweep_never_truncates_an_earlier_result(tmp_path, monkeypatch):
    import importlib

    sweep_module = importlib.import_module("dexmo.learn.sweep")

    out = tmp_path / "s.csv"
    out.write_text("earlier,results\n1,2\n")

    def broken(_specs, _workers):
        raise RuntimeError("backend died")
        yield  # pragma: no cover

    monkeypatch.setattr(sweep_module, "_local", broken)
    with pytest.raises(RuntimeError, match="backend died"):
        sweep("forward", 3, 0, out)
    assert out.read_text() == "earlier,results\n1,2\n"
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]  # no partial file left behind


def test_an_output_that_is_a_directory_is_refused(tmp_path):
    with pytest.raises(SweepError, match="is a directory"):
        sweep("forward", 2, 0, tmp_path)


def test_a_server_that_is_not_ray_fails_fast(not_ray_address):
    import time

    start = time.monotonic()
    with pytest.raises(SweepError, match=f"Ray address {not_ray_address}"):
        check_ray_address(not_ray_address)
    assert time.monotonic() - start < 15
