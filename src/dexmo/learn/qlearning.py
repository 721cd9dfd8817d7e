r"""Single-step tabular Q-learning over valid actions (Sec. IV-A).

.. math:: Q(s_t, a_t) \leftarrow (1-\alpha)Q(s_t, a_t)
          + \alpha\,[r_{t+1} + \gamma \max_a Q(s_{t+1}, a)]

with :math:`\varepsilon`-greedy selection. The max and the greedy choice range over the actions
valid in the state (Table III), so no invalid action is ever chosen; ties go to the lowest action
index, which makes the greedy policy a deterministic function of Q.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from dexmo.knuckle.actions import State

ALPHA = 0.1
GAMMA = 0.9
EPSILON = 0.1
"""The paper's learning rate, discount and exploration rate (Sec. IV-C)."""


@dataclass
class TabularLearner:
    """What every dexmo learner shares: a Q table over states discovered on-line, actions as
    indices into a fixed action list, epsilon-greedy selection over the valid actions, and the
    greedy policy over every state seen, whose changes the convergence rule counts.

    ``initial_value`` is the Q of an unvisited pair. The paper does not give it; 0 (the usual
    choice) is the default, and larger values explore more before the policy settles. Subclasses
    say what one observed step teaches (:meth:`learn_step`)."""

    name: ClassVar[str] = ""
    n_actions: int
    alpha: float = ALPHA
    gamma: float = GAMMA
    epsilon: float = EPSILON
    seed: int = 0
    initial_value: float = 0.0
    tie_tolerance: float = 0.0
    """Q values within this of the best count as equal, the lowest index winning (0: exact
    ties only, as the paper's Q-learning)."""
    q: dict[State, np.ndarray] = field(default_factory=dict)
    greedy: dict[State, int] = field(default_factory=dict)
    valid_of: dict[State, tuple[int, ...]] = field(default_factory=dict)
    """The valid actions of every state seen (as the session reported them)."""

    def __post_init__(self) -> None:
        for name, value in (
            ("alpha", self.alpha),
            ("gamma", self.gamma),
            ("epsilon", self.epsilon),
        ):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{type(self).__name__}: {name} must be in [0, 1], got {value}")
        self.rng = np.random.default_rng(self.seed)

    def values(self, state: State) -> np.ndarray:
        row = self.q.get(state)
        if row is None:
            row = self.q[state] = np.full(self.n_actions, self.initial_value)
        return row

    def best(self, state: State, valid: Sequence[int]) -> int:
        """The valid action of highest Q, the lowest index among equals (within
        :attr:`tie_tolerance`)."""
        row = self.values(state).tolist()  # Python floats: the same values, cheaper to index
        if self.tie_tolerance > 0.0:
            top = max(row[k] for k in valid)
            return min(k for k in valid if row[k] >= top - self.tie_tolerance)
        best = valid[0]
        top = row[best]
        for k in valid:  # a plain loop: max() with a key builds a tuple per action
            value = row[k]
            if value > top or (value == top and k < best):
                best, top = k, value
        return best

    def select(self, state: State, valid: Sequence[int]) -> int:
        """epsilon-greedy over ``valid``."""
        if not valid:
            raise ValueError(f"{type(self).__name__}: no valid action in state {state}")
        if self.rng.random() < self.epsilon:
            return int(valid[int(self.rng.integers(len(valid)))])
        return self.best(state, valid)

    def observe(
        self,
        state: State,
        valid: Sequence[int],
        action: int,
        reward: float,
        next_state: State,
        next_valid: Sequence[int],
    ) -> bool:
        """Learn from one executed step; return whether the greedy policy changed anywhere."""
        self.valid_of.setdefault(state, tuple(valid))
        self.valid_of.setdefault(next_state, tuple(next_valid))
        touched = self.learn_step(state, action, reward, next_state, next_valid)
        touched.add(state)
        return self.refresh(touched)

    def learn_step(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> set[State]:
        """Update Q from one step; return the states whose Q rows may have changed."""
        raise NotImplementedError

    def refresh(self, states: set[State]) -> bool:
        """Recompute the greedy action of ``states``; return whether any changed.

        Before its first update a state's greedy action is the one an all-equal Q row gives (the
        lowest valid index), so a first visit alone is no change."""
        changed = False
        for s in states:
            valid = self.valid_of[s]
            if not valid:  # a dead end has no greedy action
                continue
            new = self.best(s, valid)
            old = self.greedy.get(s, min(valid))
            self.greedy[s] = new
            changed = changed or old != new
        return changed

    def policy(self) -> dict[State, int]:
        return dict(self.greedy)


@dataclass
class QLearner(TabularLearner):
    """The paper's learner: one-step tabular Q-learning (module docstring)."""

    name: ClassVar[str] = "q"

    def learn_step(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> set[State]:
        self.update(state, action, reward, next_state, next_valid)
        return {state}

    def update(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> None:
        """Apply the Q-learning update; the max runs over ``next_valid`` only."""
        row = self.values(state)
        nxt = self.values(next_state)
        if next_valid:
            values = nxt.tolist()
            target = reward + self.gamma * max([values[k] for k in next_valid])
        else:
            target = reward + self.gamma * 0.0
        row[action] = (1.0 - self.alpha) * row[action] + self.alpha * target

    def refresh_greedy(self, state: State, valid: Sequence[int]) -> bool:
        """Recompute the greedy action of ``state``; return whether the greedy policy changed."""
        self.valid_of.setdefault(state, tuple(valid))
        return self.refresh({state})
