r"""Convergence predicates: the four-valued state of a controller (Sec. IV-B, Hart et al. [19]).

Each controller carries a :class:`ConvergencePredicate`. Its value is one of

* ``X`` (:attr:`PredicateValue.UNKNOWN`): the controller is not running, or has no sample yet;
* ``-`` (:attr:`PredicateValue.UNDEFINED`): no reference, or :math:`\phi` is outside its domain
  (non-finite);
* ``0`` (:attr:`PredicateValue.UNCONVERGED`): running and still descending;
* ``1`` (:attr:`PredicateValue.CONVERGED`): :math:`\phi \le \phi_{tol}`, or the filtered rate of
  change :math:`|\dot\phi_f| \le \dot\phi_{tol}` after ``min_samples`` steps (a local minimum, or a
  controller held at a constraint such as the 3 cm COM-ZMP limit of Sec. IV-B).

The filtered rate is a first-order low-pass of the per-step change,
:math:`\dot\phi_f \leftarrow (1-\beta)\dot\phi_f + \beta(\phi_k - \phi_{k-1})`.
The learning state of Sec. IV-B is the bit tuple of a set of predicates (:func:`state_bits`):
bit *i* is 1 exactly when predicate *i* is converged.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from dexmo.basis.exceptions import InvalidParameterError

DEFAULT_PHI_TOLERANCE = 1e-6
"""Potential below which a controller counts as converged (units of phi)."""

DEFAULT_RATE_TOLERANCE = 1e-9
"""Filtered |d phi / step| below which a running controller counts as converged (stalled)."""

DEFAULT_FILTER_COEFFICIENT = 0.5
"""Weight beta of the newest sample in the low-pass filter of d phi / step."""

DEFAULT_MIN_SAMPLES = 3
"""Samples needed before the rate test may declare convergence."""


class PredicateValue(enum.Enum):
    """Hart's four predicate values."""

    UNKNOWN = "X"
    UNDEFINED = "-"
    UNCONVERGED = "0"
    CONVERGED = "1"

    def __str__(self) -> str:
        return self.value


@dataclass
class ConvergencePredicate:
    """Judges convergence of one controller from its successive potentials."""

    phi_tolerance: float = DEFAULT_PHI_TOLERANCE
    rate_tolerance: float = DEFAULT_RATE_TOLERANCE
    filter_coefficient: float = DEFAULT_FILTER_COEFFICIENT
    min_samples: int = DEFAULT_MIN_SAMPLES
    value: PredicateValue = field(default=PredicateValue.UNKNOWN, init=False)
    filtered_rate: float = field(default=math.inf, init=False)
    samples: int = field(default=0, init=False)
    _last_phi: float | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if not self.phi_tolerance >= 0.0:
            raise InvalidParameterError(f"phi_tolerance must be >= 0, got {self.phi_tolerance}")
        if not self.rate_tolerance >= 0.0:
            raise InvalidParameterError(f"rate_tolerance must be >= 0, got {self.rate_tolerance}")
        if not 0.0 < self.filter_coefficient <= 1.0:
            raise InvalidParameterError(
                f"filter_coefficient must be in (0, 1], got {self.filter_coefficient}"
            )
        if self.min_samples < 1:
            raise InvalidParameterError(f"min_samples must be >= 1, got {self.min_samples}")

    def reset(self) -> None:
        """Back to ``X``: the controller stopped running."""
        self.value = PredicateValue.UNKNOWN
        self.filtered_rate = math.inf
        self.samples = 0
        self._last_phi = None

    def observe(self, phi: float | None) -> PredicateValue:
        """Record the potential of one control step (``None``: no reference) and judge it."""
        if phi is None or not math.isfinite(phi):
            self.reset()
            self.value = PredicateValue.UNDEFINED
            return self.value
        if self._last_phi is not None:
            change = phi - self._last_phi
            if math.isinf(self.filtered_rate):
                self.filtered_rate = change
            else:
                beta = self.filter_coefficient
                self.filtered_rate = (1.0 - beta) * self.filtered_rate + beta * change
        self._last_phi = phi
        self.samples += 1
        stalled = (
            self.samples >= self.min_samples and abs(self.filtered_rate) <= self.rate_tolerance
        )
        converged = phi <= self.phi_tolerance or stalled
        self.value = PredicateValue.CONVERGED if converged else PredicateValue.UNCONVERGED
        return self.value

    @property
    def converged(self) -> bool:
        return self.value is PredicateValue.CONVERGED


def state_bits(values: Iterable[PredicateValue]) -> tuple[int, ...]:
    """Sec. IV-B: the learning state, bit *i* = 1 iff controller *i* is converged."""
    return tuple(1 if v is PredicateValue.CONVERGED else 0 for v in values)
