"""Shared test settings."""

import os
import pathlib
import socket
import threading

import pytest
from hypothesis import settings

os.environ.setdefault("MUJOCO_GL", "egl")
# the learners' yardstick (dexmo.learn.optimum) is computed once per code version and shared by
# the test workers, without touching the user's ~/.cache
os.environ.setdefault(
    "DEXMO_CACHE_DIR",
    str(pathlib.Path(__file__).resolve().parent.parent / ".pytest_cache" / "dexmo"),
)

settings.register_profile("ci", max_examples=60, deadline=None, derandomize=True)
settings.register_profile("dev", max_examples=100, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


@pytest.fixture
def not_ray_address():
    """``host:port`` of a loopback server that answers every connection with an HTTP reply:
    it accepts TCP like a Ray head but is not one."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    server.settimeout(0.2)
    stop = threading.Event()

    def answer() -> None:
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            conn.sendall(b"HTTP/1.0 200 OK\r\n\r\nnot ray\r\n")
            conn.close()

    thread = threading.Thread(target=answer, daemon=True)
    thread.start()
    yield f"127.0.0.1:{server.getsockname()[1]}"
    stop.set()
    thread.join()
    server.close()


@pytest.fixture
def small_disk(tmp_path):
    """``fill(free_pages)``: a 64 KiB tmpfs mounted in ``tmp_path``, filled until at most
    ``free_pages`` 4 KiB pages are left (0: a full disk, where making an empty file still
    succeeds but writing any byte fails with ENOSPC). Needs root (CI runs as root); skipped
    where mounting is not allowed."""
    import subprocess

    mount = tmp_path / "small"
    mount.mkdir()
    made = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)], capture_output=True
    )
    if made.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here: {made.stderr.decode().strip()}")

    def fill(free_pages: int = 0):
        pages = []
        while True:
            page = mount / f".filler-{len(pages)}"
            try:
                page.write_bytes(b"\0" * 4096)
            except OSError:
                page.unlink(missing_ok=True)
                break
            pages.append(page)
        for page in pages[:free_pages]:
            page.unlink()
        return mount

    yield fill
    subprocess.run(["umount", "-l", str(mount)], check=False)
