"""The command line: outputs, machine-readable stdout, exit status 2 and no partial files."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from resgame_milp.cli import main


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_matrix_formats(capsys, tmp_path):
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json"], capsys)
    assert code == 0
    doc = json.loads(out)
    # row m^A = 2 of the matrix printed in Section II of the paper (enumeration agrees there)
    assert doc["matrix"][2] == [-1, 1, 2, 0, 0, 0]
    assert len(doc["edges"]) == 5 and doc["witnesses"]["format"] == "compact"
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json", "--witnesses", "full"], capsys)
    doc = json.loads(out)
    assert len(doc["witnesses"]) == 21
    w = next(x for x in doc["witnesses"] if x["m_attack"] == 2 and x["m_recover"] == 0)
    assert len(w["attacked_edges"]) == 2 and w["recovered_edges"] == []
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json", "--witnesses", "none"], capsys)
    assert "witnesses" not in json.loads(out)
    code, out, _ = run(["matrix", "cycle:5", "--cache-dir", str(tmp_path)], capsys)
    assert code == 0 and "λ = 2" in out


def test_game_and_saved_matrix(capsys, tmp_path):
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json"], capsys)
    f = tmp_path / "m.json"
    f.write_text(out)
    code, out, _ = run(["game", "--matrix", str(f), "--format", "json"], capsys)
    doc = json.loads(out)
    assert code == 0 and doc["agree"] and doc["closed_form"]["strategy"] in {"1", "2a", "2b", "3"}
    code2, out2, _ = run(["game", "paper-fig1", "--no-cache"], capsys)
    assert code2 == 0 and "Combined Strategy" in out2 and "agrees" in out2
    # the first line names the theorem's point as the paper numbers it ("2)b)I)" -> 2(b)(I)),
    # then the conditions that held: the closed form's case string, for every strategy
    seen = set()
    for energy in ("0.01", "0.3", "1", "5.03"):
        _, text, _ = run(["game", "paper-fig1", "--no-cache", "--energy-a", energy], capsys)
        _, js, _ = run(["game", "paper-fig1", "--no-cache", "--energy-a", energy, "--format", "json"], capsys)
        cf = json.loads(js)["closed_form"]
        number, _, why = cf["case"].partition(" ")
        point = {"1)": "1", "2)a)": "2(a)", "2)b)I)": "2(b)(I)", "2)b)II)": "2(b)(II)", "3)": "3", "4)": "4"}[number]
        first = text.splitlines()[0]
        assert first == f"Combined Strategy {cf['strategy']}   Theorem 3.3, point {point}: {why}", (first, cf["case"])
        assert first.count("(") == first.count(")")
        seen.add(cf["strategy"])
    assert len(seen) >= 2, seen


def test_simulate_json_and_plot(capsys, tmp_path):
    png = tmp_path / "s.png"
    code, out, _ = run(["simulate", "paper-fig1-set1", "--no-cache", "--format", "json", "--plot", str(png)], capsys)
    assert code == 0
    doc = json.loads(out)
    g = doc["games"][0]
    for key in (
        "k",
        "start",
        "strategy",
        "m_attack",
        "attack_duration",
        "m_recover",
        "recover_duration",
        "attacked_edges",
        "recovered_edges",
        "energy_attacker",
        "energy_defender",
    ):
        assert key in g
    assert doc["consensus_time"] <= doc["consensus_time_bound"]
    # Section V: the paper reports 1.04 with no jamming; 1.0397 is our exact value for the
    # inferred x0 = (1, 2, -1, -2) (docs/paper-notes.md), pinned from tests/test_consensus.py
    assert doc["consensus_time_attack_free"] == pytest.approx(1.0397, abs=1e-3)
    assert png.stat().st_size > 10_000
    code, out, _ = run(["simulate", "paper-fig1-set1", "--no-cache", "--horizon", "0.5"], capsys)
    assert code == 0 and "not reached" in out


@pytest.mark.parametrize(
    "argv,match",
    [
        (["matrix", "no-such-graph"], "unknown graph"),
        (["matrix", "grid:5x5", "--method", "enumerate"], "at most 22 edges"),
        (["game", "paper-fig1", "--rho-a", "0.5", "--beta-a", "0.4"], "beta_A must be > rho_A"),
        (["game", "paper-fig1", "--rho-d", "1.5"], r"rho_D must be in \(0, 1\)"),
        (["simulate", "nope.toml"], "not found"),
        (["game"], "exactly one of GRAPH or --matrix"),
    ],
)
def test_bad_input_exit_2(argv, match, capsys):
    code, out, err = run(argv + ["--no-cache"], capsys)
    assert code == 2 and out == ""
    assert err.startswith("resgame: error:") and len(err.strip().splitlines()) == 1
    import re

    assert re.search(match, err)


def test_argparse_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["game", "paper-fig1", "--beta-a", "-1"])
    assert exc.value.code == 2
    assert "argument --beta-a: must be > 0, got -1" in capsys.readouterr().err


def test_version_is_the_installed_distribution(capsys):
    """``resgame --version``: one line on stdout with the version pyproject.toml gives, exit 0."""
    from importlib.metadata import version

    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr()
    assert out.out == f"resgame {version('resgame_milp')}\n" and out.err == ""


def test_argparse_errors_name_the_command_once(capsys):
    """An unknown option is reported on one line naming the command it was given to."""
    for argv, want in (
        (["matrix", "petersen", "--bogus", "x"], "resgame: error: matrix: unrecognized arguments: --bogus x"),
        (["matrix"], "resgame: error: matrix: the following arguments are required: graph"),
        ([], "resgame: error: the following arguments are required: command"),
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
        assert capsys.readouterr().err.strip() == want


def test_no_partial_files_on_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('graph = "paper-fig1"\nepsilon = -1\nx0 = [1,2,3,4]\n')
    png = tmp_path / "out.png"
    code, _, _ = run(["simulate", str(bad), "--plot", str(png), "--no-cache"], capsys)
    assert code == 2 and not png.exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_reproduce_writes_everything(tmp_path, capsys):
    out_dir = tmp_path / "out"
    code, out, _ = run(["reproduce", "--out", str(out_dir), "--no-cache"], capsys)
    assert code == 0
    names = sorted(p.name for p in out_dir.iterdir() if not p.name.startswith("."))
    assert (out_dir / ".resgame-results.json").is_file()  # marks it as ours (output.MARKER)
    assert "summary.md" in names and "paper-fig1-matrix.json" in names
    # 4 scenarios + the Fig. 2, 9 and 10 maps; JSON also for the Fig. 1 matrix
    assert sum(n.endswith(".png") for n in names) == 7 and sum(n.endswith(".json") for n in names) == 8
    summary = (out_dir / "summary.md").read_text()
    assert "λ̂_G(5,4): 1 → 2" in summary
    assert "paper-fig1-set2" in out


def test_entry_point_stdout_is_pure_json(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "resgame_milp.cli",
            "matrix",
            "petersen",
            "--format",
            "json",
            "--cache-dir",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    json.loads(proc.stdout)


def test_game_on_a_bounded_matrix_is_an_input_error(tmp_path, capsys):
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
            "json",
        ],
        capsys,
    )
    f = tmp_path / "bounded.json"
    f.write_text(out)
    code, out, err = run(["game", "--matrix", str(f)], capsys)
    assert code == 2 and out == "" and "not exact" in err


def test_simulate_a_long_graph_with_a_drawn_x0(capsys, tmp_path):
    """A 300-node path: x0 drawn by the scenario, a truncated matrix (attacks above 3 edges cannot
    pay at β^A = 100), Proposition 4.1's bound beyond double precision (null in JSON, words in the
    table), and a states plot that shows the band of the 300 states instead of 300 legend entries."""
    scen = tmp_path / "long.toml"
    scen.write_text(
        'graph = "path:300"\nepsilon = 0.5\nx0 = { seed = 2, low = -1, high = 1 }\n'
        "[attacker]\nbeta = 100.0\nkappa = 500.0\nrho = 0.3\ngamma = 0.1\n"
        "[defender]\nbeta = 0.6\nkappa = 1.0\nrho = 0.1\ngamma = 0.3\n"
    )
    png = tmp_path / "long.png"
    argv = ["simulate", str(scen), "--no-cache", "--quiet", "--max-attack", "3", "--horizon", "2"]
    code, out, err = run([*argv, "--format", "json", "--plot", str(png)], capsys)
    assert code == 0, err
    doc = json.loads(out, parse_constant=lambda name: pytest.fail(f"non-standard JSON {name}"))
    assert doc["consensus_time_bound"] is None and not doc["consensus_reached"]
    assert png.stat().st_size > 0
    code, out, err = run(argv, capsys)
    assert code == 0, err
    assert "Proposition 4.1 bound:           beyond double precision" in out

    from resgame_milp.matrix import lambda_hat_matrix
    from resgame_milp.plotting import LEGEND_AGENTS, simulation_figure
    from resgame_milp.scenarios import load_scenario
    from resgame_milp.simulation import simulate

    s = load_scenario(scen)
    mat = lambda_hat_matrix(s.graph, use_cache=False, max_attack=3)
    fig = simulation_figure(simulate(mat, s.attacker, s.defender, s.x0, s.epsilon, horizon=1.0))
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert labels == ["max and min over the 300 agents", "20 of the agents"]
    assert mat.network.n > LEGEND_AGENTS


def test_simulation_table_rows_stay_readable_on_larger_graphs(capsys, tmp_path):
    """Each game's links: all of them by name up to 12, "all M" when every link is attacked, else
    the first 12 and how many more (JSON lists every link)."""
    import dataclasses

    from resgame_milp.cli import TABLE_LINKS, _games_table

    scen = tmp_path / "g.toml"
    scen.write_text(
        'graph = "grid:4x4"\nepsilon = 0.5\nx0 = { seed = 1, low = -2, high = 2 }\n'
        "[attacker]\nbeta = 0.4\nkappa = 0.5\nrho = 0.3\ngamma = 0.1\n"
        "[defender]\nbeta = 0.6\nkappa = 1.0\nrho = 0.1\ngamma = 0.3\n"
    )
    code, out, err = run(["simulate", str(scen), "--no-cache", "--quiet", "--format", "json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    every = [g for g in doc["games"] if len(g["attacked_edges"]) == 24]
    assert every  # these players attack the whole grid (Comb. Str. 2a)
    code, out, err = run(["simulate", str(scen), "--no-cache", "--quiet"], capsys)
    rows = out.splitlines()[2 : 2 + len(doc["games"])]
    assert sum("all 24 / -" in r for r in rows) == len(every)

    from resgame_milp.matrix import lambda_hat_matrix
    from resgame_milp.scenarios import load_scenario
    from resgame_milp.simulation import simulate

    s = load_scenario(scen)
    sim = simulate(lambda_hat_matrix(s.graph, use_cache=False), s.attacker, s.defender, s.x0, s.epsilon)
    first = dataclasses.replace(sim.games[0], attacked_edges=tuple(range(15)), recovered_edges=(3, 4))
    row = _games_table(dataclasses.replace(sim, games=[first])).splitlines()[1]
    names = [f"{u}-{v}" for u, v in sim.matrix.network.edge_labels(list(range(15)))]
    assert row.endswith(" ".join(names[:TABLE_LINKS]) + " … (+3) / " + " ".join(names[3:5]))


def test_states_legend_names_the_nodes():
    """Each state is named by its node: x1..x4 where the nodes are 1..n (the paper's Fig. 1),
    in brackets otherwise (x[0] is node 0 of path:4, not the initial state x0)."""
    from resgame_milp.energy import PlayerParams
    from resgame_milp.matrix import lambda_hat_matrix
    from resgame_milp.plotting import simulation_figure
    from resgame_milp.simulation import simulate

    att = PlayerParams(0.4, 0.5, 0.3, 0.1, "A")
    de = PlayerParams(0.6, 1.0, 0.1, 0.3, "D")
    for spec, names in (("paper-fig1", ["x1", "x2", "x3", "x4"]), ("path:4", ["x[0]", "x[1]", "x[2]", "x[3]"])):
        mat = lambda_hat_matrix(spec, use_cache=False)
        fig = simulation_figure(simulate(mat, att, de, [1, 2, -1, -2], 0.5))
        assert fig.axes[0].get_legend_handles_labels()[1][:4] == names
