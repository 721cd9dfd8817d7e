"""Atomic result files: a crash or Ctrl-C never leaves half a JSON, CSV or report behind.

Every result file dexmo writes goes through :func:`write_text` (or :func:`atomic_path` for
writers that take a path, such as matplotlib or an MP4 encoder): the content is written to a
temporary file in the same directory and moved over the target with :func:`os.replace`, which
is atomic on POSIX and Windows, so a reader sees the old file or the new one, never a mix.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


def temporary_sibling(target: Path) -> Path:
    """A new, empty temporary file beside ``target``, ending in ``target``'s suffix (so that
    writers that choose a format by suffix still do); move it over ``target`` with
    :func:`os.replace` when it is complete."""
    target = Path(target)
    fd, name = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=f".partial{target.suffix}", dir=target.parent
    )
    os.close(fd)
    # mkstemp makes the file private (0600); a result file gets the mode a plain open() would
    # give it (0666 less the umask), or the mode of the file it replaces
    try:
        mode = target.stat().st_mode & 0o777
    except OSError:
        mode = 0o666 & ~_umask()
    os.chmod(name, mode)
    return Path(name)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class WriteError(OSError):
    """A result file that could not be written (a full disk, a lost permission), naming the
    file: ``str()`` is ``PATH: reason``, e.g. ``out/p.json: No space left on device``."""

    def __init__(self, path: Path, cause: OSError) -> None:
        super().__init__(cause.errno, cause.strerror or str(cause), str(path))
        self.path = Path(path)

    def __str__(self) -> str:
        return f"{self.path}: {self.strerror}"


@contextlib.contextmanager
def atomic_path(target: Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target`` (same suffix); on success move it over
    ``target``, on any exception delete it and leave ``target`` as it was. An :class:`OSError`
    while the file is made or written becomes a :class:`WriteError` naming ``target``."""
    target = Path(target)
    try:
        tmp = temporary_sibling(target)
    except OSError as exc:
        raise WriteError(target, exc) from exc
    try:
        yield tmp
        os.replace(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, WriteError):
            raise
        raise WriteError(target, exc) from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(target: Path, text: str) -> Path:
    """Write ``text`` to ``target`` atomically (module docstring); return ``target``."""
    with atomic_path(Path(target)) as tmp:
        tmp.write_text(text)
    return Path(target)


def probe_writable(directory: Path) -> None:
    """Raise :class:`OSError` unless a byte can be written to a new file in ``directory``: a
    full disk lets an empty file be made, so the probe writes (and then removes) one byte."""
    with tempfile.TemporaryFile(dir=directory, buffering=0) as handle:
        handle.write(b"\0")
