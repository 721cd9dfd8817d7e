"""The ``dexmo`` command (typer). Each sub-command lives in its own module.

:func:`main` (the console script) answers ``dexmo --version`` before it imports typer and rich,
which are most of the command's start-up; :data:`app` is imported on first use."""

from __future__ import annotations

import importlib
import sys
from typing import Any

__all__ = ["app", "main", "writable_in_any_encoding"]


def main() -> None:
    """Entry point of the ``dexmo`` console script."""
    if sys.argv[1:] == ["--version"]:
        from dexmo import __version__

        print(f"dexmo {__version__}")
        return
    writable_in_any_encoding(sys.stdout, sys.stderr)
    _load().main()


ASCII_SPELLINGS = {
    "◁": "<|",
    "…": "...",
    "±": "+/-",
    "≤": "<=",
    "≥": ">=",
    "≈": "~",
    "×": "x",
    "→": "->",
    "—": "--",
    "–": "-",
    "°": " deg",
}
"""How the help and output spell, in a terminal that cannot show them, the characters dexmo
prints (the subject-to operator ◁ of Sec. II first); other letters lose their accents (φ, σ,
τ and the rest become ``?``)."""


def _spell_in_ascii(error: UnicodeError) -> tuple[str, int]:
    import unicodedata

    if not isinstance(error, UnicodeEncodeError):
        raise error
    text = error.object[error.start : error.end]
    spelled = "".join(
        ASCII_SPELLINGS.get(ch)
        or unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode()
        or "?"
        for ch in text
    )
    return spelled, error.end


def writable_in_any_encoding(*streams: Any) -> None:
    """Let ``streams`` print any text in whatever encoding they have (``PYTHONIOENCODING=ascii``,
    a Latin-1 terminal): a character the encoding lacks is spelled in ASCII
    (:data:`ASCII_SPELLINGS`) instead of raising :class:`UnicodeEncodeError`."""
    import codecs

    try:
        codecs.lookup_error("dexmo-ascii")
    except LookupError:
        codecs.register_error("dexmo-ascii", _spell_in_ascii)
    for stream in streams:
        encoding = getattr(stream, "encoding", None) or "ascii"
        if hasattr(stream, "reconfigure") and not _encodes(encoding, "◁…±"):
            stream.reconfigure(errors="dexmo-ascii")


def _encodes(encoding: str, text: str) -> bool:
    try:
        text.encode(encoding)
    except (UnicodeEncodeError, LookupError):
        return False
    return True


def _load() -> Any:
    """Import the typer app's module (:mod:`dexmo.cli.root`)."""
    return importlib.import_module("dexmo.cli.root")


def __getattr__(name: str) -> Any:
    if name == "app":
        return _load().app
    raise AttributeError(f"module 'dexmo.cli' has no attribute {name!r}")
