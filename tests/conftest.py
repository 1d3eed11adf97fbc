"""Shared helpers: seeded random connected graphs of the kinds the brief asks for."""

from __future__ import annotations

import itertools
import random

import networkx as nx
import pytest

from resgame_milp.connectivity import components, edge_connectivity, lambda_hat
from resgame_milp.graphs import Network, as_network


def random_connected_graph(rng: random.Random, max_nodes: int = 7, max_edges: int = 10) -> nx.Graph:
    """A random connected simple graph: tree, cycle, complete, bridged blocks or G(n, m)."""
    kind = rng.choice(["tree", "cycle", "complete", "bridge", "gnm", "gnm", "gnm"])
    n = rng.randint(2, max_nodes)
    if kind == "tree" or n == 2:
        g = nx.random_labeled_tree(n, seed=rng.randint(0, 10**9)) if n > 2 else nx.path_graph(2)
    elif kind == "cycle":
        g = nx.cycle_graph(max(n, 3))
    elif kind == "complete":
        g = nx.complete_graph(min(n, 5))
    elif kind == "bridge":
        k = max(3, n // 2)
        g = nx.disjoint_union(nx.cycle_graph(k), nx.complete_graph(rng.randint(2, 4)))
        g.add_edge(0, k)
    else:
        while True:
            m = rng.randint(n - 1, min(max_edges, n * (n - 1) // 2))
            g = nx.gnm_random_graph(n, m, seed=rng.randint(0, 10**9))
            if nx.is_connected(g):
                break
    while g.number_of_edges() > max_edges:
        # drop a non-bridge edge to respect the size limit
        bridges = set(nx.bridges(g))
        cand = [e for e in g.edges() if e not in bridges and (e[1], e[0]) not in bridges]
        if not cand:
            break
        g.remove_edge(*rng.choice(cand))
    return g


def brute_force_matrix(net: Network) -> list[list[int]]:
    """eq. (lam) straight from the definition: min over attack sets, max over recovery sets."""
    m = net.m
    out = [[0] * (m + 1) for _ in range(m + 1)]
    for a in range(m + 1):
        for d in range(a + 1):
            best = None
            for att in itertools.combinations(range(m), a):
                inner = max(
                    lambda_hat(net.n, [net.edges[e] for e in range(m) if e not in set(att) - set(rec)])
                    for rec in itertools.combinations(att, d)
                )
                best = inner if best is None else min(best, inner)
            out[a][d] = best
    return out


@pytest.fixture
def rng() -> random.Random:
    return random.Random(20261212)


def tree_with_chords(seed: int, n: int = 30, m: int = 40) -> Network:
    """A random labelled tree on n nodes plus random chords up to m edges (leafy, like the
    road and power networks whose column 0 the partition MILP cannot finish)."""
    rng = random.Random(seed)
    g = nx.random_labeled_tree(n, seed=seed)
    while g.number_of_edges() < m:
        g.add_edge(*rng.sample(range(n), 2))
    return as_network(g, name=f"tree+chords-{seed}")


def small_networks(seed: int, count: int, max_nodes: int = 7, max_edges: int = 10) -> list[Network]:
    r = random.Random(seed)
    return [
        as_network(random_connected_graph(r, max_nodes, max_edges), name=f"random-{seed}-{i}") for i in range(count)
    ]


def edge_subsets(m: int):
    """Every subset of the edge indices 0..m-1, smallest first."""
    for r in range(m + 1):
        yield from itertools.combinations(range(m), r)


def all_certificates(net, k: int) -> list[frozenset[int]]:
    """All k-certificates (edge sets S with (V, S) k-edge-connected); k = 1: connected spanning.
    A node with fewer than k edges of S rules S out before the connectivity oracle runs."""
    out = []
    for s in edge_subsets(net.m):
        edges = [net.edges[i] for i in s]
        if len(edges) < net.n - 1:
            continue
        degree = [0] * net.n
        for u, w in edges:
            degree[u] += 1
            degree[w] += 1
        if min(degree) < k:
            continue
        if components(net.n, edges)[0] == 1 and edge_connectivity(net.n, edges) >= k:
            out.append(frozenset(s))
    return out
