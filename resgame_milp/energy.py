"""Energy constraints of the players (eqs. (a) and (en.a)).

Player p ∈ {A, D} with initial energy κ^p > 0, recharge rate ρ^p ∈ (0, 1), unit cost
β^p > ρ^p per edge per time unit and dwell time γ^p > 0 must satisfy (eq. (a))

    Σ_{l<k} β^p m^p_l δ^p_l + β^p m^p_k (t − τ^p_k) ≤ κ^p + ρ^p t.

Acting on m edges from τ^p_k until the energy runs out gives the maximum duration (eq. (en.a))

    Δ^p_k(m) = (κ^p + ρ^p τ^p_k − Σ_{l<k} β^p m^p_l δ^p_l) / (β^p m − ρ^p).

>>> attacker = PlayerParams(beta=0.4, kappa=0.5, rho=0.3, gamma=0.1)
>>> round(max_duration(attacker, available=attacker.kappa + attacker.rho * 0.1, m=1), 6)
5.3
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"{name} must be > 0, got {value:g}")
    return value


@dataclass(frozen=True)
class PlayerParams:
    """Parameters of one player (Section II).

    Attributes
    ----------
    beta : float
        β^p, the cost of acting on one edge per unit time; must exceed ρ^p.
    kappa : float
        κ^p > 0, the initial energy.
    rho : float
        ρ^p ∈ (0, 1), the recharge rate.
    gamma : float
        γ^p > 0, the dwell time: γ^A from the start of a game to the attack,
        γ^D from the attack to the recovery.
    role : str
        "A" or "D"; used in error messages only.
    """

    beta: float
    kappa: float
    rho: float
    gamma: float
    role: str = ""

    def __post_init__(self) -> None:
        p = self.role
        sym = {"A": "_A", "D": "_D"}.get(p, "")
        _check_positive(f"kappa{sym}", self.kappa)
        _check_positive(f"gamma{sym}", self.gamma)
        rho = float(self.rho)
        if not (0 < rho < 1):
            raise InputError(f"rho{sym} must be in (0, 1), got {rho:g}")
        beta = float(self.beta)
        if not math.isfinite(beta) or beta <= rho:
            raise InputError(f"beta{sym} must be > rho{sym} = {rho:g}, got {beta:g}")


def available_energy(player: PlayerParams, t: float, spent: float) -> float:
    """κ^p + ρ^p t − (energy spent so far): the numerator of eq. (en.a)."""
    return player.kappa + player.rho * t - spent


def max_duration(player: PlayerParams, available: float, m: int) -> float:
    """Δ^p(m) of eq. (en.a) for ``m >= 1`` edges, given the available energy at τ^p_k."""
    if m < 1:
        raise InputError(f"m must be >= 1 for a maximum duration, got {m}")
    return max(available, 0.0) / (player.beta * m - player.rho)


def max_durations(player: PlayerParams, available: float, m_max: int) -> np.ndarray:
    """Array ``out[m] = Δ^p(m)`` for m = 1..m_max (``out[0] = 0``: no action)."""
    m = np.arange(m_max + 1, dtype=float)
    out = np.zeros(m_max + 1)
    out[1:] = max(available, 0.0) / (player.beta * m[1:] - player.rho)
    return out
