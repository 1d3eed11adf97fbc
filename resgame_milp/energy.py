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
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import InputError

#: Valid ranges of the players' parameters (README, "Valid ranges"). They keep every derived
#: quantity finite: durations Δ^p(m) = E/(β m − ρ) stay below κ^p/1e-9, and times stay far from
#: the limits of double precision.
RANGES = {
    "beta": (1e-9, 1e6),
    "kappa": (1e-12, 1e9),
    "gamma": (1e-6, 1e6),
}
#: β^p − ρ^p must be at least this (an edge-hour then costs net at least 1e-9 per time unit).
MIN_NET_COST = 1e-9


def real_number(name: str, value: Any) -> float:
    """``value`` as a float if it is a real number (not a bool, not a string); the one type check
    for numeric parameters. TypeError names the parameter."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, got {type(value).__name__} {value!r}")
    return float(value)


def _check_range(name: str, value: Any, lo: float, hi: float) -> float:
    x = real_number(name, value)
    if not math.isfinite(x) or not lo <= x <= hi:
        raise InputError(f"{name} must be in [{lo:g}, {hi:g}], got {x:g}")
    return x


@dataclass(frozen=True)
class PlayerParams:
    """Parameters of one player (Section II).

    Attributes
    ----------
    beta : float
        β^p, the cost of acting on one edge per unit time; must exceed ρ^p (by at least 1e-9).
    kappa : float
        κ^p > 0, the initial energy.
    rho : float
        ρ^p ∈ (0, 1), the recharge rate.
    gamma : float
        γ^p > 0, the dwell time: γ^A from the start of a game to the attack,
        γ^D from the attack to the recovery.
    role : str
        "A" or "D"; used in error messages only.

    Values are numbers (TypeError otherwise) within :data:`RANGES` (InputError otherwise).
    """

    beta: float
    kappa: float
    rho: float
    gamma: float
    role: str = ""

    def __post_init__(self) -> None:
        sym = {"A": "_A", "D": "_D"}.get(self.role, "")
        values = {k: real_number(f"{k}{sym}", getattr(self, k)) for k in ("beta", "kappa", "rho", "gamma")}
        for k in ("kappa", "gamma"):
            lo, hi = RANGES[k]
            if not math.isfinite(values[k]) or values[k] <= 0:
                raise InputError(f"{k}{sym} must be > 0, got {values[k]:g}")
            _check_range(f"{k}{sym}", values[k], lo, hi)
        rho = values["rho"]
        if not (0 < rho < 1):
            raise InputError(f"rho{sym} must be in (0, 1), got {rho:g}")
        beta = values["beta"]
        if not math.isfinite(beta) or beta <= rho:
            raise InputError(f"beta{sym} must be > rho{sym} = {rho:g}, got {beta:g}")
        _check_range(f"beta{sym}", beta, *RANGES["beta"])
        if beta - rho < MIN_NET_COST:
            raise InputError(f"beta{sym} − rho{sym} must be at least {MIN_NET_COST:g}, got {beta - rho:g}")
        for k, v in values.items():  # store plain floats (an int or numpy scalar was given)
            object.__setattr__(self, k, v)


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
