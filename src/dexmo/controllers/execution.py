"""One loop runs every stage of every action, on both plants (Sec. II; issue 30).

An action's stages come from :func:`dexmo.controllers.actions.action_plan`: its stabilizer, its
raise, its motions (concurrently), its place, each subject to the active stance. A plant runs a
stage by handing :func:`run_stage` a :class:`StageLoop`, the stage's controllers over the
plant's own context. The loop is written here once:

1. **read and update** (:meth:`StageLoop.update`): read the context, step the stage's
   controllers and their predicates; the stage ends if its predicate has converged or a
   stopping condition of the stage holds (a motion's tripod edge, an arm at the edge of its
   workspace, a timeout measured in the plant's own time);
2. **apply** (:meth:`StageLoop.apply`): send the update for one control period (MuJoCo: the
   servo references and that many physics steps; quasi-static: the geometric step); a fault
   (a near-fall) ends the stage;

until it ends or ``max_periods`` pass (:attr:`StageEnd.kind` ``"timed_out"``). What a plant does
with the end (a fault raised, a bit left 0, a phase reported) is the plant's.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal, Protocol

StageEndKind = Literal["converged", "stopped", "timed_out", "fault"]


@dataclass(frozen=True)
class StageEnd:
    """Why a stage ended, and after how many control periods were applied."""

    kind: StageEndKind
    why: str = ""
    periods: int = 0

    @property
    def converged(self) -> bool:
        return self.kind == "converged"


def converged(why: str = "") -> StageEnd:
    """The stage's predicate has converged."""
    return StageEnd("converged", why)


def stopped(why: str) -> StageEnd:
    """A stopping condition of the stage holds (``why`` says which)."""
    return StageEnd("stopped", why)


def timed_out(why: str) -> StageEnd:
    """The stage ran out of the time its plant gives it (``why`` says how long)."""
    return StageEnd("timed_out", why)


class StageLoop(Protocol):
    """One stage of an action on one plant, one control period at a time."""

    def update(self) -> StageEnd | None:
        """Read the context and update the stage's controllers; how the stage ends, or None
        to go on."""

    def apply(self) -> str | None:
        """Apply the update for one control period; a fault that ends the stage, or None."""


def run_stage(loop: StageLoop, max_periods: int) -> StageEnd:
    """Run ``loop`` until its stage ends, a fault, or ``max_periods`` applied periods (module
    docstring)."""
    if max_periods < 0:
        raise ValueError(f"run_stage: max_periods must be >= 0, got {max_periods}")
    for period in range(max_periods):
        end = loop.update()
        if end is not None:
            return replace(end, periods=period)
        fault = loop.apply()
        if fault is not None:
            return StageEnd("fault", fault, period + 1)
    return StageEnd("timed_out", f"did not end in {max_periods} control periods", max_periods)
