"""How the report's figures are saved, so that their text can be read on a phone.

:func:`save_figure` records in the file the size of its smallest text at the image's natural
size (``min_text_px``, CSS pixels: a PNG's pixels, an SVG's points at 96 px per inch), which
:func:`min_text_px` reads back. The report (:mod:`dexmo.report.html`) uses it to give each
figure, on a narrow screen, the width at which that text is at least :data:`READABLE_TEXT_PX`
(the figure then scrolls sideways in its box), and its page script measures what the browser
shows.
"""

from __future__ import annotations

import re
import struct
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from dexmo.atomic import atomic_path  # noqa: E402

FIGURE_DPI = 100
"""Pixels per inch of the report's PNG figures."""

READABLE_TEXT_PX = 9.0
"""The smallest text (CSS px) a figure may show on a phone: about the size of a phone's
smallest system captions."""

_KEY = "dexmo-min-text-px"
_SVG_PX_PER_PT = 96.0 / 72.0


def smallest_text_pt(fig: Figure) -> float:
    """The font size (pt) of the smallest visible, non-empty text in ``fig``."""
    sizes = [
        float(t.get_fontsize())
        for t in fig.findobj(Text)
        if isinstance(t, Text) and t.get_visible() and t.get_text().strip()
    ]
    if not sizes:
        raise ValueError("the figure has no text")
    return min(sizes)


def save_figure(fig: Figure, path: Path, dpi: int = FIGURE_DPI) -> Path:
    """Save ``fig`` to ``path`` (PNG or SVG, by suffix) atomically, with its smallest text's
    size at natural size recorded in the file (module docstring); close ``fig``."""
    path = Path(path)
    pt = smallest_text_pt(fig)
    if path.suffix == ".svg":
        metadata = {"Description": f"{_KEY}={pt * _SVG_PX_PER_PT:.2f}"}
    else:
        metadata = {_KEY: f"{pt * dpi / 72.0:.2f}"}
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, metadata=metadata)
    finally:
        plt.close(fig)
    return path


def min_text_px(path: Path) -> float | None:
    """The smallest text's size that :func:`save_figure` recorded in ``path``, or None."""
    data = Path(path).read_bytes()
    if path.suffix == ".svg":
        found = re.search(rf"{_KEY}=([0-9.]+)".encode(), data)
        return float(found.group(1)) if found else None
    for kind, body in _png_chunks(data):
        if kind == b"tEXt" and body.startswith(_KEY.encode() + b"\0"):
            return float(body.split(b"\0", 1)[1])
    return None


def natural_width_px(path: Path) -> float:
    """The width (CSS px) a browser gives ``path`` at its natural size."""
    data = Path(path).read_bytes()
    if path.suffix == ".svg":
        found = re.search(rb'<svg[^>]*\swidth="([0-9.]+)(pt|px)?"', data)
        if found is None:
            raise ValueError(f"{path}: no width on its <svg> element")
        value = float(found.group(1))
        return value * _SVG_PX_PER_PT if found.group(2) == b"pt" else value
    for kind, body in _png_chunks(data):
        if kind == b"IHDR":
            return float(struct.unpack(">I", body[:4])[0])
    raise ValueError(f"{path}: not a PNG (no IHDR chunk)")


def _png_chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        return []
    chunks, offset = [], 8
    while offset + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[offset : offset + 8])
        chunks.append((kind, data[offset + 8 : offset + 8 + length]))
        if kind == b"IEND":
            break
        offset += 12 + length
    return chunks
