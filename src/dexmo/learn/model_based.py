r"""Model-based learners beyond the paper: the same on-line single trial, fewer steps.

Each learner keeps the paper's protocol (:mod:`dexmo.learn.experiment`): it acts
:math:`\varepsilon`-greedily over the valid actions, the greedy policy over every state it has
seen is compared after each step, and it is fixed when that whole policy has not changed for 50
steps. What differs is what a step teaches. Every learner here learns a *maximum-likelihood model*
of the plant from its own experience, the mean reward :math:`\hat r(s, a)` and the next-state
frequencies :math:`\hat P(s' | s, a)` of each pair it has tried, and plans on it:

* ``dyna``: Dyna-Q with full sweeps. After every real step, value iteration on the learned model
  (certainty equivalence) to a tolerance of :data:`VI_TOLERANCE`:
  :math:`Q(s, a) = \hat r(s, a) + \gamma \sum_{s'} \hat P(s'|s, a) \max_{a'} Q(s', a')` for the
  pairs tried; an untried pair keeps its initial value, 0, which is optimistic against the
  per-action cost, so the learner tries what it has not tried where the known actions look poor.
* ``prioritized``: prioritized sweeping (Moore and Atkeson 1993): after each real step, at most
  :data:`SWEEP_BACKUPS` one-pair backups on the same model, largest Bellman error first,
  predecessors queued when a state's value moves by more than :data:`SWEEP_THRESHOLD`.
* ``rmax``: R-max (Brafman and Tennenholtz 2002): an untried pair is worth
  :math:`R_{max} / (1 - \gamma)`, with :math:`R_{max}` the largest reward seen so far (0 before
  any positive one), so exploration is driven by optimism rather than by the action cost alone;
  planning as ``dyna``.

Nothing is pre-trained and nothing is read from the plant: the model holds only the rewards and
state bits the session returned. The plant is deterministic, but the 11 bits do not determine
the configuration, so the same (s, a) can lead to different bits or rewards: hence frequencies and
means rather than the last outcome.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from dexmo.knuckle.actions import State
from dexmo.learn.qlearning import TabularLearner

VI_TOLERANCE = 1e-6
"""Value iteration stops when no Q value moves by more than this."""

VI_MAX_SWEEPS = 1000
"""... or after this many sweeps (gamma = 0.9 contracts 1e-6 of any error in 150)."""

SWEEP_BACKUPS = 50
"""Prioritized sweeping: backups per real step."""

SWEEP_THRESHOLD = 1e-4
"""Prioritized sweeping: a state's predecessors are queued when its value moves more than this."""


def value_iteration(
    q: np.ndarray,
    pairs: tuple[np.ndarray, np.ndarray],
    rewards: np.ndarray,
    edges: tuple[np.ndarray, np.ndarray, np.ndarray],
    gamma: float,
    dead_end: np.ndarray | np.bool_,
) -> None:
    """Value iteration in place on ``q`` (states x actions, -inf where an action is not valid)
    for the pairs ``(rows, cols)`` with mean ``rewards``, over the outcome ``edges`` (pair
    index, next-state row, probability), to :data:`VI_TOLERANCE` or :data:`VI_MAX_SWEEPS`; a
    ``dead_end`` state is worth 0."""
    rows, cols = pairs
    pair, target, weight = edges
    for _ in range(VI_MAX_SWEEPS):
        v = q.max(axis=1)
        v[dead_end] = 0.0
        future = np.bincount(pair, weight * v[target], minlength=len(rewards))
        new = rewards + gamma * future
        delta = float(np.max(np.abs(new - q[rows, cols])))
        q[rows, cols] = new
        if delta <= VI_TOLERANCE:
            break


@dataclass
class _PairModel:
    """What one (state, action) pair has done: visit count, summed reward, next-state counts."""

    visits: int = 0
    reward_sum: float = 0.0
    next_counts: dict[State, int] = field(default_factory=dict)

    @property
    def reward(self) -> float:
        return self.reward_sum / self.visits


@dataclass
class ModelBasedLearner(TabularLearner):
    """A learned maximum-likelihood model with value-iteration planning (``dyna``); subclasses
    change the value of untried pairs (``rmax``) or the planner (``prioritized``)."""

    name: ClassVar[str] = "dyna"

    model: dict[tuple[State, int], _PairModel] = field(default_factory=dict)

    def untried_value(self) -> float:
        """Q of a pair never tried (the initial value, as for Q-learning)."""
        return self.initial_value

    def record(self, state: State, action: int, reward: float, next_state: State) -> None:
        pair = self.model.setdefault((state, action), _PairModel())
        pair.visits += 1
        pair.reward_sum += reward
        pair.next_counts[next_state] = pair.next_counts.get(next_state, 0) + 1

    def state_value(self, state: State) -> float:
        valid = self.valid_of.get(state)
        if not valid:
            return 0.0
        row = self.values(state)
        return float(max(row[k] for k in valid))

    def backup(self, state: State, action: int) -> float:
        """The Bellman backup of one tried pair on the learned model."""
        pair = self.model[(state, action)]
        future = sum(count * self.state_value(nxt) for nxt, count in pair.next_counts.items())
        return pair.reward + self.gamma * future / pair.visits

    def learn_step(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> set[State]:
        self.record(state, action, reward, next_state)
        return self.plan()

    def plan(self) -> set[State]:
        """Value iteration over the whole learned model, vectorized; returns every state seen."""
        states = list(self.valid_of)
        index = {s: i for i, s in enumerate(states)}
        q = np.stack([self.values(s) for s in states])
        valid = np.zeros(q.shape, dtype=bool)
        for s, i in index.items():
            valid[i, list(self.valid_of[s])] = True
        tried = np.zeros(q.shape, dtype=bool)
        pair_s, pair_a, pair_r, e_pair, e_next, e_weight = [], [], [], [], [], []
        for n, ((s, a), pair) in enumerate(self.model.items()):
            pair_s.append(index[s])
            pair_a.append(a)
            pair_r.append(pair.reward)
            for nxt, count in pair.next_counts.items():
                e_pair.append(n)
                e_next.append(index[nxt])
                e_weight.append(count / pair.visits)
        rows, cols = np.array(pair_s), np.array(pair_a)
        tried[rows, cols] = True
        q[valid & ~tried] = self.untried_value()
        rewards, weights = np.array(pair_r), np.array(e_weight)
        edges, targets = np.array(e_pair), np.array(e_next)
        masked = np.where(valid, q, -np.inf)
        dead_end = ~valid.any(axis=1)  # a state with no valid action is worth 0 (state_value)
        value_iteration(
            masked, (rows, cols), rewards, (edges, targets, weights), self.gamma, dead_end
        )
        q = np.where(valid, masked, q)
        for s, i in index.items():
            self.q[s][:] = q[i]
        return set(states)


@dataclass
class RMaxLearner(ModelBasedLearner):
    """R-max: untried pairs are worth the largest reward seen, forever (module docstring)."""

    name: ClassVar[str] = "rmax"

    def __post_init__(self) -> None:
        super().__post_init__()
        self.r_max = 0.0

    def record(self, state: State, action: int, reward: float, next_state: State) -> None:
        self.r_max = max(self.r_max, reward)
        super().record(state, action, reward, next_state)

    def untried_value(self) -> float:
        return self.r_max / (1.0 - self.gamma)


@dataclass
class PrioritizedSweepingLearner(ModelBasedLearner):
    """Prioritized sweeping on the learned model (module docstring)."""

    name: ClassVar[str] = "prioritized"
    backups: int = SWEEP_BACKUPS

    def __post_init__(self) -> None:
        super().__post_init__()
        self._queue: list[tuple[float, int, State, int]] = []
        self._tick = 0
        self.predecessors: dict[State, set[tuple[State, int]]] = {}

    def record(self, state: State, action: int, reward: float, next_state: State) -> None:
        super().record(state, action, reward, next_state)
        self.predecessors.setdefault(next_state, set()).add((state, action))

    def _push(self, state: State, action: int) -> None:
        error = abs(self.backup(state, action) - self.values(state)[action])
        if error > SWEEP_THRESHOLD:
            self._tick += 1  # ties broken by insertion order: deterministic
            heapq.heappush(self._queue, (-error, self._tick, state, action))

    def learn_step(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> set[State]:
        self.record(state, action, reward, next_state)
        self._push(state, action)
        changed: set[State] = set()
        for _ in range(self.backups):
            if not self._queue:
                break
            _, _, s, a = heapq.heappop(self._queue)
            before = self.state_value(s)
            self.values(s)[a] = self.backup(s, a)
            changed.add(s)
            if abs(self.state_value(s) - before) > SWEEP_THRESHOLD:
                for pred in sorted(self.predecessors.get(s, ())):
                    self._push(*pred)
        return changed
