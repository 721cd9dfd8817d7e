"""Allowable actions: single controllers and Table II-valid pairs and triples (Sec. IV-B).

``Valid(i, j) <=> A(i, j)`` and ``Valid(i, j, k) <=> A(i, j) & A(i, k) & A(j, k)``: of the
``C(11,1) + C(11,2) + C(11,3) = 231`` candidate actions, 25 are allowable.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from dexmo.knuckle.exceptions import InvalidActionError
from dexmo.knuckle.tables import N_CONTROLLERS, KnuckleTables, controller_id

State = tuple[int, ...]
"""Eleven bits; bit i (0-based i-1) is 1 iff controller i is converged (Sec. IV-B)."""


def state_bits(state: State) -> str:
    """A state as its 11 bits in Table I's order, e.g. ``"10010000000"``."""
    return "".join(str(b) for b in state)


MAX_CONCURRENT = 3
"""The paper considers concurrent actions of up to three controllers."""


@dataclass(frozen=True, order=True)
class Action:
    """A set of controllers run together, by their 1-based Table I ids."""

    controllers: tuple[int, ...]

    def __post_init__(self) -> None:
        # Table I names and ids; an id beyond Table I is a controller of extended tables
        # (:meth:`KnuckleTables.extended`), checked against them where the action runs
        ids = tuple(sorted(_controller_id(c) for c in self.controllers))
        if not ids:
            raise InvalidActionError("an action needs at least one controller")
        if len(set(ids)) != len(ids):
            raise InvalidActionError(f"action repeats a controller: {self.controllers}")
        object.__setattr__(self, "controllers", ids)

    @property
    def label(self) -> str:
        """Table I numbers joined by '+', as on the edges of Fig. 6 and 7."""
        return "+".join(str(c) for c in self.controllers)

    @property
    def bits(self) -> State:
        """The action as an 11-tuple, as the paper writes it."""
        return tuple(1 if i + 1 in self.controllers else 0 for i in range(N_CONTROLLERS))

    @property
    def concurrent(self) -> bool:
        return len(self.controllers) > 1

    def __contains__(self, controller: object) -> bool:
        return controller in self.controllers

    def __str__(self) -> str:
        return self.label


def _controller_id(controller: int | str) -> int:
    """A Table I id or name as its id; an int beyond Table I as itself."""
    if (
        isinstance(controller, int | np.integer)
        and not isinstance(controller, bool)
        and controller > N_CONTROLLERS
    ):
        return int(controller)
    return controller_id(controller)


def is_allowable(controllers: tuple[int, ...], tables: KnuckleTables) -> bool:
    """Table II: every pair in the combination may run concurrently."""
    return all(tables.A(i, j) for i, j in itertools.combinations(controllers, 2))


def allowable_actions(
    tables: KnuckleTables | None = None, *, concurrency: bool = True, max_size: int = MAX_CONCURRENT
) -> tuple[Action, ...]:
    """All allowable actions, singles first; ``concurrency=False`` keeps singles only."""
    tables = tables or KnuckleTables.paper()
    sizes = range(1, (max_size if concurrency else 1) + 1)
    ids = range(1, len(tables.names) + 1)
    return tuple(
        Action(combo)
        for size in sizes
        for combo in itertools.combinations(ids, size)
        if is_allowable(combo, tables)
    )
