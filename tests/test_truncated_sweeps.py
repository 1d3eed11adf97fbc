"""Sweeps and exact critical costs on a truncated λ̂_G (docs/theory.md, "Truncated matrices over a
box of parameters"): against the same analyses on the whole matrix, on random graphs with leaves
(where small attacks pay best, so a few rows decide maps with several regions)."""

from __future__ import annotations

import dataclasses
import random

import networkx as nx
import numpy as np
import pytest

from resgame_milp.energy import PlayerParams
from resgame_milp.errors import InputError
from resgame_milp.game.params import AXES, EnergyState, available_energies, broadcast_parameters
from resgame_milp.game.truncated import box_of, lowest_beta, tail_margin, tail_rate
from resgame_milp.game.vectorized import CODE
from resgame_milp.graphs import as_network
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.sweeps import Axis, sweep
from resgame_milp.thresholds import analyse_line, critical_costs
from tests.test_cli import run

ATTACKER = PlayerParams(beta=0.9, kappa=0.5, rho=0.3, gamma=0.1, role="A")
DEFENDER = PlayerParams(beta=0.6, kappa=1.0, rho=0.1, gamma=0.3, role="D")


def _leafy(seed: int, core_nodes: int, leaves: int) -> nx.Graph:
    """A connected core (4-regular, or G(n, m) with a Hamiltonian cycle) with pendant vertices,
    some of them on chains of two."""
    rng = random.Random(seed)
    if seed % 2 == 0 and core_nodes >= 5:
        g = nx.random_regular_graph(4, core_nodes, seed=seed)
    else:
        g = nx.cycle_graph(core_nodes)
        for _ in range(core_nodes // 2):
            a, b = rng.sample(range(core_nodes), 2)
            g.add_edge(a, b)
    nxt = core_nodes
    for _ in range(leaves):
        anchor = rng.randrange(nxt) if rng.random() < 0.3 else rng.randrange(core_nodes)
        g.add_edge(nxt, anchor)
        nxt += 1
    return g


def _cases(count: int, seed: int, max_edges: int):
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        g = _leafy(rng.randrange(10**6), rng.randint(5, 10), rng.randint(2, 5))
        if g.number_of_edges() <= max_edges:
            out.append(as_network(g))
    return out


def test_gain_bound_on_graphs_with_leaves() -> None:
    """g(m) ≥ −λ̂_G(m, 0) for every m and every truncation K, against enumeration."""
    cases = checked = 0
    for net in _cases(30, 3, 18):
        full = enumerate_matrix(net)
        true = -full.values[:, 0]
        for k in range(1, full.size):
            g = full.truncated(k).attack_gain_bound()
            assert (g >= true).all(), (net.edges, k, g, true)
            assert (g[: k + 1] == true[: k + 1]).all()  # the held rows are exact
            checked += 1
            cases += int((g[k + 1 :] == true[k + 1 :]).all())
    assert checked > 300 and cases > 0


def _maps_equal(a, b) -> None:
    assert (a.labels() == b.labels()).all()
    ok = a.valid
    for name in ("attack_duration", "recover_duration", "utility_attacker", "utility_defender"):
        assert np.array_equal(getattr(a.result, name)[ok], getattr(b.result, name)[ok])
    # the exact crossings come from root finding on fewer candidates: equal up to rounding
    assert [x.between for x in a.boundaries] == [x.between for x in b.boundaries]
    for x, y in zip(a.boundaries, b.boundaries, strict=True):
        assert np.allclose(x.points, y.points, rtol=1e-12, atol=1e-12)
    _same_pieces(a.breakpoints, b.breakpoints)


def _same_pieces(a, b) -> None:
    assert [p.label for p in a] == [q.label for q in b]
    for p, q in zip(a, b, strict=True):
        assert p.lo == pytest.approx(q.lo, rel=1e-12, abs=1e-12) and p.hi == pytest.approx(q.hi, rel=1e-12, abs=1e-12)


def test_sweep_on_truncated_matrix_equals_full() -> None:
    """Maps (cells, exact boundaries, 1-D breakpoints) on rows 0..K equal those on the whole
    matrix wherever the rows decide the box; below that the sweep is refused naming a K."""
    regions = refused = compared = 0
    for i, (full, k, tr, lb) in enumerate(_truncations(_cases(12, 7, 30), range(2, 8))):
        x = Axis.parse(f"beta_a:{lb * 1.001}:1.15:13")
        y = Axis.parse("beta_d:0.3:2.5:12", "--y")
        game = 1 + i % 2  # game 2 starts from the energy state of a first game
        # the games before game K are played at the scenario's β^A, which the rows must decide too
        att = ATTACKER if lb < ATTACKER.beta else dataclasses.replace(ATTACKER, beta=1.2)
        a, b = (sweep(m, att, DEFENDER, x, y, game=game) for m in (tr, full))
        _maps_equal(a, b)
        assert a.agrees is not None and a.agrees[a.valid].all()
        assert a.to_json()["max_attack"] == k and b.to_json()["max_attack"] is None
        _maps_equal(sweep(tr, att, DEFENDER, x), sweep(full, att, DEFENDER, x))
        compared += 1
        regions += int(len({tuple(r) for r in a.labels().reshape(-1, 3).tolist()}) >= 3)
        low = Axis.parse(f"beta_a:{max(0.31, lb * 0.5)}:1.15:5")
        if tr.game_rows(float(low.values[0])) > k:
            with pytest.raises(InputError, match=r"--max-attack \d+"):
                sweep(tr, att, DEFENDER, low)
            refused += 1
    assert compared >= 20 and regions >= 5 and refused >= 5, (compared, regions, refused)


def _truncations(nets, ks):
    """(whole matrix, K, rows 0..K, β^A_K) for each graph and K whose rows decide some β^A < 1."""
    for net in nets:
        full = lambda_hat_matrix(net, use_cache=False)
        for k in ks:
            tr = full.truncated(k)
            lb = lowest_beta(tr)
            if lb < 1.0:
                yield full, k, tr, lb


def test_thresholds_on_truncated_matrix_equals_full() -> None:
    """Critical costs on rows 0..K: the defender's line, the --along lines and the attacker's line
    from where it starts equal the whole matrix's; the closed form is exact or a range holding it."""
    compared = ranges = 0
    # without leaves the best rate is often the whole graph's (n − 1)/M, out of the held rows' reach
    leafless = [nx.grid_2d_graph(4, 4), nx.random_regular_graph(3, 10, seed=1), nx.circular_ladder_graph(6)]
    for full, k, tr, lb in _truncations(_cases(10, 11, 30) + [as_network(g) for g in leafless], range(1, 7)):
        att = dataclasses.replace(ATTACKER, beta=min(lb * 1.05 + 0.01, 1.3))
        along = [("kappa_a", 0.2, 2.0), ("gamma_d", 0.05, 1.0)]
        a = critical_costs(tr, att, DEFENDER, along=along)
        b = critical_costs(full, att, DEFENDER, along=along)
        assert a.max_attack == k and b.max_attack is None
        for line_a, line_b in [(a.defender.line, b.defender.line), *zip(a.extra, b.extra, strict=True)]:
            _same_pieces(line_a.pieces, line_b.pieces)
            assert line_a.verified and line_b.verified
        if b.defender.critical is None:
            assert a.defender.critical is None
        else:
            assert a.defender.critical == pytest.approx(b.defender.critical, rel=1e-12, abs=1e-12)
        assert a.attacker.line.lo > lb
        ref = analyse_line(
            full.values.astype(float), a.params, a.state, "beta_a", a.attacker.line.lo, a.attacker.line.hi
        )
        _same_pieces(a.attacker.line.pieces, ref.pieces)
        assert a.attacker.line.verified and b.attacker.line.verified
        exact = b.attacker.closed_form
        if a.attacker.closed_form_range is None:
            assert a.attacker.closed_form == pytest.approx(exact, abs=1e-12)
            assert a.attacker.critical == pytest.approx(b.attacker.critical, abs=1e-9)
        else:
            lo, hi = a.attacker.closed_form_range
            assert lo - 1e-12 <= exact <= hi + 1e-12 and hi == tail_rate(tr)
            assert a.attacker.closed_form is None and a.attacker.critical is None
            ranges += 1
        compared += 1
    assert compared >= 20 and ranges >= 1, (compared, ranges)


def test_tail_margin_is_a_lower_bound_over_the_box() -> None:
    """b(m) of game/truncated.py is at most (β^A m − g(m))·min(Δ^A(m), γ^D) at every point of the
    box (random points of random boxes, Fig. 9's Δ^A(1) among the parameters)."""
    rng = np.random.default_rng(5)
    net = as_network(_leafy(4, 8, 3))
    tr = enumerate_matrix(net).truncated(3)
    g = tr.attack_gain_bound().astype(float)
    m = np.arange(4, g.size, dtype=float)
    tight = 0
    for trial in range(200):
        names = list(rng.choice([a for a in AXES if a != "delta_d"], size=2, replace=False))
        box: dict[str, np.ndarray] = {}
        base = {"beta_a": 1.1, "kappa_a": 0.5, "rho_a": 0.3, "gamma_a": 0.1}
        base.update({"beta_d": 0.6, "kappa_d": 1.0, "rho_d": 0.1, "gamma_d": 0.3})
        p = {k: np.array([v]) for k, v in base.items()}
        for name in names:
            lo = {"beta_a": 0.95, "rho_a": 0.05, "delta_a": 0.01}.get(name, 0.05)
            hi = {"beta_a": 3.0, "rho_a": 0.9}.get(name, 4.0)
            a, b = np.sort(rng.uniform(lo, hi, size=2))
            box[name] = np.array([a, b])
            p[name] = rng.uniform(a, b, size=400)
        state = EnergyState(1 + trial % 3, float(rng.uniform(0, 2)), float(rng.uniform(0, 0.3)), 0.0)
        bounds = box_of({**{k: v for k, v in p.items() if k not in box}, **box})
        margin = tail_margin(tr, bounds, state)
        flat, _ = broadcast_parameters(p)
        e_a, _ = available_energies(flat, state)
        e_a = np.asarray(e_a, dtype=float)
        ok = (flat["beta_a"] > flat["rho_a"]) & (e_a > 0)
        if not ok.any():
            continue
        dur = e_a[ok, None] / (flat["beta_a"][ok, None] * m[None, :] - flat["rho_a"][ok, None])
        actual = (flat["beta_a"][ok, None] * m[None, :] - g[None, 4:]) * np.minimum(dur, flat["gamma_d"][ok, None])
        assert (actual >= margin[None, :] * (1 - 1e-12) - 1e-15).all(), (names, box)
        tight += int(np.isclose(actual.min(), margin.min(), rtol=0.2))
    assert tight > 0


def test_cli_sweep_and_thresholds_on_a_truncated_matrix(capsys, tmp_path) -> None:
    graph = tmp_path / "leafy.edges"
    g = _leafy(2, 8, 4)
    graph.write_text("".join(f"{a} {b}\n" for a, b in g.edges()))
    scen = tmp_path / "leafy.toml"
    scen.write_text(
        f'graph = "{graph}"\nepsilon = 0.5\nx0 = {{ seed = 1 }}\n'
        "[attacker]\nbeta = 0.95\nkappa = 0.5\nrho = 0.3\ngamma = 0.1\n"
        "[defender]\nbeta = 0.6\nkappa = 1.0\nrho = 0.1\ngamma = 0.3\n"
    )
    k = 6
    tr = lambda_hat_matrix(as_network(g), use_cache=False, max_attack=k)
    lb = lowest_beta(tr)
    assert lb < 0.95
    common = ["--no-cache", "--quiet", "--max-attack", str(k)]
    code, out, err = run(
        ["sweep", str(scen), "--x", f"beta_a:{lb * 1.01}:1.2:9", "--y", "beta_d:0.3:2.5:5", *common], capsys
    )
    assert code == 0, err
    assert f"λ̂_G rows m^A <= {k}, which decide every cell" in out
    code, out, err = run(["sweep", str(scen), "--x", "beta_a:0.31:1.2:9", *common], capsys)
    assert code == 2 and "--max-attack" in err and "Traceback" not in err
    code, out, err = run(["thresholds", str(scen), *common], capsys)
    assert code == 0, err
    assert f"λ̂_G holds rows m^A <= {k}" in out and "NOT VERIFIED" not in out
    code, out, err = run(["compare", str(graph), "--scenario", str(scen), *common], capsys)
    assert code == 0, err
    assert f"{graph}: λ̂_G rows m^A <= {k} only" in out


def test_every_label_change_between_cells_has_its_boundary() -> None:
    """Each pair of neighbouring cells with different labels has a boundary polyline of that pair,
    also where the exact crossing lies on a grid line (β^D = 1.5 and 2 are defender gains here;
    the crossing then fell outside the segment the traced game was asked about and was lost)."""
    for seed in (2, 4, 6):
        net = as_network(_leafy(seed, 8, 4))
        mat = lambda_hat_matrix(net, use_cache=False)
        x = Axis.parse("beta_a:0.5:1.1:13")
        y = Axis.parse("beta_d:0.3:2.5:12", "--y")  # includes 1.5 (and 2.1, 2.3, ...)
        res = sweep(mat, ATTACKER, DEFENDER, x, y)
        lab = res.labels()
        codes = res.codes()
        want = set()
        for j in range(lab.shape[0]):
            for i in range(lab.shape[1]):
                for jj, ii in ((j + 1, i), (j, i + 1)):
                    if jj < lab.shape[0] and ii < lab.shape[1] and (lab[j, i] != lab[jj, ii]).any():
                        if codes[j, i] >= 0 and codes[jj, ii] >= 0:
                            want.add(frozenset((tuple(lab[j, i].tolist()), tuple(lab[jj, ii].tolist()))))
        got = {frozenset((CODE[a.strategy], a.m_attack, a.m_recover) for a in b.between) for b in res.boundaries}
        assert want <= got, want - got
        assert len(want) >= 3


def test_compare_on_truncated_matrices_equals_full(tmp_path) -> None:
    """compare with rows 0..K: the same games, consensus times and critical costs as with the
    whole matrix, column 0 and the minimum k-way cuts as far as row K reaches."""
    from resgame_milp.compare import compare
    from resgame_milp.scenarios import load_scenario

    files = []
    for seed in (2, 5):
        f = tmp_path / f"leafy{seed}.edges"
        f.write_text("".join(f"{a} {b}\n" for a, b in _leafy(seed, 8, 4).edges()))
        files.append(str(f))
    scen = dataclasses.replace(load_scenario("paper-fig1-set1"), attacker=dataclasses.replace(ATTACKER, beta=0.97))
    k = 6
    full = compare(files, scen, lambda net: lambda_hat_matrix(net, use_cache=False))
    part = compare(files, scen, lambda net: lambda_hat_matrix(net, use_cache=False, max_attack=k))
    for a, b in zip(part, full, strict=True):
        assert a.max_attack == k and b.max_attack is None
        assert a.column0 == b.column0[: k + 1] and a.cuts == b.cuts[: len(a.cuts)] and len(a.cuts) >= 2
        assert a.first_game == b.first_game and a.games == b.games
        assert a.consensus_time == b.consensus_time and a.consensus_time_bound == b.consensus_time_bound
        assert a.beta_a_critical == pytest.approx(b.beta_a_critical, abs=1e-9)
        assert a.beta_d_critical == b.beta_d_critical and a.beta_d_response == b.beta_d_response
