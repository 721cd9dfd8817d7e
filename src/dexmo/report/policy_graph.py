"""Fig. 6 / Fig. 7: the learned greedy policy as a graph, states as nodes, Table I action numbers
on the edges. Only the states the greedy policy visits from the quadruped are drawn."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402

from dexmo.learn.experiment import Trace  # noqa: E402
from dexmo.report.style import save_figure  # noqa: E402


def state_label(state: tuple[int, ...]) -> str:
    """Converged controllers of a state, e.g. '1,10,11' (empty set shown as '-')."""
    on = [str(i + 1) for i, b in enumerate(state) if b]
    return ",".join(on) or "-"


def policy_graph(trace: Trace) -> nx.DiGraph:
    """The greedy policy's visited states and the actions between them."""
    g = nx.DiGraph()
    for s, a, t in zip(trace.states, trace.actions, trace.states[1:], strict=False):
        g.add_edge(state_label(s), state_label(t), action=a)
    return g


def draw_policy_graph(trace: Trace, title: str, path: Path) -> Path:
    """Render the policy graph to ``path`` (SVG or PNG by suffix)."""
    g = policy_graph(trace)
    fig, ax = plt.subplots(figsize=(6.5, 5.0))
    pos = nx.circular_layout(g) if len(g) > 2 else nx.spring_layout(g, seed=0)
    start = state_label(trace.states[0])
    colors = ["#f2b134" if n == start else "#9ecae1" for n in g.nodes]
    nx.draw_networkx_nodes(g, pos, node_color=colors, node_size=1600, edgecolors="#333", ax=ax)
    nx.draw_networkx_labels(g, pos, font_size=8, ax=ax)
    nx.draw_networkx_edges(
        g, pos, arrows=True, arrowsize=18, connectionstyle="arc3,rad=0.15", node_size=1600, ax=ax
    )
    nx.draw_networkx_edge_labels(
        g,
        pos,
        edge_labels=nx.get_edge_attributes(g, "action"),
        font_size=9,
        ax=ax,
        connectionstyle="arc3,rad=0.15",
    )
    ax.set_title(f"{title}\nnodes: converged controllers (Table I ids); edges: action")
    ax.axis("off")
    fig.tight_layout()
    return save_figure(fig, path)
