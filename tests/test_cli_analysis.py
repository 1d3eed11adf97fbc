"""`resgame sweep`, `thresholds` and `compare` from the command line."""

from __future__ import annotations

import json

import pytest

from resgame_milp.cli import main


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_sweep_json_layout_and_plot(capsys, tmp_path):
    png = tmp_path / "map.png"
    code, out, err = run(
        [
            "sweep",
            "paper-fig1-set2",
            "--x",
            "beta_a:0.395:1.2:17",
            "--y",
            "beta_d:0.11:2.5:13",
            "--format",
            "json",
            "--plot",
            str(png),
            "--no-cache",
        ],
        capsys,
    )
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["x"]["name"] == "beta_a" and len(doc["x"]["values"]) == 17
    assert doc["y"]["name"] == "beta_d" and len(doc["y"]["values"]) == 13
    for key in ("strategy", "m_attack", "m_recover", "utility_attack", "utility_defend"):
        assert len(doc[key]) == 13 and all(len(row) == 17 for row in doc[key])  # rows indexed [y][x]
    flat = {s for row in doc["strategy"] for s in row}
    assert flat == {"1", "2a", "2b", "3"}  # the Fig. 10 analogue shows all four
    assert doc["backward_induction_agrees"] is True
    assert doc["boundaries"] and all(len(b["points"]) >= 2 for b in doc["boundaries"])
    assert png.stat().st_size > 10_000


def test_sweep_csv_and_table(capsys):
    code, out, _ = run(["sweep", "paper-fig1-set1", "--x", "beta_d:0.2:2.4:5", "--format", "csv", "--no-cache"], capsys)
    lines = out.splitlines()
    assert code == 0 and lines[0].startswith("beta_d,strategy,m_attack")
    assert len(lines) == 6
    code, out, _ = run(["sweep", "paper-fig1-set1", "--x", "beta_a:0.31:1.2:31", "--no-cache"], capsys)
    assert code == 0 and "exact pieces along β^A" in out and "agrees on all 31" in out


def test_sweep_partly_invalid_warns_once_and_all_invalid_exits_2(capsys):
    code, out, err = run(
        ["sweep", "paper-fig1-set1", "--x", "rho_a:0.1:0.6:6", "--format", "json", "--no-cache"], capsys
    )
    assert code == 0 and len(err.strip().splitlines()) == 1 and "3 of 6 cells" in err
    assert json.loads(out)["strategy"][0][3:] == [None, None, None]
    code, out, err = run(["sweep", "paper-fig1-set1", "--x", "kappa_a:-3:-1:4", "--no-cache"], capsys)
    assert code == 2 and out == "" and "every cell" in err


@pytest.mark.parametrize(
    "argv,match",
    [
        (["--x", "beta_a:1:2"], "NAME:START:STOP:NUM"),
        (["--x", "beta_a:0.4:1:5", "--y", "beta_a:0.4:1:5"], "different parameters"),
        (["--x", "delta_a:1:5:3", "--y", "kappa_a:1:2:3"], "no effect"),
        (["--x", "beta_a:0.4:1:5", "--plot", "map.gif"], "must end in .png"),
        (["--x", "beta_a:0.4:1:5", "--game", "0"], "game must be an integer"),
    ],
)
def test_sweep_bad_input(argv, match, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["sweep", "paper-fig1-set1", *argv, "--no-cache"], capsys)
    assert code == 2 and out == "" and match in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_thresholds_json(capsys):
    code, out, _ = run(["thresholds", "paper-fig1-set2", "--format", "json", "--no-cache"], capsys)
    doc = json.loads(out)
    # critical β^A = −λ̂_G(5,0)/5 = 3/5 with the Fig. 1 matrix (enumeration; docs/theory.md)
    assert doc["beta_a"]["critical"] == pytest.approx(0.6) and doc["beta_a"]["corollary_bound"] == 1
    # critical β^D: φ = λ̂_G(5,3) − λ̂_G(5,0) − 3β^D = 0 → (1 + 3)/3
    assert doc["beta_d"]["critical"] == pytest.approx(4 / 3) and doc["beta_d"]["corollary_bound"] == 2
    assert doc["beta_d"]["line"]["verified"] and doc["beta_a"]["line"]["verified"]
    code, out, _ = run(["thresholds", "paper-fig1-set1", "--along", "gamma_d:0.05:2", "--no-cache"], capsys)
    assert code == 0 and "exact pieces along γ^D" in out
    # the paper's spelling of a parameter name is accepted too
    code, out_paper, _ = run(["thresholds", "paper-fig1-set1", "--along", "gamma_D:0.05:2", "--no-cache"], capsys)
    assert code == 0 and out_paper == out


def test_compare_eight_topologies(capsys, tmp_path):
    png = tmp_path / "cmp.svg"
    graphs = [
        "cycle:5",
        "paper-fig1",
        "complete:4",
        "path:4",
        "hypercube:3",
        "grid:3x3",
        "petersen",
        "random-regular:3:8:1",
    ]
    code, out, _ = run(
        ["compare", *graphs, "--scenario", "paper-fig1-set1", "--format", "json", "--plot", str(png), "--no-cache"],
        capsys,
    )
    assert code == 0
    doc = json.loads(out)
    rows = {r["graph"]: r for r in doc["topologies"]}
    assert list(rows) == graphs
    assert rows["paper-fig1"]["x0_rule"] == "the scenario's x0" and rows["paper-fig1"]["x0"] == [1, 2, -1, -2]
    assert "seed 0" in rows["petersen"]["x0_rule"] and len(rows["petersen"]["x0"]) == 10
    assert min(rows["petersen"]["x0"]) == -2 and max(rows["petersen"]["x0"]) == 2  # same spread V(x0)
    assert rows["path:4"]["beta_a_critical"] == pytest.approx(1.0)  # a tree reaches Corollary 3.6's bound
    for r in rows.values():
        assert r["consensus_time"] is None or r["consensus_time"] <= r["consensus_time_bound"]
        assert r["min_cut_for_k_components"]["2"] == r["lambda"]
    assert png.read_text().lstrip().startswith("<?xml")  # an SVG, as the suffix says


def test_compare_rejects_a_bad_graph_before_any_work(capsys):
    code, out, err = run(["compare", "petersen", "no-such", "--scenario", "paper-fig1-set1", "--no-cache"], capsys)
    assert code == 2 and out == "" and "unknown graph" in err
