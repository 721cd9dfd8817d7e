"""Open a page in headless Chromium: its rendered DOM, its console messages and a screenshot.

Uses Debian's ``chromium`` binary (``apt-get install chromium``); ``.ci/run`` installs it.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

CHROMIUM_CANDIDATES = ("chromium", "chromium-browser", "google-chrome")
CONSOLE = re.compile(r":CONSOLE(?:\(\d+\))?:?\d*\]\s*(.*)")


class BrowserUnavailable(RuntimeError):
    """No Chromium binary on PATH."""


@dataclass(frozen=True)
class PageCheck:
    dom: str
    console: list[str]
    screenshot: Path


def chromium() -> str:
    for name in CHROMIUM_CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    raise BrowserUnavailable("no Chromium found: apt-get install chromium")


def inspect_page(
    page: Path, screenshot: Path, width: int = 1200, height: int = 2400, timeout_s: float = 120.0
) -> PageCheck:
    """Load ``page`` headless; return the DOM after scripts ran, console lines and a screenshot."""
    base = [
        chromium(),
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
        f"--window-size={width},{height}",
    ]
    url = page.resolve().as_uri()
    dom = subprocess.run(
        [*base, "--dump-dom", url], capture_output=True, text=True, timeout=timeout_s, check=True
    )
    shot = subprocess.run(
        [*base, f"--screenshot={screenshot}", url],
        capture_output=True,
        text=True,
        timeout=timeout_s,
        check=True,
    )
    console = [
        m.group(1)
        for line in (dom.stderr + shot.stderr).splitlines()
        if (m := CONSOLE.search(line))
    ]
    return PageCheck(dom.stdout, console, screenshot)
