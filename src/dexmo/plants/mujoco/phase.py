"""One result type for every phase run on the MuJoCo robot: a stance, an endpoint move, a motion,
a push-up, balancing (the tour and the knuckle-walking plant both report these)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dexmo.knuckle.vocabulary import SIDES
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO
from dexmo.ubot.physics import UBotPhysics

SUPPORT_LOAD = DEFAULT_MUJOCO.support_load

LIFT_OFF_S = 0.1
"""A knuckle off the floor for longer than this (s) has lifted off: it lands at a new anchor."""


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
    """Largest horizontal slide (m) of a loaded knuckle over its contact during the phase
    (:class:`KnuckleSlip`; stances, endpoint moves, push-ups, the brace)."""
    failures: list[str] = field(default_factory=list)
    """Each end-of-phase check that failed, in words (:mod:`dexmo.plants.mujoco.checks`)."""
    miss_m: float | None = None
    """A place: how far (m) its knuckle ended from the place target."""
    static_torques_nm: dict[str, float] = field(default_factory=dict)
    """The torques that hold the configuration the phase ended in
    (:func:`dexmo.ubot.statics.static_torques`), where the route records them."""
    saturated_s: dict[str, float] = field(default_factory=dict)
    """Per actuator, the simulated time (s) it spent at its force limit during the phase
    (:attr:`PhaseMonitor.saturated_s`), where the phase measures it (the knuckle-walking
    controllers)."""


class KnuckleSlip:
    """The largest horizontal slide (m) of a loaded knuckle over its floor contact. Each
    knuckle's anchor is where it was when it last took load after being off the floor for more
    than :data:`LIFT_OFF_S`: a knuckle that lifts off and lands elsewhere has not slipped, and a
    contact that flickers for a step or two under a rocking body keeps its anchor."""

    def __init__(self, physics: UBotPhysics, sides: tuple[str, ...] = SIDES) -> None:
        self.physics = physics
        self.sides = sides
        self.anchors: dict[str, tuple[float, float]] = {}
        """Per loaded knuckle, the floor point (x, y) its slip is measured from."""
        self.unloaded_since: dict[str, float] = {}
        self.slip = 0.0
        self._parts = [(side, f"{side}_knuckle") for side in sides]
        self.sample()

    def sample(self) -> None:
        """Call at least once per control period."""
        p = self.physics
        for side, part in self._parts:
            if p.support_force(part) > SUPPORT_LOAD:
                self.unloaded_since.pop(side, None)
                x, y, _ = p.knuckle_position(side)
                anchor = self.anchors.setdefault(side, (float(x), float(y)))
                self.slip = max(self.slip, math.hypot(x - anchor[0], y - anchor[1]))
            else:
                since = self.unloaded_since.setdefault(side, p.time)
                if p.time - since > LIFT_OFF_S:
                    self.anchors.pop(side, None)


class PhaseMonitor:
    """Bookkeeping of a phase: peak actuator torques at every physics step (the phase steps the
    physics through :meth:`advance`) and knuckle slip once per control period.

    Each step's actuator forces are written into a row of a buffer
    (:meth:`UBotPhysics.record_steps`) and folded into :attr:`peaks` when the buffer is full or
    the peaks are read: one fold for several control periods instead of one a period (single
    steps: instead of one a step). A running maximum is exact in any grouping, so the peaks
    are those of folding every step at once (tested)."""

    ROWS = 64
    """Steps buffered before they are folded into the peaks; a longer batch folds its own."""

    SATURATION = 1.0 - 1e-6
    """An actuator is at its force limit when |force| reaches this fraction of it (MuJoCo clamps
    the force to the limit exactly)."""

    def __init__(self, physics: UBotPhysics, held: tuple[str, ...] = ()) -> None:
        self.physics = physics
        self.start = physics.time
        self._peaks = np.zeros(physics.model.nu)
        self._rows = np.zeros((self.ROWS, physics.model.nu))
        self._pending = 0
        self._slip = KnuckleSlip(physics, held)
        m = physics.model
        limited = m.actuator_forcelimited.astype(bool)
        self._limits = np.where(limited, m.actuator_forcerange[:, 1] * self.SATURATION, np.inf)
        self._saturated = np.zeros(m.nu, dtype=int)

    @property
    def peaks(self) -> np.ndarray:
        """Per actuator, the largest |force| (N m) of any step so far."""
        self._fold()
        return self._peaks

    def _fold(self) -> None:
        n = self._pending
        if n:
            rows = self._rows[:n]
            self._fold_rows(rows)
            rows[:] = 0.0  # a row a faulted batch never reached counts as no force
            self._pending = 0

    def _fold_rows(self, rows: np.ndarray) -> None:
        magnitude = np.abs(rows)
        np.maximum(self._peaks, magnitude.max(axis=0), out=self._peaks)
        self._saturated += (magnitude >= self._limits).sum(axis=0)

    def advance(self, steps: int = 1) -> None:
        """Run ``steps`` physics steps, each one's |actuator force| folded into the peaks."""
        if steps < 0:
            raise ValueError(f"PhaseMonitor.advance: steps must be >= 0, got {steps}")
        if steps > self.ROWS:
            self._fold()
            rows = np.zeros((steps, self.physics.model.nu))
            try:
                self.physics.record_steps(rows)
            finally:
                self._fold_rows(rows)  # rows a fault never reached count as no force
            return
        if self._pending + steps > self.ROWS:
            self._fold()
        start = self._pending
        self._pending += steps
        try:
            self.physics.record_steps(self._rows[start : start + steps])
        finally:
            if self._pending == self.ROWS:
                self._fold()

    def sample_slip(self) -> None:
        """Call once per control period (:class:`KnuckleSlip`)."""
        self._slip.sample()

    @property
    def slip(self) -> float:
        return self._slip.slip

    @property
    def elapsed(self) -> float:
        return self.physics.time - self.start

    def peak_dict(self) -> dict[str, float]:
        m = self.physics.model
        return {m.actuator(i).name: float(v) for i, v in enumerate(self.peaks)}

    @property
    def saturated_s(self) -> dict[str, float]:
        """Per actuator, the simulated time (s) at its force limit so far."""
        self._fold()
        m, dt = self.physics.model, self.physics.timestep
        return {m.actuator(i).name: float(n * dt) for i, n in enumerate(self._saturated)}
