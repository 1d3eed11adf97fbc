import random

import networkx as nx

from resgame_milp.connectivity import deficient_cut, edge_connectivity, lambda_hat, lambda_hat_within
from tests.conftest import random_connected_graph


def test_lambda_hat_matches_networkx():
    rng = random.Random(7)
    for _ in range(150):
        g = random_connected_graph(rng, 8, 14)
        # remove a random subset so that disconnected graphs are covered too
        h = g.copy()
        h.remove_edges_from(rng.sample(list(g.edges()), rng.randint(0, g.number_of_edges())))
        h = nx.convert_node_labels_to_integers(h)
        edges = list(h.edges())
        comps = nx.number_connected_components(h)
        expect = nx.edge_connectivity(h) if comps == 1 else -(comps - 1)
        assert lambda_hat(h.number_of_nodes(), edges) == expect
        if comps == 1:
            assert edge_connectivity(h.number_of_nodes(), edges) == expect


def test_deficient_cut_is_a_real_cut():
    rng = random.Random(3)
    for _ in range(100):
        g = nx.convert_node_labels_to_integers(random_connected_graph(rng, 8, 14))
        n, edges = g.number_of_nodes(), list(g.edges())
        lam = nx.edge_connectivity(g)
        assert deficient_cut(n, edges, lam) is None
        side = deficient_cut(n, edges, lam + 1)
        assert side is not None and side[0] and not side.all()
        crossing = sum(1 for u, v in edges if side[u] != side[v])
        assert crossing < lam + 1


def test_lambda_hat_within_equals_lambda_hat_on_subgraphs():
    """The shortcut used when validating matrices (no max-flow when min(λ(G), min degree) ≤ 1)
    gives λ̂ itself on spanning subgraphs of trees, cycles, complete graphs, graphs with
    bridges and random graphs."""
    rng = random.Random(11)
    bases = [nx.path_graph(6), nx.cycle_graph(7), nx.complete_graph(5), nx.barbell_graph(4, 1)]
    bases += [random_connected_graph(rng, 8, rng.randint(8, 20)) for _ in range(40)]
    checked = 0
    for g in bases:
        g = nx.convert_node_labels_to_integers(g)
        n, edges = g.number_of_nodes(), list(g.edges())
        lam = edge_connectivity(n, edges)
        for _ in range(15):
            sub = [e for e in edges if rng.random() < 0.8]
            assert lambda_hat_within(n, sub, lam) == lambda_hat(n, sub), (edges, sub)
            checked += 1
        assert lambda_hat_within(n, edges, lam) == lam
    assert checked == 15 * len(bases)
