import pytest

from dexmo.posture.graph import POSTURES, posture_path, transition_graph


def test_fig2_graph_is_strongly_connected():
    import networkx as nx

    g = transition_graph()
    assert set(g.nodes) == set(POSTURES)
    assert nx.is_strongly_connected(g)
    assert g.edges["quadruped", "left_tripod"]["controllers"][-1] == "raise_right"


def test_path_from_prone_to_balancing():
    path = posture_path("prone", "balancing")
    assert [t.target for t in path] == ["quadruped", "balancing"]
    assert "activate LQR" in path[-1].controllers
    with pytest.raises(ValueError, match="unknown posture 'sitting'"):
        posture_path("sitting", "prone")
