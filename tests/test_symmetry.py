"""The speed-ups of the level scheme, each checked against a brute-force oracle.

Automorphisms (symmetry.py), the exact weighted separation of the LP phase and the
"previous witness plus one or two edges" primal heuristic (levels.py) must never change an
answer: they are tested on their own here and the whole engine is compared with enumeration
with each of them switched off and on.
"""

from __future__ import annotations

import itertools
import random
import time

import networkx as nx
import numpy as np
import pytest

from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions, levels, milp_matrix
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.symmetry import OrbitPool, edge_automorphisms
from resgame_milp.matrix.result import validate_matrix
from tests.conftest import all_certificates, small_networks


def _edge_adjacency(net) -> np.ndarray:
    adj = np.zeros((net.m, net.m), dtype=bool)
    for i, (a, b) in enumerate(net.edges):
        for j, (c, d) in enumerate(net.edges):
            adj[i, j] = i != j and bool({a, b} & {c, d})
    return adj


# group orders: |Aut(C_n)| = 2n, Petersen and K_5: 120 (S_5), Q_3: 48, 3x3 grid: 8 (dihedral),
# path on 4 nodes: 2, K_4: 24, the 4-cycle with a chord (K_4 minus an edge): 4
@pytest.mark.parametrize(
    ("spec", "order"),
    [
        ("cycle:7", 14),
        ("petersen", 120),
        ("complete:5", 120),
        ("hypercube:3", 48),
        ("grid:3x3", 8),
        ("path:4", 2),
        ("complete:4", 24),
        (nx.Graph([(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)]), 4),
    ],
    ids=str,
)
@pytest.mark.parametrize("method", ["nauty", "search"])
def test_edge_automorphisms_form_the_automorphism_group(spec, order, method):
    net = load_graph(spec)
    perms = edge_automorphisms(net, method=method)
    assert perms.shape == (order, net.m)
    assert (perms[0] == np.arange(net.m)).all()
    assert len({p.tobytes() for p in perms}) == order
    adj = _edge_adjacency(net)
    for p in perms:
        assert sorted(p.tolist()) == list(range(net.m))
        # edges sharing a node go to edges sharing a node (Whitney: this is a graph automorphism
        # for every connected graph other than the triangle and the claw)
        assert (adj[np.ix_(p, p)] == adj).all()
    keys = {p.tobytes() for p in perms}
    rng = np.random.default_rng(0)
    for _ in range(20):  # closed under composition
        p, q = perms[rng.integers(order)], perms[rng.integers(order)]
        assert q[p].tobytes() in keys


def test_capped_group_is_still_automorphisms():
    net = load_graph("hypercube:4")
    perms = edge_automorphisms(net, max_group=50)
    assert 1 < len(perms) <= 50
    adj = _edge_adjacency(net)
    for p in perms:
        assert (adj[np.ix_(p, p)] == adj).all()


def test_group_is_capped_by_its_size_in_entries(monkeypatch):
    """symmetry.MAX_GROUP_CELLS caps group elements × M (complete:447 held 18 GB uncapped): the
    capped group is distinct automorphisms, the identity first and the rest in lexicographic order."""
    import resgame_milp.matrix.milp.symmetry as sym

    net = load_graph("hypercube:4")
    monkeypatch.setattr(sym, "MAX_GROUP_CELLS", 20 * net.m)
    perms = edge_automorphisms(net)
    assert 1 < len(perms) <= 20
    assert (perms[0] == np.arange(net.m)).all()
    assert len({p.tobytes() for p in perms}) == len(perms)
    rest = [tuple(p) for p in perms[1:].tolist()]
    assert rest == sorted(rest)
    adj = _edge_adjacency(net)
    for p in perms:
        assert (adj[np.ix_(p, p)] == adj).all()


def test_orbit_images_are_certificates_and_violated():
    rng = np.random.default_rng(3)
    for spec in ["petersen", "hypercube:3", "grid:3x4", "cycle:8", "complete:5"]:
        net = load_graph(spec)
        eg = EdgeGraph(net)
        lam = eg.edge_connectivity()
        perms = edge_automorphisms(net)
        for k in range(1, lam + 1):
            pool = OrbitPool(perms, net.m)
            order = rng.permutation(net.m)
            cert = eg.reverse_delete(np.ones(net.m, dtype=bool), k, order)
            pool.add(np.flatnonzero(cert))
            y = rng.random(net.m)
            tau = float(y[cert].sum()) + 0.5
            images = pool.violated(y, tau, limit=1000)
            for img in images:
                mask = np.zeros(net.m, dtype=bool)
                mask[img] = True
                assert mask.sum() == cert.sum()
                assert eg.is_k_connected(mask, k)
                assert y[img].sum() < tau
            assert not pool.violated(y, tau, limit=1000)  # all of them are pooled now


def _brute_min_weight_certificate(eg: EdgeGraph, y: np.ndarray, k: int) -> float:
    best = np.inf
    for r in range(eg.n - 1, eg.m + 1):
        for sub in itertools.combinations(range(eg.m), r):
            mask = np.zeros(eg.m, dtype=bool)
            mask[list(sub)] = True
            if eg.is_k_connected(mask, k):
                best = min(best, float(y[mask].sum()))
    return best


def test_weighted_certificate_is_the_exact_separation():
    rng = np.random.default_rng(7)
    nets = [n for n in small_networks(11, 60, max_nodes=6, max_edges=10) if n.m <= 10][:25]
    checked = 0
    for net in nets:
        eg = EdgeGraph(net)
        lam = eg.edge_connectivity()
        for k in range(1, lam + 1):
            y = np.where(rng.random(net.m) < 0.2, 0.0, rng.random(net.m))
            best = _brute_min_weight_certificate(eg, y, k)
            status, cert = levels.weighted_certificate(eg, y, k, best + 1e-3, [[v] for v in range(net.n)], None, {})
            assert status == "optimal"
            assert eg.is_k_connected(cert, k)
            assert y[cert].sum() < best + 1e-3
            status, _ = levels.weighted_certificate(eg, y, k, best - 1e-6, [[v] for v in range(net.n)], None, {})
            assert status == "infeasible"
            checked += 1
    assert checked >= 25


def test_extension_pairs_match_brute_force():
    rng = random.Random(5)
    for _ in range(200):
        m = rng.randint(3, 9)
        rows = rng.randint(1, 8)
        inc = np.array([[rng.random() < 0.5 for _ in range(m)] for _ in range(rows)], dtype=float)
        base = np.array([rng.random() < 0.3 for _ in range(m)], dtype=float)
        tau = rng.randint(1, 4)
        j = rng.choice([1, 2])
        got = set(levels._extension_pairs(inc, base, tau, j))
        free = [e for e in range(m) if base[e] < 0.5]
        want = set()
        for cand in itertools.combinations(free, j):
            y = base.copy()
            y[list(cand)] = 1.0
            if (inc @ y >= tau).all():
                want.add(cand)
        assert got == want


VARIANTS = [
    # orbital branch-and-bound on every target with a symmetry group (HiGHS gets no time first)
    {"orbital_min_group": 2, "mip_first_seconds": 0.0},
    {"orbital_min_group": 2, "mip_first_seconds": 0.0, "orbital_nodes": 1},  # gives up at once
    {"symmetry": False},
    {"automorphisms": "search"},  # our own generator search instead of nauty
    {"exact_lp": False},
    {"exact_before_mip": False},
    {"symmetry": False, "exact_lp": False},
    # lex-leader rows on every symmetric graph, and never
    {"lex_min_group": 2},
    {"lex_min_group": 0},
    # lex-leader rows with orbital branching (which switches them off and back on)
    {"lex_min_group": 2, "orbital_min_group": 2, "mip_first_seconds": 0.0},
    {"node_exact": True, "orbital_min_group": 2, "mip_first_seconds": 0.0},
    # the orbital nodes' LP on the master with every pooled row, not on a working subset
    {"node_rows": False, "orbital_min_group": 2, "mip_first_seconds": 0.0},
    {"more_minimal": False},
    {"small_master_edges": 64},  # the bitmask master (the default on these graphs)
    {"small_master_edges": 64, "small_master_nodes": 3},  # gives up almost at once
    # every candidate from the integer master (no local search), also with orbital B&B; and a
    # local search of one move, which mostly misses
    {"local_steps": 0},
    {"local_steps": 0, "orbital_min_group": 2, "mip_first_seconds": 0.0},
    {"local_steps": 1},
    # whole orbits of invariant certificates pooled at a level's first target, and tried alone
    # before every orbital search
    {"seed_orbit_min_group": 2, "seed_orbit_after": -1.0},
    {"seed_orbit_min_group": 2, "seed_orbit_after": -1.0, "orbital_min_group": 2, "mip_first_seconds": 0.0},
]


@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: ",".join(f"{k}={x}" for k, x in v.items()))
def test_engine_variants_equal_enumeration(variant):
    # these graphs are small enough for the bitmask master, which would bypass every switch
    # below: the HiGHS path is what they change
    opts = EngineOptions(**{"small_master_edges": 0, **variant})
    nets = small_networks(77, 40, max_nodes=7, max_edges=12)
    nets += [load_graph(s) for s in ["hypercube:3", "complete:5", "petersen", "grid:3x3", "cycle:8"]]
    for net in nets:
        res = milp_matrix(net, options=opts)
        assert (res.values == enumerate_matrix(net).values).all(), (variant, net.edges)
        validate_matrix(res)


@pytest.mark.parametrize("variant", VARIANTS[:4], ids=lambda v: ",".join(f"{k}={x}" for k, x in v.items()))
def test_engine_variants_reach_worker_processes(variant):
    """The same variants with --jobs 2: options travel to the workers with every level."""
    opts = EngineOptions(**{"small_master_edges": 0, **variant})
    for spec in ("hypercube:3", "complete:5", "petersen"):
        net = load_graph(spec)
        res = milp_matrix(net, jobs=2, options=opts)
        assert (res.values == enumerate_matrix(net).values).all(), (variant, spec)


SYMMETRIC = {
    "hypercube:3": "hypercube:3",
    "complete:6": "complete:6",
    "wheel7": nx.wheel_graph(7),
    "circulant9": nx.circulant_graph(9, [1, 2]),
    "k33": nx.complete_bipartite_graph(3, 3),
    "prism5": nx.circular_ladder_graph(5),
}


@pytest.mark.parametrize("spec", list(SYMMETRIC))
def test_symmetric_graphs_equal_enumeration(spec):
    net = load_graph(SYMMETRIC[spec])
    res = milp_matrix(net)
    assert (res.values == enumerate_matrix(net).values).all()
    validate_matrix(res)
    # some solved level used the group (a λ-regular top level is settled by its forced edges)
    assert max(level["automorphisms"] for level in res.stats["levels"]) > 1 or res.stats["lambda"] == 1


def test_whole_group_found_on_random_graphs():
    """Against VF2 (networkx), which lists every automorphism: same group of edge permutations."""
    from networkx.algorithms.isomorphism import GraphMatcher

    nets = small_networks(21, 60, max_nodes=8, max_edges=14)
    nets += [load_graph(s) for s in ["cycle:9", "complete:5", "hypercube:3", "grid:3x4", "star:6"]]
    nontrivial = 0
    for net in nets:
        g = nx.Graph(list(net.edges))
        index = {e: i for i, e in enumerate(net.edges)}
        want = {
            tuple(index[(min(p[a], p[b]), max(p[a], p[b]))] for a, b in net.edges)
            for p in GraphMatcher(g, g).isomorphisms_iter()
        }
        for method in ("nauty", "search"):  # both equal networkx's VF2 list
            got = {tuple(p.tolist()) for p in edge_automorphisms(net, seconds=10.0, method=method)}
            assert got == want, (method, net.edges)
        nontrivial += len(want) > 1
    assert nontrivial >= 20


def test_no_time_gives_the_identity_only():
    perms = edge_automorphisms(load_graph("petersen"), seconds=0.0, method="search")
    assert perms.shape == (1, 15) and (perms[0] == np.arange(15)).all()


def test_orbital_search_is_exercised():
    # (without the local search, which would settle most of these targets before a master)
    opts = EngineOptions(small_master_edges=0, orbital_min_group=2, mip_first_seconds=0.0, local_steps=0)
    total = dropped = 0
    for spec in ["petersen", "hypercube:3", "complete:5", "cycle:8", "grid:3x3"]:
        net = load_graph(spec)
        res = milp_matrix(net, options=opts)
        assert (res.values == enumerate_matrix(net).values).all(), spec
        total += sum(level["orbital_nodes"] for level in res.stats["levels"])
        dropped += sum(st["stats"].get("node_rows_dropped", 0) for st in _level_states(net, opts))
    assert total > 0
    assert dropped > 0  # the node LP's working rows (levels._NodeLP) were dropped and taken in again


def test_invariant_certificates_are_certificates_with_whole_orbits():
    """Each returned orbit: k-certificates of the stated size (the smallest met, the same for all),
    closed under the group, and at least one smaller than the group (a certificate that a
    nontrivial element fixes)."""
    from resgame_milp.matrix.milp.symmetry import invariant_certificates

    checked = 0
    for spec in ["hypercube:3", "hypercube:4", "petersen", "complete:5", nx.circulant_graph(10, [1, 3])]:
        net = load_graph(spec)
        eg = EdgeGraph(net)
        perms = np.asarray(edge_automorphisms(net))
        for k in range(1, eg.edge_connectivity() + 1):
            found = invariant_certificates(lambda mask, k=k, eg=eg: eg.is_k_connected(mask, k), perms, 20, seed=k)
            assert found and [len(o) for _, o in found] == sorted(len(o) for _, o in found)
            assert len({s for s, _ in found}) == 1
            assert min(len(o) for _, o in found) < len(perms)
            for size, orbit in found:
                rows = {r.tobytes() for r in orbit}
                assert len(rows) == len(orbit)
                for r in orbit:
                    mask = np.zeros(net.m, dtype=bool)
                    mask[r] = True
                    assert r.size == size and eg.is_k_connected(mask, k)
                    for g in perms[:: max(1, len(perms) // 12)]:
                        assert np.sort(g[r]).astype(np.int32).tobytes() in rows
                checked += 1
    assert checked >= 20


#: Seeding from a level's first target on, with orbital B&B and no shortcuts before it
SEEDING = dict(
    small_master_edges=0,
    seed_orbit_min_group=2,
    seed_orbit_after=-1.0,
    orbital_min_group=2,
    mip_first_seconds=0.0,
    local_steps=0,
)
#: Symmetric graphs whose levels give the seeds work (K4,5, 20 edges: its level 1 has bounds that
#: the seeded orbits alone prove)
SEEDED_GRAPHS = [
    "petersen",
    "hypercube:3",
    "complete:5",
    "complete:6",
    nx.circulant_graph(9, [1, 2]),
    nx.complete_bipartite_graph(4, 5),
    nx.circulant_graph(10, [1, 3]),
]


def _seeded_states(opts):
    """Every level state of SEEDED_GRAPHS, after checking each matrix against enumeration."""
    for spec in SEEDED_GRAPHS:
        net = load_graph(spec)
        res = milp_matrix(net, options=opts)
        assert (res.values == enumerate_matrix(net).values).all(), spec
        validate_matrix(res, require_witnesses=True)
        yield from _level_states(net, opts)


def test_seeded_orbits_prove_bounds_and_equal_enumeration():
    """The seed model (whole orbits, grown by orbit separation) alone settles some lower bounds
    (levels._seed_proof), and the matrices stay those of enumeration."""
    # one orbit to start with, so that orbit separation has work to do; the union only (single
    # orbits: the next test)
    opts = EngineOptions(**SEEDING, seed_orbit_start=1, seed_solo_tries=0)
    proved = seeded = separated = 0
    for st in _seeded_states(opts):
        seeded += st["stats"].get("seed_orbit_rows", 0) > 0
        proved += st["stats"].get("seed_proved", 0)
        separated += st["stats"].get("seed_separations", 0)
    assert seeded >= 5
    assert proved > 0
    assert separated > 0  # a solution of the seed model brought in an orbit that it violates


def test_single_orbits_prove_bounds_and_equal_enumeration():
    """Single candidate orbits tried alone before the seed model (levels._seed_solo) prove some
    lower bounds, others are found weak, and the matrices stay those of enumeration. It fails if
    a single orbit's solution were read as a proof: some orbits do admit an attack of lb edges."""
    opts = EngineOptions(**SEEDING, seed_solo_seconds=0.5)
    solo_proved = weak = strong = 0
    for st in _seeded_states(opts):
        solo_proved += st["stats"].get("seed_solo_proved", 0)
        times = st.get("seed_solo") or []
        assert len(times) == len(st.get("seed_reps", []))
        weak += sum(t == -1 for t in times)
        strong += sum(isinstance(t, list) and t[1] for t in times)
    assert solo_proved > 0 and strong > 0
    assert weak > 0


def test_single_orbits_are_tried_strongest_first_and_weak_ones_dropped(monkeypatch):
    """The order and budgets of levels._seed_solo: untried orbits are first challenged to beat
    seed_solo_challenge times the champion's last seconds (a weak one hands on to the next;
    losing does not count), then the proven ones go fastest first with seed_solo_growth times
    their last seconds, then the untried ones with the slowest target's seconds times the
    growth, then those whose budget ran out; a weak orbit (it admitted a y that is no attack) is
    not tried again; after seed_solo_tries budgets ran out the call gives up (the union then
    decides); a y that may be an attack ends the call without marking the orbit."""
    from resgame_milp.matrix.milp.highs import INFEASIBLE, OPTIMAL, TIME_LIMIT, Solve

    calls = []
    verdicts = {}

    def augment(m, rows, rhs, budget, cutoff=None, order=None, interruptible=False):
        assert interruptible  # a seed model may run for minutes: Ctrl-C must reach it
        i = len(rows) - 1  # orbit i has i + 1 rows below, so its size names it
        calls.append((i, budget))
        return Solve(verdicts[i], 0.0, 0.0, np.zeros(m))

    class Ctx:
        pass

    ctx = Ctx()
    ctx.state = {"seed_reps": [[0]] * 5, "seed_solo": [None, [2.0, True], -1, [0.5, True], None]}
    ctx.options = EngineOptions(seed_solo_seconds=1.0, seed_solo_growth=4.0, seed_solo_tries=2)
    ctx.tau, ctx.deadline, ctx.augment, ctx.k = 2, None, augment, 2
    ctx.stats = {"slowest_target": 3.0}
    ctx.eg = type("E", (), {"m": 5})()
    restored = {"n": 1}  # how many edges the restoration heuristic needs for a y
    monkeypatch.setattr(levels, "restoration_heuristic", lambda eg, y, k: np.arange(5) < restored["n"])

    def orbit(i):
        return np.zeros((i + 1, 1), dtype=np.int64)

    verdicts.update({0: TIME_LIMIT, 3: TIME_LIMIT, 1: OPTIMAL, 4: INFEASIBLE})
    assert levels._seed_solo(ctx, 4, orbit, None)
    # the challenge (0 against half the champion 3's 0.5 s), then 3 and 1 by their seconds, then 4;
    # 2 is weak and skipped; the lost challenge and 1's weak y do not count as budgets run out
    assert calls == [(0, 0.25), (3, 2.0), (1, 8.0), (4, 12.0)]
    solo = ctx.state["seed_solo"]
    assert solo[0] == [0.25, False] and solo[3] == [2.0, False]  # larger budgets next time
    assert solo[1] == -1  # it admitted a y that is no attack: weak from now on
    assert solo[4][1] is True and ctx.stats["seed_solo_proved"] == 1
    calls.clear()
    verdicts.update({4: TIME_LIMIT, 0: TIME_LIMIT})
    assert not levels._seed_solo(ctx, 4, orbit, None)
    assert [i for i, _ in calls] == [4, 0]  # no untried one left to challenge; two ran out: 3 waits
    assert ctx.stats["seed_solo_lost"] == 1  # the first call proved: only this one is lost
    calls.clear()
    verdicts.update({0: OPTIMAL})
    restored["n"] = 2  # this y needs τ restorations: perhaps a true attack
    assert solo[0] == solo[4] == [1.0, False]  # a tie: the lower index first
    assert not levels._seed_solo(ctx, 4, orbit, None)
    assert [i for i, _ in calls] == [0] and solo[0] == [1.0, False]  # not marked weak
    # a weak challenger hands the challenge on to the next untried orbit
    calls.clear()
    ctx.state["seed_solo"] = [None, None, [1.0, True]]
    ctx.state["seed_reps"] = [[0]] * 3
    verdicts.update({0: OPTIMAL, 1: INFEASIBLE})
    restored["n"] = 1
    assert levels._seed_solo(ctx, 4, orbit, None)
    assert calls == [(0, 0.5), (1, 0.5)] and ctx.state["seed_solo"][0] == -1
    # no champion: an untried orbit before one whose budget ran out
    calls.clear()
    ctx.state["seed_solo"] = [[5.0, False], None]
    ctx.state["seed_reps"] = [[0]] * 2
    verdicts.update({0: TIME_LIMIT, 1: TIME_LIMIT})
    assert not levels._seed_solo(ctx, 4, orbit, None)
    assert calls == [(1, 12.0), (0, 20.0)]
    # a try cut short by the deadline is not a lost lower bound
    calls.clear()
    ctx.state["seed_solo"], ctx.deadline = [None, None], time.time() + 3.0
    lost = ctx.stats.get("seed_solo_lost", 0)
    assert not levels._seed_solo(ctx, 4, orbit, None)
    assert len(calls) == 1 and calls[0][1] <= 3.0 and ctx.stats.get("seed_solo_lost", 0) == lost
    ctx.deadline = None
    # a cap (the portfolio's later turns): no try gets more, the challenge included, and a try
    # that the cap cut short is a budget run out, recorded with the capped seconds
    calls.clear()
    ctx.state["seed_solo"] = [[0.5, True], None, [40.0, False]]
    ctx.state["seed_reps"] = [[0]] * 3
    verdicts.update({0: TIME_LIMIT, 1: TIME_LIMIT, 2: TIME_LIMIT})
    lost = ctx.stats.get("seed_solo_lost", 0)
    assert not levels._seed_solo(ctx, 4, orbit, None, cap=0.2)
    # the challenge (0.25 s uncapped), the champion (2 s), the one that ran out (160 s): two budgets
    assert calls == [(1, 0.2), (0, 0.2), (2, 0.2)]
    assert ctx.state["seed_solo"][0] == [0.2, False] and ctx.stats["seed_solo_lost"] == lost + 1
    ctx.state["seed_reps"] = [[0]] * 2
    # a cached state from before single orbits: every candidate starts untried
    calls.clear()
    del ctx.state["seed_solo"]
    assert not levels._seed_solo(ctx, 4, orbit, None)
    assert ctx.state["seed_solo"] == [[12.0, False], [12.0, False]] and [i for i, _ in calls] == [0, 1]


def test_single_orbits_stop_after_the_lost_lower_bounds(monkeypatch):
    """Without the portfolio (seed_union_share = 0), after options.seed_solo_losses lost calls of
    levels._seed_solo a level tries the union only; the matrix stays that of enumeration."""
    seen = []

    def lost(ctx, lb, orbit, order, cap=None):
        seen.append((ctx.tau, lb))
        ctx.stats["seed_solo_lost"] = ctx.stats.get("seed_solo_lost", 0) + 1
        return False

    monkeypatch.setattr(levels, "_seed_solo", lost)
    net = load_graph(nx.complete_bipartite_graph(4, 5))
    for losses in (1, 2):
        opts = EngineOptions(**SEEDING, seed_solo_losses=losses, seed_union_share=0.0)
        seen.clear()
        states = _level_states(net, opts)
        proofs = sum(st["stats"].get("seed_proofs", 0) for st in states)
        tried = [st for st in states if st["stats"].get("seed_proofs", 0)]
        assert proofs > len(seen) and len(seen) == sum(min(losses, st["stats"]["seed_proofs"]) for st in tried)
        assert (milp_matrix(net, options=opts).values == enumerate_matrix(net).values).all()


def _portfolio_ctx(augment, options):
    """A bare _Target for levels._seed_proof: two candidate orbits (one row each), orbit 0 in the
    union, no deadline."""

    class Ctx:
        pass

    ctx = Ctx()
    ctx.state = {"seed_reps": [[0], [1]], "seed_used": [0], "seed_solo": [None, None]}
    ctx.options, ctx.augment = options, augment
    ctx.tau, ctx.deadline, ctx.k = 1, None, 2
    ctx.stats = {}
    ctx.eg = type("E", (), {"m": 2})()
    ctx.orbit = type("O", (), {"perms": np.arange(2)[None, :]})()
    return ctx


def test_seed_portfolio_alternates_single_orbits_and_the_union(monkeypatch):
    """levels._seed_proof as a time-sliced portfolio (seed_union_share > 0): a lost call of the single orbits hands the
    union a budget of seed_union_share times that call's seconds (at least seed_solo_seconds, and
    at least twice the union's last budget); when it runs out the single orbits go again, each
    try capped at twice the union's last turn, until one arm proves the bound. A call that ends without a loss (a weak or attack-like y) hands the
    union all the time, as before; a union solve that stops early for another reason is no proof
    and ends the proof attempt (no endless loop)."""
    from resgame_milp.matrix.milp.highs import INFEASIBLE, TIME_LIMIT, Solve

    solo_results = []  # what each _seed_solo call does: "lost", "proved" or "none"
    events = []
    caps = []  # the most seconds per try that each call was given (None: its own budgets)

    def fake_solo(ctx, lb, orbit, order, cap=None):
        what = solo_results.pop(0)
        events.append(("solo", what))
        caps.append(cap)
        if what == "lost":
            time.sleep(0.02)  # the seconds the call spent
            ctx.stats["seed_solo_lost"] = ctx.stats.get("seed_solo_lost", 0) + 1
        return what == "proved"

    union = {"status": TIME_LIMIT, "honour": True}

    def augment(m, rows, rhs, budget, cutoff=None, order=None, interruptible=False):
        assert interruptible and cutoff == 5
        events.append(("union", None if budget is None else round(budget, 2)))
        if union["status"] == TIME_LIMIT and union["honour"] and budget is not None:
            time.sleep(budget)  # HiGHS stops at its time limit
        return Solve(union["status"], 0.0, 0.0, np.zeros(m))

    monkeypatch.setattr(levels, "_seed_solo", fake_solo)
    opts = EngineOptions(seed_solo_seconds=0.05, seed_union_share=1.0, lex_min_group=0)
    # lost, union out (0.05 s), lost, union out (0.1 s: twice the last), then a single orbit proves
    solo_results[:] = ["lost", "lost", "proved"]
    ctx = _portfolio_ctx(augment, opts)
    assert levels._seed_proof(ctx, 4)
    assert [e[0] for e in events] == ["solo", "union", "solo", "union", "solo"]
    assert events[1][1] == pytest.approx(0.05, abs=0.02) and events[3][1] == pytest.approx(0.1, abs=0.02)
    assert ctx.stats["seed_union_out"] == 2 and ctx.stats["seed_proved"] == 1
    # the first call has its own budgets; later ones at most twice the union's last turn
    assert caps[0] is None and caps[1] == pytest.approx(0.1) and caps[2] == pytest.approx(0.2)
    # the union proves on its second turn
    events.clear()
    solo_results[:] = ["lost", "lost"]
    calls = {"n": 0}

    def union_second(m, rows, rhs, budget, cutoff=None, order=None, interruptible=False):
        calls["n"] += 1
        events.append(("union", budget))
        if calls["n"] == 1:
            time.sleep(budget)
            return Solve(TIME_LIMIT, 0.0, 0.0, np.zeros(m))
        return Solve(INFEASIBLE, 0.0, 0.0, np.zeros(m))

    ctx = _portfolio_ctx(union_second, opts)
    assert levels._seed_proof(ctx, 4)
    assert [e[0] for e in events] == ["solo", "union", "solo", "union"] and not solo_results
    # a call that is not lost (weak or attack-like y): the union gets all the time left, once
    events.clear()
    solo_results[:] = ["none"]
    union.update(status=TIME_LIMIT, honour=True)
    ctx = _portfolio_ctx(augment, opts)
    assert not levels._seed_proof(ctx, 4)
    assert events == [("solo", "none"), ("union", None)]
    # a union solve that stops before its budget (a solver failure) is not a turn: no loop
    events.clear()
    solo_results[:] = ["lost"]
    union.update(status=TIME_LIMIT, honour=False)
    ctx = _portfolio_ctx(augment, EngineOptions(seed_solo_seconds=5.0, seed_union_share=1.0, lex_min_group=0))
    assert not levels._seed_proof(ctx, 4)
    assert [e[0] for e in events] == ["solo", "union"] and "seed_union_out" not in ctx.stats
    # seed_union_share = 0: the rule before, a lost call hands the union the rest
    events.clear()
    solo_results[:] = ["lost"]
    union.update(status=TIME_LIMIT, honour=True)
    ctx = _portfolio_ctx(augment, EngineOptions(seed_union_share=0.0, lex_min_group=0))
    assert not levels._seed_proof(ctx, 4)
    assert events == [("solo", "lost"), ("union", None)]


def test_seed_portfolio_turns_equal_enumeration():
    """Short single-orbit budgets and short union turns (budgets run out again and again), on
    symmetric graphs: the matrices are enumeration's, and the union's turns did run out."""
    opts = EngineOptions(**SEEDING, seed_solo_seconds=0.0, seed_solo_growth=1.0, seed_union_share=0.05)
    outs = 0
    for spec in ("petersen", "complete:6", "hypercube:3", nx.complete_bipartite_graph(4, 5)):
        net = load_graph(spec)
        outs += sum(st["stats"].get("seed_union_out", 0) for st in _level_states(net, opts))
        assert (milp_matrix(net, options=opts).values == enumerate_matrix(net).values).all(), spec
    assert outs > 0


@pytest.mark.parametrize(
    "solo",
    [
        [None, -1],  # one entry per candidate orbit
        [None, -1, 2.5],  # a bare number (the form of no version)
        [None, -1, [2.5]],
        [None, -1, [-0.5, True]],  # negative seconds
        [None, -1, [1.0, 1]],  # proved must be a bool
        [None, -2, [1.0, True]],
        "weak",
    ],
)
def test_malformed_single_orbit_records_are_refused(solo):
    st = levels.new_level_state(1)
    st["seed_reps"], st["seed_used"] = [[0, 1], [1, 2], [0, 2]], [0]
    st["seed_solo"] = [None, -1, [1.5, False]]
    levels.check_level_state(st, 1, 3, 3)  # the good form
    st["seed_solo"] = solo
    with pytest.raises(ValueError, match="seed_solo"):
        levels.check_level_state(st, 1, 3, 3)


def _level_states(net, opts):
    """Every level's state after solving it alone (the stats that the matrix leaves out)."""
    from resgame_milp.matrix.milp.graphops import EdgeGraph
    from resgame_milp.matrix.milp.levels import new_level_state, seed_level, solve_level

    eg = EdgeGraph(net)
    lam = eg.edge_connectivity()
    out = []
    for t in range(1, lam):
        st = new_level_state(t)
        seed_level(eg, lam, st)
        out.append(solve_level(net, t, st, options=opts))
    return out


def test_cover_master_drop_keeps_the_other_rows_in_order():
    from resgame_milp.matrix.milp.highs import CoverMaster

    rng = np.random.default_rng(3)
    rows = [np.sort(rng.choice(9, size=4, replace=False)).astype(np.int32) for _ in range(12)]
    cm = CoverMaster(9)
    cm.add(rows)
    cm.drop(np.array([0, 5, 6, 11]))
    kept = [r for i, r in enumerate(rows) if i not in (0, 5, 6, 11)]
    lp = cm.h.getLp()
    assert lp.num_row_ == 1 + len(kept) == cm.n_rows and cm.target_rows == list(range(1, cm.n_rows))
    _, starts, index, _ = cm.h.getRowsEntries(len(kept), np.array(cm.target_rows, dtype=np.int32))
    ends = np.r_[starts[1:], index.size]
    assert [sorted(index[a:b].tolist()) for a, b in zip(starts, ends, strict=True)] == [r.tolist() for r in kept]
    cm.set_targets(2, 0)  # the right-hand sides reach the kept rows: the LP equals a fresh one
    fresh = CoverMaster(9)
    fresh.add(kept)
    fresh.set_targets(2, 0)
    assert cm.solve(False).objective == pytest.approx(fresh.solve(False).objective)


def test_stabiliser_and_orbits():
    from resgame_milp.matrix.milp.symmetry import edge_orbits, stabiliser

    net = load_graph("cycle:6")  # dihedral group of order 12 acting on the 6 edges
    perms = edge_automorphisms(net)
    assert (edge_orbits(perms) == 0).all()  # edge-transitive
    one = np.array([0])
    stab = stabiliser(perms, one, np.zeros(0, dtype=np.int64))
    assert len(stab) == 2  # the identity and the reflection through edge 0
    assert all(p[0] == 0 for p in stab)
    labels = edge_orbits(stab)
    assert len(set(labels.tolist())) == 4  # {e0}, the opposite edge, two pairs


def test_master_time_limit_counts_from_this_solve():
    """HiGHS compares time_limit with the object's accumulated run clock; a long-lived master
    must add its budget to what earlier solves used, or it stops early with "time_limit"."""
    from resgame_milp.matrix.milp.highs import CoverMaster

    master = CoverMaster(6)
    master.add([np.arange(3, dtype=np.int32), np.arange(3, 6, dtype=np.int32)])
    master.set_targets(1, 0)
    for _ in range(3):
        master.solve(integer=True)
    used = master.h.getRunTime()
    sol = master.solve(integer=False, time_limit=5.0)
    assert sol.status == "optimal"
    limit = master.h.getOptionValue("time_limit")
    limit = limit[1] if isinstance(limit, tuple) else limit
    assert used + 5.0 - 1e-9 <= limit <= master.h.getRunTime() + 5.0


@pytest.mark.parametrize("spec", ["cycle:6", "complete:4", "hypercube:3", "grid:2x3", "petersen"])
def test_lex_leader_pairs_keep_the_lex_largest_point_of_every_orbit(spec):
    """Brute force: for 0/1 points y, the lexicographically largest image of y under the group
    satisfies y_i ≥ y_j for every pair (so the rows cut off no orbit), and the rows do cut off
    some points (they are not empty)."""
    from resgame_milp.matrix.milp.symmetry import lex_leader_pairs

    net = load_graph(spec)
    perms = edge_automorphisms(net, seconds=10.0)
    pairs = lex_leader_pairs(perms)
    assert len(pairs) > 0 and (pairs[:, 0] < pairs[:, 1]).all()
    rng = np.random.default_rng(5)
    inv = np.argsort(perms, axis=1)
    cut = 0
    for _ in range(300):
        y = (rng.random(net.m) < rng.random()).astype(int)
        images = y[inv]  # (g y)_e = y_{g^-1(e)}
        best = max(map(tuple, images.tolist()))
        lead = np.asarray(best)
        assert (lead[pairs[:, 0]] >= lead[pairs[:, 1]]).all(), (spec, y)
        cut += bool((y[pairs[:, 0]] < y[pairs[:, 1]]).any())
    assert cut > 0


def test_stable_colouring_is_kept_by_every_automorphism():
    """nauty is told the colour classes of ``stable_colouring``; that is only sound if every
    automorphism maps each class onto itself. Checked against nauty's plain group."""
    import pynauty

    from resgame_milp.matrix.milp.symmetry import _closure, nauty_generators, stable_colouring

    specs = ["petersen", "hypercube:4", "grid:4x5", "cycle:9", "complete:6", "random-regular:3:30:2", "karate"]
    for spec in specs:
        net = load_graph(spec)
        adj = {i: [] for i in range(net.n)}
        for a, b in net.edges:
            adj[a].append(b)
            adj[b].append(a)
        colours = stable_colouring(net.n, adj)
        plain, order, *_ = pynauty.autgrp(pynauty.Graph(net.n, directed=False, adjacency_dict=adj))
        for g in plain:
            assert all(colours[g[v]] == colours[v] for v in range(net.n)), spec
        gens = nauty_generators(net)
        if order == 1:
            assert gens == []
        else:  # the coloured call finds the same group
            group = _closure([np.asarray(g) for g in gens], 10**6)
            assert len(group) == round(order), spec


def test_lex_leader_pairs_cut_short_by_a_deadline_are_a_valid_prefix():
    import time

    import resgame_milp.matrix.milp.symmetry as sym
    from resgame_milp.matrix.milp.symmetry import lex_leader_pairs, lex_leader_pairs_of

    sym._LEX_CACHE.clear()  # a complete list cached by an earlier test would be returned at once
    perms = edge_automorphisms(load_graph("hypercube:3"), seconds=10.0)
    full, complete = lex_leader_pairs_of(perms)
    assert complete
    none, complete = lex_leader_pairs_of(perms, deadline=time.time() - 1)
    assert not complete and len(none) == 0  # a prefix (here empty) of the full list: fewer rows, still valid
    assert len(lex_leader_pairs(perms, deadline=time.time() - 1)) == 0  # not cached ...
    assert np.array_equal(lex_leader_pairs(perms), full)  # ... so the next caller gets the whole list


def test_cover_master_time_limit_follows_highs_clocks():
    """CoverMaster.solve's budget on HiGHS's two clocks (tools/check_highs_clock.py): an LP's
    time_limit goes on top of the object's accumulated run clock, a MIP's counts from its own
    start (adding the run clock there let MIPs overrun the deadline by that much)."""
    from resgame_milp.matrix.milp.highs import CoverMaster

    class Recording:
        def __init__(self, h):
            self._h, self.limits = h, []

        def getRunTime(self):  # noqa: N802 - HiGHS's name
            return 100.0  # as if the object had already run for 100 s

        def setOptionValue(self, name, value):  # noqa: N802 - HiGHS's name
            if name == "time_limit":
                self.limits.append(value)
            return self._h.setOptionValue(name, value)

        def __getattr__(self, name):
            return getattr(self._h, name)

    master = CoverMaster(4)
    master.add([np.array([0, 1, 2], dtype=np.int32)])
    master.set_targets(2, 0)
    rec = Recording(master.h)
    master.h = rec
    lp = master.solve(integer=False, time_limit=2.0)
    mip = master.solve(integer=True, time_limit=2.0)
    assert rec.limits == [102.0, 2.0]
    assert lp.status == "optimal" and mip.status == "optimal" and mip.objective == pytest.approx(2.0)


def test_lex_leader_rows_keep_covering_optima_on_any_subset_of_certificates():
    """docs/theory.md, "Symmetry: seeding a level with whole orbits", fact (c): with every
    certificate as a row, the lex-leader pairs leave min Σ y (= α_t(τ)) unchanged; with any subset
    of the certificates (not closed under the group) the optimum with the pairs lies between the
    subset's own optimum and α_t(τ), so an infeasible seed model with the pairs is still a proof."""
    from resgame_milp.matrix.milp.highs import OPTIMAL, solve_augmentation
    from resgame_milp.matrix.milp.symmetry import lex_leader_pairs

    rng = np.random.default_rng(5)
    checked = 0
    for spec in [
        "complete:4",
        nx.complete_bipartite_graph(3, 3),
        "hypercube:3",
        "petersen",
        nx.circular_ladder_graph(4),
    ]:
        net = load_graph(spec)
        eg = EdgeGraph(net)
        perms = np.asarray(edge_automorphisms(net))
        pairs = lex_leader_pairs(perms)
        assert len(pairs)
        for k in range(2, eg.edge_connectivity() + 1):
            certs = [np.array(sorted(c)) for c in all_certificates(net, k)]
            for tau in (1, 2, 3):
                full = solve_augmentation(net.m, certs, np.full(len(certs), float(tau)))
                lexed = solve_augmentation(net.m, certs, np.full(len(certs), float(tau)), order=pairs)
                assert full.status == lexed.status
                if full.status != OPTIMAL:
                    continue
                alpha = round(full.objective)
                assert round(lexed.objective) == alpha
                for _ in range(3):
                    sub = [c for c in certs if rng.random() < 0.3] or certs[:1]
                    rhs = np.full(len(sub), float(tau))
                    own = round(solve_augmentation(net.m, sub, rhs).objective)
                    with_pairs = solve_augmentation(net.m, sub, rhs, order=pairs)
                    assert with_pairs.status == OPTIMAL and own <= round(with_pairs.objective) <= alpha
                    checked += 1
    assert checked >= 30
