"""λ̂_G output people can read and trust: witnesses everywhere, compact storage, summary, CSV, plots."""

from __future__ import annotations

import json

import numpy as np
import pytest

from resgame_milp.graphs import load_graph
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import milp_matrix
from resgame_milp.matrix.result import OPTIMAL, from_json, validate_matrix
from resgame_milp.matrix.summary import FULL_TABLE_MAX_EDGES
from tests.conftest import small_networks
from tests.hardening import assert_one_line_error, run


def _entries(mat):
    return {(a, d): mat.witness(a, d) for a in range(mat.rows) for d in range(a + 1)}


def test_every_optimal_entry_has_a_witness_in_exact_matrices():
    for net in small_networks(120, 40, max_nodes=7, max_edges=12):
        for mat in (enumerate_matrix(net), milp_matrix(net)):
            validate_matrix(mat, require_witnesses=True)


@pytest.mark.parametrize("limit", [0.001, 0.01, 0.05, 0.2])
def test_every_optimal_entry_has_a_witness_under_a_time_limit(limit):
    for spec in ("random-regular:4:10:1", "petersen", "grid:4x4"):
        mat = milp_matrix(load_graph(spec), time_limit=limit)
        validate_matrix(mat, require_witnesses=True)
        ref = enumerate_matrix(load_graph(spec)) if mat.size <= 20 else None
        if ref is not None:
            exact = mat.status == OPTIMAL
            assert (mat.lower[exact] == ref.lower[exact]).all()


@pytest.mark.parametrize("grace", [-1e9, None])
def test_witness_extraction_stops_at_the_time_limit(monkeypatch, grace):
    """Rows whose witnesses are not extracted before the limit (plus WITNESS_GRACE) keep their
    proven values as bounds, not as exact entries; the rows that were reached stay exact."""
    import resgame_milp.matrix.milp as engine

    net = load_graph("grid:3x4")
    ref = enumerate_matrix(net)
    if grace is None:  # stop partway: after 8 rows
        real = engine._witnesses

        def partial(*args, **kwargs):
            kwargs["stop_at"] = None
            out = real(*args, **kwargs)
            args[-1]["rows"] = 8
            return out

        monkeypatch.setattr(engine, "_witnesses", partial)
    else:
        monkeypatch.setattr(engine, "WITNESS_GRACE", grace)
    mat = engine.milp_matrix(net, time_limit=60)
    validate_matrix(mat, require_witnesses=True)
    assert not mat.is_exact
    tri = np.tril(np.ones((mat.rows, mat.rows), dtype=bool))
    assert (mat.lower[tri] == ref.lower[tri]).all() and (mat.upper[tri] == ref.lower[tri]).all()
    first = 0 if grace is not None else 8
    assert (mat.status[first:][tri[first:]] == "time_limit").all()
    assert (mat.status[:first][tri[:first]] == OPTIMAL).all()
    assert mat.stats["witness_rows_skipped"] == mat.rows - first


def test_every_optimal_entry_has_a_witness_after_an_interruption(tmp_path, monkeypatch):
    import resgame_milp.matrix.milp.levels as levels

    real = levels._solve_tau
    calls = {"n": 0}

    def flaky(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 6:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(levels, "_solve_tau", flaky)
    net = load_graph("random-regular:4:10:1")
    with pytest.raises(KeyboardInterrupt):
        milp_matrix(net, cache_dir=tmp_path)
    monkeypatch.setattr(levels, "_solve_tau", real)
    resumed = milp_matrix(net, cache_dir=tmp_path, time_limit=0.005)  # what the interrupted run kept
    assert resumed.stats["resumed_targets"] >= 4
    validate_matrix(resumed, require_witnesses=True)


def test_compact_and_full_forms_round_trip():
    for spec in ("paper-fig1", "petersen", "grid:4x4"):
        mat = lambda_hat_matrix(spec, use_cache=False)
        compact = from_json(json.loads(mat.dumps("compact")))
        full = from_json(json.loads(mat.dumps("full")))
        none = from_json(json.loads(mat.dumps("none")))
        assert _entries(compact) == _entries(mat) == _entries(full)
        assert (compact.lower == mat.lower).all() and (full.status == mat.status).all()
        assert none.witnesses.count() == 0 and (none.lower == mat.lower).all()
        if mat.joint is not None:
            assert compact.joint_value == mat.joint_value == full.joint_value
    # the compact form stores far fewer sets than entries (the staircases share them)
    mat = lambda_hat_matrix("grid:5x5", use_cache=False)
    n_entries = mat.rows * (mat.rows + 1) // 2
    lam = int(mat.lower[0, 0])
    bound = (lam + 1) * mat.rows  # O(λ·|E|): one attack per level target, one recovery per (row, band)
    assert len(mat.witnesses.attack_sets) <= bound and len(mat.witnesses.recovery_sets) <= bound
    assert mat.witnesses.count() == n_entries and bound < n_entries / 5


def test_table_is_a_summary_above_the_documented_size(capsys):
    code, out, _ = run(["matrix", "hypercube:4", "--no-cache"], capsys)
    assert code == 0 and 32 > FULL_TABLE_MAX_EDGES
    assert "restorations the defender needs" in out and "to reach λ̂ ≥ 4" in out
    assert "--full (table)" in out and max(len(line) for line in out.splitlines()) <= 120
    code, out, _ = run(["matrix", "hypercube:4", "--no-cache", "--full"], capsys)
    assert len(out.splitlines()) > 33
    code, out, _ = run(["matrix", "petersen", "--no-cache"], capsys)
    assert " 3  0  0" in out.splitlines()[-16]  # M = 15: the table is printed as well


def test_csv_is_the_spreadsheet_form(capsys):
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "csv"], capsys)
    lines = out.splitlines()
    assert lines[0] == "m_attack,m_recover=0,m_recover=1,m_recover=2,m_recover=3,m_recover=4,m_recover=5"
    # row m^A = 2 of the matrix printed in Section II of the paper (enumeration agrees there)
    assert lines[3] == "2,-1,1,2,,,"
    code, out, _ = run(
        [
            "matrix",
            "random-regular:4:10:1",
            "--method",
            "milp",
            "--time-limit",
            "0.01",
            "--no-cache",
            "--format",
            "csv",
        ],
        capsys,
    )
    cells = [c for line in out.splitlines()[1:] for c in line.split(",")[1:]]
    assert any(".." in c for c in cells)  # bounded entries as lo..hi
    for c in cells:
        if ".." in c:
            lo, hi = c.split("..")
            assert int(lo) < int(hi)


def test_plot_and_show_entry(tmp_path, capsys):
    png, pdf = tmp_path / "m.png", tmp_path / "m.pdf"
    code, _, _ = run(["matrix", "paper-fig1", "--no-cache", "--plot", str(png), "--show-entry", "5,3"], capsys)
    assert code == 0 and png.read_bytes().startswith(b"\x89PNG") and png.stat().st_size > 20_000
    code, _, _ = run(["matrix", "grid:4x4", "--no-cache", "--plot", str(pdf)], capsys)
    assert code == 0 and pdf.read_bytes().startswith(b"%PDF")
    for argv, match in [
        (["matrix", "paper-fig1", "--show-entry", "5,3"], "give --plot FILE"),
        (["matrix", "paper-fig1", "--plot", str(png), "--show-entry", "6,0"], "A must be at most |E| = 5"),
        (["matrix", "paper-fig1", "--plot", str(png), "--show-entry", "2,3"], "0 <= D <= A"),
        (["matrix", "paper-fig1", "--plot", str(png), "--show-entry", "x"], "two integers"),
        (["matrix", "grid:8x8", "--plot", str(png), "--show-entry", "3,0"], "at most 60 nodes"),
    ]:
        code, out, err = run([*argv, "--no-cache"], capsys)
        assert_one_line_error(code, out, err, match)


def test_witness_of_an_entry_from_the_python_api():
    mat = lambda_hat_matrix("paper-fig1", use_cache=False)
    attack, recovery = mat.witness(5, 4)
    assert len(attack) == 5 and len(recovery) == 4
    assert mat.network.edge_labels(set(attack) - set(recovery)) == [(1, 3)]  # docs/paper-notes.md §1
    assert mat.witness(2, 3) is None and np.all(mat.witnesses.attack_ref[np.triu_indices(mat.rows, 1)] == -1)
