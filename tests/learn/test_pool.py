import os

import pytest

from dexmo.learn.pool import in_fresh_process, process_pool


def _pid_and_square(x: int) -> tuple[int, int]:
    return os.getpid(), x * x


def _fails(name: str) -> None:
    raise FileNotFoundError(f"no such file: {name}")


def test_in_fresh_process_returns_from_another_process():
    pid, square = in_fresh_process(_pid_and_square, 7)
    assert square == 49
    assert pid != os.getpid()


def test_in_fresh_process_raises_the_child_s_error_here():
    with pytest.raises(FileNotFoundError, match="no such file: report.html"):
        in_fresh_process(_fails, "report.html")


def test_process_pool_needs_a_worker():
    with pytest.raises(ValueError, match="workers must be >= 1, got 0"):
        process_pool(0)
