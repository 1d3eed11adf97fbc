"""Issue 9 (scale): truncated matrices, the pendant-leaf reduction, size guards, the k-cut
bounds restricted to small k, and the partition-MILP size cap, each against enumeration."""

from __future__ import annotations

import dataclasses
import json
import random

import networkx as nx
import numpy as np
import pytest

from resgame_milp.connectivity import lambda_hat_after
from resgame_milp.energy import PlayerParams
from resgame_milp.errors import GraphError, InputError
from resgame_milp.game.backward_induction import solve_game_backward_induction
from resgame_milp.game.closed_form import solve_game_closed_form
from resgame_milp.game.instance import GameInstance
from resgame_milp.graphs import as_network, load_graph
from resgame_milp.matrix import cache as cache_module
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions, milp_matrix
from resgame_milp.matrix.milp.column0_dp import node_order
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.kcut_bounds import boundary_profile, kcut_lower_bounds
from resgame_milp.matrix.milp.reductions import blocks, peel_leaves
from resgame_milp.matrix.result import OPTIMAL, from_json, validate_matrix
from tests.conftest import small_networks, tree_with_chords
from tests.test_column0 import min_kcuts_from_enumeration


def leafy_graph(rng: random.Random) -> nx.Graph:
    """A random 2-connected-ish core (cycle, complete or G(n,m)) with trees hanging off it."""
    kind = rng.choice(["cycle", "complete", "gnm", "tree"])
    k = rng.randint(3, 5)
    if kind == "cycle":
        g = nx.cycle_graph(k)
    elif kind == "complete":
        g = nx.complete_graph(k)
    elif kind == "tree":
        g = nx.path_graph(2)
    else:
        while True:
            g = nx.gnm_random_graph(k, rng.randint(k, k * (k - 1) // 2), seed=rng.randint(0, 10**9))
            if nx.is_connected(g):
                break
    for _ in range(rng.randint(1, 4)):  # pendant trees
        v = rng.choice(list(g.nodes))
        w = g.number_of_nodes()
        g.add_edge(v, w)
        if rng.random() < 0.5:
            g.add_edge(w, w + 1)
    return g


LEAFY = [as_network(leafy_graph(random.Random(9000 + i)), name=f"leafy-{i}") for i in range(40)]
MIXED = small_networks(901, 60, max_nodes=7, max_edges=11)
#: Column 0 that can pause without a time limit: the partition MILP refused (one node pair) and
#: the frontier DP off, and neither the hull nor the kernel search, which would settle some targets
PARTITION_MILP_REFUSED = EngineOptions(use_dp=False, kcut_max_pairs=1, hull=False, kernel_search=False)


@pytest.mark.parametrize("k", [0, 1, 2, 4])
def test_truncated_milp_equals_enumeration_rows(k: int) -> None:
    """milp_matrix(max_attack=K) holds exactly the rows 0..K of the full matrix, with witnesses."""
    for net in MIXED[:30] + LEAFY[:10]:
        ref = enumerate_matrix(net)
        res = milp_matrix(net, max_attack=k)
        kk = min(k, net.m)
        assert res.rows == kk + 1 and res.max_attack == kk
        assert res.is_complete == (kk == net.m)
        assert res.rows_exact
        assert (res.values_up_to(kk) == ref.values[: kk + 1, : kk + 1]).all(), net.edges
        validate_matrix(res)  # every witness of the held rows recomputed from its edges
        back = from_json(json.loads(res.dumps()))
        assert back.rows == kk + 1 and (back.lower == res.lower).all()


def test_truncation_from_enumeration_and_cache(tmp_path) -> None:
    net = MIXED[3]
    full = lambda_hat_matrix(net, method="enumerate", cache_dir=tmp_path)
    cut = lambda_hat_matrix(net, method="enumerate", cache_dir=tmp_path, max_attack=2)
    assert cut.stats.get("cached") and cut.rows == min(2, net.m) + 1
    assert (cut.lower == full.lower[: cut.rows, : cut.rows]).all()
    # a truncated MILP run must never be stored as the graph's whole matrix
    other = MIXED[5]
    milp_cut = lambda_hat_matrix(other, method="milp", cache_dir=tmp_path / "m", max_attack=1, progress=False)
    assert not milp_cut.is_complete or other.m <= 1
    again = lambda_hat_matrix(other, method="milp", cache_dir=tmp_path / "m", progress=False)
    assert again.is_complete and (again.values == enumerate_matrix(other).values).all()


def test_max_attack_validation() -> None:
    net = MIXED[0]
    for bad in (-1, 1.5, True, "3"):
        with pytest.raises(InputError, match="max_attack must be an integer >= 0"):
            lambda_hat_matrix(net, method="enumerate", use_cache=False, max_attack=bad)  # type: ignore[arg-type]


def test_truncated_rows_are_guarded() -> None:
    net = load_graph("cycle:6")
    res = milp_matrix(net, max_attack=2)
    with pytest.raises(InputError, match="not held"):
        res[3, 0]
    with pytest.raises(InputError, match="holds rows up to 2"):
        res.values_up_to(3)


@pytest.mark.parametrize("seed", range(6))
def test_game_on_truncated_matrix_equals_full(seed: int) -> None:
    """docs/theory.md "Truncated matrices and the game": with K = game_rows(β^A) (no attack of
    more than K edges can pay, by proven bounds on λ_k) the equilibrium computed from rows 0..K is
    the equilibrium of the whole game (closed form and exhaustive backward induction), unless the
    game's own check says an attack beyond K comes within the tie tolerance; a smaller K is
    refused with the K that is needed. K never exceeds the older rule's (n − 1)/β^A."""
    rng = random.Random(seed)
    nets = [n for n in MIXED if n.m >= 4][:10] + [load_graph(s) for s in ("grid:3x4", "petersen", "hypercube:3")]
    tighter = compared = 0
    for net in nets:
        full = enumerate_matrix(net) if net.m <= 11 else milp_matrix(net)
        for _ in range(6):
            beta_a = rng.choice([0.3, 0.45, 0.7, 1.0, 1.6, 2.5, 4.0])
            beta_d = rng.choice([0.2, 0.5, 1.0, 2.0])
            attacker = PlayerParams(
                beta=beta_a, kappa=rng.uniform(0.5, 3), rho=rng.uniform(0.02, min(0.9, 0.9 * beta_a)), gamma=0.1
            )
            defender = PlayerParams(
                beta=beta_d,
                kappa=rng.uniform(0.5, 3),
                rho=rng.uniform(0.02, min(0.9, 0.9 * beta_d)),
                gamma=rng.uniform(0.01, 0.3),
            )
            # the fewest rows whose truncated matrix accepts the game (it proves the rest from
            # what it holds); a rerun with the K a refusal names is accepted
            need = next(k for k in range(1, net.m + 1) if full.truncated(k).game_rows(beta_a) <= k)
            old = min(net.m, max(1, int(np.floor((net.n - 1) / beta_a))))
            assert need <= old
            tighter += need < old
            # every attack beyond the K rows really has a negative rate (the claim, checked exactly)
            col = -full.values[:, 0]
            assert all(col[m] < beta_a * m for m in range(need + 1, net.m + 1))
            cut = full.truncated(need)
            ea, ed = rng.choice([rng.uniform(0.5, 8), 1e-7]), rng.uniform(0, 8)
            whole = GameInstance.from_energies(full.game_values(beta_a), attacker, defender, ea, ed)
            part = GameInstance.from_energies(cut.game_values(beta_a), attacker, defender, ea, ed)
            for solve in (solve_game_closed_form, solve_game_backward_induction):
                a, b = solve(whole), solve(part)
                try:
                    cut.check_game_tail(attacker, ea, defender.gamma, b.utility_attacker)
                except InputError as exc:
                    assert "tie tolerance" in str(exc)
                    continue
                compared += 1
                assert (a.strategy, a.m_attack, a.m_recover) == (b.strategy, b.m_attack, b.m_recover)
                assert a.utility_attacker == pytest.approx(b.utility_attacker)
            if need > 1:
                named = full.truncated(need - 1).game_rows(beta_a)
                assert named >= need
                with pytest.raises(InputError, match=f"--max-attack {named}"):
                    full.truncated(need - 1).game_values(beta_a)
                full.truncated(named).game_values(beta_a)
    assert tighter > 0 and compared > 100


def test_kcut_floor_is_a_lower_bound_on_every_k_way_cut() -> None:
    """kcut_floor (docs/theory.md "Truncated matrices and the game") never exceeds λ_k, the
    fewest edges that leave k components, read off enumerated column 0 (F2)."""
    from resgame_milp.matrix.milp.kcut_bounds import kcut_floor

    rng = random.Random(17)
    graphs = list(MIXED + LEAFY)
    while len(graphs) < 220:
        k = rng.randint(3, 9)
        g = nx.gnm_random_graph(k, rng.randint(k - 1, min(k * (k - 1) // 2, 16)), seed=rng.randrange(1 << 30))
        if nx.is_connected(g):
            graphs.append(as_network(g))
    tight = 0
    for net in graphs:
        v = enumerate_matrix(net).values
        comps = np.where(v[:, 0] <= 0, 1 - v[:, 0], 1)  # components left by the worst a-edge attack
        floor = kcut_floor(EdgeGraph(net), int(v[0, 0]))
        for k in range(2, net.n + 1):
            lam_k = int(np.argmax(comps >= k))
            assert floor[k] <= lam_k, (net.edges, k)
            tight += floor[k] == lam_k
    assert tight > 500


def test_pendant_reduction_equals_enumeration() -> None:
    """Peeling pendant trees (docs/theory.md "Reductions") gives the enumerated matrix, on
    leafy graphs with and without truncation, and agrees with the unreduced engine."""
    peeled = 0
    for net in LEAFY:
        ref = enumerate_matrix(net)
        peel = peel_leaves(net)
        peeled += bool(peel.peeled)
        res = milp_matrix(net)
        assert res.is_exact and (res.values == ref.values).all(), net.edges
        validate_matrix(res)
        plain = milp_matrix(net, options=EngineOptions(reduce=False))
        assert (plain.values == ref.values).all()
        for k in (1, 3):
            cut = milp_matrix(net, max_attack=k)
            kk = min(k, net.m)
            assert (cut.values_up_to(kk) == ref.values[: kk + 1, : kk + 1]).all()
    assert peeled >= 30


def glued_blocks(rng: random.Random, max_edges: int) -> nx.Graph:
    """2 to 4 small 2-connected pieces (cycles, K4, K2,3, a chorded 5-cycle) or bridges, each glued
    to the graph so far at one node or joined to it by a bridge: a graph with cut vertices."""
    while True:
        g = nx.Graph()
        for b in range(rng.randint(2, 4)):
            kind = rng.choice(["cycle", "k4", "k23", "theta", "edge"] if rng.random() < 0.5 else ["cycle", "k4", "k23"])
            h = {
                "cycle": lambda: nx.cycle_graph(rng.randint(3, 5)),
                "k4": lambda: nx.complete_graph(4),
                "k23": lambda: nx.complete_bipartite_graph(2, 3),
                "theta": lambda: nx.Graph([(0, 1), (1, 2), (2, 3), (3, 4), (4, 0), (0, 2)]),
                "edge": lambda: nx.path_graph(2),
            }[kind]()
            off = g.number_of_nodes()
            h = nx.relabel_nodes(h, {v: v + off for v in h})
            if b and rng.random() < 0.6:
                h = nx.relabel_nodes(h, {off: rng.randrange(off)})  # share a node
            elif b:
                g.add_edge(rng.randrange(off), off)  # or a bridge
            g.add_edges_from(h.edges())
            g = nx.convert_node_labels_to_integers(g)
        if g.number_of_edges() <= max_edges:
            return g


def test_block_reduction_equals_enumeration() -> None:
    """Solving each block on its own and convolving (docs/theory.md "Reductions: blocks") gives
    the enumerated matrix with valid witnesses, for column 0 and for the levels t >= 1, with and
    without truncation, with the frontier DP off so that column 0 goes through the blocks too."""
    rng = random.Random(20261215)
    used = {"column0": 0, "levels": 0}
    for _ in range(60):
        net = as_network(glued_blocks(rng, 15))
        assert len(blocks(net)) >= 2
        ref = enumerate_matrix(net)
        opts = EngineOptions(use_dp=False)
        res = milp_matrix(net, options=opts)
        assert res.is_exact and (res.values == ref.values).all(), net.edges
        validate_matrix(res)
        used["column0"] += "blocks" in res.stats["levels"][0]["column0"]
        used["levels"] += any(level["blocks"] for level in res.stats["levels"][1:])
        for a in range(net.m + 1):
            for d in range(a + 1):
                att, rec = res.witness(a, d)
                assert len(att) == a and len(rec) == d and set(rec) <= set(att)
                assert lambda_hat_after(net.n, net.edges, att, rec) == ref.values[a, d], (net.edges, a, d)
        k = rng.randint(0, net.m)
        cut = milp_matrix(net, max_attack=k, options=opts)
        assert cut.rows_exact and (cut.values_up_to(k) == ref.values[: k + 1, : k + 1]).all()
    assert used["column0"] >= 20 and used["levels"] >= 10, used


def test_block_reduction_under_a_time_limit_and_resumed(tmp_path) -> None:
    """Blocks left unfinished give proven bounds (every interval holds the exact value), and a
    second run resumes the nested block states from the cache and ends exact."""
    g = nx.Graph()
    for i in range(12):  # a chain of random 3-regular pieces of 10 nodes sharing one node each
        h = nx.random_regular_graph(3, 10, seed=i)
        off = g.number_of_nodes()
        h = nx.relabel_nodes(h, {v: v + off - (1 if i else 0) for v in h})
        g.add_edges_from(h.edges())
    net = as_network(g)
    full = milp_matrix(net)
    assert full.is_exact and all(level["blocks"] == 12 for level in full.stats["levels"][1:])
    # where a short limit falls depends on the machine's load: level 1 reaches its blocks after
    # about 0.1 s here and is done about 0.13 s later, and the witnesses may still finish the
    # matrix within their 1 s past the limit. So the limit grows by 1.4 (less than the ratio of
    # the window's end to its start) until a run pauses inside level 1's blocks and is not exact
    # (each try with a fresh cache); a doubling limit once jumped past the window under load
    for attempt in range(14):
        cache = tmp_path / f"cache{attempt}"
        part = lambda_hat_matrix(net, method="milp", time_limit=0.1 * 1.4**attempt, cache_dir=cache)
        saved = cache_module.load(cache, net, kind="level1")
        if saved is not None and "blocks" in saved["level"] and not part.is_exact:
            break
    lo, up = np.asarray(part.lower), np.asarray(part.upper)
    # unfinished, whatever the pause point (a late pause can leave every interval closed but the
    # run still not exact, so not lo < up)
    assert not part.is_exact and ((lo <= full.values) & (full.values <= up)).all()
    assert saved is not None and len(saved["level"]["blocks"]) == 12  # the blocks' own states
    again = lambda_hat_matrix(net, method="milp", cache_dir=cache)
    assert again.is_exact and (again.values == full.values).all()


def test_blocks_are_solved_smallest_first_so_a_paused_large_block_still_settles_targets() -> None:
    """Under a deadline the block loop stops where the time runs out. G's target τ is settled only
    where every block's values are exact up to its share of τ (docs/theory.md, "Reductions:
    blocks"), so a block never started leaves all of G's targets open. The small blocks come first;
    here the time runs out inside the largest (the Petersen graph; its own α_0 cut at 7 edges,
    as a deadline would), and G's column 0 is still exact up to the pause, as enumeration says."""
    from resgame_milp.matrix.milp import levels

    g = nx.petersen_graph()  # 15 edges, nodes 0..9
    g.add_edges_from([(0, 10), (10, 11), (11, 0)])  # a triangle at node 0
    g.add_edges_from([(5, 12), (12, 13), (13, 14), (14, 12)])  # a bridge to a triangle: 2 more blocks
    net = as_network(g)
    parts = blocks(net)
    assert sorted(p.net.m for p in parts) == [1, 3, 3, 15]
    calls = []

    def solve_part(part, sub, progress, until) -> None:
        if calls and calls[-1] == 15:
            return  # the deadline passed inside the large block: no block after it starts
        calls.append(part.net.m)
        sub_eg = EdgeGraph(part.net)
        lim = 7 if part.net.m == 15 else None
        levels._solve_column0(part.net, sub_eg, sub, None, progress, levels.solve_kcut, EngineOptions(), lim)

    state = levels.new_level_state(0)
    levels._by_blocks(net, EdgeGraph(net), 0, state, parts, None, None, solve_part)
    assert calls == [1, 3, 3, 15]
    alpha0 = min_kcuts_from_enumeration(net)  # α_0(τ) = λ_{τ+1}, τ = 1..n − 1 (F2)
    # the exact prefix: every split of τ whose Petersen share has α ≤ 7 (its first 3 targets: 3, 5, 7)
    assert len(state["alpha"]) >= 5 and state["alpha"] == alpha0[: len(state["alpha"])]
    for tau, att in enumerate(state["attack"], start=1):
        assert len(att) == alpha0[tau - 1] and lambda_hat_after(net.n, net.edges, att, []) == -tau


def test_block_shares_start_every_hard_block_and_resume_them() -> None:
    """Under a time limit each block first gets an equal share of the time left, smallest first,
    the last block all that is left, then the unfinished blocks a second turn up to the deadline
    (options.block_shares). Two hard blocks (K4 and the Petersen graph at a shared node) each
    pause in their first turn, here by a truncation after their first targets as a deadline would,
    and both resume in the second: G's column 0 ends equal to enumeration. Without shares each
    block runs once, to the deadline."""
    import time

    from resgame_milp.matrix.milp import levels

    g = nx.petersen_graph()  # 15 edges, nodes 0..9
    g.add_edges_from((u, v) for u in (0, 10, 11, 12) for v in (0, 10, 11, 12) if u < v)  # K4 at node 0
    net = as_network(g)
    parts = blocks(net)
    assert sorted(p.net.m for p in parts) == [6, 15]
    alpha0 = min_kcuts_from_enumeration(net)  # α_0(τ) = λ_{τ+1}, τ = 1..n − 1 (F2)
    for shares in (True, False):
        calls: list[tuple[int, float]] = []
        seen: set[int] = set()

        def solve_part(part, sub, progress, until, seen=seen, calls=calls, shares=shares) -> None:
            calls.append((part.net.m, until))
            first = part.net.m not in seen
            seen.add(part.net.m)
            # the share ends inside a target: K4 keeps α_0(1) = 3 (α_0(2) = 5), the Petersen graph
            # α_0(1..2) = 3, 5 (α_0(3) = 7)
            lim = (4 if part.net.m == 6 else 6) if first and shares else None
            levels._solve_column0(
                part.net, EdgeGraph(part.net), sub, None, progress, levels.solve_kcut, EngineOptions(), lim
            )

        state = levels.new_level_state(0)
        start = time.time()
        deadline = start + 1000.0
        levels._by_blocks(net, EdgeGraph(net), 0, state, parts, deadline, None, solve_part, None, shares)
        assert state["done"] and state["alpha"] == alpha0
        sizes = [m for m, _ in calls]
        if shares:
            assert sizes == [6, 15, 6, 15]
            # the first turn: K4 half the time left, the Petersen graph the rest; then the deadline
            assert start + 499 < calls[0][1] < start + 501
            assert all(until == deadline for _, until in calls[1:])
        else:
            assert sizes == [6, 15] and all(until == deadline for _, until in calls)
        for tau, att in enumerate(state["attack"], start=1):
            assert lambda_hat_after(net.n, net.edges, att, []) == -tau


def test_milp_matrix_takes_a_cache_directory_as_text(tmp_path) -> None:
    net = load_graph("petersen")
    first = milp_matrix(net, cache_dir=str(tmp_path), max_attack=3)  # a truncated run keeps its level states
    assert first.rows_exact and list(tmp_path.glob("*level*.json"))
    again = milp_matrix(net, cache_dir=str(tmp_path), max_attack=3)
    assert again.stats["resumed_targets"] > 0 and (again.values_up_to(3) == first.values_up_to(3)).all()


def test_peeling_of_a_tree_and_a_core() -> None:
    tree = load_graph("path:5")
    p = peel_leaves(tree)
    assert p.peeled
    core = peel_leaves(load_graph("cycle:5"))
    assert not core.peeled


def test_kcut_bounds_restricted_to_small_k_agree() -> None:
    for net in MIXED[:30]:
        eg = EdgeGraph(net)
        conn, _ = boundary_profile(eg, eg.edge_connectivity())
        deg = np.bincount(np.r_[eg.u, eg.v], minlength=net.n)
        full = kcut_lower_bounds(conn, deg)
        for kmax in (2, 3, net.n):
            part = kcut_lower_bounds(conn, deg, kmax)
            assert (part[: kmax + 1] == full[: kmax + 1]).all()
        # the bounds are valid: λ_k from enumeration is the fewest attacked edges leaving k parts
        ref = enumerate_matrix(net).values
        for k in range(2, net.n + 1):
            lam_k = min(a for a in range(net.m + 1) if ref[a, 0] <= -(k - 1))
            assert full[k] <= lam_k


def test_node_order_is_cached_and_deterministic() -> None:
    net = load_graph("grid:5x6")
    a = node_order(net.n, net.edges)
    b = node_order(net.n, list(net.edges))
    assert a == b and sorted(a[0]) == list(range(net.n))
    assert node_order(net.n, net.edges, tries=1)[1] >= a[1]


def test_partition_milp_cap_gives_proven_bounds() -> None:
    """With the partition MILP refused (kcut_max_pairs tiny) and the frontier DP off, column 0
    can stop early: every entry is then an interval that contains the enumerated value, and
    every entry still marked exact is exact with a valid witness."""
    opts = PARTITION_MILP_REFUSED
    bounded = 0
    for net in MIXED[:25]:
        ref = enumerate_matrix(net).values
        res = milp_matrix(net, options=opts)
        tri = np.tril(np.ones_like(ref, dtype=bool))
        assert ((res.lower <= ref) | ~tri).all() and ((ref <= res.upper) | ~tri).all(), net.edges
        exact = res.status == OPTIMAL
        assert (res.lower[exact] == ref[exact]).all()
        bounded += int((~exact & tri).sum())
        validate_matrix(res)
    assert bounded > 0


def _widths(nets: list[tuple[object, np.ndarray]], switch: str, base: EngineOptions) -> dict[bool, int]:
    """Column 0 with the partition MILP refused (``base``: use_dp off, one k-cut pair), with the
    option ``switch`` on and off: on every (network, exact matrix) pair each interval contains the
    value, exact entries equal it with valid witnesses; returns the summed interval width of each."""
    width = {True: 0, False: 0}
    for net, ref in nets:
        tri = np.tril(np.ones_like(ref, dtype=bool))
        for flag in (True, False):
            res = milp_matrix(net, options=dataclasses.replace(base, **{switch: flag}))
            assert ((res.lower <= ref) | ~tri).all() and ((ref <= res.upper) | ~tri).all(), (switch, flag, net.edges)
            done = res.status == OPTIMAL
            assert (res.lower[done] == ref[done]).all()
            validate_matrix(res, require_witnesses=True)
            width[flag] += int(((res.upper - res.lower) * tri).sum())
    return width


def _ahead_widths(nets: list[tuple[object, np.ndarray]]) -> dict[bool, int]:
    """:func:`_widths` of the ahead record, the hull off (pauses, not the hull, are tested)."""
    return _widths(nets, "ahead", PARTITION_MILP_REFUSED)


def test_ahead_bounds_contain_the_values_and_are_narrower() -> None:
    """A column 0 stopped inside a target records bounds on the later targets (options.ahead,
    docs/theory.md, "Bounds under a time limit"). With the partition MILP refused, every interval
    still contains the value (enumeration on MIXED, the exact engine on 40-edge trees with
    chords), exact entries keep valid witnesses, and the intervals are narrower than without
    the record (the flat bound of the last exact target)."""
    nets = [(net, enumerate_matrix(net).values) for net in MIXED[:12]]
    for seed in (0, 3):
        net = tree_with_chords(seed)
        exact = milp_matrix(net)
        assert exact.is_exact
        nets.append((net, exact.values))
    width = _ahead_widths(nets)
    assert width[True] < width[False]


def _glued_pieces(seed: int) -> object:
    """Two or three random connected G(k, m) pieces (4-7 nodes), each glued to the graph built so
    far at one shared node or by a bridge, and a pendant edge: cut vertices for the block
    reduction, leaves for the peeling."""
    rng = random.Random(seed)
    g = nx.Graph()
    for _ in range(2 + seed % 2):
        k = rng.randint(4, 7)
        h = nx.gnm_random_graph(k, rng.randint(k, min(k * (k - 1) // 2, 2 * k)), seed=rng.randint(0, 10**9))
        if not nx.is_connected(h):
            h = nx.cycle_graph(k)
        start = g.number_of_nodes()
        h = nx.relabel_nodes(h, {x: x + start for x in h})
        if start:
            anchor = rng.randrange(start)
            if rng.random() < 0.6:
                h = nx.relabel_nodes(h, {start: anchor})  # share a node
            else:
                g.add_edge(anchor, start)  # a bridge
        g.add_edges_from(h.edges)
    g.add_edge(rng.randrange(g.number_of_nodes()), g.number_of_nodes())
    return as_network(nx.convert_node_labels_to_integers(g), name=f"glued-{seed}")


def test_ahead_bounds_through_blocks_and_peeling(monkeypatch) -> None:
    """Graphs with cut vertices and leaves: the blocks' ahead records are combined into G's
    (levels._blocks_ahead, a min-plus convolution) and shifted by the peeled edges. The
    intervals contain the exact engine's values, witnesses stay valid, and they are narrower
    than without the records."""
    from resgame_milp.matrix.milp import levels

    calls = {"n": 0}
    real = levels._blocks_ahead

    def counted(*args: object, **kwargs: object) -> dict:
        calls["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(levels, "_blocks_ahead", counted)
    nets = []
    for seed in range(10):
        net = _glued_pieces(seed)
        exact = milp_matrix(net)
        assert exact.is_exact
        nets.append((net, exact.values))
    width = _ahead_widths(nets)
    assert calls["n"] > 0
    assert width[True] < width[False]


def test_hull_bounds_under_a_paused_column0_contain_the_values_and_are_narrower() -> None:
    """With the partition MILP refused, the hull (docs/theory.md, "Column 0's convex hull")
    settles targets and raises the bounds of the rest, also those the ahead record carries: every
    interval contains the exact value, witnesses stay valid, and the summed width is below the
    run without the hull."""
    nets = [tree_with_chords(seed) for seed in (0, 1, 3)] + [_glued_pieces(seed) for seed in range(6)]
    width = _widths(
        [(net, milp_matrix(net).values) for net in nets], "hull", EngineOptions(use_dp=False, kcut_max_pairs=1)
    )
    assert width[True] < width[False], width


def _ahead_bound(record: dict, tau: int, m: int) -> int:
    """The fewest edges of a recorded attack forcing at least τ restorations (m + 1: none)."""
    return min((len(att) for forced, att in record["attack"] if forced >= tau), default=m + 1)


def test_ahead_record_takes_attacks_from_the_hull() -> None:
    """A paused column 0 records attacks for its later targets (levels._column0_ahead); with the
    convex hull computed, its partitions and their merges join the greedy splits. Each recorded
    attack leaves at least τ + 1 components, the record passes the cache checks, and for every
    target its bound is no worse than the greedy splits' alone, and better for some."""
    from resgame_milp.matrix.milp.attack_hull import attack_hull
    from resgame_milp.matrix.milp.levels import _check_ahead, _column0_ahead

    better = 0
    for seed in range(4):
        net = tree_with_chords(seed, n=60, m=80)
        eg = EdgeGraph(net)
        hull = {k: lab for k, (_, lab) in attack_hull(net.n, eg.u, eg.v).points.items()}
        start = hull[min(k for k in hull if k > 2)]  # a paused partition: a hull point's
        kbound = np.zeros(net.n + 1, dtype=np.int64)
        tau = int(start.max())
        plain = _column0_ahead(eg, start, tau, kbound, net.m)
        with_hull = _column0_ahead(eg, start, tau, kbound, net.m, hull)
        for rec in (plain, with_hull):
            _check_ahead(rec, net.m)
            for forced, att in rec["attack"]:
                cut = np.zeros(net.m, dtype=bool)
                cut[att] = True
                assert eg.components(~cut)[0] >= forced + 1 and forced >= tau
        for t in range(tau, net.n):
            assert _ahead_bound(with_hull, t, net.m) <= _ahead_bound(plain, t, net.m), (seed, t)
        better += any(_ahead_bound(with_hull, t, net.m) < _ahead_bound(plain, t, net.m) for t in range(tau, net.n))
    assert better >= 2, better


def test_ahead_bounds_travel_to_worker_processes() -> None:
    """With --jobs 2 the levels run in worker processes and the ahead record comes back inside the
    level state: the bounds equal the serial run's and the witnesses stay valid."""
    opts = PARTITION_MILP_REFUSED
    for net in (tree_with_chords(0), _glued_pieces(2)):
        serial = milp_matrix(net, options=opts)
        assert not serial.is_exact  # the record is in play
        pooled = milp_matrix(net, options=opts, jobs=2)
        assert (pooled.lower == serial.lower).all() and (pooled.upper == serial.upper).all()
        validate_matrix(pooled, require_witnesses=True)


def test_ahead_record_survives_the_cache_and_a_resume_ends_exact(tmp_path) -> None:
    """The paused level-0 state with its ahead record is saved, loads back through the checks,
    and a second run with the partition MILP allowed resumes from it and ends exact."""
    from resgame_milp.matrix.milp.levels import check_level_state

    net = tree_with_chords(1)
    first = milp_matrix(net, options=PARTITION_MILP_REFUSED, cache_dir=tmp_path)
    assert not first.is_exact
    saved = [json.loads(p.read_text())["payload"]["level"] for p in tmp_path.glob("*level0*.json")]
    assert saved and saved[0].get("ahead")
    check_level_state(saved[0], 0, net.n, net.m)
    second = milp_matrix(net, options=EngineOptions(use_dp=False), cache_dir=tmp_path)
    assert second.is_exact and second.stats["resumed_targets"] > 0
    assert (second.values == milp_matrix(net).values).all()


@pytest.mark.parametrize(
    "ahead",
    [
        {"attack": [], "lower": []},  # a key missing
        {"attack": [[2]], "lower_from": 2, "lower": []},  # not a [τ, edges] pair
        {"attack": [[2, [0, 1]], [2, [0, 1, 2]]], "lower_from": 2, "lower": []},  # τ not increasing
        {"attack": [[2, [0, 1, 2]], [3, [0, 1]]], "lower_from": 2, "lower": []},  # fewer edges
        {"attack": [[2, [0, 9]]], "lower_from": 2, "lower": []},  # edge out of range
        {"attack": [], "lower_from": 0, "lower": []},  # target 0
        {"attack": [], "lower_from": 2, "lower": [-1]},  # negative bound
    ],
)
def test_malformed_ahead_records_are_refused(ahead: dict) -> None:
    from resgame_milp.matrix.milp.levels import check_level_state, new_level_state

    state = new_level_state(0)
    check_level_state(state, 0, 4, 4)
    state["ahead"] = ahead
    with pytest.raises(ValueError, match="ahead"):
        check_level_state(state, 0, 4, 4)


@pytest.mark.parametrize(
    "spec, rule",
    [
        ("path:100001", "at most 50,000 nodes and"),
        ("complete:1000", "499,500 edges; at most 50,000 nodes and 100,000 edges"),
        ("grid:1000x1000", "at most"),
        ("hypercube:31", "at most 30"),
    ],
)
def test_size_guards_refuse_before_building(spec: str, rule: str) -> None:
    with pytest.raises(GraphError, match=rule):
        load_graph(spec)


def test_size_guard_on_networkx_input_and_files(tmp_path) -> None:
    g = nx.star_graph(50001)
    with pytest.raises(GraphError, match="at most 50,000 nodes"):
        as_network(g)
    path = tmp_path / "big.txt"
    path.write_text("".join(f"{i} {i + 1}\n" for i in range(50001)))
    with pytest.raises(GraphError, match="at most 50,000 nodes"):
        load_graph(str(path))


def test_full_matrix_entry_guard() -> None:
    net = load_graph("path:2100")
    with pytest.raises(InputError, match="--max-attack K"):
        lambda_hat_matrix(net, use_cache=False)
    res = lambda_hat_matrix(net, use_cache=False, max_attack=2, progress=False)
    assert res.rows == 3 and res.rows_exact
    # a tree: every edge is a bridge, so m^A cut edges leave m^A + 1 components (λ̂ = −m^A)
    assert res[0, 0] == 1 and res[1, 0] == -1 and res[2, 0] == -2 and res[2, 1] == -1 and res[2, 2] == 1


@pytest.mark.parametrize("spec", ["random-regular:3:20:1", "dodecahedron", "random-regular:4:14:3", "grid:4x5"])
def test_truncated_rows_equal_the_full_milp_matrix_beyond_the_small_master(spec: str) -> None:
    """Graphs above options.small_master_edges = 24 edges, so targets go through the LP phase,
    which stops as soon as ⌈LP⌉ > K proves a target is not needed: rows 0..K stay exact and
    equal the full matrix's (issue 9 asks for this check against the full MILP matrix)."""
    net = load_graph(spec)
    assert net.m > EngineOptions().small_master_edges
    full = milp_matrix(net)
    assert full.is_exact
    for k in (1, 2, 3, 5):
        res = milp_matrix(net, max_attack=k)
        assert res.rows_exact
        assert (res.values_up_to(k) == full.values[: k + 1, : k + 1]).all(), (spec, k)
        validate_matrix(res)


def test_entries_left_open_without_a_time_limit_say_why() -> None:
    """Without a time limit an interval can only come from a model too large to build
    ("size_limit", here column 0's partition MILP under a tiny kcut_max_pairs) or from a solver
    that ends unproven; the game's refusal says which, instead of advising to drop --time-limit."""
    net = load_graph("grid:3x4")
    opts = EngineOptions(use_dp=False, kcut_max_pairs=10, hull=False, kernel_search=False)
    res = milp_matrix(net, options=opts)
    ref = enumerate_matrix(net).values
    open_ = (res.status != OPTIMAL) & np.tril(np.ones(res.status.shape, dtype=bool))
    assert open_.any() and set(res.status[open_].tolist()) == {"size_limit"}
    assert (res.lower <= ref).all() and (ref <= res.upper).all()
    validate_matrix(res)
    with pytest.raises(InputError, match="partition MILP is too large to build") as info:
        res.values_up_to(res.max_attack)
    assert "--time-limit" not in str(info.value)
    timed = milp_matrix(net, options=opts, time_limit=60)
    assert "size_limit" not in set(timed.status.ravel().tolist())
    back = from_json(json.loads(res.dumps()))
    assert (back.status == res.status).all()
    # with pendant vertices column 0 runs on the 2-core in a nested level state; its size limit
    # must still be named (it was reported as "not_proven")
    g = nx.grid_2d_graph(3, 4)
    g.add_edge((0, 0), "leaf")
    leafy = as_network(g)
    res = milp_matrix(leafy, options=opts)
    open_ = (res.status != OPTIMAL) & np.tril(np.ones(res.status.shape, dtype=bool))
    assert open_.any() and set(res.status[open_].tolist()) == {"size_limit"}
    ref = enumerate_matrix(leafy).values
    assert (res.lower <= ref).all() and (ref <= res.upper).all()
