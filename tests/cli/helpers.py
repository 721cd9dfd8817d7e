"""What the CLI tests share."""

from pathlib import Path
from typing import Any


def flat(output: str) -> str:
    """The output with rich's box drawing and line wrapping removed."""
    return " ".join(output.replace("│", " ").replace("╭", " ").replace("╰", " ").split())


def finished_reproduction(build: Path, **_kwargs: Any) -> dict[str, Any]:
    """A stand-in for ``run_reproduction`` that writes one report and returns at once."""
    (build / "report.html").write_text("new report")
    return {"seed": 0}
