"""One two-stage game (Section III): its inputs, its result, utilities and the tie rule.

Notation (the paper's, subscript k dropped): the attacker picks (m^A, δ^A), then the
defender, seeing it, picks (m^D, δ^D) with m^D ≤ m^A and δ^D ≤ min(Δ^D(m^D), δ^A − γ^D);
when δ^A ≤ γ^D the defender cannot act. Utilities are eqs. (ua) and (ud):

    U^A = −λ̂_G(m^A,0)(δ^A − δ^D) − λ̂_G(m^A,m^D) δ^D − β^A m^A δ^A
    U^D =  λ̂_G(m^A,0)(δ^A − δ^D) + λ̂_G(m^A,m^D) δ^D − β^D m^D δ^D

Ties (one place for the whole package): utilities closer than ``TOL·(1 + |U|)`` are equal.
Among equal utilities the paper's rule "players choose more edges" (Section II) applies,
and between candidate classes the order implied by the conditions of Theorem 3.3
(3 over 2a over 2b over 1; see ``docs/paper-notes.md``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..energy import PlayerParams, max_durations, real_number
from ..errors import InputError

#: Relative tolerance under which two utilities count as tied.
TOL = 1e-9

#: Order between candidate classes at equal utility (higher wins); "other" only arises in
#: the continuous-duration extension.
PRIORITY = {"1": 0, "other": 1, "2b": 2, "2a": 3, "3": 4}


def tied(u: Any, v: Any) -> bool:
    """True when two utilities are equal up to the package-wide tolerance.

    Numbers that record the comparisons made on them (:class:`~.piecewise.Traced`, used to
    find where the equilibrium changes along a parameter) answer through their own hook, which
    records ``u - v`` and then applies this same rule to their values.
    """
    hook = getattr(u, "traced_tied", None) or getattr(v, "traced_tied", None)
    if hook is not None:
        return hook(u, v)
    if not (math.isfinite(u) and math.isfinite(v)):
        return bool(u == v)
    return abs(u - v) <= TOL * (1.0 + max(abs(u), abs(v)))


def better(u: Any, key: tuple[Any, ...], best_u: Any, best_key: tuple[Any, ...]) -> bool:
    """Is (u, key) preferred to (best_u, best_key)? Higher utility, then larger key."""
    if tied(u, best_u):
        return key > best_key
    return u > best_u


def argmax_more_edges(values: Mapping[int, Any]) -> tuple[int, Any]:
    """(m, values[m]) maximising ``values`` over edge counts m, ties to the larger m ("choose
    more edges"); (0, −inf) when empty. A scan in increasing m with :func:`better`.

    On traced numbers (:mod:`.piecewise`) the same scan runs on their values, and only each
    candidate's difference to the winner is recorded: the winner keeps winning while none of
    those changes sign, and the scan's comparisons with earlier leaders would add nothing.
    """
    hook = next((u.traced_argmax for u in values.values() if hasattr(u, "traced_argmax")), None)
    if hook is not None:
        return hook(values)
    best_m, best_u = 0, -np.inf
    for m, u in values.items():
        if best_m == 0 or better(u, (m,), best_u, (best_m,)):
            best_m, best_u = m, u
    return best_m, best_u


def tied_array(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`tied` elementwise over arrays (the same rule, the same floating-point operations)."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    with np.errstate(invalid="ignore", over="ignore"):
        finite = np.isfinite(u) & np.isfinite(v)
        close = np.abs(u - v) <= TOL * (1.0 + np.maximum(np.abs(u), np.abs(v)))
    return np.where(finite, close, u == v)


def better_array(u: np.ndarray, best_u: np.ndarray, key_greater: np.ndarray | bool) -> np.ndarray:
    """:func:`better` elementwise: ``key_greater`` is the (already compared) key order."""
    with np.errstate(invalid="ignore"):
        return np.where(tied_array(u, best_u), key_greater, np.asarray(u) > np.asarray(best_u))


def game_utilities(
    values: np.ndarray, m_a: int, d_a: Any, m_d: int, d_d: Any, beta_attack: Any, beta_defend: Any
) -> tuple[Any, Any]:
    """(U^A, U^D) of eqs. (ua) and (ud) for one attack (m_a, d_a) and recovery (m_d, d_d).

    Written once for floats, numpy arrays (one value per parameter cell) and traced numbers.
    """
    v0 = float(values[m_a, 0])
    vd = float(values[m_a, m_d])
    u_a = -v0 * (d_a - d_d) - vd * d_d - beta_attack * m_a * d_a
    u_d = v0 * (d_a - d_d) + vd * d_d - beta_defend * m_d * d_d
    return u_a, u_d


@dataclass(frozen=True)
class GameInstance:
    """Everything one game needs: λ̂_G, the maximum durations and the costs.

    Attributes
    ----------
    values : ndarray (M+1, M+1)
        The exact matrix λ̂_G(m^A, m^D).
    delta_attack, delta_defend : ndarray (M+1,)
        Δ^A(m) and Δ^D(m) of eq. (en.a) for m = 1..M (entry 0 unused).
    beta_attack, beta_defend : float
        β^A, β^D.
    gamma_defend : float
        γ^D, the defender's dwell time after the attack starts.
    """

    values: np.ndarray
    delta_attack: np.ndarray
    delta_defend: np.ndarray
    beta_attack: float
    beta_defend: float
    gamma_defend: float

    def __post_init__(self) -> None:
        v = np.asarray(self.values)
        if v.ndim != 2 or v.shape[0] != v.shape[1] or v.shape[0] < 2:
            raise InputError(f"values must be a square (M+1)x(M+1) matrix with M >= 1, got shape {v.shape}")
        m = v.shape[0] - 1
        for name, arr in (("delta_attack", self.delta_attack), ("delta_defend", self.delta_defend)):
            a = np.asarray(arr, dtype=float)
            if a.shape != (m + 1,):
                raise InputError(f"{name} must have length M+1 = {m + 1}, got shape {a.shape}")
            if np.any(~np.isfinite(a[1:])) or np.any(a[1:] <= 0):
                raise InputError(f"{name} must be finite and > 0 for m = 1..M")
        for name, x in (
            ("beta_attack", self.beta_attack),
            ("beta_defend", self.beta_defend),
            ("gamma_defend", self.gamma_defend),
        ):
            v = real_number(name, x)
            if not math.isfinite(v) or v <= 0:
                raise InputError(f"{name} must be > 0, got {x}")

    @property
    def size(self) -> int:
        return int(np.asarray(self.values).shape[0] - 1)

    @classmethod
    def from_energies(
        cls,
        values: np.ndarray,
        attacker: PlayerParams,
        defender: PlayerParams,
        energy_attack: float,
        energy_defend: float,
    ) -> GameInstance:
        """Build from the energy available at τ^A (attacker) and at τ^A + γ^D (defender)."""
        if not isinstance(attacker, PlayerParams) or not isinstance(defender, PlayerParams):
            raise TypeError("attacker and defender must be PlayerParams")
        ea, ed = real_number("energy_attack", energy_attack), real_number("energy_defend", energy_defend)
        if not (math.isfinite(ea) and 0 < ea <= 1e12):
            raise InputError(f"energy_attack must be in (0, 1e12], got {energy_attack:g}")
        if not (math.isfinite(ed) and 0 <= ed <= 1e12):
            raise InputError(f"energy_defend must be in [0, 1e12], got {energy_defend:g}")
        m = np.asarray(values).shape[0] - 1
        dd = max_durations(defender, energy_defend, m)
        if energy_defend == 0:
            dd[1:] = 1e-300  # the defender cannot act: a positive but negligible duration
        return cls(
            values=np.asarray(values, dtype=float),
            delta_attack=max_durations(attacker, energy_attack, m),
            delta_defend=dd,
            beta_attack=attacker.beta,
            beta_defend=defender.beta,
            gamma_defend=defender.gamma,
        )

    def utilities(self, m_a: int, d_a: float, m_d: int, d_d: float) -> tuple[float, float]:
        """(U^A, U^D) of eqs. (ua) and (ud)."""
        return game_utilities(self.values, m_a, d_a, m_d, d_d, self.beta_attack, self.beta_defend)


@dataclass(frozen=True)
class GameResult:
    """The equilibrium of one game.

    ``strategy`` is the combined strategy of Table III ("1", "2a", "2b", "3"; "other" only
    in the continuous-duration extension). ``case`` names the point of Theorem 3.3 that
    decided it and ``conditions`` holds the quantities it compared.
    """

    strategy: str
    m_attack: int
    attack_duration: float
    m_recover: int
    recover_duration: float
    utility_attacker: float
    utility_defender: float
    lambda_attacked: float
    lambda_recovered: float
    method: str
    case: str = ""
    conditions: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "strategy": self.strategy,
            "m_attack": self.m_attack,
            "attack_duration": self.attack_duration,
            "m_recover": self.m_recover,
            "recover_duration": self.recover_duration,
            "utility_attacker": self.utility_attacker,
            "utility_defender": self.utility_defender,
            "lambda_attacked": self.lambda_attacked,
            "lambda_recovered": self.lambda_recovered,
            "method": self.method,
            "case": self.case,
            "conditions": {
                k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in self.conditions.items()
            },
        }

    def same_outcome(self, other: GameResult) -> bool:
        """Same strategy, edge counts, durations and utilities (up to the tie tolerance)."""
        return (
            self.strategy == other.strategy
            and self.m_attack == other.m_attack
            and self.m_recover == other.m_recover
            and tied(self.attack_duration, other.attack_duration)
            and tied(self.recover_duration, other.recover_duration)
            and tied(self.utility_attacker, other.utility_attacker)
            and tied(self.utility_defender, other.utility_defender)
        )
