"""The local search over the chain kernel's partitions (matrix/milp/kernel_search.py;
docs/theory.md, "Column 0: searching the kernel's partitions")."""

from __future__ import annotations

import random

import networkx as nx
import numpy as np

from resgame_milp.graphs import as_network
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import milp_matrix
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.kernel_search import INFEASIBLE, KernelSearch
from resgame_milp.matrix.milp.levels import new_level_state, solve_level
from resgame_milp.matrix.milp.options import EngineOptions
from resgame_milp.matrix.result import validate_matrix
from tests.conftest import small_networks, tree_with_chords
from tests.test_attack_hull import all_partitions
from tests.test_column0 import CHAIN_NETS, min_kcuts_from_enumeration


def _without_kernel() -> list:
    """Graphs that have no chain kernel (the search then works on every node): a cycle, K4, the
    Petersen graph, K2,3 with a pendant edge, and small random graphs."""
    g = nx.complete_bipartite_graph(2, 3)
    g.add_edge(0, 5)
    fixed = [nx.cycle_graph(6), nx.complete_graph(4), nx.petersen_graph(), g]
    return [as_network(h) for h in fixed] + small_networks(77, 8, max_nodes=7, max_edges=11)


def test_price_and_expansion_agree_and_the_least_price_is_lambda_k():
    """For every partition of the kernel nodes (all of them: kernels of at most 7 nodes) and every
    k: the expansion cuts exactly the price's edges into at least k components; and the least
    price over all kernel partitions is λ_k, against enumeration (the kernel model of
    docs/theory.md, with the links used as the closed form says)."""
    tried = 0
    for net in [*CHAIN_NETS, *_without_kernel()]:
        search = KernelSearch(net.n, net.edges)
        if search.size > 7:
            continue
        tried += 1
        eg = EdgeGraph(net)
        truth = min_kcuts_from_enumeration(net)
        least = {k: INFEASIBLE for k in range(2, net.n + 1)}
        for klab in all_partitions(search.size):
            for k in range(2, net.n + 1):
                price = search.cost(klab, k)
                least[k] = min(least[k], price)
                if price >= INFEASIBLE:
                    continue
                labels = search.expand(klab, k)
                cut = labels[eg.u] != labels[eg.v]
                assert int(cut.sum()) == price, (net.edges, klab, k)
                assert len(np.unique(labels)) >= k and eg.components(~cut)[0] >= k
                assert np.array_equal(search.project(labels), np.unique(klab, return_inverse=True)[1])
        assert [least[k] for k in range(2, net.n + 1)] == truth, net.edges
    assert tried >= 25, tried


def test_search_returns_valid_partitions_and_stops_at_the_bound():
    """From any start the search returns a partition into at least k parts that cuts no more than
    the start's projection prices, never below λ_k (the exact engine's, itself tested against
    enumeration) and, with λ_k as its stopping bound, at λ_k for at least 40 % of the k on these
    leafy graphs (the trees' pendant nodes leave no chain kernel: the search runs on every
    node, from random starts that may miss some of the k labels)."""
    reached = total = 0
    for seed in range(4):
        net = tree_with_chords(seed, 24, 32)
        core_eg = EdgeGraph(net)
        search = KernelSearch(net.n, net.edges)
        st = solve_level(net, 0, new_level_state(0))  # the exact column 0 (tested elsewhere)
        alpha = st["alpha"]
        rng = np.random.default_rng(seed)
        for k in range(2, net.n + 1):
            start = rng.integers(0, k, size=net.n)
            lab = search.search([start], k, alpha[k - 2], rounds=50, seed=k)
            assert lab is not None
            cut = lab[core_eg.u] != lab[core_eg.v]
            assert core_eg.components(~cut)[0] >= k
            assert alpha[k - 2] <= int(cut.sum()) <= search.cost(search.project(start), k)
            reached += int(cut.sum()) == alpha[k - 2]
            total += 1
    assert reached >= total * 2 // 5, (reached, total)  # measured 2026-12-24: 52 of 92


def test_column0_with_the_kernel_search_equals_enumeration_and_needs_fewer_milps():
    """The partition path (frontier DP off) with and without the search: α_0 equal to
    enumeration on small graphs with and without chains; on leafy graphs of 50 nodes the same
    α_0 with fewer partition MILPs; whole matrices with --jobs 2 and truncation valid."""
    on, off = EngineOptions(use_dp=False), EngineOptions(use_dp=False, kernel_search=False)
    for net in [*CHAIN_NETS[:15], *_without_kernel()]:
        truth = min_kcuts_from_enumeration(net)
        a = solve_level(net, 0, new_level_state(0), options=on)
        assert a["alpha"] == truth, net.edges
    milps = [0, 0]
    calls = 0
    for seed in range(2):
        net = tree_with_chords(100 + seed, 50, 49 + 15)
        a = solve_level(net, 0, new_level_state(0), options=on)
        b = solve_level(net, 0, new_level_state(0), options=off)
        assert a["alpha"] == b["alpha"] and a["done"] and b["done"]
        milps[0] += a["core"]["stats"]["master"]
        milps[1] += b["core"]["stats"]["master"]
        calls += a["core"]["stats"].get("kernel_search", {}).get("calls", 0)
    assert calls > 0 and milps[0] < milps[1], (calls, milps)  # measured 2026-12-24: 7 against 16
    rng = random.Random(5)
    net = tree_with_chords(11, 40, 39 + 12)
    ref = milp_matrix(net, options=EngineOptions(kernel_search=False))
    got = milp_matrix(net, options=on, jobs=2)
    assert got.is_exact and (got.values == ref.values).all()
    validate_matrix(got, require_witnesses=True)
    k = rng.randint(3, 8)
    cut = milp_matrix(net, options=on, max_attack=k)
    assert cut.rows_exact and (cut.values_up_to(k) == ref.values[: k + 1, : k + 1]).all()


def test_kernel_search_on_graphs_with_chains_equals_enumeration_in_whole_matrices():
    """Whole matrices through the search (DP off, hull on and off) equal enumeration."""
    for net in CHAIN_NETS[:12]:
        if net.m > 18:
            continue
        ref = enumerate_matrix(net)
        for opts in (EngineOptions(use_dp=False), EngineOptions(use_dp=False, hull=False)):
            got = milp_matrix(net, options=opts)
            assert got.is_exact and (got.values == ref.values).all(), net.edges
            validate_matrix(got, require_witnesses=True)


def test_kernel_search_options_are_checked():
    import pytest

    from resgame_milp.errors import InputError

    for bad, rule in (
        ({"kernel_search_rounds": -1}, "kernel_search_rounds must be an integer >= 0"),
        ({"kernel_search_rounds": 2.5}, "kernel_search_rounds must be an integer >= 0"),
        ({"kernel_search_seconds": -0.5}, "kernel_search_seconds must be a number >= 0"),
        ({"kernel_search_seconds": float("nan")}, "kernel_search_seconds must be a number >= 0"),
        ({"kernel_search_seconds": "1"}, "kernel_search_seconds must be a number >= 0"),
    ):
        with pytest.raises(InputError, match=rule):
            EngineOptions(**bad)
    assert EngineOptions(kernel_search_rounds=0, kernel_search_seconds=0).kernel_search_rounds == 0
