"""The postural stability transition graph of Fig. 2 as data (networkx).

Nodes are the four principal postures and the two tripods; each edge carries the controller
sequence of Sec. III-C that performs the transition and its precondition. Queries such as
``posture_path("prone", "balancing")`` return the sequence of postures and controllers.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

POSTURES = ("prone", "quadruped", "left_tripod", "right_tripod", "balancing")


@dataclass(frozen=True)
class Transition:
    source: str
    target: str
    controllers: tuple[str, ...]
    precondition: str


TRANSITIONS: tuple[Transition, ...] = (
    Transition(
        "prone",
        "quadruped",
        ("pushup(theta1_ref=pi/6): shoulder ◁ forelimb",),
        "lying prone, arms in push-up position",
    ),
    Transition(
        "quadruped",
        "left_tripod",
        ("stabilize_left_tripod", "raise_right"),
        "four-point stance; COM brought to the left tripod's ZMP before lifting",
    ),
    Transition(
        "left_tripod",
        "quadruped",
        ("place_right", "stabilize_quadruped"),
        "right endpoint raised, left tripod stable",
    ),
    Transition(
        "quadruped",
        "right_tripod",
        ("stabilize_right_tripod", "raise_left"),
        "four-point stance; COM brought to the right tripod's ZMP before lifting",
    ),
    Transition(
        "right_tripod",
        "quadruped",
        ("place_left", "stabilize_quadruped"),
        "left endpoint raised, right tripod stable",
    ),
    Transition(
        "quadruped",
        "balancing",
        ("pushup(theta1_ref=0): shoulder ◁ forelimb", "activate LQR", "withdraw endpoints"),
        "stable quadruped",
    ),
    Transition(
        "balancing",
        "quadruped",
        ("position endpoints for a four-point brace", "deactivate LQR"),
        "balancing under LQR",
    ),
    Transition("quadruped", "prone", ("pushup(theta1_ref=pi/2): set-down",), "stable quadruped"),
)


def transition_graph() -> nx.DiGraph:
    """Fig. 2: postures as nodes, transitions as edges with ``controllers`` and ``precondition``."""
    g = nx.DiGraph()
    g.add_nodes_from(POSTURES)
    for t in TRANSITIONS:
        g.add_edge(t.source, t.target, controllers=t.controllers, precondition=t.precondition)
    return g


def posture_path(source: str, target: str) -> list[Transition]:
    """The shortest sequence of transitions from ``source`` to ``target``."""
    for name in (source, target):
        if name not in POSTURES:
            raise ValueError(f"unknown posture {name!r}; the graph has {', '.join(POSTURES)}")
    g = transition_graph()
    nodes = nx.shortest_path(g, source, target)
    by_edge = {(t.source, t.target): t for t in TRANSITIONS}
    return [by_edge[(a, b)] for a, b in zip(nodes, nodes[1:], strict=False)]
