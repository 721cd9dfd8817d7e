r"""Which actions may run from which state (Table III and the stability rule, Sec. IV-B).

:math:`\mathrm{Valid}(s, a) \Leftrightarrow \forall i, j: s[i] \wedge a[j] \Rightarrow C(i, j)`, and
at least one stability controller (1-3) must be converged in the state the action starts from
(every action runs subject to a stability controller).
"""

from __future__ import annotations

from dataclasses import dataclass

from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.exceptions import InvalidActionError
from dexmo.knuckle.tables import CONTROLLERS, N_CONTROLLERS, STABILITY, KnuckleTables

_BITS = frozenset((0, 1))


def check_state(state: State, n: int = N_CONTROLLERS) -> State:
    """Validate a state tuple of ``n`` bits (Table I's 11 unless the tables are extended)."""
    if len(state) != n or any(b not in (0, 1) for b in state):
        raise InvalidActionError(f"a state is {n} bits of 0/1, got {state!r}")
    return tuple(int(b) for b in state)


def is_stable(state: State) -> bool:
    """At least one of controllers 1-3 converged."""
    return any(state[i - 1] for i in STABILITY)


@dataclass(frozen=True)
class Violation:
    """Why an action is not executable: state bit ``bit`` forbids controller ``controller``."""

    bit: int
    controller: int
    names: tuple[str, ...] = CONTROLLERS

    def __str__(self) -> str:
        return (
            f"C({self.bit}, {self.controller}) = F: controller {self.controller} "
            f"({self.names[self.controller - 1]}) may not run while controller {self.bit} "
            f"({self.names[self.bit - 1]}) is converged"
        )


def violations(state: State, action: Action, tables: KnuckleTables) -> list[Violation]:
    """Every Table III entry that forbids ``action`` in ``state``."""
    for j in action.controllers:
        tables.index(j)  # an id the tables do not have is named
    return [
        Violation(i + 1, j, tables.names)
        for i in range(len(tables.names))
        if state[i]
        for j in action.controllers
        if not tables.executability[i, j - 1]
    ]


def why_invalid(state: State, action: Action, tables: KnuckleTables | None = None) -> str | None:
    """A sentence explaining why ``action`` is invalid in ``state``, or ``None`` if it is valid."""
    tables = tables or KnuckleTables.paper()
    state = check_state(state, len(tables.names))
    if not is_stable(state):
        return "no stability controller (1-3) is converged in this state"
    found = violations(state, action, tables)
    if found:
        return "; ".join(str(v) for v in found)
    return None


def is_valid(state: State, action: Action, tables: KnuckleTables) -> bool:
    """``Valid(s, a)`` of Sec. IV-B together with the stability rule."""
    if not is_stable(state):
        return False
    rows = [i for i in range(len(state)) if state[i]]
    return all(tables.executability[i, j - 1] for i in rows for j in action.controllers)


def require_valid(state: State, action: Action, tables: KnuckleTables) -> None:
    """Raise :class:`InvalidActionError` naming the forbidding table entries.

    A well-formed state in which the action is valid (every step of learning) returns after
    :func:`is_valid`; anything else takes :func:`why_invalid`, which names what is wrong."""
    n = len(tables.names)
    if (
        len(state) == n
        and _BITS.issuperset(state)
        and action.controllers[-1] <= n
        and is_valid(state, action, tables)
    ):
        return
    reason = why_invalid(state, action, tables)
    if reason is not None:
        raise InvalidActionError(f"action {action.label} is invalid in state {state}: {reason}")
