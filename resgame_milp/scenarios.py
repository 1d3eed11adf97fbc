"""Scenario files (``models/*.toml``): one graph, both players' parameters, x0 and ε.

Format (keys follow the paper's symbols)::

    name = "paper-fig1-set1"
    description = "Section V, first simulation"
    graph = "paper-fig1"          # named graph, or a file path relative to this file
    epsilon = 0.5                 # ε of the approximate consensus set D_ε
    x0 = [1, 2, -1, -2]           # initial states, one per node in sorted node order
    # x0 = { seed = 0, low = -1, high = 1 }   # or a seeded uniform draw (large graphs)
    horizon = 10.0                # optional: simulate until this time (default: until T*)

    [attacker]                    # β^A, κ^A, ρ^A, γ^A
    beta = 0.4
    kappa = 0.5
    rho = 0.3
    gamma = 0.1

    [defender]                    # β^D, κ^D, ρ^D, γ^D
    beta = 0.6
    kappa = 1.0
    rho = 0.1
    gamma = 0.3

    [weights]                     # optional link weights of ẋ_i = Σ_j w_ij (x_j − x_i);
    "1-2" = 1.25                  # "u-v" = w ≥ 0, links not named keep weight 1
    "1-3" = 0.0                   # (``resgame weights`` prints such a table)

Unknown keys are errors (a typo must not silently fall back to a default).

``x0`` as a table ``{ seed, low, high }`` (each optional: 0, −1, 1) draws one state per node of the
scenario's graph, uniformly on [low, high] with the smallest drawn value set to low and the largest to
high (:func:`uniform_state`), so the spread max − min, and with it whether x0 is already in D_ε, is
the one written; ``resgame compare`` draws x0 for other graphs by the same function.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .energy import PlayerParams
from .errors import InputError, os_reason, utf8_text

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
_TOP_KEYS = {"name", "description", "graph", "epsilon", "x0", "horizon", "attacker", "defender", "weights"}
_PLAYER_KEYS = {"beta", "kappa", "rho", "gamma"}


@dataclass(frozen=True)
class Scenario:
    """A validated scenario."""

    name: str
    graph: str
    attacker: PlayerParams
    defender: PlayerParams
    epsilon: float
    x0: tuple[float, ...]
    horizon: float | None = None
    description: str = ""
    #: link weights as (u, v, w) with node names as written; None = every weight 1
    weights: tuple[tuple[str, str, float], ...] | None = None

    def weight_vector(self, net: Any) -> list[float] | None:
        """One weight per edge of ``net`` (canonical order; 1 where none is given), or None."""
        if self.weights is None:
            return None
        from .graphs import edge_indices

        out = [1.0] * net.m
        for u, v, w in self.weights:
            (e,) = edge_indices(net, [(u, v)], f"scenario {self.name}: weights")
            out[e] = w
        return out


#: Largest |x0_i| accepted (V(x0) and the states stay far from double-precision overflow).
MAX_STATE = 1e12


def _number(where: str, key: str, value: Any) -> float:
    """A TOML number (integer or float, not a boolean, string, array, table or date)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{where}: {key} must be a number, got {_toml_type(value)} {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise InputError(f"{where}: {key} must be finite, got {value!r}")
    return x


def _toml_type(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def _text(where: str, key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise InputError(f"{where}: {key} must be a string, got {_toml_type(value)}")
    return value


def _player(data: Any, role: str, where: str) -> PlayerParams:
    table = "attacker" if role == "A" else "defender"
    if not isinstance(data, dict):
        raise InputError(f"{where}: [{table}] table is missing")
    unknown = set(data) - _PLAYER_KEYS
    if unknown:
        raise InputError(f"{where}: unknown key(s) {sorted(unknown)} in [{table}]; allowed: {sorted(_PLAYER_KEYS)}")
    missing = _PLAYER_KEYS - set(data)
    if missing:
        raise InputError(f"{where}: missing key(s) {sorted(missing)} for the {table}")
    vals = {k: _number(where, f"{table}.{k}", data[k]) for k in sorted(_PLAYER_KEYS)}
    try:
        return PlayerParams(role=role, **vals)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


_DRAW_KEYS = {"seed", "low", "high"}


def uniform_state(n: int, low: float, high: float, seed: int) -> list[float]:
    """n states drawn uniformly on [low, high] (numpy's default generator seeded with ``seed``),
    the smallest then set to low and the largest to high, so that max − min = high − low exactly
    (n ≥ 2). One rule for scenario files and for ``resgame compare`` on other graphs."""
    x = np.random.default_rng(seed).uniform(low, high, n)
    x[int(np.argmin(x))] = low
    x[int(np.argmax(x))] = high
    return [float(v) for v in x]


def _initial_state(where: str, x0: Any, graph: str) -> list[float]:
    """x0 as written (an array), or drawn for the graph's nodes (a table; see the module docstring)."""
    if isinstance(x0, dict):
        unknown = set(x0) - _DRAW_KEYS
        if unknown:
            raise InputError(f"{where}: unknown key(s) {sorted(unknown)} in x0; allowed: {sorted(_DRAW_KEYS)}")
        seed = x0.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
            raise InputError(f"{where}: x0.seed must be an integer in [0, 2^63), got {seed!r}")
        low, high = (_number(where, f"x0.{k}", x0.get(k, dflt)) for k, dflt in (("low", -1.0), ("high", 1.0)))
        if not -MAX_STATE <= low < high <= MAX_STATE:
            raise InputError(
                f"{where}: x0 needs -{MAX_STATE:g} <= low < high <= {MAX_STATE:g}, got low = {low:g}, high = {high:g}"
            )
        from .graphs import load_graph

        return uniform_state(load_graph(graph).n, low, high, seed)
    if not isinstance(x0, list) or not x0:
        got = "an empty array" if x0 == [] else _toml_type(x0)
        raise InputError(
            f"{where}: x0 must be a non-empty array of numbers or a table {{ seed, low, high }}, got {got}"
        )
    x0v = [_number(where, f"x0[{i}]", v) for i, v in enumerate(x0)]
    big = next((i for i, v in enumerate(x0v) if abs(v) > MAX_STATE), None)
    if big is not None:
        raise InputError(f"{where}: x0[{big}] must be within ±{MAX_STATE:g}, got {x0v[big]:g}")
    return x0v


def scenario_path(spec: str | Path) -> Path:
    """A scenario file path, or the name of a file in ``models/`` (with or without .toml)."""
    path = Path(spec)
    if path.is_file():
        return path
    for cand in (MODELS_DIR / f"{spec}.toml", MODELS_DIR / str(spec)):
        if cand.is_file():
            return cand
    raise InputError(f"scenario {str(spec)!r} not found (a .toml path or a name in {MODELS_DIR})")


def load_scenario(spec: str | Path) -> Scenario:
    """Read and validate a scenario file (the one validator for scenarios)."""
    path = scenario_path(spec)
    where = f"scenario {path.name}"
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{where}: cannot be read: {os_reason(exc)}") from None
    text = utf8_text(data, where)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{where}: not valid TOML: {exc}") from None
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise InputError(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(_TOP_KEYS)}")
    for key in ("graph", "epsilon", "x0"):
        if key not in data:
            raise InputError(f"{where}: missing key {key!r}")
    graph = _text(where, "graph", data["graph"])
    rel = path.parent / graph
    if rel.is_file():
        graph = str(rel)
    x0v = _initial_state(where, data["x0"], graph)
    horizon = data.get("horizon")
    if horizon is not None:
        horizon = _number(where, "horizon", horizon)
        if horizon <= 0:
            raise InputError(f"{where}: horizon must be > 0, got {horizon:g}")
    eps = _number(where, "epsilon", data["epsilon"])
    if eps <= 0:
        raise InputError(f"{where}: epsilon must be > 0, got {eps:g}")
    weights = None
    if "weights" in data:
        table = data["weights"]
        if not isinstance(table, dict):
            raise InputError(f'{where}: weights must be a table of "u-v" = w, got {_toml_type(table)}')
        from .graphs import parse_pair

        weights = []
        for key, value in table.items():
            pair = parse_pair(key, f"{where}: weights key")
            w = _number(where, f"weights.{key}", value)
            if not (0 <= w <= 1e6):
                raise InputError(f"{where}: weights.{key} must be in [0, 1e6], got {w:g}")
            weights.append((*pair, w))
        weights = tuple(weights)
    return Scenario(
        name=_text(where, "name", data.get("name", path.stem)),
        graph=graph,
        attacker=_player(data.get("attacker"), "A", where),
        defender=_player(data.get("defender"), "D", where),
        epsilon=eps,
        x0=tuple(x0v),
        horizon=horizon,
        description=_text(where, "description", data.get("description", "")),
        weights=weights,
    )
