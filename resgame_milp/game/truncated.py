"""Many games on one truncated λ̂_G: a whole box of parameters at once.

``game`` and ``simulate`` solve one game at a time on the rows m^A = 0..K of a truncated
matrix and check that game's tail afterwards (:meth:`~resgame_milp.matrix.result.LambdaHatMatrix.check_game_tail`).
A sweep or a threshold analysis solves games at every cell of a grid and, along its lines, at
parameter values no one lists in advance (the exact crossings of :mod:`.piecewise`). So the
check here is made once, for every point of the *box* spanned by the parameters' ranges:

* every attack of more than K edges has a negative rate, g(m) < β^A m, at the box's smallest
  β^A (:meth:`~resgame_milp.matrix.result.LambdaHatMatrix.game_rows`), hence at all of it;
* its utility is at most B(m) = −(β^A m − g(m))·min(Δ^A(m), γ^D), and a lower bound on
  (β^A m − g(m))·min(Δ^A(m), γ^D) over the box comes from the ranges alone (interval
  arithmetic: each factor is monotone in each parameter it depends on);
* that bound must exceed 4·TOL, which keeps every such attack out of the tie tolerance of the
  equilibrium U*, whatever U* is (U* ≥ −TOL: the attacker attacks only when that beats or ties 0).

The proof is in docs/theory.md, "Truncated matrices over a box of parameters".

>>> from resgame_milp.graphs import named_graph
>>> from resgame_milp.matrix import lambda_hat_matrix
>>> mat = lambda_hat_matrix(named_graph("grid:6x6"), use_cache=False, max_attack=2)
>>> rows = box_values(mat, {"beta_a": (0.9, 1.2), "kappa_a": (0.5, 0.5), "rho_a": (0.3, 0.3),
...     "gamma_a": (0.1, 0.1), "gamma_d": (0.2, 0.2)}, EnergyState(), "sweep")
>>> rows.shape
(3, 3)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError
from ..matrix.result import RATE_MARGIN
from .instance import TOL
from .params import EnergyState


def box_of(p: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    """(smallest, largest) value of every parameter given as scalars or arrays."""
    out = {}
    for k, v in p.items():
        a = np.asarray(v, dtype=float).ravel()
        out[k] = (float(a.min()), float(a.max()))
    return out


def tail_rate(matrix: Any) -> float:
    """max over m > K of g(m)/m: a proven upper bound on the rate −λ̂_G(m,0)/m of every attack the
    held rows leave out (at most 1, as g(m) ≤ m). 0 for a complete matrix."""
    if matrix.is_complete:
        return 0.0
    g = matrix.attack_gain_bound().astype(float)
    k = matrix.max_attack
    m = np.arange(k + 1, g.size, dtype=float)
    if m.size == 0:
        return 0.0
    return float(max(0.0, (g[k + 1 :] / m).max()))


def lowest_beta(matrix: Any) -> float:
    """The β^A above which the held rows 0..K decide every game: beyond K no attack can pay,
    g(m) < β^A m (1 − 1e-9) for all m > K (the near-tie rule of ``game_rows``). 0 for a complete
    matrix."""
    return tail_rate(matrix) / (1 - RATE_MARGIN)


def tail_margin(matrix: Any, box: Mapping[str, tuple[float, float]], state: EnergyState) -> np.ndarray:
    """A lower bound, over every point of ``box``, on (β^A m − g(m))·min(Δ^A(m), γ^D) for each
    attack size m = K + 1..|E| that the held rows leave out (module docstring). A value ≤ 0
    means no bound."""
    b_lo, b_hi = box["beta_a"]
    r_lo, r_hi = box["rho_a"]
    if "delta_a" in box:
        # E^A = Δ^A(1)(β^A − ρ^A) (Fig. 9's parameter), smallest at the smallest Δ^A(1) and gap
        e_lo = box["delta_a"][0] * max(b_lo - r_hi, 0.0)
    else:
        # E^A = κ^A + ρ^A (t_k + γ^A) − spent: increasing in κ^A, ρ^A and γ^A (t_k ≥ 0)
        e_lo = box["kappa_a"][0] + r_lo * (state.start + box["gamma_a"][0]) - state.spent_attacker
    return matrix.tail_margin(b_lo, b_hi, r_lo, e_lo, box["gamma_d"][0])


def box_values(matrix: Any, box: Mapping[str, tuple[float, float]], state: EnergyState, what: str) -> np.ndarray:
    """The exact rows every game in ``box`` needs: the whole λ̂_G, or for a truncated matrix its
    rows 0..K when they decide every game of the box (module docstring); otherwise an
    InputError that says what the box needs."""
    if matrix.is_complete:
        return matrix.values.astype(float)
    b_lo = box["beta_a"][0]
    need = matrix.game_rows(b_lo)
    if need > matrix.max_attack:
        whole = " (the whole matrix)" if need == matrix.attackable else ""
        beta = lowest_beta(matrix)
        raise InputError(
            f"{what}: at β^A = {b_lo:g} an attack of up to {need} edges can pay, but this λ̂_G holds rows "
            f'm^A <= {matrix.max_attack} (docs/theory.md, "Truncated matrices and the game"): it needs '
            f"--max-attack {need}{whole}, or β^A above {beta:.6g} throughout"
        )
    values = matrix.values_up_to(matrix.max_attack).astype(float)
    margin = tail_margin(matrix, box, state)
    if margin.size and margin.min() <= 4 * TOL:
        m = matrix.max_attack + 1 + int(np.argmin(margin))
        raise InputError(
            f"{what}: somewhere in its range of parameters an attack of {m} edges may come within the tie tolerance "
            f"of the equilibrium found on rows m^A <= {matrix.max_attack} (nearly no energy, or β^A close to the rate of "
            "a left-out row): it needs the whole matrix (rerun without --max-attack)"
        )
    return values
