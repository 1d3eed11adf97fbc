"""Vectorised games, sweeps and exact critical costs against the scalar solvers and fine scans."""

from __future__ import annotations

import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from resgame_milp.energy import PlayerParams
from resgame_milp.errors import InputError
from resgame_milp.game import GameInstance, solve_game_backward_induction, solve_game_closed_form
from resgame_milp.game.instance import better, better_array, tied, tied_array
from resgame_milp.game.params import EnergyState, make_grid, player_parameters
from resgame_milp.game.piecewise import Label, label_at, pieces_along
from resgame_milp.game.vectorized import (
    STRATEGIES,
    GameGrid,
    solve_grid_backward_induction,
    solve_grid_closed_form,
)
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.repeated import iter_games
from resgame_milp.scenarios import load_scenario
from resgame_milp.sweeps import Axis, sweep
from resgame_milp.thresholds import attack_threshold, critical_costs
from tests.conftest import small_networks
from tests.test_game import random_instance

NETS = small_networks(80, 40, max_nodes=6, max_edges=9)
MATS = [enumerate_matrix(net) for net in NETS]


def _outcome(r) -> tuple:
    return (
        r.strategy,
        r.m_attack,
        r.m_recover,
        r.attack_duration,
        r.recover_duration,
        r.utility_attacker,
        r.utility_defender,
    )


def _cell(res, c: int) -> tuple:
    return (
        STRATEGIES[int(res.strategy[c])],
        int(res.m_attack[c]),
        int(res.m_recover[c]),
        float(res.attack_duration[c]),
        float(res.recover_duration[c]),
        float(res.utility_attacker[c]),
        float(res.utility_defender[c]),
    )


def _grid_of(insts: list[GameInstance]) -> GameGrid:
    return GameGrid(
        insts[0].values,
        np.array([i.delta_attack for i in insts]),
        np.array([i.delta_defend for i in insts]),
        np.array([i.beta_attack for i in insts]),
        np.array([i.beta_defend for i in insts]),
        np.array([i.gamma_defend for i in insts]),
    )


def test_tie_rule_arrays_equal_scalars():
    rng = np.random.default_rng(1)
    base = rng.normal(size=400)
    u = np.r_[base, base, base + 1e-12, np.inf, -np.inf, -np.inf, 0.0]
    v = np.r_[base, base * (1 + 1e-10), base, np.inf, -np.inf, 1.0, 1e-10]
    got = tied_array(u, v)
    assert got.tolist() == [bool(tied(a, b)) for a, b in zip(u, v, strict=True)]
    assert got.sum() > 800  # the sample does exercise ties
    keys = rng.random(u.size) < 0.5
    assert better_array(u, v, keys).tolist() == [
        bool(better(a, (int(k),), b, (0,))) for a, b, k in zip(u, v, keys, strict=True)
    ]


def test_vectorised_games_equal_scalar_solvers_on_random_grids():
    """Every cell equals solve_game_closed_form / backward induction exactly (same floats)."""
    rng = random.Random(8)
    kinds: dict[str, int] = {}
    for _ in range(40):
        insts = [random_instance(rng)]
        v = insts[0].values
        while len(insts) < 150:
            cand = random_instance(rng)
            if cand.values.shape == v.shape and (cand.values == v).all():
                insts.append(cand)
            else:  # same random costs and energies on this cell's matrix
                m = v.shape[0] - 1
                insts.append(
                    GameInstance(
                        v,
                        np.r_[0.0, cand.delta_attack[1] * (1 + np.arange(m)) ** -rng.uniform(0.5, 1.5)],
                        np.r_[0.0, cand.delta_defend[1] * (1 + np.arange(m)) ** -rng.uniform(0.5, 1.5)],
                        cand.beta_attack,
                        cand.beta_defend,
                        cand.gamma_defend,
                    )
                )
        grid = _grid_of(insts)
        cf, bi = solve_grid_closed_form(grid), solve_grid_backward_induction(grid)
        for c, inst in enumerate(insts):
            ref = solve_game_closed_form(inst)
            assert _cell(cf, c) == _outcome(ref)
            assert _cell(bi, c) == _outcome(solve_game_backward_induction(inst))
            kinds[ref.strategy] = kinds.get(ref.strategy, 0) + 1
    assert min(kinds.values()) >= 100, kinds


@settings(max_examples=60, deadline=None)
@given(
    k=st.integers(0, len(MATS) - 1),
    beta_a=st.sampled_from([0.25, 0.5, 0.75, 1.0]),
    beta_d=st.sampled_from([0.5, 1.0, 1.5, 2.0]),
    gamma_d=st.sampled_from([0.25, 0.5, 1.0]),
    e_a=st.sampled_from([0.25, 1.0, 4.0]),
    e_d=st.sampled_from([0.0, 0.5, 2.0]),
)
def test_vectorised_ties_on_dyadic_inputs(k, beta_a, beta_d, gamma_d, e_a, e_d):
    """Dyadic costs make utilities tie to the last bit (s0(m) = 0, φ = 0); both paths agree."""
    v = MATS[k].values.astype(float)
    att = PlayerParams(beta_a, 1.0, 0.125, 1.0, "A")
    de = PlayerParams(beta_d, 1.0, 0.125, gamma_d, "D")
    inst = GameInstance.from_energies(v, att, de, e_a, e_d)
    grid = _grid_of([inst, inst])
    assert _cell(solve_grid_closed_form(grid), 1) == _outcome(solve_game_closed_form(inst))
    assert _cell(solve_grid_backward_induction(grid), 0) == _outcome(solve_game_backward_induction(inst))


def _random_params(rng: random.Random) -> dict[str, float]:
    return {
        "beta_a": rng.uniform(0.35, 1.1),
        "kappa_a": rng.choice([0.5, 2.0, 5.0]),
        "rho_a": rng.uniform(0.05, 0.3),
        "gamma_a": 0.1,
        "beta_d": rng.uniform(0.3, 2.3),
        "kappa_d": rng.choice([0.5, 1.0, 3.0]),
        "rho_d": rng.uniform(0.05, 0.25),
        "gamma_d": rng.choice([0.1, 0.3, 0.8]),
    }


def test_sweep_cells_equal_games_built_from_player_parameters():
    """A sweep cell is GameInstance.from_energies + Theorem 3.3 on that cell's parameters."""
    rng = random.Random(3)
    for mat in MATS[:12]:
        p = _random_params(rng)
        att = PlayerParams(p["beta_a"], p["kappa_a"], p["rho_a"], p["gamma_a"], "A")
        de = PlayerParams(p["beta_d"], p["kappa_d"], p["rho_d"], p["gamma_d"], "D")
        for xname, yname in (("beta_a", "beta_d"), ("kappa_a", "rho_d"), ("gamma_d", "kappa_d")):
            x = Axis(xname, np.linspace(0.6 * p[xname], 1.4 * p[xname], 7))
            y = Axis(yname, np.linspace(0.6 * p[yname], 1.4 * p[yname], 5))
            res = sweep(mat, att, de, x, y, boundaries=False)
            assert res.agrees is not None and res.agrees[res.valid].all()
            for j, yv in enumerate(y.values):
                for i, xv in enumerate(x.values):
                    q = {**p, xname: xv, yname: yv}
                    try:
                        a = PlayerParams(q["beta_a"], q["kappa_a"], q["rho_a"], q["gamma_a"], "A")
                        d = PlayerParams(q["beta_d"], q["kappa_d"], q["rho_d"], q["gamma_d"], "D")
                    except InputError:
                        assert not res.valid.reshape(res.shape)[j, i]
                        continue
                    inst = GameInstance.from_energies(
                        mat.values, a, d, a.kappa + a.rho * a.gamma, d.kappa + d.rho * (a.gamma + d.gamma)
                    )
                    assert _cell(res.result, j * x.values.size + i) == _outcome(solve_game_closed_form(inst))


def test_sweep_at_the_scenarios_parameters_is_the_scenarios_game_k():
    scen = load_scenario("paper-fig1-set2")
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    games = []
    for rec in iter_games(mat, scen.attacker, scen.defender):
        games.append(rec)
        if rec.k == 4:
            break
    for k in (1, 2, 4):
        b = scen.attacker.beta
        res = sweep(mat, scen.attacker, scen.defender, Axis("beta_a", np.array([b, b])), game=k, boundaries=False)
        assert _cell(res.result, 0) == _outcome(games[k - 1].result)


def test_delta_axes_set_the_durations_of_one_edge():
    scen = load_scenario("paper-fig1-set1")
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    res = sweep(mat, scen.attacker, scen.defender, Axis.parse("delta_a:2:40:5"), Axis.parse("delta_d:0.5:3:4"))
    grid, ok, _ = make_grid(
        mat.values.astype(float),
        {**player_parameters(scen.attacker, scen.defender), "delta_a": 7.0, "delta_d": 2.0},
        EnergyState(),
    )
    assert ok.all()
    assert grid.delta_attack[0, 1] == pytest.approx(7.0) and grid.delta_defend[0, 1] == pytest.approx(2.0)
    assert res.valid.all()


def test_invalid_cells_are_null_and_all_invalid_is_an_error():
    scen = load_scenario("paper-fig1-set1")
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    res = sweep(mat, scen.attacker, scen.defender, Axis.parse("rho_a:0.1:0.6:6"), boundaries=False)
    doc = res.to_json()
    # β^A = 0.4: ρ^A ∈ {0.4, 0.5, 0.6} breaks β^A > ρ^A
    assert None not in doc["strategy"][0][:3] and doc["strategy"][0][3:] == [None] * 3
    assert list(doc["invalid_reasons"].values()) == [3] and "beta_A must exceed rho_A" in next(
        iter(doc["invalid_reasons"])
    )
    with pytest.raises(InputError, match="every cell of the sweep breaks the model"):
        sweep(mat, scen.attacker, scen.defender, Axis.parse("kappa_a:-2:-1:3"))


@pytest.mark.parametrize(
    "text,match",
    [
        ("beta_a:0:1", "NAME:START:STOP:NUM"),
        ("nope:0:1:3", "unknown parameter"),
        ("beta_a:x:1:3", "must be numbers"),
        ("beta_a:0:inf:3", "finite"),
        ("beta_a:0:1:0", "NUM must be in"),
        ("beta_a:1:1:3", "must differ"),
    ],
)
def test_axis_errors(text, match):
    with pytest.raises(InputError, match=match):
        Axis.parse(text)


def test_axis_names_as_the_paper_writes_them():
    # "beta_A" (the paper's β^A) names the same axis as "beta_a"
    a, b = Axis.parse("beta_A:0.5:1:3"), Axis.parse("beta_a:0.5:1:3")
    assert a.name == b.name == "beta_a"
    assert np.array_equal(a.values, b.values)


def _scan_labels(values, params, state, name, xs):
    grid, ok, _ = make_grid(values, {**params, name: xs}, state)
    r = solve_grid_closed_form(grid)
    return [
        Label(STRATEGIES[int(c)], int(a), int(d)) if v else Label(None, 0, 0)
        for c, a, d, v in zip(r.strategy, r.m_attack, r.m_recover, ok, strict=True)
    ]


def _check_against_scan(values, params, name, lo, hi, points=4001):
    state = EnergyState()
    pieces = pieces_along(values, params, state, name, lo, hi)
    bps = [p.hi for p in pieces[:-1]]
    assert all(a.label != b.label for a, b in zip(pieces, pieces[1:], strict=False))
    xs = np.linspace(lo + 1e-9, hi, points)
    labels = _scan_labels(values, params, state, name, xs)
    for i in range(points - 1):
        if labels[i] != labels[i + 1]:  # a change on the scan lies next to a reported boundary
            assert any(xs[i] - 1e-6 <= b <= xs[i + 1] + 1e-6 for b in bps), (name, xs[i], labels[i], labels[i + 1])
    for k, b in enumerate(bps):  # and the labels on both sides are the pieces' labels
        near = _scan_labels(values, params, state, name, np.array([b - 1e-7 * (1 + b), b + 1e-7 * (1 + b)]))
        assert near == [pieces[k].label, pieces[k + 1].label]
    for q in pieces:  # every piece's label is what the scan shows inside it
        inside = (xs > q.lo + 1e-7) & (xs < q.hi - 1e-7)
        assert all(lab == q.label for lab, keep in zip(labels, inside, strict=True) if keep)
    return pieces


def test_pieces_agree_with_a_fine_scan_on_random_graphs():
    rng = random.Random(11)
    changes = 0
    for mat in MATS[:25]:
        v = mat.values.astype(float)
        p = _random_params(rng)
        pa = _check_against_scan(v, p, "beta_a", p["rho_a"] + 1e-6, 1.3)
        pd = _check_against_scan(v, p, "beta_d", p["rho_d"] + 1e-6, 2.6)
        changes += len(pa) + len(pd) - 2
    assert changes >= 40  # the sample has boundaries to find


def test_pieces_along_other_parameters_agree_with_scans():
    rng = random.Random(12)
    for mat, name, lo, hi in [
        (MATS[3], "kappa_a", 0.05, 6.0),
        (MATS[5], "rho_d", 0.01, 0.9),
        (MATS[7], "gamma_d", 0.02, 2.0),
        (MATS[9], "delta_a", 0.1, 30.0),
        (MATS[11], "delta_d", 0.05, 8.0),
    ]:
        p = _random_params(rng)
        _check_against_scan(mat.values.astype(float), p, name, lo, hi, points=3001)


def test_critical_beta_a_is_the_closed_form_on_random_graphs():
    rng = random.Random(13)
    for net, mat in zip(NETS[:20], MATS[:20], strict=True):
        p = _random_params(rng)
        att = PlayerParams(p["beta_a"], p["kappa_a"], p["rho_a"], p["gamma_a"], "A")
        de = PlayerParams(p["beta_d"], p["kappa_d"], p["rho_d"], p["gamma_d"], "D")
        rep = critical_costs(mat, att, de)
        beta_star, _ = attack_threshold(mat.values.astype(float))
        assert rep.attacker.line.verified and rep.defender.line.verified
        assert beta_star <= 1 + 1e-12  # Corollary 3.6
        if net.m == net.n - 1:
            assert beta_star == pytest.approx(1.0)  # trees: m cut edges give m + 1 components
        if beta_star > p["rho_a"]:
            assert rep.attacker.critical == pytest.approx(beta_star, abs=1e-12)
        else:
            assert rep.attacker.critical is None
        resp = rep.defender.closed_form
        assert resp is None or resp <= 2 + 1e-12  # Corollary 3.5
        if rep.defender.critical is not None:
            assert rep.defender.critical <= resp + 1e-12


def test_critical_beta_a_does_not_depend_on_beta_d():
    mat = MATS[2]
    v = mat.values.astype(float)
    beta_star, _ = attack_threshold(v)
    base = _random_params(random.Random(4))
    for bd in (0.3, 0.9, 1.7, 2.4):
        pieces = pieces_along(v, {**base, "beta_d": bd}, EnergyState(), "beta_a", base["rho_a"] + 1e-6, 1.3)
        attacking = [q for q in pieces if q.label.m_attack > 0]
        assert attacking[-1].hi == pytest.approx(beta_star, abs=1e-12)


def test_two_agents_equal_proposition_3_7():
    """n = 2: the exact pieces are Proposition 3.7's regions, boundary for boundary."""
    v = np.array([[1.0, 0.0], [-1.0, 1.0]])
    rng = random.Random(37)
    for _ in range(30):
        p = _random_params(rng)
        st = EnergyState()
        # along β^A at fixed β^D ≤ 2: 3 below the line, 2b up to 1, then 1
        pieces = pieces_along(v, {**p, "beta_d": min(p["beta_d"], 1.9)}, st, "beta_a", p["rho_a"] + 1e-6, 1.4)
        assert pieces[-1].label.strategy == "1" and pieces[-1].lo == pytest.approx(1.0)
        q = {**p, "beta_d": min(p["beta_d"], 1.9)}
        e_a = q["kappa_a"] + q["rho_a"] * q["gamma_a"]
        e_d = q["kappa_d"] + q["rho_d"] * (q["gamma_a"] + q["gamma_d"])
        dd = e_d / (q["beta_d"] - q["rho_d"])

        def line(b, q=q, e_a=e_a, dd=dd):
            da = e_a / (b - q["rho_a"])
            return 1 - 2 * min(dd, da - q["gamma_d"]) / (da - q["gamma_d"])

        for piece in pieces:
            mid = 0.5 * (piece.lo + piece.hi)
            da = e_a / (mid - q["rho_a"])
            if mid > 1:
                expect = "1"
            elif da <= q["gamma_d"]:
                expect = "2a"  # outside Proposition 3.7's assumption Δ^A > γ^D (paper-notes §3)
            else:
                expect = "3" if mid <= line(mid) else "2b"
            assert piece.label.strategy == expect
        # along β^D: 2a exactly above 2 (when the attacker attacks and the defender can answer)
        b = min(p["beta_a"], 0.95)
        if e_a / (b - p["rho_a"]) > p["gamma_d"]:
            pd = pieces_along(v, {**p, "beta_a": b}, st, "beta_d", p["rho_d"] + 1e-6, 3.0)
            assert pd[-1].label.strategy == "2a" and pd[-1].lo == pytest.approx(2.0)
            assert all(x.label.strategy in ("2b", "3") for x in pd[:-1])


def test_label_at_a_boundary_follows_the_tie_rule():
    # at β^A = 1 exactly (n = 2) the attacker's rate is 0: it attacks ("more edges")
    v = np.array([[1.0, 0.0], [-1.0, 1.0]])
    p = {
        "beta_a": 0.5,
        "kappa_a": 1.0,
        "rho_a": 0.25,
        "gamma_a": 0.125,
        "beta_d": 3.0,
        "kappa_d": 1.0,
        "rho_d": 0.25,
        "gamma_d": 0.5,
    }
    assert label_at(v, p, EnergyState(), "beta_a", 1.0).m_attack == 1
    assert label_at(v, p, EnergyState(), "beta_a", 1.0 + 1e-6).m_attack == 0


def test_boundary_polylines_lie_on_label_changes():
    scen = load_scenario("paper-fig1-set2")
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    x, y = Axis.parse("beta_a:0.395:1.0:31"), Axis.parse("beta_d:0.15:2.4:25", "--y")
    res = sweep(mat, scen.attacker, scen.defender, x, y)
    assert len(res.boundaries) >= 4
    v = mat.values.astype(float)
    base = player_parameters(scen.attacker, scen.defender)
    on_lines = 0
    for b in res.boundaries:
        want = set(b.between)
        for px, py in b.points:
            if np.isclose(py, y.values).any():  # exact point on a horizontal grid line
                got = _scan_labels(v, {**base, "beta_d": py}, EnergyState(), "beta_a", np.array([px - 1e-7, px + 1e-7]))
            elif np.isclose(px, x.values).any():
                got = _scan_labels(v, {**base, "beta_a": px}, EnergyState(), "beta_d", np.array([py - 1e-7, py + 1e-7]))
            else:
                continue  # a cell centre where three regions meet
            on_lines += 1
            assert set(got) == want, (px, py, got, want)
    assert on_lines >= 20


def test_fig9_one_edge_recovery_needs_a_fast_recharging_defender():
    """docs/paper-notes.md §6: with Section V's defender (β^D = 0.6, ρ^D = 0.1) restoring three
    edges always beats restoring one against the five-edge attack; with ρ^D = 0.5 both occur."""
    scen = load_scenario("paper-fig1-set1")
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    x, y = Axis.parse("delta_a:5.2:120:41"), Axis.parse("delta_d:0.02:6:31", "--y")
    seen = {
        tuple(int(v) for v in lab)
        for lab in sweep(mat, scen.attacker, scen.defender, x, y, boundaries=False).labels().reshape(-1, 3)
    }
    assert (3, 5, 3) in seen and not any(lab[2] == 1 for lab in seen)
    fast = PlayerParams(0.6, 1.0, 0.5, 0.3, "D")
    seen = {
        tuple(int(v) for v in lab)
        for lab in sweep(mat, scen.attacker, fast, x, y, boundaries=False).labels().reshape(-1, 3)
    }
    assert {(3, 5, 1), (3, 5, 3)} <= seen
