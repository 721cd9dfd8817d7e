r"""A learner that knows the MDP's structure and learns only what the robot does: ``structured``.

What the paper's designer knows before the robot moves: Tables II-III (which actions are valid
where) and the transition rules (:mod:`dexmo.knuckle.transitions`); the paper's own count of 144
reachable states comes from them. What only the robot can tell: how much each action moves it,
in each configuration, and where the physics departs from the rules. So this learner

* **plans on the documented transition model** for every pair it has not tried, and on the
  observed next-state frequencies for every pair it has (a plant whose bits depart from the
  rules, as the MuJoCo plant's place bits do, is learned as it is);
* **predicts an untried pair's reward from the control basis**: a concurrent action does what
  its controllers do, so an untried pair is predicted to earn the best mean reward its action
  has earned in any state; an action never tried anywhere, the best its member controllers have
  earned alone (when each has been tried alone); otherwise the best mean reward of any pair so
  far, 0 before any is positive (optimism in the face of uncertainty, as R-max);
* **plans by value iteration** (:func:`~dexmo.learn.model_based.value_iteration`) over the model's
  reachable states and any the robot showed, after every step;
* acts greedily on that plan (:attr:`epsilon` 0: optimism, not chance, explores), Q values
  within :data:`TIE_TOLERANCE` counting as equal, under the one convergence rule every learner
  has (:mod:`dexmo.learn.experiment`), compared over the states the robot has been in.

A tried pair that earned less than predicted is re-valued and the plan moves to the next most
promising untried pair, until the best gait it predicts is one it has measured. Measured on the
quasi-static plant (seeds 0-9, 100-109, 200-209; docs/learners.md): forward fixed after 59
steps, rotate after 127, both at optimality 1.00 (the best gait found, :mod:`dexmo.learn.optimum`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from dexmo.knuckle.actions import State
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.model_based import ModelBasedLearner, value_iteration

TIE_TOLERANCE = 1e-3
"""Q values this close count as equal, the lowest action index winning: a (state, action)'s
mean reward drifts with the configuration behind the bits, and with exact ties the forward
policy flipped between 4 and 4+6 in one state for 200 steps (fixed after 267 steps instead of
59, seed 0; 1e-3 and 5e-3 give the same policies)."""


@dataclass
class StructuredLearner(ModelBasedLearner):
    """The documented transition model and rewards predicted from the control basis (module
    docstring); needs the MDP (``mdp``) whose actions its indices name."""

    name: ClassVar[str] = "structured"
    epsilon: float = 0.0
    tie_tolerance: float = TIE_TOLERANCE
    mdp: KnuckleMDP | None = None
    action_best: dict[int, float] = field(default_factory=dict)
    """Per action, the best mean reward it has earned in any state tried."""
    seen: set[State] = field(default_factory=set)
    """The states the robot has been in: the greedy policy the convergence rule compares is
    theirs (the plan covers the model's states too, but the robot has not been there)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.mdp is None:
            raise ValueError("StructuredLearner: give it the MDP it acts in (mdp=)")
        if len(self.mdp.actions) != self.n_actions:
            raise ValueError(
                f"StructuredLearner: {self.n_actions} actions, but the MDP has "
                f"{len(self.mdp.actions)}"
            )
        self._alone = {
            a.controllers[0]: k for k, a in enumerate(self.mdp.actions) if len(a.controllers) == 1
        }
        for s in self.mdp.states:
            self.valid_of.setdefault(s, self.mdp.valid_action_indices(s))
        self.refresh(self.plan())  # the first action is already the plan's

    def record(self, state: State, action: int, reward: float, next_state: State) -> None:
        super().record(state, action, reward, next_state)
        self.seen.update((state, next_state))
        self.action_best[action] = max(p.reward for (_, a), p in self.model.items() if a == action)

    def predicted_reward(self, action: int) -> float:
        """What an untried pair of ``action`` is predicted to earn (module docstring)."""
        held = self.action_best.get(action)
        if held is not None:
            return held
        assert self.mdp is not None
        controllers = self.mdp.actions[action].controllers
        alone = [self.action_best.get(self._alone.get(c, -1)) for c in controllers]
        if len(controllers) > 1 and all(v is not None for v in alone):
            return max(v for v in alone if v is not None)
        return max(0.0, max(self.action_best.values(), default=0.0))

    def plan(self) -> set[State]:
        """Value iteration over every state known, the model's and the robot's; returns them."""
        assert self.mdp is not None
        states = list(self.valid_of)
        index = {s: i for i, s in enumerate(states)}
        rewards: list[float] = []
        pair_s: list[int] = []
        pair_a: list[int] = []
        e_pair: list[int] = []
        e_next: list[int] = []
        e_weight: list[float] = []
        for s in states:
            for a in self.valid_of[s]:
                n = len(rewards)
                pair = self.model.get((s, a))
                if pair is None:
                    rewards.append(self.predicted_reward(a))
                    nxt = self.mdp.rules.next_state(s, self.mdp.actions[a])
                    if nxt not in index:  # a rule's successor outside the known states
                        index[nxt] = len(states)
                        states.append(nxt)
                        self.valid_of.setdefault(nxt, self.mdp.valid_action_indices(nxt))
                    outcomes: dict[State, float] = {nxt: 1.0}
                else:
                    rewards.append(pair.reward)
                    outcomes = {k: c / pair.visits for k, c in pair.next_counts.items()}
                for nxt, weight in outcomes.items():
                    e_pair.append(n)
                    e_next.append(index[nxt])
                    e_weight.append(weight)
                pair_s.append(index[s])
                pair_a.append(a)
        rows, cols = np.array(pair_s), np.array(pair_a)
        q = np.full((len(states), self.n_actions), -np.inf)
        q[rows, cols] = [self.values(states[i])[a] for i, a in zip(pair_s, pair_a, strict=True)]
        reward, weights = np.array(rewards), np.array(e_weight)
        edges, targets = np.array(e_pair), np.array(e_next)
        dead_end = np.isneginf(q).all(axis=1)
        value_iteration(q, (rows, cols), reward, (edges, targets, weights), self.gamma, dead_end)
        for i, s in enumerate(states):
            valid = list(self.valid_of[s])
            self.values(s)[valid] = q[i, valid]
        return set(states)

    def learn_step(
        self, state: State, action: int, reward: float, next_state: State, next_valid: Sequence[int]
    ) -> set[State]:
        self.record(state, action, reward, next_state)
        return self.plan()

    def best(self, state: State, valid: Sequence[int]) -> int:
        """The greedy action: the one it already has while that stays within
        :attr:`tie_tolerance` of the best Q value (:data:`TIE_TOLERANCE`), else the lowest index
        among the actions within it. Without that hysteresis a pair of equal gaits whose
        measured values straddle the tolerance swapped at every step in physics."""
        choice = super().best(state, valid)
        held = self.greedy.get(state)
        if held is None or held == choice or held not in valid:
            return choice
        row = self.values(state)
        top = max(float(row[k]) for k in valid)
        return held if float(row[held]) >= top - self.tie_tolerance else choice

    def refresh(self, states: set[State]) -> bool:
        """Recompute the greedy action of ``states`` (every state planned); return whether it
        changed in any state the robot has been in (:attr:`seen`)."""
        changed = False
        for s in states:
            valid = self.valid_of[s]
            if not valid:
                continue
            new = self.best(s, valid)
            old = self.greedy.get(s)
            self.greedy[s] = new
            changed = changed or (s in self.seen and old is not None and old != new)
        return changed
