"""Theorem 3.3: the subgame perfect equilibrium of one game in closed form.

The candidates of Table III are built from the simplified utilities

* Û^{A2a}(m) = (−λ̂_G(m,0) − β^A m) Δ^A(m)                          eq. (hoa)
* Û^{A2b}(m) = (−λ̂_G(m,0) − β^A m)(τ^D − τ^A), τ^D − τ^A = γ^D      eq. (hoa4)
* Û^{D3}(m, m^D) = φ ξ + λ̂_G(m,0) Δ^A(m), φ = λ̂_G(m,m^D) − λ̂_G(m,0) − β^D m^D,
  ξ = min{Δ^D(m^D), Δ^A(m) − γ^D}                                    eqs. (ho3), (xi)
* Û^{A3}(m) = −λ̂_G(m,0)(Δ^A − ξ) − λ̂_G(m,m^{D3*}) ξ − β^A m Δ^A     eq. (hoa3)
* Û^A_0 = max over 𝓜 of Û^{A2a}, 𝓜 = attack counts 1..|E| against which the defender's
  best response is not to recover (the paper's "m ∈ {0, |E|}" read as 1..|E|).

and Theorem 3.3 picks among them. Where the theorem leaves a tie open (Ĉ3 < Ĉ2b = Ĉ0) we
follow Table IV (Comb. Str. 2a). Every argmax over m breaks ties toward more edges.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .instance import GameInstance, GameResult, argmax_more_edges, better, tied

NEG = -math.inf


def defender_recovery(inst: GameInstance, m: int) -> tuple[int, float, float] | None:
    """eq. (ex4a): (m^{D3*}(m), ξ, Û^{D3}) for δ^A = Δ^A(m); None when Δ^A(m) ≤ γ^D."""
    v = inst.values
    # durations are used as given (no float()): the same code runs on traced numbers
    # (piecewise.py) to find where the equilibrium changes along a parameter
    window = inst.delta_attack[m] - inst.gamma_defend
    if window <= 0 or tied(window, 0.0):
        return None
    v0 = float(v[m, 0])
    best: tuple[int, float, float] | None = None
    for d in range(1, m + 1):
        xi = min(inst.delta_defend[d], window)
        phi = float(v[m, d]) - v0 - inst.beta_defend * d
        u = phi * xi + v0 * inst.delta_attack[m]
        if best is None or better(u, (d,), best[2], (best[0],)):
            best = (d, xi, u)
    return best


Recovery = tuple[int, float, float] | None


def _recovery_table(inst: GameInstance) -> Callable[[int], Recovery]:
    """defender_recovery(inst, m), computed at most once per m and only when asked for.

    An instance may answer itself through a ``recovery(m)`` method: the traced game of
    :mod:`.piecewise` does, to reuse a response over the parameter interval where it is proven
    to keep its form.
    """
    own = getattr(inst, "recovery", None)
    cache: dict[int, Recovery] = {}

    def get(m: int) -> Recovery:
        if m not in cache:
            cache[m] = own(m) if own is not None else defender_recovery(inst, m)
        return cache[m]

    return get


def _recovers(inst: GameInstance, m: int, rec: Recovery) -> bool:
    if rec is None:
        return False
    u_no = float(inst.values[m, 0]) * inst.delta_attack[m]
    return rec[2] > u_no or tied(rec[2], u_no)  # tie: "choose more edges" -> recover


def solve_game_closed_form(inst: GameInstance) -> GameResult:
    """The optimal combined strategy by Theorem 3.3, with the conditions that decided it."""
    v = inst.values
    size = inst.size
    da, gd, ba = inst.delta_attack, inst.gamma_defend, inst.beta_attack
    recovery = _recovery_table(inst)

    def s0(m: int) -> float:
        return -float(v[m, 0]) - ba * m

    u2a = {m: s0(m) * da[m] for m in range(1, size + 1)}
    m2a, c2a = argmax_more_edges(u2a)
    rec_m2a = recovery(m2a)
    ud3_2 = rec_m2a[2] if rec_m2a is not None else NEG
    ud2a = float(v[m2a, 0]) * da[m2a]
    conditions: dict[str, float | int | bool] = {
        "U_A2a*": c2a,
        "m_A2a*": m2a,
        "U_D3_2": ud3_2,
        "U_D2a": ud2a,
    }

    def result(strategy: str, m: int, case: str) -> GameResult:
        if strategy == "1":
            m, dur, d, ddur = 0, 0.0, 0, 0.0
        elif strategy == "2b":
            dur, d, ddur = gd, 0, 0.0
        elif strategy == "2a":
            dur, d, ddur = da[m], 0, 0.0
        else:
            rec = recovery(m)
            assert rec is not None
            dur, d, ddur = da[m], rec[0], rec[1]
        ua, ud = inst.utilities(m, dur, d, ddur) if m else (0.0, 0.0)
        return GameResult(
            strategy=strategy,
            m_attack=m,
            attack_duration=float(dur),
            m_recover=d,
            recover_duration=float(ddur),
            utility_attacker=float(ua),
            utility_defender=float(ud),
            lambda_attacked=float(v[m, 0]),
            lambda_recovered=float(v[m, d]),
            method="closed_form",
            case=case,
            conditions=conditions,
        )

    if c2a < 0 and not tied(c2a, 0.0):
        return result("1", 0, "1) U_A2a* < 0")
    if not _recovers(inst, m2a, rec_m2a):
        conditions["defender_recovers_at_m_A2a*"] = False
        return result("2a", m2a, "2)a) U_A2a* >= 0 and U_D3_2 < U_D2a")
    conditions["defender_recovers_at_m_A2a*"] = True
    recovered = {m: _recovers(inst, m, recovery(m)) for m in range(1, size + 1)}
    m0, c0 = argmax_more_edges({m: u2a[m] for m in recovered if not recovered[m]})
    feasible_2b = {m: s0(m) * gd for m in range(1, size + 1) if da[m] > gd and not tied(da[m], gd)}
    m2b, c2b = argmax_more_edges(feasible_2b)
    u3 = {}
    for m, rec in recovered.items():
        if rec:
            d, xi, _ = recovery(m)  # type: ignore[misc]
            u3[m] = inst.utilities(m, da[m], d, xi)[0]
    m3, c3 = argmax_more_edges(u3)
    conditions.update({"U_A0": c0, "m_A0": m0, "U_A2b*": c2b, "m_A2b*": m2b, "U_A3*": c3, "m_A3*": m3})

    def geq(x: float, y: float) -> bool:
        return x > y or tied(x, y)

    if geq(c3, c2b):
        if c0 > c3 and not tied(c0, c3):
            return result("2a", m0, "2)b)II) U_A3* >= U_A2b* and U_A0 > U_A3*")
        return result("3", m3, "4) U_A3* >= U_A2b* >= 0, U_D3_2 >= U_D2a, U_A0 <= U_A3*")
    if geq(c0, c2b):
        return result("2a", m0, "2)b)I) U_A3* < U_A2b* and U_A0 >= U_A2b* (Table IV)")
    return result("2b", m2b, "3) U_A2b* > U_A3* and U_A2b* > U_A0")
