"""The inputs of one game as named parameters, and the energy state it is played from.

A game k of the repeated game (Section II) is fixed by the players' parameters
(β^p, κ^p, ρ^p, γ^p) and by its *energy state*: its start time t_k and the energy each player
spent in games 1..k−1. From them eq. (a) gives the energy available when each player may act,

    E^A = κ^A + ρ^A τ^A_k − spent^A,          τ^A_k = t_k + γ^A,
    E^D = κ^D + ρ^D (τ^A_k + γ^D) − spent^D,

and eq. (en.a) the maximum durations Δ^A(m) = E^A / (β^A m − ρ^A), Δ^D(m) = E^D / (β^D m − ρ^D).
The paper's Fig. 9 instead sets Δ^A(1) and Δ^D(1) directly ("by changing the total consumed
energy"); the parameters ``delta_a`` and ``delta_d`` do that: E^A = Δ^A(1)(β^A − ρ^A).

The arithmetic here is written once for floats, numpy arrays (one value per cell of a sweep)
and traced numbers (:mod:`.piecewise`), in the order :mod:`~resgame_milp.repeated` uses, so a
sweep cell at the scenario's own parameters is exactly the scenario's game k.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..energy import MIN_NET_COST, RANGES, PlayerParams

#: The players' parameters (Section II), by the names the CLI uses.
PLAYER_PARAMETERS = ("beta_a", "kappa_a", "rho_a", "gamma_a", "beta_d", "kappa_d", "rho_d", "gamma_d")
#: What a sweep or a threshold analysis may vary: the parameters and Δ^A(1), Δ^D(1) (Fig. 9).
AXES = (*PLAYER_PARAMETERS, "delta_a", "delta_d")


def axis_key(name: str) -> str:
    """The name of an axis as :data:`AXES` spells it: any case, so "beta_A" as the paper writes
    β^A is beta_a (used by sweep axes and threshold lines alike)."""
    return name.strip().lower()


SYMBOLS = {
    "beta_a": "β^A",
    "kappa_a": "κ^A",
    "rho_a": "ρ^A",
    "gamma_a": "γ^A",
    "beta_d": "β^D",
    "kappa_d": "κ^D",
    "rho_d": "ρ^D",
    "gamma_d": "γ^D",
    "delta_a": "Δ^A(1)",
    "delta_d": "Δ^D(1)",
}
#: What the defender's Δ^D becomes when it has no energy at all (as GameInstance.from_energies).
NO_ENERGY_DURATION = 1e-300


@dataclass(frozen=True)
class EnergyState:
    """Where game ``game`` starts: its start time t_k and the energy spent before it."""

    game: int = 1
    start: float = 0.0
    spent_attacker: float = 0.0
    spent_defender: float = 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "game": self.game,
            "start": self.start,
            "spent_attacker": self.spent_attacker,
            "spent_defender": self.spent_defender,
        }


def player_parameters(attacker: PlayerParams, defender: PlayerParams) -> dict[str, float]:
    """The eight named parameters of two players."""
    return {
        "beta_a": float(attacker.beta),
        "kappa_a": float(attacker.kappa),
        "rho_a": float(attacker.rho),
        "gamma_a": float(attacker.gamma),
        "beta_d": float(defender.beta),
        "kappa_d": float(defender.kappa),
        "rho_d": float(defender.rho),
        "gamma_d": float(defender.gamma),
    }


def available_energies(p: Mapping[str, Any], state: EnergyState) -> tuple[Any, Any]:
    """(E^A, E^D): the numerators of eq. (en.a) for the game of ``state`` (module docstring)."""
    tau_a = state.start + p["gamma_a"]
    if "delta_a" in p:
        e_a = p["delta_a"] * (p["beta_a"] - p["rho_a"])
    else:
        e_a = p["kappa_a"] + p["rho_a"] * tau_a - state.spent_attacker
    if "delta_d" in p:
        e_d = p["delta_d"] * (p["beta_d"] - p["rho_d"])
    else:
        e_d = p["kappa_d"] + p["rho_d"] * (tau_a + p["gamma_d"]) - state.spent_defender
    return e_a, e_d


def model_rules(p: Mapping[str, Any], e_a: Any, e_d: Any) -> list[tuple[str, Any]]:
    """(rule, holds) for every rule of the model (Section II, eq. (a)) and the valid ranges of
    energy.RANGES, written with ``&`` and comparisons only, so that it works on floats, numpy
    arrays (one value per cell; NaN and inf break a rule) and traced numbers alike."""
    rules = []
    for side in ("a", "d"):
        up = side.upper()
        rho, beta, kappa, gamma = (p[f"{k}_{side}"] for k in ("rho", "beta", "kappa", "gamma"))
        rules.append((f"rho_{up} must be in (0, 1)", (rho > 0) & (rho < 1)))
        rules.append(
            (
                f"beta_{up} must exceed rho_{up} by at least {MIN_NET_COST:g} and be at most {RANGES['beta'][1]:g}",
                (beta > rho) & (beta - rho >= MIN_NET_COST) & (beta <= RANGES["beta"][1]),
            )
        )
        rules.append(
            (f"kappa_{up} must be in (0, {RANGES['kappa'][1]:g}]", (kappa > 0) & (kappa <= RANGES["kappa"][1]))
        )
        lo, hi = RANGES["gamma"]
        rules.append((f"gamma_{up} must be in [{lo:g}, {hi:g}]", (gamma >= lo) & (gamma <= hi)))
        if f"delta_{side}" in p:
            rules.append((f"delta_{side} must be > 0", (p[f"delta_{side}"] > 0) & (p[f"delta_{side}"] < np.inf)))
    rules.append(("the attacker's energy must be > 0", (e_a > 0) & (e_a < np.inf)))
    rules.append(("the defender's energy must be >= 0", (e_d >= 0) & (e_d < np.inf)))
    return rules


def validity(p: Mapping[str, np.ndarray], e_a: np.ndarray, e_d: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """(rule, cells breaking it) for arrays of parameters (see :func:`model_rules`)."""
    with np.errstate(invalid="ignore"):
        return [(rule, ~np.asarray(ok, dtype=bool)) for rule, ok in model_rules(p, e_a, e_d)]


def duration_arrays(beta: np.ndarray, rho: np.ndarray, energy: np.ndarray, size: int, defender: bool) -> np.ndarray:
    """Δ^p(m) for m = 0..size per cell, shape (cells, size+1), as energy.max_durations
    computes it (column 0 is 0). For the defender, no energy at all gives a negligible
    positive duration (GameInstance.from_energies)."""
    m = np.arange(size + 1, dtype=float)
    out = np.zeros((energy.shape[0], size + 1))
    out[:, 1:] = np.maximum(energy, 0.0)[:, None] / (beta[:, None] * m[None, 1:] - rho[:, None])
    if defender:
        out[energy == 0, 1:] = NO_ENERGY_DURATION
    return out


def broadcast_parameters(p: Mapping[str, Any]) -> tuple[dict[str, np.ndarray], tuple[int, ...]]:
    """Every parameter as a float array of one common shape (scalars are repeated)."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in p.items()}
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    return {k: np.broadcast_to(a, shape).ravel() for k, a in arrays.items()}, shape


def make_grid(values: np.ndarray, p: Mapping[str, Any], state: EnergyState) -> tuple[Any, np.ndarray, dict[str, int]]:
    """(GameGrid, valid mask, {broken rule: cells}) for parameters given as arrays or scalars.

    Cells that break a rule get harmless stand-in inputs so that the grid can be solved in
    one piece; their results must be discarded (the mask says which).
    """
    from .vectorized import GameGrid

    flat, _ = broadcast_parameters(p)
    e_a, e_d = available_energies(flat, state)
    e_a, e_d = np.asarray(e_a, dtype=float), np.asarray(e_d, dtype=float)
    bad = np.zeros(e_a.shape, dtype=bool)
    broken: dict[str, int] = {}
    for rule, mask in validity(flat, e_a, e_d):
        if mask.any():
            broken[rule] = int(mask.sum())
        bad |= mask
    size = np.asarray(values).shape[0] - 1
    safe = {k: np.where(bad, 1.0, v) for k, v in flat.items()}
    safe["rho_a"] = np.where(bad, 0.5, safe["rho_a"])
    safe["rho_d"] = np.where(bad, 0.5, safe["rho_d"])
    e_a = np.where(bad, 1.0, e_a)
    e_d = np.where(bad, 1.0, e_d)
    grid = GameGrid(
        values=np.asarray(values, dtype=float),
        delta_attack=duration_arrays(safe["beta_a"], safe["rho_a"], e_a, size, defender=False),
        delta_defend=duration_arrays(safe["beta_d"], safe["rho_d"], e_d, size, defender=True),
        beta_attack=safe["beta_a"],
        beta_defend=safe["beta_d"],
        gamma_defend=safe["gamma_d"],
    )
    return grid, ~bad, broken
