"""Depth-first discovery of the reachable states (Sec. IV-B) and queries on the state graph."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from dexmo.knuckle.actions import Action, State, allowable_actions
from dexmo.knuckle.tables import KnuckleTables
from dexmo.knuckle.transitions import DEFAULT_RULES, STABLE_QUADRUPED, TransitionRules
from dexmo.knuckle.validity import check_state, is_stable, is_valid, require_valid

if TYPE_CHECKING:
    import networkx as nx

PAPER_ALLOWABLE_ACTIONS = 25
"""Sec. IV-B: allowable actions of up to three controllers under Table II."""

PAPER_REACHABLE_STATES = 144
"""Sec. IV-B: states the paper's depth-first search discovered."""


@dataclass(frozen=True)
class Transition:
    state: State
    action: Action
    next_state: State


@dataclass
class KnuckleMDP:
    """The knuckle-walking MDP's discrete structure: actions, validity, reachable states."""

    tables: KnuckleTables = field(default_factory=KnuckleTables.paper)
    rules: TransitionRules = DEFAULT_RULES
    concurrency: bool = True
    start: State = STABLE_QUADRUPED

    def __post_init__(self) -> None:
        self.start = check_state(self.start)
        self.actions: tuple[Action, ...] = allowable_actions(
            self.tables, concurrency=self.concurrency
        )
        self._valid_cache: dict[State, tuple[int, ...]] = {}
        self.transitions: list[Transition] = []
        self.states: list[State] = []
        self._discover()
        self.index = {s: i for i, s in enumerate(self.states)}

    def valid_action_indices(self, state: State) -> tuple[int, ...]:
        """Indices into :attr:`actions` of the actions valid in ``state`` whose result is stable."""
        cached = self._valid_cache.get(state)
        if cached is None:
            cached = tuple(
                k
                for k, a in enumerate(self.actions)
                if is_valid(state, a, self.tables) and is_stable(self.rules.next_state(state, a))
            )
            self._valid_cache[state] = cached
        return cached

    def checked_action(self, state: State, k: int) -> Action:
        """Action ``k``, which must be valid in ``state``
        (:func:`~dexmo.knuckle.validity.require_valid`: an error naming the forbidding Table III
        entries). Answered from the valid indices already computed for ``state`` when ``k`` is
        one of them: every step of learning, since the learner chooses among them."""
        action = self.actions[k]
        known = self._valid_cache.get(state)
        if known is None or k not in known:
            require_valid(state, action, self.tables)
        return action

    def valid_actions(self, state: State) -> tuple[Action, ...]:
        return tuple(self.actions[k] for k in self.valid_action_indices(check_state(state)))

    def _discover(self) -> None:
        seen = {self.start}
        order = [self.start]
        stack = [self.start]
        while stack:
            state = stack.pop()
            for k in self.valid_action_indices(state):
                action = self.actions[k]
                nxt = self.rules.next_state(state, action)
                self.transitions.append(Transition(state, action, nxt))
                if nxt not in seen:
                    seen.add(nxt)
                    order.append(nxt)
                    stack.append(nxt)
        self.states = sorted(order)

    def graph(self) -> nx.MultiDiGraph:
        """States as nodes, one edge per valid (state, action) labelled with the action."""
        import networkx as nx  # here, not at import: learning never needs it (0.2 s to import)

        g = nx.MultiDiGraph()
        g.add_nodes_from(self.states)
        for t in self.transitions:
            g.add_edge(t.state, t.next_state, action=t.action.label)
        return g

    def has_cycle_with(self, controller: int) -> bool:
        """Is an action containing ``controller`` on a cycle reachable from the start?"""
        import networkx as nx

        g = self.graph()
        component = {}
        for k, nodes in enumerate(nx.strongly_connected_components(g)):
            for node in nodes:
                component[node] = k
        return any(
            controller in t.action and component[t.state] == component[t.next_state]
            for t in self.transitions
        )

    def summary(self) -> dict[str, int]:
        return {
            "allowable_actions": len(self.actions),
            "reachable_states": len(self.states),
            "transitions": len(self.transitions),
        }
