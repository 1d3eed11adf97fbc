"""The MILP engine against the enumeration oracle, and its limits, cache, resume and scale-out."""

from __future__ import annotations

import json
import logging
import random
import subprocess
import sys

import numpy as np
import pytest

from resgame_milp.connectivity import lambda_hat_after
from resgame_milp.graphs import as_network, load_graph
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions, best_recovery, milp_matrix
from resgame_milp.matrix.result import OPTIMAL, validate_matrix
from tests.conftest import small_networks

NETS = small_networks(300, 300, max_nodes=8, max_edges=14)


def staircase(v: np.ndarray, t: int) -> np.ndarray:
    """D_t(a) = max{d : v(a, d) <= t} (-1 if none), docs/theory.md F6."""
    m = v.shape[0] - 1
    return np.array([max([d for d in range(a + 1) if v[a, d] <= t], default=-1) for a in range(m + 1)])


def test_milp_equals_enumeration_on_300_graphs():
    kinds = {"tree": 0, "bridge": 0, "complete": 0, "cycle": 0}
    for net in NETS:
        res = milp_matrix(net)
        ref = enumerate_matrix(net)
        assert res.is_exact
        assert (res.values == ref.values).all(), net.edges
        validate_matrix(res)  # every witness recomputed from its edges, F4
        v = res.values
        lam = int(v[0, 0])
        degrees = np.bincount(np.ravel(net.edges), minlength=net.n)
        if net.m == net.n - 1:
            kinds["tree"] += 1
        if net.m == net.n * (net.n - 1) // 2:
            kinds["complete"] += 1
        if net.m == net.n and (degrees == 2).all():
            kinds["cycle"] += 1
        if lam == 1 and net.m > net.n - 1:
            kinds["bridge"] += 1
        for a in range(net.m + 1):
            if a < lam:
                assert v[a, 0] == lam - a  # F1
            for d in range(a + 1):
                if v[a, 0] + d <= -1:
                    assert v[a, d] == v[a, 0] + d  # F3
        for t in range(1, lam):  # F6
            dt = staircase(v, t)
            assert (dt[:-1] <= dt[1:]).all() and (dt[1:] <= dt[:-1] + 1).all()
    assert min(kinds.values()) >= 5, kinds


@pytest.mark.parametrize(
    "spec",
    [
        "petersen",
        "grid:3x4",
        "cycle:9",
        "random-regular:4:10:1",
        # the other named families: hubs, rungs, wraps, bipartite, circulant jumps, bridges
        "wheel:7",
        "prism:5",
        "ladder:5",
        "torus:3x3",
        "complete-bipartite:3:4",
        "circulant:10:1,3",
        "barbell:4:1",
        "gnm:9:16:2",
    ],
)
def test_named_graphs_equal_enumeration(spec):
    net = load_graph(spec)
    res = milp_matrix(net)
    assert (res.values == enumerate_matrix(net).values).all()
    validate_matrix(res)


def test_time_limit_gives_valid_bounds_and_status():
    net = load_graph("random-regular:4:10:1")  # M = 20: enumeration is the reference
    ref = enumerate_matrix(net).values
    res = milp_matrix(net, time_limit=0.01)
    tri = np.tril(np.ones_like(ref, dtype=bool))
    assert (res.lower[tri] <= ref[tri]).all() and (ref[tri] <= res.upper[tri]).all()
    open_entries = tri & (res.status != OPTIMAL)
    assert open_entries.any() and set(res.status[open_entries]) == {"time_limit"}
    assert (res.lower[tri & ~open_entries] == ref[tri & ~open_entries]).all()
    assert not res.is_exact
    with pytest.raises(ValueError, match="not exact"):
        _ = res.values
    doc = json.loads(res.dumps())
    assert doc["matrix"] is None and "time_limit" in {s for row in doc["status"] for s in row}
    validate_matrix(res)


def test_levels_share_the_time_limit_then_finish_in_a_second_turn(monkeypatch):
    """options.level_shares: under a time limit the first turn gives each waiting level at most
    1 / (levels still waiting) of the time left, the second turn hands all that remains to the
    unfinished ones; without it each level may use the whole deadline. The levels here are
    stand-ins that record their deadline and solve nothing (so none finishes), and the matrix
    they leave is still a valid interval matrix."""
    import time

    import resgame_milp.matrix.milp as engine

    calls: list[tuple[int, float]] = []

    def record(net, t, state, deadline=None, share_until=None, **kwargs):
        assert round((deadline - time.time()) / 1000, 2) == 1.0  # the whole limit is the hard stop
        calls.append((t, None if share_until is None else round((share_until - time.time()) / 1000, 2)))
        return state

    monkeypatch.setattr(engine, "solve_level", record)
    # λ = 3: column 0 by the frontier DP, levels 2 and 1 left (the two extra edges lie in no
    # 3-edge cut, so level 2 is not settled by the edges in minimum cuts as Petersen's own, or
    # Petersen's with one extra edge, would be: docs/theory.md, "The top level")
    net = as_network([*load_graph("petersen").edges, (0, 2), (1, 3)], name="petersen+2")
    res = milp_matrix(net, time_limit=1000)
    assert calls == [(2, 0.5), (1, 1.0), (2, None), (1, None)]
    validate_matrix(res)
    assert not res.is_exact
    calls.clear()
    milp_matrix(net, time_limit=1000, options=EngineOptions(level_shares=False))
    assert calls == [(2, None), (1, None)]
    # column 0 without the DP runs first, inline, with its share of three levels, and only once
    # in the first turn
    calls.clear()
    milp_matrix(net, time_limit=1000, options=EngineOptions(use_dp=False))
    assert calls == [(0, 0.33), (2, 0.5), (1, 1.0), (0, None), (2, None), (1, None)]


def test_a_level_past_its_share_stops_at_a_slow_target_not_at_a_quick_one(monkeypatch):
    """solve_level's share_until: past the share, the level goes on while its targets are quick
    (at most half the share each) and stops before the next target once one was slow; a
    target gets until the later of the share's end and half the share after its start.
    The targets are stand-ins whose durations a fake clock of the levels module gives."""
    import types

    import resgame_milp.matrix.milp.levels as levels

    clock = {"now": 1000.0}
    fake = types.SimpleNamespace(time=lambda: clock["now"], perf_counter=lambda: clock["now"])
    monkeypatch.setattr(levels, "time", fake)
    net = load_graph("hypercube:3")

    def run(durations: list[float]) -> tuple[list[float], int]:
        steps = iter(durations)
        seen: list[float] = []

        def fake_tau(eg, k, tau, lb, state, master, orbit, until, *rest):
            seen.append(round(until - clock["now"], 6))
            clock["now"] += next(steps)
            state["alpha"].append(state["alpha"][-1] + 1 if state["alpha"] else lb)
            state["attack"].append(list(range(state["alpha"][-1])))
            state["restore"].append([])
            return OPTIMAL

        monkeypatch.setattr(levels, "_solve_tau", fake_tau)
        clock["now"] = 1000.0
        state = levels.new_level_state(1)
        # a share of 100 s (half of it: 50 s) inside a limit of 1,000 s
        levels.solve_level(net, 1, state, deadline=2000.0, share_until=1100.0)
        return seen, len(state["alpha"])

    # 60 s, then 55 s that ends past the share: a slow target, so the level stops there
    assert run([60, 55]) == ([100, 50], 2)
    # quick targets (20, 30 s) past the share go on; the 60-s one ends the turn
    assert run([95, 1, 20, 30, 60]) == ([100, 50, 50, 50, 50], 5)


def test_resume_after_time_limit(tmp_path):
    net = load_graph("hypercube:3")
    first = milp_matrix(net, time_limit=0.3, cache_dir=tmp_path)
    saved = list(tmp_path.glob("*level*.json"))
    second = milp_matrix(net, cache_dir=tmp_path)
    assert second.is_exact and (second.values == enumerate_matrix(net).values).all()
    if not first.is_exact:
        assert saved and second.stats["resumed_targets"] > 0
    assert not list(tmp_path.glob("*level*.json"))  # finished: level files are cleaned up


def test_interrupt_keeps_finished_work(tmp_path, monkeypatch):
    import resgame_milp.matrix.milp.levels as levels

    real = levels._solve_tau
    calls = {"n": 0}

    def flaky(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(levels, "_solve_tau", flaky)
    net = load_graph("petersen")
    with pytest.raises(KeyboardInterrupt):
        milp_matrix(net, cache_dir=tmp_path)
    saved = [json.loads(p.read_text())["payload"]["level"] for p in tmp_path.glob("*level*.json")]
    assert sum(len(s["alpha"]) for s in saved) >= 3
    monkeypatch.setattr(levels, "_solve_tau", real)
    res = milp_matrix(net, cache_dir=tmp_path)
    assert res.stats["resumed_targets"] >= 3
    assert (res.values == enumerate_matrix(net).values).all()


def test_damaged_level_cache_is_recomputed(tmp_path, capsys):
    net = load_graph("grid:3x3")
    milp_matrix(net, time_limit=0.001, cache_dir=tmp_path)  # stops with level states saved
    levels = list(tmp_path.glob("*level*.json"))
    assert levels
    for p in levels:
        p.write_text(p.read_text()[:-20])
    capsys.readouterr()
    res = milp_matrix(net, cache_dir=tmp_path)
    assert (res.values == enumerate_matrix(net).values).all()
    assert "damaged or unusable cache entry" in capsys.readouterr().err


def test_matrix_cache_reused_by_every_command(tmp_path):
    a = lambda_hat_matrix("grid:3x4", method="milp", cache_dir=tmp_path)
    b = lambda_hat_matrix("grid:3x4", method="auto", cache_dir=tmp_path)
    assert b.stats.get("cached") and (a.values == b.values).all()
    validate_matrix(b)


def test_progress_bar_on_stderr(capsys):
    milp_matrix(load_graph("petersen"), progress=True)
    assert "levels" in capsys.readouterr().err


def test_process_pool_equals_serial():
    net = load_graph("hypercube:3")
    a = milp_matrix(net)
    b = milp_matrix(net, jobs=2)
    assert (a.values == b.values).all()
    validate_matrix(b)


def test_dask_local_cluster_equals_serial():
    distributed = pytest.importorskip("distributed")
    net = load_graph("petersen")
    serial = milp_matrix(net)
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        host="127.0.0.1",
        silence_logs=logging.ERROR,
    ) as cluster:
        res = milp_matrix(net, scheduler=cluster.scheduler_address)
    assert (res.values == serial.values).all()
    validate_matrix(res)


@pytest.mark.parametrize("spec", ["cycle:6", "petersen"])
def test_pyomo_backend_equals_highspy(spec):
    pytest.importorskip("pyomo")
    net = load_graph(spec)
    res = milp_matrix(net, solver="appsi_highs")
    assert (res.values == enumerate_matrix(net).values).all()
    validate_matrix(res)
    # every master went through Pyomo; on Petersen the weighted separation (costs and a
    # cutoff) did too (on cycle:6 the primal heuristic settles every target first)
    assert sum(level["master"] + level["lp"] for level in res.stats["levels"]) > 0 or spec == "cycle:6"
    if spec == "petersen":
        assert sum(level["exact_lp"] for level in res.stats["levels"]) > 0


def test_a_highs_scheduler_left_by_another_front_end_does_not_stop_the_engine():
    """A solve with another thread count in the same process first (as Pyomo's appsi_highs does,
    with HiGHS's default) leaves a task scheduler that HiGHS refuses for our one-thread solves:
    the engine used to come back "not proven" on every graph that reaches its LPs. It must reset
    the scheduler and give the same exact matrix (highs.run_plain)."""
    import highspy

    net = load_graph("random-regular:3:20:1")  # 30 edges: above the small master, so LPs run
    before = milp_matrix(net)
    assert before.is_exact
    highspy.Highs.resetThreadScheduler(False)
    other = highspy.Highs()
    other.setOptionValue("output_flag", False)
    other.setOptionValue("threads", 2)
    other.addVar(0.0, 1.0)
    other.run()
    assert other.getModelStatus() == highspy.HighsModelStatus.kOptimal
    res = milp_matrix(net)
    assert res.is_exact and (res.values == before.values).all()
    validate_matrix(res)


def test_unknown_pyomo_solver_is_an_input_error():
    pytest.importorskip("pyomo")
    with pytest.raises(ValueError, match="not available"):
        milp_matrix(load_graph("cycle:5"), solver="no-such-solver")


def test_best_recovery_is_exact():
    rng = random.Random(4)
    for net in NETS[:40]:
        ref = enumerate_matrix(net)
        for _ in range(3):
            a = rng.randint(1, net.m)
            attacked = tuple(sorted(rng.sample(range(net.m), a)))
            d = rng.randint(0, a)
            rec, val = best_recovery(net, attacked, d)
            assert len(rec) == d and set(rec) <= set(attacked)
            assert val == lambda_hat_after(net.n, net.edges, attacked, rec)
            # exhaustive check over all recovery sets of size d
            import itertools

            best = max(lambda_hat_after(net.n, net.edges, attacked, r) for r in itertools.combinations(attacked, d))
            assert val == best
            assert val >= ref.values[a, d]


def test_cli_milp_json_stdout_is_clean(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "resgame_milp.cli",
            "matrix",
            "grid:3x3",
            "--method",
            "milp",
            "--format",
            "json",
            "--no-cache",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(proc.stdout)  # the HiGHS banner went to stderr
    assert doc["method"] == "milp" and doc["exact"]
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "resgame_milp.cli",
            "matrix",
            "random-regular:4:10:1",
            "--method",
            "milp",
            "--time-limit",
            "0.05",
            "--no-cache",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "[" in proc.stdout and "not proven exact" in proc.stdout


def test_parallel_levels_with_milp_column0():
    """Column 0 by the k-cut MILP, running beside the other levels in worker processes (the
    options travel to the workers with each level)."""
    net = load_graph("petersen")
    res = milp_matrix(net, jobs=2, options=EngineOptions(use_dp=False))
    assert res.stats["levels"][0]["column0"] == "partition"  # not the frontier DP
    assert (res.values == enumerate_matrix(net).values).all()
    validate_matrix(res)


def test_vectorised_entry_values_equal_the_scalar_rule():
    """milp_matrix fills the grid with ``_values`` (numpy); it must equal ``_value`` entry by entry,
    including unfinished staircases (entries −1) and rows beyond a truncation."""
    from resgame_milp.matrix.milp import _value, _values

    rng = np.random.default_rng(5)
    for _ in range(200):
        lam = int(rng.integers(1, 5))
        m = int(rng.integers(1, 15))
        stair = rng.integers(-1, m + 1, size=(lam, m + 1))
        rows = int(rng.integers(1, m + 2))
        got = _values(stair, rows, lam)
        for a in range(rows):
            for d in range(rows):
                assert got[a, d] == _value(stair, a, d, lam), (stair, a, d)


def test_pool_turns_give_each_level_its_share_at_submission(monkeypatch):
    """options.level_shares with workers: a level submitted while w other levels wait gets
    slots / (w + 1) of the time left, capped at all of it. A pool that runs each call at once
    makes the order of submissions and completions fixed."""
    from concurrent.futures import Future

    import resgame_milp.matrix.milp as engine

    shares: list[tuple[int, float | None]] = []

    class AtOnce:
        def submit(self, fn, *args):
            fut: Future = Future()
            fut.set_result(fn(*args))
            return fut

    def record(net, t, state, deadline=None, **kwargs):
        return state

    real = engine._run_level

    def run_level(net, t, state, *rest):
        shares.append((t, rest[-1]))
        return real(net, t, state, *rest)

    monkeypatch.setattr(engine, "solve_level", record)
    monkeypatch.setattr(engine, "_run_level", run_level)
    net = load_graph("petersen")
    states = [{"done": False} for _ in range(5)]
    run_args = (None, None, "highspy", EngineOptions(), None, None)
    order = list(engine._run_in_pool(AtOnce(), 2, net, [0, 4, 3, 2, 1], True, states, run_args))
    assert sorted(order) == [0, 1, 2, 3, 4]
    assert shares == [(0, 0.4), (4, 0.5), (3, 2 / 3), (2, 1.0), (1, 1.0)]
    shares.clear()
    list(engine._run_in_pool(AtOnce(), 2, net, [2, 1], False, states, run_args))
    assert shares == [(2, None), (1, None)]


def test_local_candidate_meets_every_pooled_row_or_gives_none():
    """levels.local_candidate proposes only attacks of exactly lb edges that meet every pooled
    row τ times, and None when no set of lb edges does (brute force over all sets); it finds
    most of the feasible ones."""
    from itertools import combinations

    from resgame_milp.matrix.milp.levels import local_candidate

    rng = random.Random(5)
    found = feasible = 0
    for _ in range(150):
        m = rng.randint(6, 11)
        inc = np.zeros((rng.randint(1, 12), m))
        for row in inc:
            row[rng.sample(range(m), rng.randint(2, m))] = 1.0
        allowed = np.array([rng.random() < 0.85 for _ in range(m)])  # protected edges: never attacked
        tau, lb = rng.randint(1, 3), rng.randint(1, m - 1)
        sets = combinations(np.flatnonzero(allowed).tolist(), lb)
        exists = any((inc[:, list(c)].sum(axis=1) >= tau).all() for c in sets)
        start = None if rng.random() < 0.5 else np.array([rng.random() < 0.5 for _ in range(m)])
        y = local_candidate(inc, tau, lb, start, 200, seed=rng.randrange(100), allowed=allowed)
        feasible += exists
        if y is None:
            continue
        assert exists and int(y.sum()) == lb and (inc @ y >= tau).all() and not (y & ~allowed).any()
        found += 1
    assert feasible > 30 and found >= 0.8 * feasible, (found, feasible)


def test_local_search_settles_targets_and_the_matrix_stays_exact():
    """With the HiGHS master path (no bitmask master), the local search proposes candidates on
    these graphs, and every matrix equals enumeration."""
    opts = EngineOptions(small_master_edges=0)
    used = 0
    nets = small_networks(91, 30, max_nodes=8, max_edges=14)
    nets += [load_graph(s) for s in ["petersen", "grid:3x4", "complete:5", "hypercube:3"]]
    for net in nets:
        res = milp_matrix(net, options=opts)
        assert (res.values == enumerate_matrix(net).values).all(), net.edges
        validate_matrix(res, require_witnesses=True)
        used += sum(level["local"] for level in res.stats["levels"])
    assert used > 0


def test_augmentation_cutoff_is_exact_at_the_optimum():
    """solve_augmentation with a cutoff: "optimal" only for a solution whose cost is below it, so
    a cutoff equal to the optimum is "infeasible" (a proof), one above it gives a solution. With
    unit costs the cost is the number of chosen columns, not HiGHS's objective, which can fall a
    rounding error below an integer cutoff."""
    from itertools import combinations

    from resgame_milp.matrix.milp.highs import INFEASIBLE, solution_cost, solve_augmentation

    # the case met on hypercube:5: 19 columns at 1 - 1e-15 each, an objective just below 19
    assert solution_cost(np.full(19, 1 - 1e-15), None, 18.999999999999986) == 19
    assert solution_cost(np.full(3, 0.5 + 1e-9), np.full(3, 0.25), 0.75) == 0.75  # weighted: the objective
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        n = int(rng.integers(4, 10))
        rows = [np.sort(rng.choice(n, size=int(rng.integers(2, n + 1)), replace=False)) for _ in range(6)]
        rhs = np.array([float(rng.integers(1, min(3, len(r)) + 1)) for r in rows])
        # the optimum by enumeration: the fewest columns meeting every row rhs times
        opt = next(
            size
            for size in range(n + 1)
            for cols in combinations(range(n), size)
            if all(np.isin(r, cols).sum() >= b for r, b in zip(rows, rhs, strict=True))
        )
        assert solve_augmentation(n, rows, rhs, cutoff=opt).status == INFEASIBLE
        for cut in (opt + 0.5, opt + 1):
            sol = solve_augmentation(n, rows, rhs, cutoff=cut)
            assert sol.status == OPTIMAL and int((sol.x > 0.5).sum()) == opt
            assert all((sol.x[r] > 0.5).sum() >= b for r, b in zip(rows, rhs, strict=True))
        checked += 1
    assert checked == 40
