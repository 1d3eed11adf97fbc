"""Exact backward induction for one game (eqs. (st1), (st2)), the check on Theorem 3.3.

The defender's problem (eq. (st1)) is solved by enumeration: for every m^D = 0..m^A its
utility is linear in δ^D, so the best δ^D is 0 or its largest value
min{Δ^D(m^D), δ^A − γ^D}. The attacker's problem (eq. (st2)) is solved by enumerating m^A
and a finite set of durations δ^A:

* ``durations="paper"``: the paper's candidates {Δ^A(m^A), γ^D} (Table III), under which the
  result must coincide with :func:`~resgame_milp.game.closed_form.solve_game_closed_form`;
* ``durations="continuous"``: every δ^A ∈ [0, Δ^A(m^A)] — the attacker's utility is piecewise
  linear in δ^A between the breakpoints γ^D, γ^D + Δ^D(m^D) and the points where the
  defender's best m^D switches, so those breakpoints suffice. This is the exact game of
  Section II with continuous durations; it can beat Theorem 3.3 (``docs/paper-notes.md``).

Ties follow :mod:`resgame_milp.game.instance` (more edges; then longer durations).
"""

from __future__ import annotations

from .instance import PRIORITY, GameInstance, GameResult, better, tied


def defender_best_response(inst: GameInstance, m_a: int, d_a: float) -> tuple[int, float, float]:
    """(m^D*, δ^D*, U^D) for the attack (m_a, d_a): eq. (st1) by enumeration."""
    best_d, best_dur = 0, 0.0
    best_u = inst.utilities(m_a, d_a, 0, 0.0)[1]
    window = d_a - inst.gamma_defend
    if window > 0 and not tied(window, 0.0):
        for d in range(1, m_a + 1):
            dur = min(float(inst.delta_defend[d]), window)
            u = inst.utilities(m_a, d_a, d, dur)[1]
            if better(u, (d, dur), best_u, (best_d, best_dur)):
                best_d, best_dur, best_u = d, dur, u
    return best_d, best_dur, best_u


def _breakpoints(inst: GameInstance, m: int, mode: str) -> list[float]:
    da = float(inst.delta_attack[m])
    gd = inst.gamma_defend
    pts = {da}
    if da > gd and not tied(da, gd):
        pts.add(gd)
    if mode == "paper":
        return sorted(pts)
    v0 = float(inst.values[m, 0])
    phis = {}
    for d in range(1, m + 1):
        cap = float(inst.delta_defend[d])
        if gd + cap < da:
            pts.add(gd + cap)
        phi = float(inst.values[m, d]) - v0 - inst.beta_defend * d
        if phi > 0:
            phis[d] = (phi, cap)
    for d1, (p1, c1) in phis.items():
        for d2, (p2, c2) in phis.items():
            if d1 != d2:
                x = p1 * c1 / p2  # f_d1 capped at c1 meets f_d2 still growing
                if c1 <= x <= c2 and gd + x < da:
                    pts.add(gd + x)
    return sorted(p for p in pts if p > 0)


def _classify(inst: GameInstance, m: int, dur: float, d: int) -> str:
    da = float(inst.delta_attack[m])
    if tied(dur, da):
        return "3" if d > 0 else "2a"
    if tied(dur, inst.gamma_defend):
        return "2b"
    return "other"


def solve_game_backward_induction(inst: GameInstance, durations: str = "paper") -> GameResult:
    """Subgame perfect equilibrium by exhaustive backward induction.

    Parameters
    ----------
    durations : {"paper", "continuous"}
        The attacker's duration set (see module docstring).
    """
    if durations not in {"paper", "continuous"}:
        raise ValueError(f"durations must be 'paper' or 'continuous', got {durations!r}")
    best = (0.0, (PRIORITY["1"], 0, 0.0), (0, 0.0, 0, 0.0, 0.0, "1"))
    sup = 0.0
    for m in range(1, inst.size + 1):
        pts = _breakpoints(inst, m, durations)
        for dur in pts:
            d, ddur, ud = defender_best_response(inst, m, dur)
            ua = inst.utilities(m, dur, d, ddur)[0]
            cls = _classify(inst, m, dur, d)
            key = (PRIORITY[cls], m, dur)
            if better(ua, key, best[0], best[1]):
                best = (ua, key, (m, dur, d, ddur, ud, cls))
        if durations == "continuous":
            # one-sided limits at the breakpoints: the defender's response on each open piece
            edges = [0.0, *pts]
            for lo, hi in zip(edges, edges[1:], strict=False):
                mid = 0.5 * (lo + hi)
                d, ddur, _ = defender_best_response(inst, m, mid)
                # on the piece, δ^D = min(cap, δ^A − γ^D) is affine in δ^A
                for x in (lo, hi):
                    xd = 0.0 if d == 0 else max(0.0, min(float(inst.delta_defend[d]), x - inst.gamma_defend))
                    sup = max(sup, inst.utilities(m, x, d, xd)[0])
    ua, _, (m, dur, d, ddur, ud, cls) = best
    conditions: dict[str, float | bool] = {}
    if durations == "continuous":
        conditions["supremum_attacker"] = sup
        conditions["supremum_attained"] = bool(tied(sup, ua) or sup < ua)
    return GameResult(
        strategy=cls,
        m_attack=m,
        attack_duration=dur if m else 0.0,
        m_recover=d,
        recover_duration=ddur,
        utility_attacker=ua,
        utility_defender=ud if m else 0.0,
        lambda_attacked=float(inst.values[m, 0]),
        lambda_recovered=float(inst.values[m, d]),
        method=f"backward_induction[{durations}]",
        conditions=conditions,
    )
