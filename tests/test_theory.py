"""docs/theory.md checked by brute force on small graphs (all edge subsets)."""

from __future__ import annotations

import itertools
import random

import networkx as nx
import numpy as np
import pytest

from resgame_milp.connectivity import components, edge_connectivity, lambda_hat
from resgame_milp.graphs import as_network, load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.levels import new_level_state, only_trivial_min_cuts, seed_level
from resgame_milp.thresholds import attack_threshold
from tests.conftest import all_certificates, edge_subsets, random_connected_graph, small_networks

NETS = small_networks(99, 30, max_nodes=6, max_edges=9)


def _kept(net, removed) -> list[tuple[int, int]]:
    gone = set(removed)
    return [e for i, e in enumerate(net.edges) if i not in gone]


@pytest.mark.parametrize("net", NETS, ids=lambda n: n.name)
def test_f2_column0_is_minimum_k_cuts(net):
    v = enumerate_matrix(net).values
    lam = int(v[0, 0])
    # λ_k: fewest removed edges leaving at least k components
    best = {}
    for f in edge_subsets(net.m):
        c, _ = components(net.n, _kept(net, f))
        for k in range(2, c + 1):
            best[k] = min(best.get(k, net.m + 1), len(f))
    assert best[2] == lam and best[net.n] == net.m
    for a in range(lam, net.m + 1):
        k_star = max(k for k, lk in best.items() if lk <= a)
        assert v[a, 0] == -(k_star - 1)


def _rho(attack: frozenset[int], certs: list[frozenset[int]]) -> int:
    return min(len(attack & s) for s in certs)


@pytest.mark.parametrize("net", NETS[:12], ids=lambda n: n.name)
def test_f5_covering_characterisation(net):
    v = enumerate_matrix(net).values
    lam = int(v[0, 0])
    attacks = {a: [frozenset(x) for x in itertools.combinations(range(net.m), a)] for a in range(net.m + 1)}
    for t in range(1, lam):
        certs = all_certificates(net, t + 1)
        for a in range(net.m + 1):
            best = max(_rho(A, certs) for A in attacks[a])  # max over A of min over S of |A ∩ S|
            for d in range(a + 1):
                assert (v[a, d] <= t) == (best >= d + 1), (t, a, d)


@pytest.mark.parametrize("net", NETS[:12], ids=lambda n: n.name)
def test_f6_staircases_and_alpha(net):
    v = enumerate_matrix(net).values
    lam = int(v[0, 0])
    m = net.m
    stairs = []
    alphas = []
    for t in range(lam):
        certs = all_certificates(net, t + 1)
        rho = {A: _rho(A, certs) for a in range(m + 1) for A in map(frozenset, itertools.combinations(range(m), a))}
        if t == 0:  # ρ_0(A) = components of G − A, minus one
            assert all(r == components(net.n, _kept(net, A))[0] - 1 for A, r in rho.items())
        d_t = np.array([max(r for A, r in rho.items() if len(A) == a) - 1 for a in range(m + 1)])
        assert (d_t[:-1] <= d_t[1:]).all() and (d_t[1:] <= d_t[:-1] + 1).all()
        alpha = [min(len(A) for A, r in rho.items() if r >= tau) for tau in range(1, max(rho.values()) + 1)]
        assert all(x < y for x, y in zip(alpha, alpha[1:], strict=False))  # strictly increasing
        if t >= 1:
            assert alpha[0] == lam - t  # α_t(1) = λ − t (F1)
            # the first t + 1 targets in closed form, as levels.seed_level seeds them, and its
            # witnesses: the attack forces τ restorations, the restoration reaches λ ≥ t + 1
            first = [lam - t + tau - 1 for tau in range(1, t + 2)]
            assert alpha[: t + 1] == first
            state = new_level_state(t)
            seed_level(EdgeGraph(net), lam, state)
            assert state["alpha"][: t + 1] == first
            # the top level also seeds α(τ) = τ for every τ up to the number f of edges that lie
            # in a minimum cut (they lie in every λ-certificate) when that settles the level:
            # f = |E|, or a truncation limit of at most f, or f + 1 with α(f + 1) ≥ f + 2 kept as
            # the pending bound; the brute force agrees
            forced = sum(1 for e in range(m) if edge_connectivity(net.n, _kept(net, [e])) < lam)
            seeded = t + 1
            with_pair = len(alpha) > forced and alpha[forced] == forced + 2
            if t == lam - 1 and (forced >= m - 2 or (forced == m - 3 and with_pair)):
                seeded = len(alpha)  # the top level's rules settle the whole level (f + 1..f + 3 ≥ M)
            elif lam == 3 and t == 1 and len(state["alpha"]) == 3:  # α_1(3) = 4 or 5 from the cuts
                seeded = 3  # ("The target after them", "Level one at five edges"), checked next
            assert len(state["alpha"]) == seeded
            assert state["alpha"] == alpha[: len(state["alpha"])]
            if t == lam - 1:
                if forced == m - 1:  # without a limit too: α(M) ≥ M + 1, so the level is done
                    assert state["pending"] == {"tau": m, "lower": m + 1}
                assert alpha[:forced] == list(range(1, forced + 1))
                assert all(x >= forced + 2 for x in alpha[forced:])  # α(f + 1) ≥ f + 2
                for limit in (forced, forced + 1):
                    cut = new_level_state(t)
                    seed_level(EdgeGraph(net), lam, cut, limit=limit)
                    top = min(forced, limit)
                    assert cut["alpha"] == list(range(1, top + 1)) and cut["done"] == (top == m)
                    if limit == forced + 1 <= m:
                        assert cut["pending"] == {"tau": forced + 1, "lower": forced + 2}
                    for tau, (att, rest) in enumerate(zip(cut["attack"], cut["restore"], strict=True), start=1):
                        assert rho[frozenset(att)] >= tau and rest == att
            for tau, (att, rest) in enumerate(zip(state["attack"], state["restore"], strict=True), start=1):
                assert rho[frozenset(att)] >= tau and len(rest) == tau and set(rest) <= set(att)
                kept = [e for i, e in enumerate(net.edges) if i not in set(att) - set(rest)]
                assert lambda_hat(net.n, kept) >= t + 1
            # the target after them, when the only minimum cuts are stars: α_t(t + 2) ≥ λ + 2
            if t <= lam - 2 and len(alpha) >= t + 2 and only_trivial_min_cuts(EdgeGraph(net), lam):
                assert alpha[t + 1] >= lam + 2
            assert all(d_t[a] <= max(-1, a - lam + t) for a in range(m + 1))  # the time-limit bound
        stairs.append(d_t)
        alphas.append(alpha)
    for t in range(1, lam):
        assert (stairs[t - 1] <= stairs[t]).all()
        assert all(x <= y for x, y in zip(alphas[t], alphas[0], strict=False))  # α_t ≤ α_0 (the hint)
    for a in range(m + 1):  # the value formula of F6 rebuilds the matrix
        for d in range(a + 1):
            if d <= stairs[0][a]:
                want = -(stairs[0][a] + 1) + d
            else:
                want = next((t for t in range(1, lam) if d <= stairs[t][a]), lam)
            assert v[a, d] == want


def test_attack_threshold_properties():
    for net in NETS:
        v = enumerate_matrix(net).values.astype(float)
        b, _ = attack_threshold(v)
        lam = int(v[0, 0])
        has_bridge = any(True for _ in nx.bridges(net.to_networkx()))
        assert b <= 1 + 1e-12
        assert (abs(b - 1) < 1e-12) == has_bridge
        if lam >= 2:
            assert b < 2 / lam
    for n in (3, 4, 5, 6):
        kn = enumerate_matrix(load_graph(f"complete:{n}")).values.astype(float)
        assert attack_threshold(kn)[0] == pytest.approx(2 / n)
        cn = enumerate_matrix(load_graph(f"cycle:{n}")).values.astype(float)
        assert attack_threshold(cn)[0] == pytest.approx((n - 1) / n)


def test_lambda_hat_monotone_under_adding_edges():
    """The elementary fact every proof above uses."""
    for net in NETS[:10]:
        for f in edge_subsets(net.m):
            base = lambda_hat(net.n, _kept(net, f))
            for e in f:
                assert lambda_hat(net.n, _kept(net, set(f) - {e})) >= base
    assert as_network([(0, 1)]).m == 1


def _alpha_through(net, forced: int | None, tau: int) -> int | None:
    """min |B| with c(H − B) ≥ τ + 1 (and edge ``forced`` in B), by brute force; None if none."""
    from resgame_milp.connectivity import components

    for size in range(0, net.m + 1):
        for b in itertools.combinations(range(net.m), size):
            if forced is not None and forced not in b:
                continue
            c, _ = components(net.n, [e for i, e in enumerate(net.edges) if i not in set(b)])
            if c >= tau + 1:
                return size
    return None


def test_degree2_chain_needs_more_than_the_reduced_column0():
    """docs/theory.md, "Degree-2 chains": replacing edge e = uw of H by a path with L inner nodes
    gives α^G(τ) = min(α^H(τ), min over 1 ≤ x ≤ min(L, τ) of x + α^H_{∋e}(τ − x)), with α^H_{∋e}(σ)
    the fewest edges containing e that leave σ + 1 components; and chains of the same length in the
    same graph H can give different columns (pinned below), so no rule from H's column 0 alone exists."""
    rng = random.Random(17)
    checked = 0
    while checked < 25:
        h = as_network(random_connected_graph(rng, max_nodes=5, max_edges=7))
        e = rng.randrange(h.m)
        length = rng.randint(1, 3)
        u, w = h.edges[e]
        path = [u, *range(h.n, h.n + length), w]
        g = as_network([x for i, x in enumerate(h.edges) if i != e] + list(zip(path, path[1:], strict=False)))
        if g.m > 12:
            continue
        col = enumerate_matrix(g).values[:, 0]
        for tau in range(1, g.n):
            want = min(a for a in range(g.m + 1) if col[a] <= -tau)  # fewest edges leaving τ + 1 parts
            options = [_alpha_through(h, None, tau)]
            for x in range(1, min(length, tau) + 1):
                through = _alpha_through(h, e, tau - x)
                options.append(None if through is None else x + through)
            assert want == min(v for v in options if v is not None), (h.edges, e, length, tau)
        checked += 1
    # the same H (a triangle with a pendant edge), chains of one inner node on different edges.
    # The columns follow from the definition by hand: on the pendant chain 0-4-3 two cuts already
    # leave 3 parts (0, 4, the triangle), so λ̂(2, 0) = −2; on the 4-cycle 3-1-4-2 two cuts leave
    # only 2 parts however they are placed, so λ̂(2, 0) = −1; every further cut adds one part.
    h = as_network([(0, 3), (1, 2), (1, 3), (2, 3)])
    bridge = as_network([(1, 2), (1, 3), (2, 3), (0, 4), (4, 3)])
    cycle = as_network([(0, 3), (1, 3), (2, 3), (1, 4), (4, 2)])
    assert enumerate_matrix(bridge).values[:, 0].tolist() == [1, -1, -2, -2, -3, -4]
    assert enumerate_matrix(cycle).values[:, 0].tolist() == [1, -1, -1, -2, -3, -4]
    assert h.m == 4 and bridge.m == cycle.m == 5


def _three_connected_graphs(count: int, seed: int) -> list:
    """Small graphs with λ = 3: named ones (K4, the prism, K3,3, the cube, the Wagner graph, the
    Petersen graph, a triangle-rich cubic graph) and random ones (random cubic graphs, dense
    random graphs with a node of degree 3), some with nontrivial 3-edge cuts."""
    r = random.Random(seed)
    graphs = [
        nx.complete_graph(4),
        nx.circular_ladder_graph(3),
        nx.complete_bipartite_graph(3, 3),
        nx.hypercube_graph(3),
        nx.circulant_graph(8, [1, 4]),
        nx.petersen_graph(),
        nx.truncated_tetrahedron_graph(),
    ]
    tries = 0
    while len(graphs) < count and tries < 10_000:
        tries += 1
        if r.random() < 0.5:
            g = nx.random_regular_graph(3, 2 * r.randint(3, 6), seed=r.randint(0, 10**6))
        else:
            g = nx.gnm_random_graph(r.randint(5, 8), r.randint(9, 14), seed=r.randint(0, 10**6))
        if g.number_of_edges() <= 15 and nx.is_connected(g) and nx.edge_connectivity(g) == 3:
            graphs.append(g)
    return [as_network(g, name=f"lambda3-{i}") for i, g in enumerate(graphs)]


def test_three_cuts_and_the_third_target_of_level_one():
    """docs/theory.md, "The target after them": kcut_bounds.three_cuts lists every 3-edge cut
    (against all node sets), and α_1(3) = 4 exactly when four edges lie pairwise in common
    3-edge cuts (against brute force over every 4-edge attack and every restoration of it)."""
    from resgame_milp.matrix.milp.kcut_bounds import cocut_clique, three_cuts

    seen = {True: 0, False: 0}
    for net in _three_connected_graphs(40, 3):
        eg = EdgeGraph(net)
        trivial, other = three_cuts(eg)
        truth = set()
        for mask in range(1, 2 ** (net.n - 1)):  # node sets without the last node
            cut = tuple(i for i, (a, b) in enumerate(net.edges) if ((mask >> a) & 1) != ((mask >> b) & 1))
            if len(cut) == 3:
                truth.add(cut)
        assert set(trivial) | set(other) == truth, net.edges
        assert len(set(trivial) | set(other)) == len(trivial) + len(other)
        # α_1(3) ≤ 4 iff some 4-edge attack needs 3 restorations for 2-edge-connectivity, i.e.
        # restoring any two of its edges (or fewer: a subgraph) leaves G minus the other two
        # without 2-edge-connectivity
        bad = {pair: lambda_hat(net.n, _kept(net, pair)) < 2 for pair in itertools.combinations(range(net.m), 2)}
        needs_three = any(
            all(bad[pair] for pair in itertools.combinations(attack, 2))
            for attack in itertools.combinations(range(net.m), 4)
        )
        clique = cocut_clique(trivial + other)
        assert (clique is not None) == needs_three, net.edges
        seen[needs_three] += 1
        if clique is not None:  # the witness: any three of the four restore 2-edge-connectivity
            assert all(lambda_hat(net.n, _kept(net, [e])) >= 2 for e in clique)
    # no graph here has such four edges (nor did 2,128 random graphs with λ = 3 tried while writing
    # this; docs/theory.md): the clique search itself on cut families that do have one
    assert seen[False] > 30
    assert cocut_clique([(0, 1, 2), (0, 3, 9), (1, 3, 8), (2, 3, 7)]) == [0, 1, 2, 3]
    assert cocut_clique([(0, 1, 2), (0, 3, 9), (1, 3, 8), (4, 5, 6)]) is None
    assert cocut_clique([(5, 6, 7), (1, 5, 6), (1, 7, 9), (1, 2, 3)]) == [1, 5, 6, 7]


def test_target_after_the_seeds_with_only_trivial_minimum_cuts():
    """docs/theory.md, "The target after them": when every minimum cut is a star
    (levels.only_trivial_min_cuts proves it), α_t(t + 2) ≥ λ + 2 for 1 ≤ t ≤ λ − 2, against brute
    force over certificates on small graphs with λ = 3 and 4; and rows m^A ≤ λ + 2 of the
    truncated engine, which starts from that bound, equal enumeration."""
    from resgame_milp.matrix.milp import milp_matrix

    graphs = [  # at most 12 edges: the brute force lists every certificate
        nx.complete_graph(4),
        nx.complete_graph(5),
        nx.octahedral_graph(),
        nx.complete_bipartite_graph(3, 3),
        nx.hypercube_graph(3),
        nx.circulant_graph(8, [1, 4]),
    ]
    checked = 0
    for i, g in enumerate(graphs):
        net = as_network(g, name=f"trivial-cuts-{i}")
        lam = edge_connectivity(net.n, net.edges)
        eg = EdgeGraph(net)
        if not only_trivial_min_cuts(eg, lam):
            continue
        checked += 1
        truth = enumerate_matrix(net).values
        for t in range(1, lam - 1):
            certs = all_certificates(net, t + 1)
            attacks = itertools.combinations(range(net.m), lam + 1)
            assert all(_rho(frozenset(A), certs) < t + 2 for A in attacks), (net.name, t)
        k = lam + 2
        res = milp_matrix(net, max_attack=k)
        assert res.rows_exact
        for a in range(k + 1):
            for d in range(a + 1):
                assert res.lower[a, d] == truth[a, d], (net.name, a, d)
    assert checked >= 4


def _one_node_of_degree_three(count: int, seed: int) -> list:
    """4-regular graphs (random, or the circulant C_n(1, 2)) plus a node joined to three of their
    nodes: λ = 3 with a single 3-edge cut, the star of the new node, so that α_1(3) ≥ 6 can occur."""
    r = random.Random(seed)
    out = []
    while len(out) < count:
        n = r.choice([6, 7, 8])
        g = (
            nx.random_regular_graph(4, n, seed=r.randrange(10**6))
            if r.random() < 0.7
            else nx.circulant_graph(n, [1, 2])
        )
        g.add_edges_from((n, x) for x in r.sample(range(n), 3))
        if nx.is_connected(g) and nx.edge_connectivity(g) == 3:
            out.append(as_network(g, name=f"one-three-{len(out)}"))
    return out


def _valid_five(net, broken: dict, attack: list[int], pair: tuple[int, int]) -> bool:
    """Five edges of which every three are in ``broken`` (G without them is not 2-edge-connected),
    with a pair of them whose removal alone keeps G 2-edge-connected."""
    return (
        len(set(attack)) == 5
        and all(broken[x] for x in itertools.combinations(sorted(attack), 3))
        and lambda_hat(net.n, _kept(net, pair)) >= 2
        and set(pair) <= set(attack)
    )


def test_four_cuts_and_level_one_at_five_edges():
    """docs/theory.md, "Level one at five edges (λ = 3)": kcut_bounds.four_cuts lists every 4-edge
    cut (against all node sets); with no four pairwise joined edges, five_edge_attack finds five
    edges of which every three leave G without 2-edge-connectivity exactly when such five exist
    (against brute force over every 5-edge attack), disjoint_cut_attack finds valid ones, and each
    witness pair can stay missing; both answers occur. Then the truncated engine (K = 5 and 6),
    which seeds α_1(3) = 5 or the bound α_1(3) ≥ 6, equals enumeration."""
    from resgame_milp.matrix.milp import milp_matrix
    from resgame_milp.matrix.milp.kcut_bounds import (
        cocut_clique,
        disjoint_cut_attack,
        five_edge_attack,
        four_cuts,
        three_cuts,
    )

    seen = {True: 0, False: 0, "disjoint": 0}
    nets = _three_connected_graphs(40, 23) + _one_node_of_degree_three(16, 29)
    for net in nets:
        eg = EdgeGraph(net)
        truth = set()
        for mask in range(1, 2 ** (net.n - 1)):  # node sets without the last node
            cut = tuple(i for i, (a, b) in enumerate(net.edges) if ((mask >> a) & 1) != ((mask >> b) & 1))
            if len(cut) == 4:
                truth.add(cut)
        four = four_cuts(eg)
        assert four is not None and set(four) == truth and len(four) == len(truth), net.edges
        trivial, other = three_cuts(eg)
        if cocut_clique(trivial + other) is not None or net.m < 6:
            continue
        broken = {x: lambda_hat(net.n, _kept(net, x)) < 2 for x in itertools.combinations(range(net.m), 3)}
        exists = any(
            all(broken[x] for x in itertools.combinations(a, 3)) for a in itertools.combinations(range(net.m), 5)
        )
        found = five_edge_attack(trivial + other, four)
        assert found is not None and (found is not False) == exists, net.edges
        if found is not False:
            assert _valid_five(net, broken, *found), (net.edges, found)
        quick = disjoint_cut_attack(trivial + other)
        if quick is not None:
            assert _valid_five(net, broken, *quick), (net.edges, quick)
            seen["disjoint"] += 1
        seen[exists] += 1
    assert seen[True] >= 20 and seen[False] >= 10 and seen["disjoint"] >= 10, seen
    for net in _three_connected_graphs(10, 31)[7:] + _one_node_of_degree_three(4, 37):
        truth = enumerate_matrix(net).values
        for k in (5, 6):
            res = milp_matrix(net, max_attack=k)
            assert res.rows_exact and (res.values_up_to(k) == truth[: k + 1, : k + 1]).all(), (net.edges, k)


def test_truncated_rows_of_three_connected_graphs_equal_enumeration():
    """The seeded targets of every level (the first t + 1 in closed form, and for λ = 3 the bound
    α_1(3) ≥ 5 or its witness) inside the engine: rows m^A ≤ 5 of the truncated MILP matrix equal
    enumeration on small graphs with λ = 3, and every entry of them is exact with its witness."""
    from resgame_milp.matrix.milp import milp_matrix
    from resgame_milp.matrix.result import validate_matrix

    for net in _three_connected_graphs(16, 11):
        truth = enumerate_matrix(net).values
        res = milp_matrix(net, max_attack=5)
        assert res.rows_exact, net.edges
        for a in range(6):
            for d in range(a + 1):
                assert res.lower[a, d] == truth[a, d], (net.edges, a, d)
        validate_matrix(res, require_witnesses=True)


def _graphs_with_nontrivial_min_cuts(count: int, seed: int) -> list:
    """Small graphs with λ = 2 or 3, most with minimum cuts that are not stars: two dense pieces
    joined by λ disjoint edges, cycles with a chord, ladders, and random G(n, m)."""
    r = random.Random(seed)
    graphs = [nx.ladder_graph(4), nx.circular_ladder_graph(4), nx.cycle_graph(6)]
    while len(graphs) < count:
        kind = r.choice(["glued", "glued", "chord", "gnm"])
        if kind == "glued":
            lam = r.choice([2, 3])
            a = nx.complete_graph(r.randint(lam + 1, 5))
            b = nx.complete_graph(r.randint(lam + 1, 4))
            g = nx.disjoint_union(a, b)
            k = a.number_of_nodes()
            for i in range(lam):
                g.add_edge(i, k + i)
            while g.number_of_edges() > 15:  # inside a piece, keeping its λ + 1 connectivity
                inner = [(x, y) for x, y in g.edges if (x < k) == (y < k)]
                x, y = r.choice(inner)
                g.remove_edge(x, y)
                if nx.edge_connectivity(g) < lam:
                    g.add_edge(x, y)
                    break
        elif kind == "chord":
            n = r.randint(5, 9)
            g = nx.cycle_graph(n)
            g.add_edge(0, r.randint(2, n - 2))
        else:
            g = nx.gnm_random_graph(r.randint(5, 8), r.randint(8, 14), seed=r.randint(0, 10**6))
        if g.number_of_edges() <= 15 and nx.is_connected(g) and nx.edge_connectivity(g) >= 2:
            graphs.append(g)
    return [as_network(g, name=f"mincut-{i}") for i, g in enumerate(graphs)]


def test_min_cut_edges_equal_brute_force():
    """docs/theory.md, "The top level: edges in minimum cuts": EdgeGraph.min_cut_edges lists the
    edges e with λ(G − e) < λ, complete, or a prefix of them when it stops early."""
    beyond_stars = 0
    for net in _graphs_with_nontrivial_min_cuts(80, 5):
        eg = EdgeGraph(net)
        lam = eg.edge_connectivity()
        truth = [e for e in range(net.m) if edge_connectivity(net.n, _kept(net, [e])) < lam]
        assert eg.min_cut_edges(lam, 0, net.m + 1) == (truth, True), net.edges
        f = len(truth)
        for k in range(1, f + 1):  # stops once ``enough`` are found
            assert eg.min_cut_edges(lam, 0, k)[0] == truth[:k]
        found, complete = eg.min_cut_edges(lam, f + 1, net.m + 1)  # more are needed than exist
        assert found == truth[: len(found)] and (found == truth or not complete)
        deg = eg.degree
        beyond_stars += f > sum(1 for a, b in net.edges if lam in (deg[a], deg[b]))
    assert beyond_stars >= 15  # minimum cuts that are not stars add edges


def _joined_cliques(sizes: list[int], joins: list[int]) -> nx.Graph:
    """Cliques of the given sizes in a row, consecutive ones joined by the given numbers of
    disjoint edges."""
    g = nx.Graph()
    start = []
    for k in sizes:
        first = g.number_of_nodes()
        start.append(first)
        g.add_edges_from((first + i, first + j) for i in range(k) for j in range(i + 1, k))
    for i, j in enumerate(joins):
        g.add_edges_from((start[i] + x, start[i + 1] + x) for x in range(j))
    return g


def test_pair_in_a_cut_above_equals_brute_force():
    """levels._pair_in_a_cut_above finds two edges outside the minimum cuts whose removal breaks
    λ-edge-connectivity exactly when such a pair exists (against every pair), through a node of
    degree λ + 1, through the pair search, and proves there is none otherwise; and
    levels._edges_in_cuts_above finds three such edges, every two of them such a pair, exactly when
    they exist (against every triple), through a star, through the search, or none."""
    from resgame_milp.matrix.milp.levels import _edges_in_cuts_above, _pair_in_a_cut_above

    graphs = [as_network(g) for g in (_joined_cliques([5, 5, 5], [2, 3]), _joined_cliques([5, 5], [2]))]
    graphs += [as_network(_joined_cliques([5, 6, 5], [3, 4])), as_network(_joined_cliques([4, 5], [2]))]
    graphs += _graphs_with_nontrivial_min_cuts(60, 7)
    kinds = {"star": 0, "search": 0, "none": 0}
    threes = dict(kinds)
    for net in graphs:
        eg = EdgeGraph(net)
        lam = eg.edge_connectivity()
        forced, complete = eg.min_cut_edges(lam, 0, net.m + 1)
        assert complete
        rest = [e for e in range(net.m) if e not in set(forced)]
        truth = [
            (e, g) for e, g in itertools.combinations(rest, 2) if edge_connectivity(net.n, _kept(net, [e, g])) < lam
        ]
        pair = _pair_in_a_cut_above(eg, lam, forced)
        assert (pair is not False) == bool(truth), net.edges
        if pair:
            assert pair in truth
            at = set(net.edges[pair[0]]) & set(net.edges[pair[1]])
            kinds["star" if any(eg.degree[x] == lam + 1 for x in at) else "search"] += 1
        else:
            kinds["none"] += 1
        # three such edges, every two sharing a (λ + 1)-cut: α(f + 2) = f + 3 (docs/theory.md)
        bad = set(truth)
        triples = [t for t in itertools.combinations(rest, 3) if all(p in bad for p in itertools.combinations(t, 2))]
        two, triple = _edges_in_cuts_above(eg, lam, forced, 3)
        assert two == (list(pair) if pair else pair), net.edges  # one scan, the same pair
        assert (triple is not False) == bool(triples), net.edges
        if triple:
            assert tuple(triple) in triples
            threes["star" if len(set.intersection(*(set(net.edges[e]) for e in triple))) else "search"] += 1
        else:
            threes["none"] += 1
    assert min(kinds.values()) >= 1, kinds
    assert min(threes.values()) >= 1, threes


def test_top_level_settled_by_min_cut_edges_equals_enumeration():
    """The top level t = λ − 1 of a truncated run with K = f, f + 1, f + 2 or f + 3, f the number
    of edges in minimum cuts, is settled without solving (α(τ) = τ for τ ≤ f, α(f + 1) ≥ f + 2,
    α(f + 1) = f + 2 or ≥ f + 3 from the pairs in (λ + 1)-cuts, and with such a pair α(f + 2) =
    f + 3 or ≥ f + 4 from the triples), and the rows m^A ≤ K equal enumeration, every entry exact
    with its witness; K = f + 3 without a pair may need solving."""
    from resgame_milp.matrix.milp import milp_matrix
    from resgame_milp.matrix.milp.levels import _pair_in_a_cut_above
    from resgame_milp.matrix.result import validate_matrix

    checked = settled_at_three = 0
    for net in _graphs_with_nontrivial_min_cuts(40, 6):
        eg = EdgeGraph(net)
        lam = eg.edge_connectivity()
        forced = eg.min_cut_edges(lam, 0, net.m + 1)[0]
        f = len(forced)
        pair = _pair_in_a_cut_above(eg, lam, forced)
        truth = enumerate_matrix(net).values
        for k in {min(f, net.m), min(f + 1, net.m), min(f + 2, net.m), min(f + 3, net.m)}:
            res = milp_matrix(net, max_attack=k)
            assert res.rows_exact, net.edges
            assert (res.values_up_to(k) == truth[: k + 1, : k + 1]).all(), (net.edges, k)
            validate_matrix(res, require_witnesses=True)
            top = res.stats["levels"][lam - 1]
            solved = top["lp"] + top["master"] + top["separations"]
            if k < f + 3:
                assert solved == 0, (net.edges, k, top)
            elif k == f + 3 and isinstance(pair, tuple):  # with a pair the triples settle it
                assert solved == 0, (net.edges, k, top)
                settled_at_three += 1
            checked += 1
    assert checked >= 110 and settled_at_three >= 10, (checked, settled_at_three)


def test_lp_bound_of_an_edge_transitive_graph_is_m_tau_over_s():
    """docs/theory.md, "Why symmetric graphs stay hard": on an edge-transitive graph the LP
    relaxation of target τ of level t over every (t + 1)-certificate is exactly M·τ/s, with s the
    fewest edges of a (t + 1)-certificate. Checked by solving that LP (scipy) over all
    certificates of small edge-transitive graphs. On other graphs uniform y = τ/s is still feasible,
    so the LP is at most M·τ/s, and it is below it somewhere (the rule needs the symmetry)."""
    from scipy.optimize import linprog

    k4_minus_edge = nx.complete_graph(4)
    k4_minus_edge.remove_edge(0, 1)
    graphs = [  # at most 12 edges: every certificate is listed
        (nx.complete_graph(4), True),
        (nx.complete_bipartite_graph(3, 3), True),
        (nx.hypercube_graph(3), True),
        (nx.cycle_graph(7), True),
        (k4_minus_edge, False),
        (nx.circulant_graph(8, [1, 4]), False),  # the Wagner graph: rim and rungs, two edge orbits
    ]
    below = 0
    for i, (g, transitive) in enumerate(graphs):
        net = as_network(g, name=f"lp-{i}")
        lam = edge_connectivity(net.n, net.edges)
        for t in range(1, lam):
            certs = all_certificates(net, t + 1)
            s = min(len(c) for c in certs)
            rows = np.zeros((len(certs), net.m))
            for r, c in enumerate(certs):
                rows[r, list(c)] = 1.0
            for tau in range(1, s + 1):
                lp = linprog(np.ones(net.m), A_ub=-rows, b_ub=-np.full(len(certs), tau), bounds=(0, 1))
                assert lp.status == 0
                if transitive:
                    assert lp.fun == pytest.approx(net.m * tau / s, abs=1e-7), (net.name, t, tau)
                else:
                    assert lp.fun <= net.m * tau / s + 1e-7, (net.name, t, tau)
                    below += lp.fun < net.m * tau / s - 1e-7
    assert below > 0
