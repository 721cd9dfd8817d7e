"""Atomic result files (dexmo.atomic)."""

import os

import pytest

from dexmo import atomic


def test_a_new_file_gets_the_mode_a_plain_open_would_give(tmp_path):
    mask = os.umask(0o022)
    try:
        path = atomic.write_text(tmp_path / "r.json", "{}")
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644
    assert path.read_text() == "{}"


def test_a_replaced_file_keeps_its_mode(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("old")
    path.chmod(0o640)
    atomic.write_text(path, "new")
    assert path.stat().st_mode & 0o777 == 0o640 and path.read_text() == "new"


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "r.txt"
    path.write_text("old")
    with pytest.raises(RuntimeError), atomic.atomic_path(path) as tmp:
        tmp.write_text("half")
        raise RuntimeError("crash")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.txt"]


def test_a_write_that_fails_names_the_target_and_keeps_the_old_file(tmp_path, monkeypatch):
    import errno

    path = tmp_path / "r.json"
    path.write_text("old")

    def full(*_args, **_kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(atomic.WriteError) as caught:
        atomic.write_text(path, "new")
    assert str(caught.value) == f"{path}: No space left on device"
    assert caught.value.errno == errno.ENOSPC and caught.value.path == path
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.json"]


def test_other_exceptions_pass_through_unchanged(tmp_path):
    with pytest.raises(KeyError), atomic.atomic_path(tmp_path / "r.txt"):
        raise KeyError("not a write")
    assert list(tmp_path.iterdir()) == []
