"""Numbers and types in scenario files, options and the API: valid ranges, named rejections."""

from __future__ import annotations

import pytest

from resgame_milp.energy import PlayerParams
from resgame_milp.errors import InputError
from resgame_milp.game import GameInstance
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.simulation import simulate
from tests.hardening import assert_one_line_error, run, strict_json

GOOD = {
    "graph": '"paper-fig1"',
    "epsilon": "0.5",
    "x0": "[1, 2, -1, -2]",
    "attacker": {"beta": "0.4", "kappa": "0.5", "rho": "0.3", "gamma": "0.1"},
    "defender": {"beta": "0.6", "kappa": "1.0", "rho": "0.1", "gamma": "0.3"},
}


def _toml(**changes) -> str:
    doc = {**GOOD, **{k: v for k, v in changes.items() if k in GOOD and not isinstance(v, dict)}}
    att = {**GOOD["attacker"], **changes.get("attacker", {})}
    de = {**GOOD["defender"], **changes.get("defender", {})}
    top = "\n".join(f"{k} = {v}" for k, v in doc.items() if k not in ("attacker", "defender"))
    extra = changes.get("extra", "")
    return (
        f"{top}\n{extra}\n[attacker]\n"
        + "\n".join(f"{k} = {v}" for k, v in att.items())
        + "\n[defender]\n"
        + "\n".join(f"{k} = {v}" for k, v in de.items())
        + "\n"
    )


@pytest.mark.parametrize(
    "changes,match",
    [
        ({"attacker": {"beta": '"0.9"'}}, "attacker.beta must be a number, got a string"),
        ({"epsilon": "true"}, "epsilon must be a number, got a boolean"),
        ({"x0": "[true, false, 1, 2]"}, "x0[0] must be a number, got a boolean"),
        ({"attacker": {"kappa": "[1, 2]"}}, "attacker.kappa must be a number, got an array"),
        ({"defender": {"rho": "{a = 1}"}}, "defender.rho must be a number, got a table"),
        ({"epsilon": "1979-05-27"}, "epsilon must be a number, got a date"),
        ({"graph": "3"}, "graph must be a string"),
        ({"attacker": {"gamma": "1e-300"}}, "gamma_A must be in [1e-06, 1e+06]"),
        ({"attacker": {"gamma": "1e308"}}, "gamma_A must be in [1e-06, 1e+06]"),
        ({"attacker": {"beta": "1e308"}}, "beta_A must be in [1e-09, 1e+06]"),
        ({"defender": {"kappa": "1e308"}}, "kappa_D must be in [1e-12, 1e+09]"),
        ({"attacker": {"rho": "0.4"}}, "beta_A must be > rho_A"),
        ({"x0": "[1e308, 2, -1, -2]"}, "x0[0] must be within ±1e+12"),
        ({"x0": "[1, 2, -1]"}, "x0 must have one value per agent (n = 4)"),
        ({"epsilon": "1e-300"}, "double precision cannot decide a smaller spread"),
        ({"epsilon": "inf"}, "epsilon must be finite"),
        ({"extra": "horizon = 1e308"}, "at most 100000 are simulated"),
        ({"extra": "horizon = -1"}, "horizon must be > 0"),
        ({"extra": "colour = 1"}, "unknown key(s) ['colour']"),
        ({"x0": "{ seed = 1, spread = 2 }"}, "unknown key(s) ['spread'] in x0"),
        ({"x0": "{ low = 1, high = 1 }"}, "x0 needs -1e+12 <= low < high <= 1e+12, got low = 1, high = 1"),
        ({"x0": "{ seed = -1 }"}, "x0.seed must be an integer in [0, 2^63), got -1"),
        ({"x0": "{ seed = true }"}, "x0.seed must be an integer"),
        ({"x0": "{ high = 1e308 }"}, "x0 needs -1e+12 <= low < high <= 1e+12"),
        ({"x0": '"random"'}, "x0 must be a non-empty array of numbers or a table { seed, low, high }, got a string"),
        ({"x0": "[]"}, "x0 must be a non-empty array of numbers or a table { seed, low, high }, got an empty array"),
    ],
)
def test_scenario_values_are_checked_with_the_key_named(changes, match, tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text(_toml(**changes))
    code, out, err = run(["simulate", str(f), "--no-cache"], capsys)
    assert_one_line_error(code, out, err, match)


def test_non_utf8_scenario(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_bytes(_toml().encode() + b"# \xff\xfe\n")
    code, out, err = run(["simulate", str(f), "--no-cache"], capsys)
    assert_one_line_error(code, out, err, "not UTF-8 text")


@pytest.mark.parametrize(
    "argv,match",
    [
        (["simulate", "paper-fig1-set1", "--horizon", "1e308"], "argument --horizon: must be at most 1e+09, got 1e308"),
        (["simulate", "paper-fig1-set1", "--horizon", "1e6"], "at most 100000 are simulated"),
        (["game", "paper-fig1", "--gamma-d", "1e-300"], "gamma_D must be in"),
        (["game", "paper-fig1", "--energy-a", "1e308"], "argument --energy-a: must be at most 1e+09, got 1e308"),
        (["game", "paper-fig1", "--beta-a", "nan"], "argument --beta-a: must be > 0, got nan"),
        (["matrix", "petersen", "--time-limit", "inf"], "argument --time-limit: must be > 0, got inf"),
    ],
)
def test_option_values_are_checked(argv, match, capsys):
    code, out, err = run([*argv, "--no-cache"], capsys)
    assert_one_line_error(code, out, err, match)


@pytest.mark.parametrize(
    "argv",
    [
        ["matrix", "petersen", "--format", "json"],
        ["game", "paper-fig1", "--format", "json"],
        ["game", "path:3", "--energy-a", "0.01", "--format", "json"],  # candidates with −inf utilities
        ["simulate", "paper-fig1-set1", "--horizon", "0.5", "--format", "json"],  # T* not reached: null
        ["sweep", "paper-fig1-set1", "--x", "rho_a:0.1:0.6:6", "--format", "json"],  # invalid cells: null
        ["thresholds", "paper-fig1-set1", "--format", "json"],
        ["compare", "path:3", "cycle:4", "--scenario", "paper-fig1-set1", "--format", "json"],
    ],
)
def test_stdout_is_strict_json(argv, capsys):
    code, out, _ = run([*argv, "--no-cache"], capsys)
    assert code == 0
    strict_json(out)  # no NaN, no Infinity


def test_api_types_are_checked_at_construction():
    with pytest.raises(TypeError, match="beta_A must be a number, got str"):
        PlayerParams(beta="0.4", kappa=0.5, rho=0.3, gamma=0.1, role="A")
    with pytest.raises(TypeError, match="got bool"):
        PlayerParams(beta=0.4, kappa=True, rho=0.3, gamma=0.1)
    p = PlayerParams(beta=1, kappa=2, rho=0.5, gamma=1)
    assert isinstance(p.beta, float) and isinstance(p.kappa, float)  # stored as floats
    with pytest.raises(TypeError, match="matrix must be a LambdaHatMatrix"):
        simulate(None, p, p, [1, 2], 0.5)
    mat = lambda_hat_matrix("path:3", use_cache=False)
    with pytest.raises(TypeError, match="x0\\[1\\] must be a number"):
        simulate(mat, p, p, [1, "2", 3], 0.5)
    with pytest.raises(TypeError, match="graph must be a name"):
        lambda_hat_matrix(None)
    with pytest.raises(TypeError, match="energy_attack must be a number"):
        GameInstance.from_energies(mat.values, p, p, "1", 1.0)
    with pytest.raises(InputError, match="time_limit must be > 0"):
        lambda_hat_matrix("path:3", time_limit=float("nan"), use_cache=False)


def test_x0_drawn_for_the_scenarios_graph(tmp_path, capsys):
    """x0 = { seed, low, high }: one state per node of the scenario's graph, uniform on [low, high]
    with the extremes pinned (the spread is the one written), the same draw for the same seed."""
    from resgame_milp.scenarios import load_scenario

    f = tmp_path / "s.toml"
    draws = []
    for seed in (3, 3, 4):
        f.write_text(_toml(graph='"grid:7x9"', x0=f"{{ seed = {seed}, low = -2.5, high = 4 }}"))
        scen = load_scenario(f)
        assert len(scen.x0) == 63 and min(scen.x0) == -2.5 and max(scen.x0) == 4.0
        assert all(-2.5 <= v <= 4.0 for v in scen.x0)
        draws.append(scen.x0)
    assert draws[0] == draws[1] and draws[0] != draws[2]
    f.write_text(_toml(graph='"path:5"', x0="{}"))  # every key has a default: seed 0 on [-1, 1]
    scen = load_scenario(f)
    assert len(scen.x0) == 5 and (min(scen.x0), max(scen.x0)) == (-1.0, 1.0)
    code, out, err = run(["simulate", str(f), "--no-cache", "--quiet", "--format", "json"], capsys)
    assert code == 0, err
    assert strict_json(out)["consensus_reached"]
