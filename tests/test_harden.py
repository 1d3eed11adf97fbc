"""Network hardening: protected edges in the engines, the exact search, the weights SDP."""

from __future__ import annotations

import itertools
import json
import random

import networkx as nx
import numpy as np
import pytest
from conftest import random_connected_graph

from resgame_milp.cli import main
from resgame_milp.connectivity import lambda_hat
from resgame_milp.graphs import as_network, load_graph
from resgame_milp.harden import _add_upper, _coarse_upper, _protect_upper, harden, profile_of
from resgame_milp.matrix import lambda_hat_matrix, protected_lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions
from resgame_milp.matrix.milp.protected import protected_matrix
from resgame_milp.matrix.result import from_json, validate_matrix
from resgame_milp.scenarios import MODELS_DIR, load_scenario
from resgame_milp.simulation import simulate

cvxpy = pytest.importorskip("cvxpy")  # the [design] extra; part of [test]


def definition_matrix(net, protected) -> np.ndarray:
    """eq. (lam) from the definition with attacks restricted to the unprotected edges."""
    free = [e for e in range(net.m) if e not in set(protected)]
    top = len(free)
    out = np.zeros((top + 1, top + 1), dtype=int)
    for a in range(top + 1):
        for d in range(a + 1):
            out[a, d] = min(
                max(
                    lambda_hat(net.n, [net.edges[e] for e in range(net.m) if e not in set(att) - set(rec)])
                    for rec in itertools.combinations(att, d)
                )
                for att in itertools.combinations(free, a)
            )
    return out


def _random_cases(seed: int, count: int, max_edges: int):
    rng = random.Random(seed)
    for _ in range(count):
        net = as_network(random_connected_graph(rng, max_nodes=7, max_edges=max_edges))
        k = rng.randint(0, min(3, net.m))
        yield net, tuple(sorted(rng.sample(range(net.m), k)))


def test_protected_enumeration_is_the_definition():
    for net, p in _random_cases(11, 40, 7):
        got = enumerate_matrix(net, protected=p)
        validate_matrix(got, require_witnesses=True)
        assert np.array_equal(got.values, definition_matrix(net, p)), (net.edges, p)


@pytest.mark.parametrize("local_steps", [EngineOptions().local_steps, 0])
def test_protected_milp_equals_enumeration_on_random_graphs(local_steps):
    """Trees, cycles, complete graphs, bridged blocks and G(n, m), random protected sets; with
    the local search before the master (the default) and without it."""
    seen = set()
    local = 0
    for net, p in _random_cases(5, 70, 12):
        seen.add("tree" if net.m == net.n - 1 else "other")
        want = enumerate_matrix(net, protected=p)
        got = protected_matrix(net, p, options=EngineOptions(local_steps=local_steps))
        local += sum(level["local"] for level in got.stats["levels"])
        validate_matrix(got, require_witnesses=True)
        assert got.is_exact and got.max_attack == net.m - len(p)
        assert np.array_equal(got.values, want.values), (net.edges, p)
        for a in range(got.rows):  # every witness attack avoids the protected edges
            for d in range(a + 1):
                assert not set(got.witness(a, d)[0]) & set(p)
    assert seen == {"tree", "other"}
    assert (local > 0) == (local_steps > 0)


def test_protected_milp_reusing_the_parent_staircases_equals_enumeration():
    """The parent's α_t(τ) as lower bounds and its witnesses (or their images under Aut(G)) that
    avoid P as answers (docs/theory.md, "Hardening bounds", H1)."""
    reused = 0
    for net, p in _random_cases(13, 50, 12):
        base = enumerate_matrix(net)
        got = protected_matrix(net, p, base=base)
        validate_matrix(got, require_witnesses=True)
        assert np.array_equal(got.values, enumerate_matrix(net, protected=p).values), (net.edges, p)
        reused += sum(level["reused"] for level in got.stats["levels"])
    for spec in ("petersen", "complete:5", "hypercube:3"):
        net = load_graph(spec)
        got = protected_matrix(net, (1, 4), base=enumerate_matrix(net, max_edges=20))
        assert np.array_equal(got.values, enumerate_matrix(net, protected=(1, 4), max_edges=20).values)
        reused += sum(level["reused"] for level in got.stats["levels"])
    assert reused > 0  # the shortcut was taken, so it was tested


def test_protected_milp_row_generation_for_column0(monkeypatch):
    """Level 0 without the contracted-graph DP (what wide graphs use) against enumeration."""
    import resgame_milp.matrix.milp.protected as prot

    monkeypatch.setattr(prot, "column0_contracted", lambda eg, shield, state: False)
    for net, p in _random_cases(9, 30, 10):
        got = prot.protected_matrix(net, p)
        assert np.array_equal(got.values, enumerate_matrix(net, protected=p).values), (net.edges, p)


@pytest.mark.parametrize("spec", ["complete:5", "petersen", "grid:3x3", "cycle:6"])
def test_protected_milp_on_named_graphs(spec):
    net = load_graph(spec)
    p = (0, net.m // 2)
    want = enumerate_matrix(net, protected=p, max_edges=20)
    got = protected_matrix(net, p)
    assert np.array_equal(got.values, want.values)


def test_no_protection_is_the_plain_matrix_and_json_round_trips():
    net = load_graph("paper-fig1")
    plain = lambda_hat_matrix(net, method="enumerate", use_cache=False)
    assert np.array_equal(enumerate_matrix(net, protected=()).values, plain.values)
    got = protected_lambda_hat_matrix(net, [(1, 2)], method="milp")
    doc = json.loads(got.dumps())
    assert doc["protected"] == [[1, 2]]
    back = from_json(doc)
    validate_matrix(back, require_witnesses=True)
    assert back.protected == got.protected and np.array_equal(back.values, got.values)
    for a in range(back.rows):
        for d in range(a + 1):
            assert back.witness(a, d) == got.witness(a, d)


def test_protected_matrices_are_cached_per_protected_set(tmp_path):
    first = protected_lambda_hat_matrix("petersen", [0, 5], method="milp", cache_dir=tmp_path)
    again = protected_lambda_hat_matrix("petersen", [5, 0], method="milp", cache_dir=tmp_path)
    other = protected_lambda_hat_matrix("petersen", [0, 6], method="milp", cache_dir=tmp_path)
    assert again.stats.get("cached") and not other.stats.get("cached")
    assert np.array_equal(first.values, again.values) and again.protected == (0, 5)
    validate_matrix(again, require_witnesses=True)
    for f in tmp_path.iterdir():  # damaged entries are recomputed, never misread
        f.write_text(f.read_text()[:-20])
    redo = protected_lambda_hat_matrix("petersen", [0, 5], method="milp", cache_dir=tmp_path)
    assert not redo.stats.get("cached") and np.array_equal(redo.values, first.values)


def test_protected_matrix_errors_name_the_argument():
    with pytest.raises(ValueError, match="protected: 0-2 is not an edge"):
        protected_lambda_hat_matrix("cycle:4", [(0, 2)])
    with pytest.raises(ValueError, match="protected: node 9"):
        protected_lambda_hat_matrix("cycle:4", [(0, 9)])


def test_time_limited_protected_matrix_has_valid_bounds():
    net = load_graph("petersen")
    exact = enumerate_matrix(net, protected=(0,), max_edges=20)
    got = protected_matrix(net, (0,), time_limit=0.05)
    validate_matrix(got)
    assert np.all(got.lower[np.tril_indices(got.rows)] <= exact.values[np.tril_indices(got.rows)])
    assert np.all(exact.values[np.tril_indices(got.rows)] <= got.upper[np.tril_indices(got.rows)])


def test_hardening_bounds_are_valid():
    """docs/theory.md, "Hardening bounds": the cheap entrywise bounds hold on random cases."""
    rng = random.Random(3)
    for _ in range(40):
        net = as_network(random_connected_graph(rng, max_nodes=6, max_edges=9))
        base = enumerate_matrix(net)
        k = rng.randint(1, min(2, net.m))
        p = rng.sample(range(net.m), k)
        ub = _protect_upper(base, set(p), k)
        got = enumerate_matrix(net, protected=tuple(p)).values
        tri = np.tril_indices(got.shape[0])
        assert np.all(got[tri] <= ub[tri]), (net.edges, p)
        assert np.all(got[tri] <= _coarse_upper(base, "protect", k)[tri])
        non = [(u, v) for u in range(net.n) for v in range(u + 1, net.n) if (u, v) not in set(net.edges)]
        if len(non) >= k:
            x = rng.sample(non, k)
            net2 = as_network([*net.edges, *x])
            got2 = enumerate_matrix(net2).values
            tri2 = np.tril_indices(got2.shape[0])
            assert np.all(got2[tri2] <= _add_upper(base, net2, x, k)[tri2])
            assert np.all(got2[tri2] <= _coarse_upper(base, "add", k)[tri2])


def test_add_bounds_without_the_column0_dp(monkeypatch):
    import resgame_milp.matrix.milp.column0_dp as dp

    monkeypatch.setattr(dp, "column0_by_dp", lambda eg: None)
    rng = random.Random(8)
    for _ in range(30):
        net = as_network(random_connected_graph(rng, max_nodes=6, max_edges=8))
        non = [(u, v) for u in range(net.n) for v in range(u + 1, net.n) if (u, v) not in set(net.edges)]
        if not non:
            continue
        base = enumerate_matrix(net)
        x = rng.sample(non, 1)
        net2 = as_network([*net.edges, *x])
        got = enumerate_matrix(net2).values
        tri = np.tril_indices(got.shape[0])
        assert np.all(got[tri] <= _add_upper(base, net2, x, 1)[tri])


def _brute_best(net, mode, k):
    best = None
    if mode == "protect":
        for s in itertools.combinations(range(net.m), k):
            prof = profile_of(enumerate_matrix(net, protected=s).values)
            best = prof if best is None else max(best, prof)
    else:
        non = [(u, v) for u in range(net.n) for v in range(u + 1, net.n) if (u, v) not in set(net.edges)]
        for s in itertools.combinations(non, k):
            prof = profile_of(enumerate_matrix(as_network([*net.edges, *s])).values)
            best = prof if best is None else max(best, prof)
    return best


def _get(g):
    return lambda_hat_matrix(g, method="enumerate", use_cache=False)


@pytest.mark.parametrize("mode", ["protect", "add"])
def test_harden_equals_brute_force_on_random_graphs(mode):
    rng = random.Random(21 if mode == "protect" else 22)
    done = 0
    while done < 12:
        net = as_network(random_connected_graph(rng, max_nodes=6, max_edges=9))
        k = rng.randint(1, 2)
        n_items = net.m if mode == "protect" else net.n * (net.n - 1) // 2 - net.m
        if n_items < k:
            continue
        res = harden(net, mode, k, get_matrix=_get)
        assert res.optimal and res.upper is None
        assert res.best.profile == _brute_best(net, mode, k), (net.edges, mode, k)
        assert res.evaluated + res.pruned <= res.classes <= res.subsets
        done += 1


def test_harden_classes_and_pruning_on_named_graphs():
    res = harden(load_graph("grid:3x3"), "add", 2, get_matrix=_get)
    assert res.optimal and res.best.profile == _brute_best(load_graph("grid:3x3"), "add", 2)
    assert res.classes < res.subsets and res.pruned > 0  # symmetry and bounds both did work


@pytest.mark.parametrize("mode", ["protect", "add"])
def test_harden_time_limit_reports_a_proven_upper_bound(mode):
    net = load_graph("grid:3x3")
    truth = harden(net, mode, 2, get_matrix=_get).best.profile
    for limit in (1e-6, 0.05, 0.3):
        cut = harden(net, mode, 2, get_matrix=_get, time_limit=limit)
        assert (cut.best is None) == (cut.evaluated == 0)  # only finished choices are counted
        if cut.optimal:  # finished in time: then it is the truth
            assert cut.best.profile == truth
            continue
        assert cut.upper is not None and cut.upper >= truth
        if cut.best is not None:
            assert cut.best.profile <= truth <= cut.upper


def test_harden_consensus_objective_equals_brute_force():
    scen = load_scenario("paper-fig1-set1")
    net = load_graph(scen.graph)
    res = harden(net, "protect", 1, objective="consensus", scenario=scen, get_matrix=_get)
    times = []
    for e in range(net.m):
        mat = enumerate_matrix(net, protected=(e,))
        sim = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon)
        times.append(sim.consensus_time)
        assert all(not set(g.attacked_edges) & {e} for g in sim.games)  # the attacker obeys P
    assert res.best.consensus_time == pytest.approx(min(times))
    assert res.ties == sum(1 for t in times if t == min(times))


def test_harden_add_consensus_objective_equals_brute_force():
    scen = load_scenario("paper-path4")
    net = load_graph(scen.graph)
    res = harden(net, "add", 1, objective="consensus", scenario=scen, get_matrix=_get)
    times = {}
    for u, v in [(0, 2), (0, 3), (1, 3)]:
        net2 = as_network([*net.edges, (u, v)])
        sim = simulate(_get(net2), scen.attacker, scen.defender, scen.x0, scen.epsilon)
        times[(net.labels[u], net.labels[v])] = sim.consensus_time
    best = min(times.values())
    assert res.optimal and res.best.consensus_time == pytest.approx(best)
    assert times[res.best.links[0]] == best


def test_harden_input_errors():
    net = load_graph("paper-fig1")
    with pytest.raises(ValueError, match="k .* must be an integer >= 1"):
        harden(net, "protect", 0)
    with pytest.raises(ValueError, match="more than the 1 candidate"):
        harden(net, "add", 2, get_matrix=_get)
    with pytest.raises(ValueError, match="needs a scenario"):
        harden(net, "protect", 1, objective="consensus")
    with pytest.raises(ValueError, match="is not an edge"):
        harden(net, "protect", 1, candidates=[(2, 4)], get_matrix=_get)
    with pytest.raises(ValueError, match="already an edge"):
        harden(net, "add", 1, candidates=[(1, 2)], get_matrix=_get)


def _exit(argv) -> int:
    try:
        return main(argv)
    except SystemExit as exc:  # argparse's errors (exit status 2 by the parser's error())
        return int(exc.code)


def test_cli_matrix_protect(tmp_path, capsys):
    out = tmp_path / "m.png"
    assert main(["matrix", "paper-fig1", "--protect", "1-2,1-4", "--no-cache", "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "protected (unjammable) links: 1-2, 1-4" in text and out.stat().st_size > 0
    assert main(["matrix", "paper-fig1", "--protect", "1-2", "--format", "json", "--no-cache"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["protected"] == [[1, 2]] and doc["max_attack"] == 4 and doc["complete"]
    back = from_json(doc)
    assert np.array_equal(back.values, enumerate_matrix(back.network, protected=back.protected).values)
    for argv, msg in [
        (["--protect", "1-9"], "node '9' is not in graph"),
        (["--protect", "2-4"], "2-4 is not an edge"),
        (["--protect", "1-2", "--max-attack", "2"], "does not take --max-attack"),
        (["--protect", " "], "needs at least one link"),
    ]:
        assert _exit(["matrix", "paper-fig1", *argv, "--no-cache"]) == 2
        assert msg in capsys.readouterr().err


def test_cli_harden(tmp_path, capsys):
    assert main(["harden", "paper-fig1", "--protect", "1", "--no-cache"]) == 0
    out = capsys.readouterr().out
    assert "status optimal" in out and "protect: 1-2" in out
    cand = tmp_path / "cands.txt"
    cand.write_text("2 4\n")
    assert (
        main(["harden", "paper-fig1", "--add", "1", "--candidates", str(cand), "--format", "json", "--no-cache"]) == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["best"]["links"] == [[2, 4]] and doc["status"] == "optimal"
    for argv, msg in [
        (["harden", "paper-fig1", "--protect", "0"], "--protect must be >= 1"),
        (["harden", "paper-fig1", "--protect", "1", "--objective", "consensus"], "needs --scenario"),
        (["harden", "paper-fig1", "--protect", "1", "--candidates", str(tmp_path / "none.txt")], "does not exist"),
        (["harden", "paper-fig1", "--protect", "1", "--add", "1"], "not allowed with"),
    ]:
        assert _exit([*argv, "--no-cache"]) == 2
        assert msg in capsys.readouterr().err


# ---- consensus-optimal weights (SDP) ------------------------------------------------------


def test_sdp_optimum_matches_eigenvalues_and_a_grid_search():
    """A 3-edge example: the triangle and the triangle minus edge 0 (a path), budget 3."""
    from resgame_milp.weights import algebraic_connectivity, optimal_weights

    net = as_network(nx.cycle_graph(3))
    design = optimal_weights(net, [(1, 2)], budget=3.0)
    assert sum(design.weights) == pytest.approx(3.0)
    worst = min(
        algebraic_connectivity(3, net.edges, design.weights),
        algebraic_connectivity(3, [net.edges[1], net.edges[2]], design.weights[1:]),
    )
    assert design.lambda2 == pytest.approx(worst, abs=1e-9)  # our eigensolver, not the solver's value
    assert design.solver_value == pytest.approx(worst, abs=1e-5)
    grid = 0.0
    step = 0.01
    for i in range(301):
        for j in range(301 - i):
            w = (i * step, j * step, 3.0 - (i + j) * step)
            grid = max(
                grid,
                min(
                    algebraic_connectivity(3, net.edges, w),
                    algebraic_connectivity(3, [net.edges[1], net.edges[2]], w[1:]),
                ),
            )
    assert grid - 1e-6 <= design.lambda2 <= grid + 0.05  # the SDP is at least the grid's best, and close


def test_sdp_reports_uniform_weights_when_they_are_optimal():
    """On an edge-transitive graph the uniform weights are optimal (the objective is concave and
    invariant, so averaging an optimum over the group keeps it optimal); they are reported exactly."""
    from resgame_milp.weights import optimal_weights

    for spec in ("complete:4", "cycle:5", "petersen"):
        net = load_graph(spec)
        d = optimal_weights(net, [], budget=2.0 * net.m)
        assert d.weights == (2.0,) * net.m and d.lambda2 == pytest.approx(d.lambda2_unit)


def test_sdp_on_random_phases_beats_unit_weights():
    from resgame_milp.weights import algebraic_connectivity, optimal_weights

    rng = random.Random(4)
    for _ in range(8):
        net = as_network(random_connected_graph(rng, max_nodes=7, max_edges=12))
        phases = [tuple(sorted(rng.sample(range(net.m), max(1, net.m - 2)))) for _ in range(3)]
        d = optimal_weights(net, phases)
        assert d.lambda2 >= d.lambda2_unit - 1e-6
        for p in d.phases:  # every kept phase is connected and reaches the optimum
            assert (
                algebraic_connectivity(net.n, [net.edges[e] for e in p], [d.weights[e] for e in p]) >= d.lambda2 - 1e-9
            )


@pytest.mark.parametrize("spec", ["grid:3x8", "grid:6x6", "ladder:7", "karate", "barbell:4:2"])
def test_sdp_on_grids_and_larger_graphs_is_solved_and_not_beaten(spec):
    """Grids made Clarabel stop at its first iteration with the orthonormal basis of 1^⊥ (its
    rounding noise; weights._ATTEMPTS): the design must still be solved, and no other weights of
    the same budget may beat it: not random ones, not the uniform ones, not perturbations of it."""
    from resgame_milp.weights import algebraic_connectivity, optimal_weights

    net = load_graph(spec)
    rng = np.random.default_rng(7)
    phases = [tuple(sorted(rng.choice(net.m, net.m - 2, replace=False).tolist())) for _ in range(2)]
    d = optimal_weights(net, phases)
    assert d.status in ("optimal", "optimal_inaccurate")
    assert sum(d.weights) == pytest.approx(net.m) and min(d.weights) >= 0

    def worst(w):
        return min(algebraic_connectivity(net.n, [net.edges[e] for e in p], [w[e] for e in p]) for p in d.phases)

    assert d.lambda2 == pytest.approx(worst(d.weights), abs=1e-9)
    assert d.lambda2 >= d.lambda2_unit - 1e-9
    assert d.solver_value == pytest.approx(d.lambda2, rel=1e-5, abs=1e-6)  # the solver's optimum is reached
    for _ in range(30):
        other = rng.random(net.m) if rng.random() < 0.5 else np.array(d.weights) * rng.uniform(0.9, 1.1, net.m)
        other *= net.m / other.sum()
        assert worst(other.tolist()) <= d.lambda2 + 1e-6


def test_sdp_failures_fall_back_in_order_and_end_in_a_status(monkeypatch, tmp_path, capsys):
    """The attempts of weights._ATTEMPTS are tried in order until one gives weights; when all fail,
    the uniform weights come back with status "solver_failed (...)" and no solver value, JSON stays
    valid and the CLI warns on stderr (exit 0), never an internal error."""
    from resgame_milp import weights

    real = weights._solve_sdp
    calls = []

    statuses = []

    def first_fails(cp, net, connected, budget, basis, tolerance):
        calls.append((basis, tolerance))
        got = "stub failure" if len(calls) == 1 else real(cp, net, connected, budget, basis, tolerance)
        statuses.append(got if isinstance(got, str) else got[1])
        return got

    monkeypatch.setattr(weights, "_solve_sdp", first_fails)
    d = weights.optimal_weights(load_graph("grid:2x4"), [])
    assert len(calls) >= 2 and calls == list(weights._ATTEMPTS[: len(calls)])  # in order, past the failure
    assert statuses[:-1] == ["stub failure"] * (len(calls) - 1)  # on only after a failure
    assert d.status == statuses[-1] in ("optimal", "optimal_inaccurate")  # the first that gives weights
    assert d.lambda2 > d.lambda2_unit  # a path-like grid gains from weights: they were optimised

    monkeypatch.setattr(weights, "_solve_sdp", lambda *a: "stub failure")
    d = weights.optimal_weights(load_graph("grid:2x4"), [])
    assert d.status == "solver_failed (" + "; ".join(["stub failure"] * len(weights._ATTEMPTS)) + ")"
    assert d.weights == (1.0,) * 10 and d.lambda2 == d.lambda2_unit and d.solver_value is None
    assert json.loads(json.dumps(d.to_json(), allow_nan=False))["solver_value"] is None
    assert _exit(["weights", "--scenario", "paper-fig1-set1", "--no-cache"]) == 0
    out, err = capsys.readouterr()
    assert err.startswith("resgame: warning: the weights SDP failed, uniform weights reported: solver_failed")
    assert "SDP status solver_failed" in out


def test_weights_sdp_size_is_refused_before_any_work(tmp_path, capsys):
    """Above weights.SDP_ENTRY_LIMIT semidefinite entries (phases × n(n − 1)/2) the SDP is refused
    with the numbers and the rule: by the CLI before the scenario is simulated (nothing cached),
    and by optimal_weights before it states the problem."""
    from resgame_milp.errors import InputError
    from resgame_milp.weights import SDP_ENTRY_LIMIT, check_sdp_size, optimal_weights

    assert SDP_ENTRY_LIMIT == 10_000
    check_sdp_size(141, 1)  # 9,870 entries
    check_sdp_size(100, 2)  # 9,900
    for n, phases in ((142, 1), (101, 2)):
        with pytest.raises(
            InputError, match=rf"{phases} connected phase graphs? on {n} nodes: .* above the limit 10,000"
        ):
            check_sdp_size(n, phases)
    net = load_graph("cycle:101")  # two connected phases: the cycle and the path left without edge 0
    with pytest.raises(InputError, match="2 connected phase graphs on 101 nodes: 10,100 semidefinite entries"):
        optimal_weights(net, [tuple(range(1, net.m))])
    scen = tmp_path / "big.toml"
    scen.write_text(
        (MODELS_DIR / "paper-fig1-set1.toml")
        .read_text()
        .replace('graph = "paper-fig1"', 'graph = "path:142"')
        .replace("x0 = [1, 2, -1, -2]", "x0 = { seed = 1 }")
    )
    cache = tmp_path / "cache"
    assert _exit(["weights", "--scenario", str(scen), "--cache-dir", str(cache)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "1 connected phase graph on 142 nodes: 10,011 semidefinite entries" in err
    assert not cache.exists() or not any(cache.iterdir())


def test_weights_improve_consensus_on_the_fig1_scenario(tmp_path, capsys):
    from resgame_milp.weights import equilibrium_phases, optimal_weights

    scen = load_scenario("paper-fig1-set1")
    mat = lambda_hat_matrix(scen.graph, method="enumerate", use_cache=False)
    before = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon)
    d = optimal_weights(mat.network, equilibrium_phases(before))
    after = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon, weights=d.weights)
    assert after.consensus_time < before.consensus_time
    assert after.consensus_time_attack_free < before.consensus_time_attack_free
    # the printed [weights] table, pasted into a scenario, gives the same run
    assert main(["weights", "--scenario", "paper-fig1-set1", "--no-cache"]) == 0
    out = capsys.readouterr().out
    table = out[out.index("[weights]") :].splitlines()
    text = tmp_path / "w.toml"
    src = (MODELS_DIR / "paper-fig1-set1.toml").read_text()
    text.write_text(src + "\n" + "\n".join(line.split("#")[0] for line in table) + "\n")
    assert main(["simulate", str(text), "--format", "json", "--no-cache"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["consensus_time"] == pytest.approx(after.consensus_time, rel=1e-5)
    assert main(["simulate", str(text), "--no-cache"]) == 0
    out = capsys.readouterr().out
    assert f"every weight 1 instead: T* = {before.consensus_time:.4g}" in out


def test_weights_input_errors(tmp_path, capsys):
    from resgame_milp.simulation import check_weights

    net = load_graph("paper-fig1")
    with pytest.raises(ValueError, match="one value per edge"):
        check_weights(net, [1.0])
    with pytest.raises(ValueError, match=r"weights\[0\] .* must be in \[0, 1e6\]"):
        check_weights(net, [-1.0, 1, 1, 1, 1])
    with pytest.raises(ValueError, match="leave G in 2 components"):
        check_weights(net, [0.0, 1, 1, 0, 0])
    src = (MODELS_DIR / "paper-fig1-set1.toml").read_text()
    for extra, msg in [
        ('[weights]\n"1-9" = 1\n', "node '9' is not in graph"),
        ('[weights]\n"1-2" = -1\n', "must be in [0, 1e6]"),
        ('[weights]\n"12" = 1\n', "node pairs as u-v"),
        ("weights = 3\n", "weights must be a table"),
    ]:
        path = tmp_path / "s.toml"
        path.write_text(
            src.replace("[attacker]", extra + "\n[attacker]") if extra.startswith("weights =") else src + "\n" + extra
        )
        assert _exit(["simulate", str(path), "--no-cache"]) == 2
        assert msg in capsys.readouterr().err
