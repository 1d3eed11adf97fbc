"""Column 0 (minimum k-way cuts, docs/theory.md F2): the frontier DP, the partition MILP, the
spanning-tree row generation and the combinatorial bounds, all against enumeration."""

from __future__ import annotations

import numpy as np
import pytest

from resgame_milp.graphs import as_network, load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp.column0_dp import column0_by_dp
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.kcut_bounds import boundary_profile, kcut_lower_bounds
from resgame_milp.matrix.milp.levels import new_level_state, solve_level
from resgame_milp.matrix.milp.options import EngineOptions
from tests.conftest import small_networks

NETS = small_networks(77, 40, max_nodes=8, max_edges=14)


def min_kcuts_from_enumeration(net) -> list[int]:
    col = enumerate_matrix(net).values[:, 0]
    # λ_k = fewest edges whose deletion leaves >= k components: v(a,0) <= -(k-1)
    return [int(np.flatnonzero(col <= -(k - 1))[0]) for k in range(2, net.n + 1)]


@pytest.mark.parametrize("net", NETS, ids=lambda n: n.name)
def test_frontier_dp_equals_enumeration(net):
    eg = EdgeGraph(net)
    found = column0_by_dp(eg)
    assert found is not None
    kmax, cuts = found
    col = enumerate_matrix(net).values[:, 0]
    lam = int(col[0])
    for a in range(net.m + 1):
        if a >= lam:
            assert col[a] == -(kmax[a] - 1)
    assert [int(c.sum()) for c in cuts] == min_kcuts_from_enumeration(net)
    for k, c in zip(range(2, net.n + 1), cuts, strict=True):
        assert eg.components(~c)[0] >= k  # the witness really leaves k components


@pytest.mark.parametrize("mode", ["partition", "trees"])
def test_milp_column0_paths_equal_enumeration(mode):
    opts = EngineOptions(use_dp=False, column0=mode)
    for net in NETS[:15]:
        st = solve_level(net, 0, new_level_state(0), options=opts)
        assert st["alpha"] == min_kcuts_from_enumeration(net), net.edges


def test_kcut_lower_bounds_are_valid():
    for net in NETS + [load_graph(s) for s in ("petersen", "grid:3x4", "hypercube:3")]:
        eg = EdgeGraph(net)
        lam = int(enumerate_matrix(net).values[0, 0]) if net.m <= 20 else None
        truth = min_kcuts_from_enumeration(net)
        conn, _ = boundary_profile(eg, lam)
        bound = kcut_lower_bounds(conn, np.bincount(np.ravel(net.edges), minlength=net.n))
        for k, value in zip(range(2, net.n + 1), truth, strict=True):
            assert bound[k] <= value


def test_wide_graph_falls_back():
    assert column0_by_dp(EdgeGraph(load_graph("hypercube:5"))) is None


def _brute_beta(net, connected: bool = False) -> list[int]:
    """min |δ(S)| over |S| = s, over all node sets (or the connected ones)."""
    import networkx as nx

    g = net.to_networkx()
    best = [10**9] * (net.n + 1)
    for mask in range(1 << net.n):
        s = bin(mask).count("1")
        if connected and s and not nx.is_connected(g.subgraph([v for v in range(net.n) if (mask >> v) & 1])):
            continue
        cut = sum(((mask >> a) & 1) != ((mask >> b) & 1) for a, b in net.edges)
        best[s] = min(best[s], cut)
    return best


def test_boundary_dp_is_exact_with_witnesses():
    """β(s) = min |δ(S)| over |S| = s by the subset DP, against all 2^n node sets."""
    from resgame_milp.matrix.milp.kcut_bounds import BoundaryDP

    nets = NETS[:30] + [load_graph(s) for s in ("petersen", "grid:3x4", "hypercube:3", "path:2", "star:5")]
    for net in nets:
        dp = BoundaryDP(net.n, list(net.edges))
        assert dp.beta is not None
        assert dp.beta.tolist() == _brute_beta(net), net.edges
        side = np.zeros(net.n, dtype=bool)
        for s in range(net.n + 1):
            side = dp.witness(s)
            assert side.sum() == s
            assert sum(side[a] != side[b] for a, b in net.edges) == dp.beta[s]


def test_best_split_is_a_valid_upper_bound():
    from resgame_milp.matrix.milp.kcut_bounds import best_split

    for net in NETS[:20]:
        eg = EdgeGraph(net)
        truth = min_kcuts_from_enumeration(net)
        labels = np.zeros(net.n, dtype=np.int64)
        cost = 0
        cache: dict = {}
        for k in range(2, net.n + 1):
            got = best_split(eg, labels, cache)
            assert got is not None
            step, new = got
            assert len(np.unique(new)) == k
            cost += step
            assert int(np.sum(new[eg.u] != new[eg.v])) == cost  # the split really costs that
            assert cost >= truth[k - 2]
            labels = new


def test_hypercube5_column0_without_milp():
    """The exact boundary profile makes the k-cut lower bound meet the best-split upper bound on
    Q_5 for every k (measured: no partition MILP is needed), and the column is consistent:
    strictly increasing, λ_2 = 5, λ_32 = M = 80, each witness leaves k components."""
    net = load_graph("hypercube:5")
    eg = EdgeGraph(net)
    st = solve_level(net, 0, new_level_state(0))
    assert st["done"] and st["stats"]["master"] == 0
    alpha = st["alpha"]
    assert alpha[0] == 5 and alpha[-1] == 80 and len(alpha) == 31
    assert all(x < y for x, y in zip(alpha, alpha[1:], strict=False))
    for k, att in zip(range(2, 33), st["attack"], strict=True):
        mask = np.zeros(net.m, dtype=bool)
        mask[att] = True
        assert mask.sum() == alpha[k - 2] and eg.components(~mask)[0] >= k


def test_hypercube5_column0_meets_harpers_bound():
    """Independent oracle: by Harper's edge-isoperimetric theorem a set of s nodes of Q_d spans
    at most h(s) = Σ_{i<s} popcount(i) edges, so λ_k(Q_5) ≥ 80 − max Σ_i h(s_i) over k part
    sizes. Our witnesses attain the column, so meeting this bound proves it optimal."""
    h = [sum(bin(i).count("1") for i in range(s)) for s in range(33)]
    best = np.full((33, 33), -1)
    best[0, 0] = 0
    for p in range(1, 33):
        for total in range(p, 33):
            best[p, total] = max(
                best[p - 1, total - s] + h[s] for s in range(1, total - p + 2) if best[p - 1, total - s] >= 0
            )
    harper = [80 - int(best[k, 32]) for k in range(2, 33)]
    st = solve_level(load_graph("hypercube:5"), 0, new_level_state(0))
    assert st["alpha"] == harper


def test_nontrivial_min_cut_against_all_node_sets():
    """docs/theory.md, "Lower bounds for column 0": the cut test against every S with
    2 ≤ |S| ≤ n − 2, and the boundary bounds it raises against the exact β(s)."""
    from resgame_milp.connectivity import edge_connectivity
    from resgame_milp.matrix.milp.kcut_bounds import nontrivial_min_cut

    decided = {True: 0, False: 0}
    for i, net in enumerate(small_networks(300, 77, max_nodes=8, max_edges=14)):
        eg = EdgeGraph(net)
        lam = edge_connectivity(net.n, net.edges)
        got = nontrivial_min_cut(eg, lam, seed=i)
        beta = _brute_beta(net)
        if got is not None:
            truth = any(beta[s] == lam for s in range(2, net.n - 1))
            assert got == truth, (net.edges, lam)
            decided[got] += 1
        conn, anyset = boundary_profile(eg, lam)
        beta_conn = _brute_beta(net, connected=True)
        assert all(anyset[s] <= beta[s] for s in range(1, net.n))
        assert all(conn[s] <= beta_conn[s] for s in range(1, net.n))
    assert decided[True] > 20 and decided[False] > 20  # both answers were exercised
    assert nontrivial_min_cut(EdgeGraph(load_graph("grid:40x40")), 2) is False  # only the corners


def _two_connected_graphs_with_small_cuts(seed: int, count: int) -> list:
    """Graphs with λ = 2 on 9..14 nodes: two random cubic or 4-regular pieces joined by two edges,
    ladders, grids, cycles with chords and random G(n, m) graphs."""
    import random

    import networkx as nx

    r = random.Random(seed)
    out = [nx.ladder_graph(6), nx.grid_2d_graph(3, 4), nx.grid_2d_graph(3, 5)]
    while len(out) < count:
        kind = r.choice(["joined", "joined", "chords", "gnm"])
        if kind == "joined":
            d = r.choice([3, 4])
            a = nx.random_regular_graph(d, r.choice([6, 8]) if d == 3 else r.choice([5, 6]), seed=r.randint(0, 10**6))
            b = nx.random_regular_graph(d, 6, seed=r.randint(0, 10**6))
            g = nx.disjoint_union(a, b)
            k = a.number_of_nodes()
            g.add_edges_from([(0, k), (1, k + 1)])
        elif kind == "chords":
            n = r.randint(9, 14)
            g = nx.cycle_graph(n)
            for _ in range(r.randint(2, 5)):
                x, y = r.sample(range(n), 2)
                g.add_edge(x, y)
        else:
            g = nx.gnm_random_graph(r.randint(9, 13), r.randint(14, 24), seed=r.randint(0, 10**6))
        if g.number_of_nodes() <= 14 and nx.is_connected(g) and nx.edge_connectivity(g) == 2:
            out.append(g)
    return [as_network(g, name=f"small-cuts-{i}") for i, g in enumerate(out)]


def test_small_cut_floors_against_all_node_sets():
    """docs/theory.md, "Small cuts by size (λ = 2)": kcut_bounds.small_cut_floors is at most the
    exact β(s) for every 2 ≤ s ≤ n − 2 (over every node set), and it is β(s) where it says 2 or 3;
    so is boundary_profile, which uses it. And on two cubic graphs joined by two edges, the bound
    on λ_3 reaches the three-way cut of a node, the rest of its half and the other half."""
    import networkx as nx

    from resgame_milp.matrix.milp import milp_matrix
    from resgame_milp.matrix.milp.kcut_bounds import small_cut_floors
    from resgame_milp.matrix.result import validate_matrix

    tight = {2: 0, 3: 0}
    for net in _two_connected_graphs_with_small_cuts(12, 30):
        eg = EdgeGraph(net)
        floors = small_cut_floors(eg)
        assert floors is not None
        beta = _brute_beta(net)
        for s in range(2, net.n - 1):
            assert floors[s] <= beta[s], (net.edges, s)
            if floors[s] < 4:
                assert floors[s] == beta[s], (net.edges, s)
                tight[int(floors[s])] += 1
        conn, anyset = boundary_profile(eg, 2, small_cuts=True)
        assert all(anyset[s] <= beta[s] for s in range(1, net.n))
        beta_conn = _brute_beta(net, connected=True)
        assert all(conn[s] <= beta_conn[s] for s in range(1, net.n))
    assert min(tight.values()) >= 5, tight
    g = nx.disjoint_union(nx.random_regular_graph(3, 40, seed=1), nx.random_regular_graph(3, 40, seed=2))
    g.add_edges_from([(0, 40), (1, 41)])
    net = as_network(g)
    eg = EdgeGraph(net)
    plain, _ = boundary_profile(eg, 2)
    conn, _ = boundary_profile(eg, 2, small_cuts=True)
    # 3 + 2 edges cut {x}, its half − x and the other half, so λ_3 = 5; the plain floor misses it
    assert kcut_lower_bounds(conn, eg.degree)[3] == 5 > kcut_lower_bounds(plain, eg.degree)[3]
    # inside the engine, without the frontier DP, on 2 × 100 nodes (the exact profile's DP is too
    # wide there): row 4 of column 0 (four removed edges leave two parts) is settled by the bound,
    # with no partition MILP (without the floors it ran one and was open after 20 s)
    h = 100
    g = nx.disjoint_union(nx.random_regular_graph(3, h, seed=1), nx.random_regular_graph(3, h, seed=2))
    g.add_edges_from([(0, h), (1, h + 1)])
    res = milp_matrix(as_network(g), max_attack=4, options=EngineOptions(use_dp=False))
    assert res.rows_exact and res.lower[4, 0] == -1
    assert res.stats["levels"][0]["master"] == 0 and "hull" not in res.stats["levels"][0]
    validate_matrix(res, require_witnesses=True)


def _graphs_of_high_connectivity(seed: int) -> list:
    """Graphs with λ = 4..6 on 6..14 nodes: random regular graphs, dense G(n, m) graphs, two
    cliques joined by a few disjoint edges (a nontrivial minimum cut when they are λ), complete
    graphs (too small for λ + 1 disjoint root edges) and hypercube:4."""
    import random

    import networkx as nx

    from resgame_milp.graphs import as_network

    r = random.Random(seed)
    out = []
    for i in range(36):
        kind = i % 4
        if kind == 0:
            d = r.choice([4, 5])
            n = r.randint(d + 5, 14)
            n += (d * n) % 2  # d·n even
            g = nx.random_regular_graph(d, n, seed=r.randint(0, 10**6))
        elif kind == 1:
            n = r.randint(10, 14)
            g = nx.gnm_random_graph(n, r.randint(3 * n, 4 * n), seed=r.randint(0, 10**6))
        elif kind == 2:  # two cliques K_a, K_b joined by j disjoint edges
            a, b, j = r.randint(5, 7), r.randint(5, 7), r.randint(3, 6)
            g = nx.disjoint_union(nx.complete_graph(a), nx.complete_graph(b))
            g.add_edges_from((x, a + x) for x in range(min(j, a, b)))
        else:
            g = nx.complete_graph(r.randint(5, 8)) if i % 8 == 3 else nx.hypercube_graph(4)
        if not nx.is_connected(g) or nx.edge_connectivity(g) < 4:
            continue
        out.append(as_network(nx.convert_node_labels_to_integers(g), name=f"high{i}"))
    return out


def test_nontrivial_min_cut_for_lambda_four_and_more_against_all_node_sets():
    """docs/theory.md, "No nontrivial minimum cut, any λ": the flow test (and the enumeration it
    falls back to on graphs without λ + 1 disjoint edges) against every S with 2 ≤ |S| ≤ n − 2,
    listed with itertools and counted with networkx."""
    import itertools

    import networkx as nx

    from resgame_milp.connectivity import edge_connectivity
    from resgame_milp.matrix.milp import kcut_bounds

    decided = {True: 0, False: 0}
    nets = _graphs_of_high_connectivity(11) + _graphs_of_high_connectivity(12)
    for net in nets:
        lam = edge_connectivity(net.n, net.edges)
        g = net.to_networkx()
        truth = any(
            nx.cut_size(g, side) == lam
            for s in range(2, net.n // 2 + 1)
            for side in itertools.combinations(range(net.n), s)
        )
        got = kcut_bounds.nontrivial_min_cut(EdgeGraph(net), lam)
        assert got == truth, (net.name, net.edges, lam)
        decided[got] += 1
    assert decided[True] >= 8 and decided[False] >= 8  # both answers were exercised
    # both routes ran: complete graphs have no λ + 1 disjoint edges, the others do
    assert any(net.m == net.n * (net.n - 1) // 2 for net in nets)
    assert any(net.n >= 2 * edge_connectivity(net.n, net.edges) + 2 for net in nets)


def _random_graphs(seed: int, count: int) -> list:
    """Connected graphs of 6..40 nodes of several kinds: G(n, m), trees, cycles, complete graphs,
    two blocks joined by a bridge, and cycles with long chords (chains of degree-2 nodes)."""
    import random

    import networkx as nx

    from resgame_milp.graphs import as_network

    r = random.Random(seed)
    out = []
    for i in range(count):
        kind = i % 6
        n = r.randint(6, 40)
        if kind == 0:
            g = nx.gnm_random_graph(n, r.randint(n, 3 * n), seed=r.randint(0, 10**6))
            g = g.subgraph(max(nx.connected_components(g), key=len)).copy()
        elif kind == 1:
            g = nx.random_labeled_tree(n, seed=r.randint(0, 10**6))
        elif kind == 2:
            g = nx.cycle_graph(n)
        elif kind == 3:
            g = nx.complete_graph(r.randint(3, 9))
        elif kind == 4:
            a = nx.gnm_random_graph(n // 2, n, seed=r.randint(0, 10**6))
            b = nx.gnm_random_graph(n - n // 2, n, seed=r.randint(0, 10**6))
            g = nx.disjoint_union(a.subgraph(max(nx.connected_components(a), key=len)),
                                  b.subgraph(max(nx.connected_components(b), key=len)))  # fmt: skip
            comps = list(nx.connected_components(g))
            g.add_edge(min(comps[0]), min(comps[1]))
        else:
            g = nx.cycle_graph(n)
            for _ in range(r.randint(1, max(1, n // 6))):
                g.add_edge(*r.sample(range(n), 2))
        if g.number_of_nodes() >= 2:
            out.append(as_network(g, name=f"kind{kind}-{i}"))
    return out


def test_bidirectional_paths_count_disjoint_paths_and_give_a_minimum_cut():
    """EdgeGraph._paths (the bidirectional augmenting-path search) against networkx's local edge
    connectivity on random alive masks: it finds min(k, λ_H(s, t)) paths, and when it finds
    fewer than k its side holds s and not t and is crossed by exactly that many alive edges."""
    import random

    import networkx as nx

    r = random.Random(5)
    for net in _random_graphs(11, 60):
        eg = EdgeGraph(net)
        for _ in range(6):
            alive = [r.random() < 0.85 for _ in range(net.m)]
            s, t = r.sample(range(net.n), 2)
            k = r.randint(1, 5)
            h = nx.Graph()
            h.add_nodes_from(range(net.n))
            h.add_edges_from(e for e, keep in zip(net.edges, alive, strict=True) if keep)
            truth = nx.edge_connectivity(h, s, t) if nx.has_path(h, s, t) else 0
            got, side = eg._paths(alive, s, t, k)
            assert got == min(k, truth), (net.edges, s, t, k)
            if got < k:
                assert side is not None and side[s] and not side[t]
                crossing = sum(keep and side[a] != side[b] for (a, b), keep in zip(net.edges, alive, strict=True))
                assert crossing == got
            else:
                assert side is None


def test_part_min_cut_is_the_edge_connectivity():
    import networkx as nx

    from resgame_milp.matrix.milp.kcut_bounds import part_min_cut

    for net in _random_graphs(12, 60):
        value, side = part_min_cut(net.n, list(net.edges))
        assert value == nx.edge_connectivity(net.to_networkx()), net.edges
        assert 0 < side.sum() < net.n
        assert sum(side[a] != side[b] for a, b in net.edges) == value


def test_multistart_splits_are_valid_upper_bounds():
    """Every labelling it returns has at least k parts that are really cut apart, and its cut
    value is never below the true λ_k (enumeration)."""
    from resgame_milp.matrix.milp.kcut_bounds import multistart_splits

    for net in NETS:
        eg = EdgeGraph(net)
        truth = min_kcuts_from_enumeration(net)
        got = multistart_splits(eg, int(truth[0]), net.n)
        for k, labels in got.items():
            cut = labels[eg.u] != labels[eg.v]
            assert eg.components(~cut)[0] >= k
            assert int(cut.sum()) >= truth[k - 2]


def test_shattered_sets_are_valid_upper_bounds():
    """Every labelling has at least k parts that are really cut apart, its cut value is the
    cheapest e(S) + |δ(S)| over the connected sets of k − 1 nodes (brute force over node sets),
    and it is never below the true λ_k (enumeration)."""
    import itertools

    import networkx as nx

    from resgame_milp.matrix.milp.kcut_bounds import shattered_sets

    for net in NETS:
        eg = EdgeGraph(net)
        truth = min_kcuts_from_enumeration(net)
        g = net.to_networkx()
        for k, labels in shattered_sets(eg).items():
            cut = labels[eg.u] != labels[eg.v]
            assert eg.components(~cut)[0] >= k
            assert int(cut.sum()) >= truth[k - 2]
            cheapest = min(
                g.subgraph(c).number_of_edges() + nx.cut_size(g, c)
                for c in itertools.combinations(range(net.n), k - 1)
                if nx.is_connected(g.subgraph(c))
            )
            assert int(cut.sum()) == cheapest


def test_cubic_graphs_with_triangles_get_column0_from_shattered_clusters(monkeypatch):
    """A cubic graph with a triangle has λ_4 ≤ 6 (the triangle's three nodes alone), which the
    greedy from λ_3's two adjacent nodes misses (it finds 7). With the frontier DP and the
    partition MILP off, rows 0..6 must still come out exact, equal to the default engine's
    (which has them), and without the shattered clusters they do not."""
    import networkx as nx

    from resgame_milp.graphs import as_network
    from resgame_milp.matrix.milp import kcut_bounds, milp_matrix

    off = EngineOptions(
        use_dp=False, kcut_max_pairs=0, hull=False, kernel_search=False
    )  # (the hull and the kernel search are ways in too)
    tried = 0
    for seed in range(200):
        g = nx.random_regular_graph(3, 30, seed=seed)
        if not nx.is_connected(g) or sum(nx.triangles(g).values()) != 3:  # exactly one triangle
            continue
        net = as_network(g, name=f"cubic{seed}")
        ref = milp_matrix(net, max_attack=6)
        got = milp_matrix(net, max_attack=6, options=off)
        rows = np.tril(np.ones((7, 7), dtype=bool))
        assert (got.status[:7, :7][rows] == "optimal").all(), net.edges
        assert (got.lower[:7, :7][rows] == ref.lower[:7, :7][rows]).all()
        tried += 1
        if tried == 3:
            break
    assert tried == 3
    monkeypatch.setattr(kcut_bounds, "shattered_sets", lambda eg, max_size=5: {})
    again = milp_matrix(net, max_attack=6, options=off)
    assert (again.status[:7, :7][rows] != "optimal").any()


def test_chain_graphs_column0_exact_without_the_partition_milp():
    """A 2-edge-connected graph has λ_k ≥ k (the k parts' boundaries sum to 2|F| and each is at
    least 2), and cutting k edges of a chain of ≥ k edges reaches it, so a cycle with chords
    and one long chain has λ_k = k for small k. With the partition MILP disabled
    (kcut_max_pairs = 0) and the frontier DP off, the engine must still prove it, from the
    greedy runs that start inside the chain (kcut_bounds.multistart_splits; without them the
    greedy from the first cut it finds stops at λ_2 or λ_3 here, measured)."""
    import random

    import networkx as nx

    from resgame_milp.graphs import as_network

    opts = EngineOptions(
        use_dp=False, kcut_max_pairs=0, hull=False, kernel_search=False
    )  # (the hull and the kernel search are ways in too)
    for seed in range(6):
        r = random.Random(seed)
        n = 120
        g = nx.cycle_graph(n)
        chain = set(range(50, 60))  # nodes 50..59 keep degree 2: a chain of 11 edges, away from node 0
        while g.number_of_edges() < n + 60:
            a, b = r.sample([v for v in range(n) if v not in chain], 2)
            g.add_edge(a, b)
        net = as_network(g, name=f"chain-{seed}")
        assert nx.edge_connectivity(g) == 2
        st = solve_level(net, 0, new_level_state(0), options=opts, limit=5)
        assert st["alpha"][:4] == [2, 3, 4, 5], (seed, st["alpha"], st.get("pending"))
        eg = EdgeGraph(net)
        for k, att in zip(range(2, 6), st["attack"], strict=False):
            cut = np.zeros(net.m, dtype=bool)
            cut[att] = True
            assert eg.components(~cut)[0] >= k


def test_restoration_heuristic_and_split_reverse_delete_are_the_old_certificate():
    """The shortcuts in levels.py give exactly what the full heuristic gave: the attacked edges
    kept by certificate_heuristic (restoration_heuristic), the same certificate when its
    reverse-delete is split into an attacked and an unattacked pass, and no change from a second
    minimalising pass over a reverse-delete result."""
    import random

    import networkx as nx

    from resgame_milp.matrix.milp.levels import certificate_heuristic, minimalise, restoration_heuristic

    r = random.Random(9)
    for net in _random_graphs(13, 48):
        eg = EdgeGraph(net)
        lam = nx.edge_connectivity(net.to_networkx())
        for _ in range(4):
            attacked = np.array([r.random() < 0.3 for _ in range(net.m)], dtype=bool)
            for k in range(1, lam + 1):
                full = certificate_heuristic(eg, attacked, k)
                keep = restoration_heuristic(eg, attacked, k)
                assert np.array_equal(keep, full & attacked)
                if k > 1:
                    split = eg.reverse_delete(~attacked | keep, k, np.flatnonzero(~attacked))
                    assert np.array_equal(split, full)
                assert np.array_equal(minimalise(eg, full, k, attacked), full)
                assert eg.is_k_connected(full, k)


def test_deficient_cuts_of_a_subgraph_checks_only_the_removed_edges():
    """deficient_cuts on H = G minus a few edges (G k-edge-connected: the shortcut of docs/theory.md,
    "Checking a subgraph of a k-connected graph") is empty iff λ(H) ≥ k (networkx), and every set
    it returns is crossed by fewer than k edges of H."""
    import random

    import networkx as nx

    r = random.Random(21)
    nets = [n for n in _random_graphs(14, 60) if n.n >= 4]
    checked = {True: 0, False: 0}
    for net in nets:
        eg = EdgeGraph(net)
        lam = nx.edge_connectivity(net.to_networkx())
        for _ in range(5):
            mask = np.ones(net.m, dtype=bool)
            mask[r.sample(range(net.m), min(net.m, r.randint(1, 4)))] = False
            for k in range(2, lam + 1):
                h = nx.Graph()
                h.add_nodes_from(range(net.n))
                h.add_edges_from(e for e, keep in zip(net.edges, mask, strict=True) if keep)
                truth = nx.is_connected(h) and nx.edge_connectivity(h) >= k
                cuts = eg.deficient_cuts(mask, k)
                assert (not cuts) == truth, (net.edges, mask, k)
                checked[truth] += 1
                for side in cuts:
                    assert 0 < side.sum() < net.n
                    assert int(np.sum(eg.crossing(side) & mask)) < k
    assert min(checked.values()) > 20  # both answers exercised


def _multi_reference(conn: np.ndarray, pmax: int) -> np.ndarray:
    """The plain O(pmax · n²) min-plus recursion the fast one replaces."""
    n = len(conn) - 1
    multi = np.full((pmax + 1, n + 1), np.inf)
    multi[0, 0] = 0
    for p in range(1, pmax + 1):
        for total in range(2 * p, n + 1):
            s = np.arange(2, total - 2 * (p - 1) + 1)
            multi[p, total] = np.min(multi[p - 1, total - s] + conn[s])
    return multi


def test_multi_part_bounds_equal_the_plain_recursion():
    """kcut_bounds._multi_part_bounds (special sizes plus a constant middle through prefix
    minima) against the direct recursion, on random profiles with and without a constant middle
    and on the profiles of real graphs."""
    from resgame_milp.matrix.milp.kcut_bounds import _multi_part_bounds

    rng = np.random.default_rng(3)
    cases = []
    for _ in range(60):
        n = int(rng.integers(2, 60))
        conn = rng.integers(1, 9, size=n + 1).astype(float)
        if rng.random() < 0.6:  # exact near the ends, a constant floor in between
            edge = int(rng.integers(0, max(1, n // 3)))
            conn[edge + 1 : n - edge] = rng.integers(1, 5)
        conn[n] = 0
        cases.append(conn)
    for spec in ("grid:5x6", "petersen", "hypercube:4", "cycle:30"):
        eg = EdgeGraph(load_graph(spec))
        cases.append(boundary_profile(eg, eg.edge_connectivity())[0])
    for conn in cases:
        n = len(conn) - 1
        for pmax in {1, 3, n // 2}:
            if pmax >= 1:
                assert np.array_equal(_multi_part_bounds(conn, pmax), _multi_reference(conn, pmax)), conn


def test_local_edge_connectivity_methods_equal_networkx():
    """The ways λ(G) is found: max-flows (small graphs) or path searches (large graphs, above
    graphops.LOCAL_LAMBDA_NODES) between the paired nodes of a dominating set, and the cut labels
    (on large graphs first at any minimum degree: a bridge or a 2-edge cut), against networkx on
    random graphs. Bridges, 2-edge cuts and 3-connected graphs all occur, and so do graphs of minimum degree 4 or 5 with a smaller cut (two regular graphs joined by a few
    edges, cliques joined by a few edges): the case where the dominating set must meet both sides
    of the cut (docs/theory.md, "λ(G) of a large graph")."""
    import random

    import networkx as nx

    from resgame_milp.graphs import as_network
    from resgame_milp.matrix.milp import graphops
    from resgame_milp.matrix.milp.kcut_bounds import lambda_at_most_three

    r = random.Random(17)
    nets = _random_graphs(15, 48)
    for i in range(30):  # minimum degree 3: random 3-regular graphs, some joined by 1 or 2 edges
        a = nx.random_regular_graph(3, 2 * r.randint(2, 10), seed=i)
        b = nx.random_regular_graph(3, 2 * r.randint(2, 10), seed=100 + i)
        g = nx.disjoint_union(a, b)
        for _ in range(i % 4):
            g.add_edge(r.randrange(a.number_of_nodes()), a.number_of_nodes() + r.randrange(b.number_of_nodes()))
        if nx.is_connected(g):
            nets.append(as_network(g, name=f"cubic-pair-{i}"))
    for i in range(40):  # minimum degree 4 or 5 with cuts of 1..5 edges between two halves
        deg = 4 + i % 2
        if i % 3 == 0:
            a, b = nx.complete_graph(deg + 1 + r.randint(0, 3)), nx.complete_graph(deg + 1 + r.randint(0, 3))
        else:
            a = nx.random_regular_graph(deg, 2 * r.randint(4, 12), seed=200 + i)
            b = nx.random_regular_graph(deg, 2 * r.randint(4, 12), seed=300 + i)
        g = nx.disjoint_union(a, b)
        for _ in range(1 + i % 5):
            g.add_edge(r.randrange(a.number_of_nodes()), a.number_of_nodes() + r.randrange(b.number_of_nodes()))
        g = nx.relabel_nodes(g, dict(zip(g, r.sample(range(len(g)), len(g)), strict=True)))
        nets.append(as_network(g, name=f"regular-pair-{i}"))
    for i in range(20):  # dense graphs: δ ≥ (n − 1)/2 settles λ = δ without any flow
        g = nx.gnp_random_graph(r.randint(8, 30), 0.75, seed=400 + i)
        if nx.is_connected(g):
            nets.append(as_network(g, name=f"dense-{i}"))
    seen, seen_high = set(), set()
    for net in nets:
        g = net.to_networkx()
        truth = nx.edge_connectivity(g)
        eg = EdgeGraph(net)
        degree = min(d for _, d in g.degree())
        assert eg._lambda_by_dominating_pairs(degree) == truth, net.edges
        assert eg._lambda_by_flows(degree) == truth, net.edges
        assert EdgeGraph(net).edge_connectivity() == truth, net.edges
        graphops._LAMBDA.clear()  # the large-graph route: the cut labels first, at any degree
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(graphops, "LOCAL_LAMBDA_NODES", 0)
            assert EdgeGraph(net).edge_connectivity() == truth, net.edges
        graphops._LAMBDA.clear()
        if degree <= 3:
            assert lambda_at_most_three(eg, degree) == truth, net.edges
            if degree == 3:
                seen.add(truth)
        else:
            assert lambda_at_most_three(eg, 3) == min(truth, 3), net.edges  # 3: no cut below 3
            seen_high.add((degree, truth))
        # the pairs: a dominating set, joined into one tree, each pair at most three edges apart
        dom, pairs = eg.dominating_pairs()
        members = set(dom)
        assert all(x in members or members & set(g[x]) for x in g)
        assert {x for p in pairs for x in p} <= members
        tree = nx.Graph(pairs)
        tree.add_nodes_from(members)
        assert nx.is_tree(tree)
        assert all(nx.shortest_path_length(g, a, b) <= 3 for a, b in pairs)
    assert seen == {1, 2, 3}
    assert {t for _, t in seen_high} >= {1, 2, 3, 4}


def test_lambda_past_the_deadline_is_an_upper_bound(monkeypatch):
    """λ by dominating pairs (path searches or max-flows) past its deadline raises
    LambdaUnfinished with a proven upper bound, and the engine turns that into a matrix of proven
    intervals (never an exact-looking value): checked against enumeration on the Petersen graph
    (minimum degree 3 < (n − 1)/2, so λ needs max-flows)."""
    import networkx as nx

    from resgame_milp.graphs import as_network
    from resgame_milp.matrix.enumeration import enumerate_matrix
    from resgame_milp.matrix.milp import graphops, milp_matrix

    monkeypatch.setattr(graphops, "LAMBDA_CHECK_EVERY", 1)  # check from the second pair on
    net = as_network(nx.petersen_graph(), name="petersen")
    eg = EdgeGraph(net)
    assert len(eg.dominating_pairs()[1]) >= 2
    for method in (eg._lambda_by_dominating_pairs, eg._lambda_by_flows):
        with pytest.raises(graphops.LambdaUnfinished) as info:
            method(3, deadline=0.0)
        assert info.value.upper >= 3
    truth = enumerate_matrix(net)
    monkeypatch.setattr(graphops, "_LAMBDA", {})
    res = milp_matrix(net, time_limit=0.0, max_attack=3)
    assert not res.rows_exact
    assert res.stats["lambda"] is None
    from resgame_milp.matrix.summary import summary

    assert "λ = 1..3 (not settled)" in summary(res).splitlines()[0]
    for a in range(4):
        for d in range(a + 1):
            assert res.lower[a, d] <= truth.lower[a, d] <= res.upper[a, d], (a, d)
            assert res.status[a, d] != "optimal"


@pytest.mark.parametrize("limit", [0, 1, 2, 4])
def test_truncated_frontier_dp_is_a_prefix_of_the_full_one(limit):
    """column0_by_dp(eg, limit) keeps budgets ≤ limit + 1: the same kmax there, and the same
    witnesses for every k whose minimum cut has at most ``limit`` edges, and no others."""
    for net in NETS[:25]:
        eg = EdgeGraph(net)
        full_kmax, full_cuts = column0_by_dp(eg)
        kmax, cuts = column0_by_dp(eg, limit)
        top = min(net.m, limit + 1)
        assert kmax.tolist() == full_kmax[: top + 1].tolist()
        want = [c for c in full_cuts if int(c.sum()) <= limit]
        assert len(cuts) == len(want)
        assert all(np.array_equal(a, b) for a, b in zip(cuts, want, strict=True))


def test_truncated_dp_level_resumes_with_a_larger_limit(tmp_path):
    """A matrix truncated at K = 1 caches a column 0 paused by the DP; K = 3 from that cache
    reruns the DP and its rows equal enumeration."""
    from resgame_milp.matrix.milp import milp_matrix

    for net in NETS[25:33]:
        full = enumerate_matrix(net)
        milp_matrix(net, max_attack=1, cache_dir=tmp_path)
        mat = milp_matrix(net, max_attack=3, cache_dir=tmp_path)
        kk = min(3, net.m)
        assert mat.rows_exact
        assert np.array_equal(mat.values_up_to(kk), full.values[: kk + 1, : kk + 1]), net.edges


def test_cut_rows_from_adjacency_equal_the_edge_mask_rows():
    """levels._cut_rows takes a small set's boundary from the adjacency lists; every row and
    right-hand side equals the one built from the full edge mask δ(U), on random graphs with
    random node sets of every size and random column sets."""
    import random

    from resgame_milp.matrix.milp.levels import _cut_rows

    r = random.Random(5)
    for net in _random_graphs(40, 30):
        eg = EdgeGraph(net)
        columns = np.array([r.random() < 0.4 for _ in range(net.m)], dtype=bool)
        pos = -np.ones(net.m, dtype=np.int64)
        pos[np.flatnonzero(columns)] = np.arange(int(columns.sum()))
        cuts = [[v] for v in range(net.n)] + [
            sorted(r.sample(range(net.n), r.randint(1, net.n - 1))) for _ in range(20)
        ]
        for k in (1, 2, 3):
            rows, rhs = _cut_rows(eg, cuts, k, columns, pos)
            want_rows, want_rhs = [], []
            for nodes in cuts:
                side = np.zeros(net.n, dtype=bool)
                side[nodes] = True
                cross = side[eg.u] != side[eg.v]
                need = k - int(np.sum(cross & ~columns))
                if need > 0:
                    want_rows.append(pos[np.flatnonzero(cross & columns)].tolist())
                    want_rhs.append(need)
            assert [row.tolist() for row in rows] == want_rows
            assert rhs == want_rhs


def test_reverse_delete_past_its_stop_time_keeps_a_connected_superset():
    """EdgeGraph.reverse_delete stops deleting past ``stop_at`` and returns a k-edge-connected
    subgraph of its input (checked with networkx); without a stop time the result is minimal:
    dropping any further edge breaks k-edge-connectivity."""
    import random

    import networkx as nx

    r = random.Random(8)
    stopped = 0
    for net in _random_graphs(60, 36):
        g = net.to_networkx()
        lam = nx.edge_connectivity(g)
        if lam < 2:
            continue
        k = r.randint(2, lam)
        eg = EdgeGraph(net)
        order = np.array(r.sample(range(net.m), net.m))
        full = eg.reverse_delete(np.ones(net.m, dtype=bool), k, order)
        eg.stop_at = 0.0
        part = eg.reverse_delete(np.ones(net.m, dtype=bool), k, order)
        for mask in (full, part):
            h = nx.Graph([net.edges[e] for e in np.flatnonzero(mask)])
            h.add_nodes_from(range(net.n))
            assert nx.edge_connectivity(h) >= k
        stopped += int(part.sum() > full.sum())
        for e in np.flatnonzero(full):
            h = nx.Graph([net.edges[f] for f in np.flatnonzero(full) if f != e])
            h.add_nodes_from(range(net.n))
            assert nx.edge_connectivity(h) < k
    assert stopped > 0  # the stop time did cut some passes short


def test_boundary_profile_memo_returns_private_arrays_and_skips_late_results():
    """The per-graph memo of boundary_profile: a second EdgeGraph of the same graph gets equal
    values in arrays of its own, and a result computed past the deadline is not kept."""
    import time

    from resgame_milp.matrix.milp import kcut_bounds

    net = load_graph("random-regular:3:16:4")
    eg = EdgeGraph(net)
    lam = eg.edge_connectivity()
    kcut_bounds._MEMO.clear()
    late = EdgeGraph(net)
    late.stop_at = time.time() - 1.0  # already past: the result must not be remembered
    first = boundary_profile(late, lam)
    assert not any(key[0] == "boundary_profile" for key in kcut_bounds._MEMO)
    again = boundary_profile(eg, lam)
    assert any(key[0] == "boundary_profile" for key in kcut_bounds._MEMO)
    other = EdgeGraph(net)
    third = boundary_profile(other, lam)
    for x, y in zip(again, third, strict=True):
        assert np.array_equal(x, y)
        x[:] = -7  # the caller's own copy: the memo keeps its values
    fourth = boundary_profile(EdgeGraph(net), lam)
    assert np.array_equal(fourth[0], third[0]) and np.array_equal(fourth[1], third[1])
    # the late result holds valid lower bounds too, never above the complete ones
    assert np.all(first[1] <= third[1])


def test_frontier_dp_stops_at_the_deadline_and_runs_again_later():
    """Past ``eg.stop_at`` the frontier DP raises DPStopped (random-regular:7:16:2 is narrow
    enough to be tried and took 8 s under ``--time-limit 1``); the level is marked "dp-stopped",
    not "too wide", stays empty while the stop time has passed, and a later call without a stop
    time (a resume) runs the DP and equals enumeration."""
    from resgame_milp.matrix.milp.column0_dp import DPStopped
    from resgame_milp.matrix.milp.levels import column0_dp_into

    no_pendants = [net for net in NETS if min(np.bincount(np.ravel(net.edges), minlength=net.n)) >= 2]
    assert len(no_pendants) >= 10
    for net in no_pendants[:10]:  # (pendant vertices send column 0 to the 2-core instead)
        eg = EdgeGraph(net)
        eg.stop_at = 0.0
        with pytest.raises(DPStopped):
            column0_by_dp(eg)
        state = new_level_state(0)
        assert column0_dp_into(eg, state) is False
        assert state["stats"]["column0"] == "dp-stopped" and not state["alpha"]
        assert column0_dp_into(eg, state) is False and not state["alpha"]  # still past it
        eg.stop_at = None
        assert column0_dp_into(eg, state) is True
        assert state["alpha"] == min_kcuts_from_enumeration(net)


def _graphs_with_chains(seed: int, count: int) -> list:
    """Random graphs of minimum degree 2 with degree-2 chains, at most 16 edges: a random
    base of minimum degree 2 (a cycle with chords, or a cubic graph), some edges subdivided 1–3
    times, sometimes a cycle hung at one node (a kernel loop) or a second chain between the ends
    of an edge (parallel links)."""
    import random

    import networkx as nx

    from resgame_milp.graphs import as_network

    rng = random.Random(seed)
    out = []
    while len(out) < count:
        if rng.random() < 0.5:
            n = rng.randint(3, 6)
            g = nx.cycle_graph(n)
            for _ in range(rng.randint(1, 3)):
                u, v = rng.sample(range(n), 2)
                g.add_edge(u, v)
        else:
            g = nx.random_regular_graph(3, rng.choice([4, 6]), seed=rng.randrange(10**6))
        nxt = max(g) + 1
        for u, v in list(g.edges):
            if rng.random() < 0.4:
                g.remove_edge(u, v)
                nx.add_path(g, [u, *range(nxt, nxt + rng.randint(1, 3)), v])
                nxt = max(g) + 1
        if rng.random() < 0.3:  # a cycle hung at one node
            u = rng.choice(list(g))
            nx.add_cycle(g, [u, *range(nxt, nxt + rng.randint(2, 3))])
            nxt = max(g) + 1
        if rng.random() < 0.3:  # a second chain between the ends of an edge
            u, v = rng.choice(list(g.edges))
            nx.add_path(g, [u, *range(nxt, nxt + rng.randint(1, 2)), v])
        degrees = [d for _, d in g.degree]
        if g.number_of_edges() <= 16 and 2 in degrees and max(degrees) >= 3 and nx.is_connected(g):
            out.append(as_network(g, name=f"chains-{seed}-{len(out)}"))
    return out


CHAIN_NETS = _graphs_with_chains(5, 30)


def test_chain_kernel_links_partition_the_edges_into_walks():
    """Every edge lies on exactly one link; each link is a walk from its first end through its
    inner nodes (all of degree 2) to its second end; the kernel nodes are those of degree ≥ 3."""
    from resgame_milp.matrix.milp.reductions import chain_kernel

    for net in CHAIN_NETS:
        deg = np.bincount(np.ravel(net.edges), minlength=net.n)
        kern = chain_kernel(net.n, net.edges)
        assert kern is not None
        assert list(kern.nodes) == [v for v in range(net.n) if deg[v] >= 3]
        assert sorted(e for path in kern.path for e in path) == list(range(net.m))
        for (a, b), path, inner in zip(kern.ends, kern.path, kern.inner, strict=True):
            walk = [kern.nodes[a], *inner, kern.nodes[b]]
            assert all(deg[v] == 2 for v in inner) and len(path) == len(inner) + 1
            for i, e in enumerate(path):
                assert set(net.edges[e]) == {walk[i], walk[i + 1]}
    assert chain_kernel(5, [(0, 1), (1, 2), (2, 3), (3, 4), (0, 4)]) is None  # a cycle
    assert chain_kernel(4, [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]) is None  # no degree 2


def test_kernel_partition_milp_equals_enumeration():
    """The kernel model of solve_kcut (docs/theory.md, "Degree-2 chains: the kernel model of
    column 0") gives λ_k for every k, against enumeration, with and without a start and with the
    tight lower bound; its labels cut exactly the objective's edges into at least k components."""
    from resgame_milp.matrix.milp.highs import OPTIMAL, solve_kcut
    from resgame_milp.matrix.milp.reductions import chain_kernel

    for net in CHAIN_NETS:
        eg = EdgeGraph(net)
        edges = np.array(net.edges)
        kern = chain_kernel(net.n, net.edges)
        truth = min_kcuts_from_enumeration(net)
        for k in range(2, net.n + 1):
            plain, plain_labels = solve_kcut(net.n, edges, k, 1)
            for start, lower in ((None, 1), (plain_labels, 1), (None, truth[k - 2])):
                sol, labels = solve_kcut(net.n, edges, k, lower, start, kernel=kern)
                assert sol.status == OPTIMAL and round(sol.objective) == truth[k - 2], (net.edges, k)
                cut = labels[eg.u] != labels[eg.v]
                assert int(cut.sum()) == truth[k - 2] and np.array_equal(sol.x.astype(bool), cut)
                assert eg.components(~cut)[0] >= k
            assert round(plain.objective) == truth[k - 2]


def test_partition_milp_from_a_worse_start_returns_an_optimal_partition():
    """Starts that are not optimal (random partitions) and lower bounds up to λ_k, kernel and
    plain model: the labels always cut exactly λ_k edges into at least k parts. HiGHS 1.16 once
    returned such a start itself with the optimum's objective (9 edges reported as 8, on the
    2-core of the first graph below, found by a random check), which solve_kcut now catches."""
    from resgame_milp.matrix.milp.highs import OPTIMAL, solve_kcut
    from resgame_milp.matrix.milp.reductions import chain_kernel

    found = as_network([(0, 3), (0, 5), (1, 2), (1, 3), (1, 5), (1, 6), (2, 7), (3, 7), (4, 5), (4, 6)])
    eg = EdgeGraph(found)
    kern = chain_kernel(found.n, found.edges)
    sol, labels = solve_kcut(found.n, np.array(found.edges), 6, 8, np.array([0, 1, 2, 3, 2, 1, 6, 7]), kernel=kern)
    assert round(sol.objective) == 8 == int(np.sum(labels[eg.u] != labels[eg.v]))  # the start cuts 9
    rng = np.random.default_rng(5)
    for net in [found, *CHAIN_NETS[:12]]:
        eg = EdgeGraph(net)
        edges = np.array(net.edges)
        truth = min_kcuts_from_enumeration(net)
        for kern in (chain_kernel(net.n, net.edges), None):
            for k in range(2, net.n + 1):
                for _ in range(4):
                    part = rng.integers(0, net.n, size=net.n)
                    start = np.array([np.flatnonzero(part == part[x])[0] for x in range(net.n)])
                    lower = int(rng.integers(0, truth[k - 2] + 1))
                    sol, labels = solve_kcut(net.n, edges, k, lower, start, kernel=kern)
                    cut = labels[eg.u] != labels[eg.v]
                    assert sol.status == OPTIMAL and round(sol.objective) == truth[k - 2], (net.edges, k)
                    assert int(cut.sum()) == truth[k - 2] and eg.components(~cut)[0] >= k, (net.edges, k)
    # the whole matrix of the graph the check found (its 2-core is the graph above plus three
    # pendant edges), with column 0 through the partition MILP
    from resgame_milp.matrix.milp import milp_matrix

    net = as_network(
        [(0, 8), (0, 4), (1, 4), (2, 9), (2, 3), (2, 8), (2, 4), (3, 6), (3, 10), (4, 10), (5, 9), (5, 8), (7, 10)]
    )
    res = milp_matrix(net, options=EngineOptions(use_dp=False))
    assert np.array_equal(res.values, enumerate_matrix(net).values)


def test_column0_through_the_kernel_milp_equals_enumeration():
    """With the frontier DP off, column 0 of graphs with chains goes through the partition
    MILP: on the kernel (default) and on G, both equal enumeration, and the MILP ran."""
    from resgame_milp.matrix.milp import milp_matrix

    masters = 0
    for net in CHAIN_NETS:
        truth = enumerate_matrix(net).values
        for kernel in (True, False):
            res = milp_matrix(net, options=EngineOptions(use_dp=False, chain_kernel=kernel))
            assert np.array_equal(res.values, truth), (net.edges, kernel)
            masters += res.stats["levels"][0]["master"] if kernel else 0
    assert masters > 0


def test_pyomo_kernel_partition_milp_equals_highspy():
    pytest.importorskip("pyomo")
    from resgame_milp.matrix.milp.highs import solve_kcut
    from resgame_milp.matrix.milp.pyomo_backend import make_pyomo_kcut
    from resgame_milp.matrix.milp.reductions import chain_kernel

    solve = make_pyomo_kcut("appsi_highs")
    for net in CHAIN_NETS[:4]:
        edges = np.array(net.edges)
        kern = chain_kernel(net.n, net.edges)
        for k in range(2, net.n + 1):
            a, la = solve(net.n, edges, k, 1, None, None, kern)
            b, _ = solve_kcut(net.n, edges, k, 1, kernel=kern)
            assert round(a.objective) == round(b.objective)
            assert int((la[edges[:, 0]] != la[edges[:, 1]]).sum()) == round(a.objective)


def test_frontier_dp_backtracking_stopped_keeps_a_prefix_and_the_exact_next_bound(monkeypatch):
    """When the deadline passes during the backtracking (after the first witness here), the DP
    returns the witnesses so far; the level keeps them as a prefix ("dp (stopped)") with the exact
    next λ_k as its pending bound, keeps them while the deadline has passed, and a later run
    without one runs the DP again and completes column 0, equal to enumeration."""
    from resgame_milp.matrix.milp import column0_dp
    from resgame_milp.matrix.milp.levels import column0_dp_into

    net = next(x for x in NETS if x.n >= 5 and min(np.bincount(np.ravel(x.edges), minlength=x.n)) >= 2)
    truth = min_kcuts_from_enumeration(net)
    eg = EdgeGraph(net)
    real = column0_dp._backtrack

    def first_then_stop(*args):
        eg.stop_at = 0.0  # the deadline passes after this backtrack
        return real(*args)

    monkeypatch.setattr(column0_dp, "_backtrack", first_then_stop)
    kmax, cuts = column0_by_dp(eg)
    assert len(cuts) == 1 and int(cuts[0].sum()) == truth[0]
    assert [int(np.flatnonzero(kmax >= k)[0]) for k in range(2, net.n + 1)] == truth  # kmax is whole
    eg.stop_at = None
    state = new_level_state(0)
    assert column0_dp_into(eg, state) is False
    assert state["stats"]["column0"] == "dp (stopped)" and state["alpha"] == truth[:1]
    assert state["pending"] == {"tau": 2, "lower": truth[1]}
    assert column0_dp_into(eg, state) is False and state["alpha"] == truth[:1]  # still past it
    monkeypatch.setattr(column0_dp, "_backtrack", real)
    eg.stop_at = None
    assert column0_dp_into(eg, state) is True
    assert state["alpha"] == truth and state["done"]


def test_frontier_dp_gives_up_past_its_visit_cap_and_the_engine_falls_back(monkeypatch):
    """In a truncated run with K ≤ SMALL_K the DP returns None once it has visited more than
    MAX_VISITS states (the cell cap does not bound such a run), and the level then takes the
    other column-0 path: still equal to enumeration. Whole matrices and larger K are not capped."""
    from resgame_milp.matrix.milp import column0_dp, milp_matrix

    nets = [x for x in NETS if min(np.bincount(np.ravel(x.edges), minlength=x.n)) >= 2][:8]
    assert all(column0_by_dp(EdgeGraph(net)) is not None for net in nets)
    monkeypatch.setattr(column0_dp, "MAX_VISITS", 3)
    for net in nets:
        with pytest.raises(column0_dp.DPCapped):
            column0_by_dp(EdgeGraph(net), 3)
        assert column0_by_dp(EdgeGraph(net)) is not None and column0_by_dp(EdgeGraph(net), 5) is not None
        res = milp_matrix(net, max_attack=3)
        assert res.stats["levels"][0]["column0"] == "dp-capped"
        kk = min(3, net.m)
        assert np.array_equal(res.values_up_to(kk), enumerate_matrix(net).values[: kk + 1, : kk + 1])


def test_a_capped_dp_runs_again_for_a_larger_truncation_limit(tmp_path, monkeypatch):
    """Column 0 capped at K = 2 (the other path filled it) is cached; K = 6 from that cache runs
    the DP after all, and its rows equal enumeration."""
    from resgame_milp.matrix.milp import column0_dp, milp_matrix

    monkeypatch.setattr(column0_dp, "MAX_VISITS", 3)
    nets = [x for x in NETS if x.m >= 8 and min(np.bincount(np.ravel(x.edges), minlength=x.n)) >= 2][:5]
    assert nets
    for net in nets:
        cache = tmp_path / net.name
        assert milp_matrix(net, max_attack=2, cache_dir=cache).stats["levels"][0]["column0"] == "dp-capped"
        mat = milp_matrix(net, max_attack=6, cache_dir=cache)
        assert mat.stats["levels"][0]["column0"] in ("dp", "dp (truncated)")
        kk = min(6, net.m)
        assert np.array_equal(mat.values_up_to(kk), enumerate_matrix(net).values[: kk + 1, : kk + 1])
