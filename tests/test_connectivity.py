import random

import networkx as nx

from resgame_milp.connectivity import deficient_cut, edge_connectivity, lambda_hat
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
