"""A greedy gait run for a number of actions, reported action by action (``dexmo walk``).

:func:`walk` executes a policy (learned in either plant, :mod:`dexmo.learn.policy_file`) on any
:class:`~dexmo.knuckle.plant.Plant` from the stable quadruped and records per action what the
issue's ``dexmo walk`` reports: the action, its simulated duration, the body's translation and
rotation, whether it fell, and the drives' peak torques (from a plant that measures them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

from dexmo.controllers.actions import action_plan
from dexmo.knuckle.actions import Action, State, state_bits
from dexmo.knuckle.plant import (
    PEAK_TORQUE_KEY,
    PLACE_MISS_KEY,
    PLACE_OFFSET_KEY,
    SATURATED_KEY,
    SLIP_KEY,
    Plant,
    StepResult,
    plant_name,
)
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import Trace, run_policy


@dataclass(frozen=True)
class WalkStep:
    """One executed action."""

    action: str
    duration_s: float
    """Simulated time it took (0 on a plant without time)."""
    forward_m: float
    """Translation along the heading it started with."""
    translation_m: float
    rotation_rad: float
    """Clockwise rotation."""
    state: str
    """The state bits it ended in (empty after a fall)."""
    fell: bool = False
    fault: str = ""
    peak_torques_nm: dict[str, float] = field(default_factory=dict)
    place_miss_m: dict[str, float] = field(default_factory=dict)
    """Per place the action ran, how far (m) its knuckle ended from the place target."""
    converged: bool = True
    """Whether the action's composition converged: every one of its controllers' bits is 1 in
    the state it ended in (:meth:`dexmo.controllers.actions.ActionPlan.converged`)."""
    place_offset_m: dict[str, float] = field(default_factory=dict)
    """Per knuckle a place put down (and no raise since), how far (m) it lies from that place's
    target after the action: its place bit is 1 only within the tolerance."""
    slip_m: float | None = None
    """The largest slide (m) of a loaded knuckle over its contact during the action (None on a
    plant that does not measure it)."""
    saturated_s: dict[str, float] = field(default_factory=dict)
    """Per actuator that reached its force limit, the simulated time (s) it spent there."""


@dataclass
class WalkResult:
    """A walk: its per-action steps and the issue's summary keys."""

    task: str
    plant: str
    seed: int
    steps: list[WalkStep]
    trace: Trace

    @property
    def translation_m(self) -> float:
        """Net forward translation, summed in each action's starting body frame."""
        return self.trace.forward[-1] if self.trace.forward else 0.0

    @property
    def rotation_rad(self) -> float:
        """Net clockwise rotation."""
        return self.trace.rotation[-1] if self.trace.rotation else 0.0

    @property
    def falls(self) -> int:
        return self.trace.falls

    def peak_torques_nm(self) -> dict[str, float]:
        """Per drive, the largest |torque| over the walk."""
        peaks: dict[str, float] = {}
        for step in self.steps:
            for name, value in step.peak_torques_nm.items():
                peaks[name] = max(peaks.get(name, 0.0), value)
        return peaks

    def saturated_s(self) -> dict[str, float]:
        """Per drive that reached its force limit, the simulated time (s) it spent there."""
        total: dict[str, float] = {}
        for step in self.steps:
            for name, seconds in step.saturated_s.items():
                total[name] = round(total.get(name, 0.0) + seconds, 4)
        return total

    def to_dict(self) -> dict[str, Any]:
        return {
            "task": self.task,
            "plant": self.plant,
            "seed": self.seed,
            "translation_m": self.translation_m,
            "rotation_rad": self.rotation_rad,
            "axle_displacement_m": self.trace.displacement,
            "falls": self.falls,
            "simulated_s": sum(s.duration_s for s in self.steps),
            "peak_torques_nm": self.peak_torques_nm(),
            "saturated_s": self.saturated_s(),
            "worst_slip_m": max((s.slip_m or 0.0 for s in self.steps), default=0.0),
            "actions": [asdict(s) for s in self.steps],
        }


def walk(
    plant: Plant,
    mdp: KnuckleMDP,
    choose: Callable[[State, tuple[int, ...]], int],
    n_actions: int,
    *,
    task: str = "forward",
    seed: int = 0,
    on_step: Callable[[WalkStep], None] | None = None,
) -> WalkResult:
    """Run ``n_actions`` actions chosen by ``choose(state, valid)`` from the stable quadruped
    (:func:`~dexmo.learn.experiment.run_policy`: a fall is counted, then the plant is reset)."""
    if n_actions < 1:
        raise ValueError(f"walk: n_actions must be >= 1, got {n_actions}")
    steps: list[WalkStep] = []

    def record(action: Action, result: StepResult | None, fault: str) -> None:
        if result is None:
            step = WalkStep(
                action.label, 0.0, 0.0, 0.0, 0.0, "", fell=True, fault=fault, converged=False
            )
        else:
            info = result.info
            peaks = {
                k[len(PEAK_TORQUE_KEY) :]: round(v, 4)
                for k, v in info.items()
                if k.startswith(PEAK_TORQUE_KEY)
            }
            misses, offsets, saturated = (
                {k[len(key) :]: round(v, 4) for k, v in info.items() if k.startswith(key)}
                for key in (PLACE_MISS_KEY, PLACE_OFFSET_KEY, SATURATED_KEY)
            )
            step = WalkStep(
                action.label,
                float(info.get("simulated_s", 0.0)),
                result.forward,
                result.translation,
                result.rotation_cw,
                state_bits(result.state),
                peak_torques_nm=peaks,
                place_miss_m=misses,
                converged=action_plan(action).converged(result.state),
                place_offset_m=offsets,
                slip_m=round(info[SLIP_KEY], 4) if SLIP_KEY in info else None,
                saturated_s={k: v for k, v in saturated.items() if v > 0.0},
            )
        steps.append(step)
        if on_step is not None:
            on_step(step)

    trace = run_policy(plant, mdp, choose, n_actions, on_action=record)
    return WalkResult(task, plant_name(plant), seed, steps, trace)
