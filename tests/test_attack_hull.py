"""Column 0's convex hull by max-flows (matrix/milp/attack_hull.py; docs/theory.md, "Column 0's
convex hull"): the attack value against every partition of small graphs, the hull against
enumerated column 0, and the engine with and without it."""

from __future__ import annotations

import random
import time

import networkx as nx
import numpy as np
import pytest

from resgame_milp.graphs import as_network
from resgame_milp.matrix.milp import milp_matrix
from resgame_milp.matrix.milp.attack_hull import attack_hull, attack_value
from resgame_milp.matrix.milp.levels import new_level_state, solve_level
from resgame_milp.matrix.milp.options import EngineOptions
from resgame_milp.matrix.result import validate_matrix
from tests.conftest import small_networks, tree_with_chords
from tests.test_column0 import min_kcuts_from_enumeration


def ends(net):
    return np.array([e[0] for e in net.edges]), np.array([e[1] for e in net.edges])


def all_partitions(n: int):
    """Every partition of 0..n−1 as labels (restricted growth strings)."""
    labels = [0] * n

    def grow(i: int, top: int):
        if i == n:
            yield np.array(labels)
            return
        for c in range(top + 2):
            labels[i] = c
            yield from grow(i + 1, max(top, c))

    yield from grow(1, 0)


def structured(seed: int) -> list:
    r = random.Random(seed)
    tree = nx.random_labeled_tree(7, seed=seed)
    bridged = nx.disjoint_union(nx.cycle_graph(4), nx.complete_graph(3))
    bridged.add_edge(0, 4)
    chorded = nx.cycle_graph(7)
    chorded.add_edge(0, r.randrange(2, 6))
    return [tree, nx.cycle_graph(6), nx.complete_graph(5), bridged, chorded, nx.path_graph(2), nx.star_graph(5)]


GRAPHS = [as_network(g) for g in structured(3)] + small_networks(2026, 30, max_nodes=8, max_edges=14)


def column0(net) -> dict[int, int]:
    """λ_k for k = 1..n from the enumerated matrix (F2), keyed by k."""
    return {1: 0, **dict(zip(range(2, net.n + 1), min_kcuts_from_enumeration(net), strict=True))}


@pytest.mark.parametrize("net", GRAPHS[:20], ids=lambda n: n.name)
def test_attack_value_is_the_least_over_all_partitions(net):
    u, v = ends(net)
    parts = list(all_partitions(net.n))
    for p, q in [(0, 1), (1, 1), (1, 2), (2, 1), (3, 2), (5, 3), (9, 4), (1, 7)]:
        h, labels = attack_value(net.n, u, v, p, q)
        best = min(q * int(np.sum(lab[u] != lab[v])) - p * (int(lab.max()) + 1) for lab in parts)
        assert h == best, (net.edges, p, q)
        assert q * int(np.sum(labels[u] != labels[v])) - p * (int(labels.max()) + 1) == h  # it attains H
        assert sorted(set(labels.tolist())) == list(range(int(labels.max()) + 1))


@pytest.mark.parametrize("net", GRAPHS, ids=lambda n: n.name)
def test_hull_is_the_rounded_lower_convex_hull_of_column0(net):
    lam = column0(net)
    u, v = ends(net)
    hull = attack_hull(net.n, u, v)
    assert hull.complete
    for k, (cut, labels) in hull.points.items():  # exact points, with a partition of k parts
        assert cut == lam[k] and int(labels.max()) + 1 == k and int(np.sum(labels[u] != labels[v])) == cut
    # the lower convex hull of (k, λ_k), from the enumerated values
    pts = sorted(lam.items())
    low: list[tuple[int, int]] = []
    for x, y in pts:
        while len(low) >= 2 and (low[-1][1] - low[-2][1]) * (x - low[-2][0]) >= (y - low[-2][1]) * (
            low[-1][0] - low[-2][0]
        ):
            low.pop()
        low.append((x, y))
    assert all(k in hull.points for k, _ in low)  # every hull vertex is found
    conv = np.interp(np.arange(1, net.n + 1), [x for x, _ in low], [y for _, y in low])
    bound = hull.lower()
    assert [int(bound[k]) for k in range(1, net.n + 1)] == [int(np.ceil(c - 1e-9)) for c in conv]
    assert all(bound[k] <= lam[k] for k in range(1, net.n + 1))


def test_hull_past_the_deadline_is_still_valid():
    net = as_network(nx.random_labeled_tree(30, seed=1))
    u, v = ends(net)
    hull = attack_hull(net.n, u, v, deadline=time.time() - 1)
    assert not hull.complete and set(hull.points) == {1, net.n} and hull.oracle_calls == 0
    assert (hull.lower()[2:-1] == 0).all() and hull.lower()[net.n] == net.m


def test_column0_with_the_hull_equals_enumeration_and_the_engine_without_it():
    """The partition path (frontier DP off) with and without the hull: the same α_0, equal to
    enumeration on small graphs; on leafy graphs of 50 nodes, where the hull decides targets that
    would need a partition MILP, against the engine without the hull."""
    on = EngineOptions(use_dp=False, kernel_search=False)  # the hull alone: what this test measures
    off = EngineOptions(use_dp=False, hull=False, kernel_search=False)
    for net in GRAPHS:
        lam = column0(net)
        a = solve_level(net, 0, new_level_state(0), options=on)
        assert a["alpha"] == [lam[k] for k in range(2, net.n + 1)], net.edges
    used, milps = 0, [0, 0]
    for seed in range(4):
        net = tree_with_chords(seed, 50, 49 + 15)  # a tree plus 0.3 n chords
        a = solve_level(net, 0, new_level_state(0), options=on)
        b = solve_level(net, 0, new_level_state(0), options=off)
        assert a["alpha"] == b["alpha"] and a["done"] and b["done"]
        hull = a["core"]["stats"].get("hull")  # (leaves peeled: column 0 of the 2-core)
        used += bool(hull and hull["complete"] and hull["points"] > 2)
        milps[0] += a["core"]["stats"]["master"]
        milps[1] += b["core"]["stats"]["master"]
    assert used == 4 and milps[0] < milps[1], (used, milps)  # measured 2026-12-24: 24 against 75 MILPs


def test_matrix_with_the_hull_under_truncation_and_jobs():
    net = tree_with_chords(7, 40, 39 + 12)
    ref = milp_matrix(net, options=EngineOptions(hull=False))
    for opts in (EngineOptions(), EngineOptions(use_dp=False)):
        got = milp_matrix(net, options=opts, jobs=2)
        assert got.is_exact and (got.values == ref.values).all()
        validate_matrix(got, require_witnesses=True)
        cut = milp_matrix(net, options=opts, max_attack=6)
        assert (cut.values_up_to(6) == ref.values[:7, :7]).all()
