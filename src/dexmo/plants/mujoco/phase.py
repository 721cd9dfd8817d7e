"""One result type for every phase run on the MuJoCo robot: a stance, an endpoint move, a motion,
a push-up, balancing (the tour and the knuckle-walking plant both report these)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexmo.ubot.physics import UBotPhysics


@dataclass
class Phase:
    """What one phase did, measured at its end (``None``: not measured for this phase)."""

    name: str
    success: bool
    duration_s: float
    theta1_error_rad: float | None = None
    """|theta_1 - reference| at the end (push-up phases), or another phase's tilt error."""
    com_zmp_distance_m: float | None = None
    worst_forelimb_deviation_rad: float | None = None
    peak_torques_nm: dict[str, float] = field(default_factory=dict)
    fell: bool = False
    note: str = ""
    slip_m: float | None = None
    """Largest horizontal slide (m) of a knuckle that was loaded at the start of the phase and
    was meant to stay put (stances, endpoint moves)."""
    failures: list[str] = field(default_factory=list)
    """Each end-of-phase check that failed, in words (:mod:`dexmo.plants.mujoco.checks`)."""


class PhaseMonitor:
    """Per-step bookkeeping of a phase: peak actuator torques and knuckle slip."""

    def __init__(self, physics: UBotPhysics, held: tuple[str, ...] = ()) -> None:
        self.physics = physics
        self.start = physics.time
        self.peaks = np.zeros(physics.model.nu)
        self.anchors = {side: physics.knuckle_position(side)[:2].copy() for side in held}
        self.slip = 0.0

    def step(self) -> None:
        """Call after every physics step."""
        np.maximum(self.peaks, np.abs(self.physics.data.actuator_force), out=self.peaks)

    def sample_slip(self) -> None:
        """Call once per control period: the held knuckles' distance from their anchors."""
        for side, anchor in self.anchors.items():
            d = self.physics.knuckle_position(side)[:2] - anchor
            self.slip = max(self.slip, float(np.hypot(d[0], d[1])))

    @property
    def elapsed(self) -> float:
        return self.physics.time - self.start

    def peak_dict(self) -> dict[str, float]:
        m = self.physics.model
        return {m.actuator(i).name: float(v) for i, v in enumerate(self.peaks)}
