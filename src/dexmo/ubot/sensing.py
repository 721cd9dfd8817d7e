"""What the controllers read of the robot: its COM, ZMP and contact-force estimates (issue 31).

The controllers of Table I and the postural controllers read three estimates of the robot's
state: the COM's ground projection, the ZMP of a support set (Sec. III-B) and each support's
normal force. On the simulated uBot-5 they are exact unless a
:class:`~dexmo.ubot.variation.PhysicsVariation` gives them noise; the checks that judge a run
(a fall, a slide, a lifted wheel) always read the true values.

:class:`Sensors` is what a controller reads; :class:`~dexmo.ubot.physics.UBotPhysics` is its own
exact one, and :class:`NoisySensors` adds to it, at every new physics state, zero-mean Gaussian
noise drawn by a seeded RNG: ``com_m`` (m, per axis) on the COM, ``zmp_m`` (m, per axis) on a
ZMP, and a relative ``force`` on each part's normal force. The COM's error may drift instead of
jumping (``com_tau_s``): a COM computed from the encoders and the mass model is wrong by an
amount that changes with the posture, not afresh every 2 ms. The noise of one state is the same
for every read of it (a controller that reads twice in a control period sees one estimate), and
the same seed gives the same noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from dexmo.ubot.physics import UBotPhysics

SENSING_STREAM = 3101
"""The RNG stream of a seed's estimate noise, apart from its other draws."""


class Sensors(Protocol):
    """The estimates a controller reads (module docstring), and how uncertain the COM's is."""

    @property
    def com_sigma_m(self) -> float:
        """The COM estimate's stated standard deviation (m, per axis): 0 when it is exact.
        A predicate that reads the COM sizes its noise allowances from it, as a filter reads
        its measurement covariance."""
        ...

    def com_ground(self) -> np.ndarray: ...

    def zmp(self, support: tuple[str, ...] = ...) -> np.ndarray | None: ...

    def support_forces(self) -> dict[str, float]: ...

    def support_force(self, part: str) -> float: ...


@dataclass(frozen=True)
class EstimateNoise:
    """Standard deviations of the estimate noise (module docstring); all zero: exact."""

    com_m: float = 0.0
    zmp_m: float = 0.0
    force: float = 0.0
    com_tau_s: float = 0.0
    """Correlation time of the COM error (s): a first-order Gauss-Markov process whose
    stationary deviation is ``com_m``; 0: white, a fresh draw at every state."""

    def __post_init__(self) -> None:
        for name in ("com_m", "zmp_m", "force", "com_tau_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"EstimateNoise.{name} must be finite and >= 0, got {value}")

    @property
    def exact(self) -> bool:
        return self.com_m == 0.0 and self.zmp_m == 0.0 and self.force == 0.0


class NoisySensors:
    """:class:`Sensors` of ``physics`` with :class:`EstimateNoise` ``noise``, drawn from
    ``numpy.random.default_rng([seed, SENSING_STREAM])`` once per physics state."""

    def __init__(self, physics: UBotPhysics, noise: EstimateNoise, seed: int) -> None:
        from dexmo.ubot.physics import PARTS

        self.physics = physics
        self.noise = noise
        self._rng = np.random.default_rng([seed, SENSING_STREAM])
        self._parts = {part: k for k, part in enumerate(PARTS)}
        self._key: tuple[float, int] | None = None
        self._com = np.zeros(2)
        self._zmp = np.zeros(2)
        self._force = np.ones(len(PARTS))

    @property
    def com_sigma_m(self) -> float:
        return self.noise.com_m

    def _draw(self) -> None:
        """New noise when the physics state changed since the last read."""
        key = self.physics.state_key()
        if key == self._key:
            return
        n = self.noise
        draw = self._rng.standard_normal(4 + len(self._force))
        time, last = key[0], None if self._key is None else self._key[0]
        self._key = key
        if n.com_tau_s > 0.0 and last is not None and time >= last:
            # the COM error drifts: exact discretization over the time since the last state
            a = math.exp(-(time - last) / n.com_tau_s)
            self._com = a * self._com + n.com_m * math.sqrt(1.0 - a * a) * draw[0:2]
        else:  # white, the first state, or a state set back in time (a reset)
            self._com = n.com_m * draw[0:2]
        self._zmp = n.zmp_m * draw[2:4]
        self._force = np.maximum(1.0 + n.force * draw[4:], 0.0)

    def com_ground(self) -> np.ndarray:
        self._draw()
        result: np.ndarray = self.physics.com_ground() + self._com
        return result

    def zmp(self, support: tuple[str, ...] | None = None) -> np.ndarray | None:
        self._draw()
        true = self.physics.zmp() if support is None else self.physics.zmp(support)
        return None if true is None else true + self._zmp

    def support_forces(self) -> dict[str, float]:
        self._draw()
        forces = self.physics.support_forces()
        return {p: f * float(self._force[self._parts[p]]) for p, f in forces.items()}

    def support_force(self, part: str) -> float:
        self._draw()
        return self.physics.support_force(part) * float(self._force[self._parts[part]])
