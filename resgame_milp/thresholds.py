"""Exact critical costs: the β^A above which the attacker never attacks and the β^D above
which the defender never recovers, for one game of a scenario (Corollaries 3.5, 3.6 and the
remark after Fig. 10 that on real graphs the critical values lie below the bounds 1 and 2).

Two kinds of value are reported (``docs/theory.md``, "Exact critical costs", has the proofs):

* **Closed forms from λ̂_G.** Theorem 3.3 point 1 makes the attacker attack iff
  Û^{A2a*} ≥ 0, i.e. iff −λ̂_G(m,0) − β^A m ≥ 0 for some m, so

      β^A* = max_m −λ̂_G(m, 0) / m,

  for every β^D and every energy state (so it is also the supremum over β^D). It is ≤ 1
  because m removed edges leave at most m + 1 components, with equality for trees
  (Corollary 3.6's bound is tight exactly when some attack splits off m + 1 components).
  The defender's best response recovers against m^A only if φ = λ̂_G(m^A, m^D) − λ̂_G(m^A, 0)
  − β^D m^D ≥ 0 for some m^D, so no recovery is ever a best response above

      β^D_resp = max over the attacks it can answer, m^D ≤ m^A, of (λ̂_G(m^A,m^D) − λ̂_G(m^A,0)) / m^D,

  which is ≤ 2 (Corollary 3.5: one restored edge raises λ̂ by at most 2).
* **The equilibrium along the parameter**, exactly, from the piecewise structure of the
  utilities (:mod:`~resgame_milp.game.piecewise`): every interval of β^A (β^D fixed) or β^D
  (β^A fixed) with its combined strategy, and the critical value as the end of the last
  interval in which the player acts. The equilibrium critical β^D can be well below
  β^D_resp: the attacker may avoid attacks the defender would answer.

Every interval is checked against the vectorised solver at its ends and middle (``verified``).

A truncated λ̂_G (rows m^A = 0..K) serves where those rows decide every game of a line
(:mod:`.game.truncated`; :func:`critical_costs` says what changes).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .energy import PlayerParams
from .errors import InputError
from .game.params import SYMBOLS, EnergyState, available_energies, make_grid, player_parameters
from .game.piecewise import Label, Piece, PieceSearch, pieces_along
from .game.truncated import box_of, box_values, lowest_beta, tail_rate
from .game.vectorized import STRATEGIES, solve_grid_closed_form
from .matrix.result import LambdaHatMatrix
from .sweeps import energy_state_of, require_exact_rows

#: Corollary 3.6 (attacker) and Corollary 3.5 (defender).
COROLLARY_BOUND = {"beta_a": 1.0, "beta_d": 2.0}


@dataclass(frozen=True)
class LineAnalysis:
    """The equilibrium along one parameter, the others fixed."""

    name: str
    lo: float
    hi: float
    pieces: list[Piece]
    verified: bool
    evaluations: int

    def acting(self, who: str) -> list[Piece]:
        key = "m_attack" if who == "attacker" else "m_recover"
        return [p for p in self.pieces if p.label.strategy is not None and getattr(p.label, key) > 0]

    def to_json(self) -> dict[str, Any]:
        return {
            "parameter": self.name,
            "symbol": SYMBOLS[self.name],
            "from": self.lo,
            "to": self.hi,
            "pieces": [p.to_json() for p in self.pieces],
            "verified": self.verified,
            "traced_evaluations": self.evaluations,
        }


@dataclass(frozen=True)
class CriticalCost:
    """One player's critical unit cost."""

    name: str
    fixed: Mapping[str, float]
    critical: float | None
    line: LineAnalysis
    closed_form: float | None
    closed_form_entries: list[dict[str, Any]]
    corollary_bound: float
    determined_by: str
    acting_intervals: list[tuple[float, float]]
    #: where the defender's threat alone shapes the attack (Comb. Str. 2b: the attacker
    #: stops at τ^D because the defender would recover); empty for the attacker
    threat_intervals: list[tuple[float, float]] = field(default_factory=list)
    #: on a truncated matrix whose rows cannot decide the closed form: its proven range
    closed_form_range: tuple[float, float] | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "parameter": self.name,
            "symbol": SYMBOLS[self.name],
            "fixed": dict(self.fixed),
            "critical": self.critical,
            "acting_intervals": [list(a) for a in self.acting_intervals],
            "threat_intervals": [list(a) for a in self.threat_intervals],
            "closed_form": self.closed_form,
            "closed_form_range": None if self.closed_form_range is None else list(self.closed_form_range),
            "closed_form_entries": self.closed_form_entries,
            "corollary_bound": self.corollary_bound,
            "determined_by": self.determined_by,
            "line": self.line.to_json(),
        }


@dataclass(frozen=True)
class ThresholdReport:
    graph: str
    state: EnergyState
    params: Mapping[str, float]
    energy_attack: float
    energy_defend: float
    attacker: CriticalCost
    defender: CriticalCost
    extra: list[LineAnalysis] = field(default_factory=list)
    #: K for a truncated matrix (rows m^A = 0..K), None for the whole matrix
    max_attack: int | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "graph": self.graph,
            "max_attack": self.max_attack,
            "game": self.state.game,
            "energy_state": self.state.to_json(),
            "parameters": dict(self.params),
            "energy_available_attacker": self.energy_attack,
            "energy_available_defender": self.energy_defend,
            "beta_a": self.attacker.to_json(),
            "beta_d": self.defender.to_json(),
            "lines": [line.to_json() for line in self.extra],
        }


def attack_threshold(values: np.ndarray) -> tuple[float, list[int]]:
    """β^A* = max_m −λ̂_G(m,0)/m and the m attaining it (module docstring)."""
    m = np.arange(1, values.shape[0])
    ratio = -values[1:, 0] / m
    best = float(ratio.max())
    return best, [int(k) for k in m[np.isclose(ratio, best, rtol=0, atol=1e-12)]]


def response_threshold(values: np.ndarray, answerable: np.ndarray) -> tuple[float | None, list[tuple[int, int]]]:
    """β^D_resp = max over answerable m, d ≤ m of (λ̂_G(m,d) − λ̂_G(m,0))/d, and its (m, d)."""
    best, where = None, []
    for m in np.flatnonzero(answerable):
        if m == 0:
            continue
        d = np.arange(1, m + 1)
        gain = (values[m, 1 : m + 1] - values[m, 0]) / d
        k = float(gain.max())
        hits = [(int(m), int(x)) for x in d[np.isclose(gain, k, rtol=0, atol=1e-12)]]
        if best is None or k > best + 1e-12:
            best, where = k, hits
        elif abs(k - best) <= 1e-12:
            where += hits
    return best, where


def analyse_line(
    values: np.ndarray, params: Mapping[str, float], state: EnergyState, name: str, lo: float, hi: float
) -> LineAnalysis:
    """Exact pieces along ``name`` ∈ [lo, hi], each checked by the vectorised solver.

    A piece is checked at its middle and near both ends. Within about TOL/(slope) of a
    breakpoint the solver's tie rule (utilities within TOL count as equal, ties go to more
    edges) may already pick the neighbour's label, and near a critical cost every utility is
    within TOL of 0; so an end is checked at 10⁻⁶, 10⁻⁴ and 10⁻² of the piece's width inside it
    and passes when one of them shows the piece's label. The middle must always match.
    """
    stats = PieceSearch()
    pieces = pieces_along(values, params, state, name, lo, hi, stats)
    offsets = (1e-6, 1e-4, 1e-2)
    probes = []
    for q in pieces:
        w = q.hi - q.lo
        probes.append(0.5 * (q.lo + q.hi))
        probes.extend(q.lo + f * w for f in offsets)
        probes.extend(q.hi - f * w for f in offsets)
    grid, ok, _ = make_grid(values, {**params, name: np.asarray(probes)}, state)
    res = solve_grid_closed_form(grid)
    got = [
        Label(STRATEGIES[int(c)], int(a), int(d)) if v else Label(None, 0, 0)
        for c, a, d, v in zip(res.strategy, res.m_attack, res.m_recover, ok, strict=True)
    ]
    k = len(offsets)
    verified = True
    for i, q in enumerate(pieces):
        at = got[i * (2 * k + 1) : (i + 1) * (2 * k + 1)]
        middle, near_lo, near_hi = at[0], at[1 : k + 1], at[k + 1 :]
        verified &= middle == q.label and q.label in near_lo and q.label in near_hi
    return LineAnalysis(name, lo, hi, pieces, verified, stats.evaluations)


def _just_above(x: float) -> float:
    return x + 1e-9 * max(1.0, abs(x))


def _merge(intervals: list[Piece]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for p in intervals:
        if out and abs(out[-1][1] - p.lo) <= 1e-12 * (1 + abs(p.lo)):
            out[-1] = (out[-1][0], p.hi)
        else:
            out.append((p.lo, p.hi))
    return out


def _attacker_line_start(
    matrix: LambdaHatMatrix, p: Mapping[str, float], state: EnergyState, start: float, hi: float
) -> float:
    """Where the attacker's line on a truncated matrix starts: at ``start`` (just above ρ^A, or
    β^A_K when that is larger) or a little above it, so that the attacks beyond the held rows keep
    a margin above the tie tolerance (:mod:`.game.truncated`); the first of the relative steps
    0, 1e-6, 1e-4, 1e-2, 1e-1 whose box passes."""
    err: InputError | None = None
    for step in (0.0, 1e-6, 1e-4, 1e-2, 1e-1):
        lo = start * (1 + step)
        try:
            box_values(matrix, box_of({**p, "beta_a": np.array([lo, max(hi, lo)])}), state, "the attacker's line")
        except InputError as e:
            err = e
            continue
        return lo
    assert err is not None
    raise err


def critical_costs(
    matrix: LambdaHatMatrix,
    attacker: PlayerParams,
    defender: PlayerParams,
    game: int = 1,
    along: list[tuple[str, float, float]] | None = None,
) -> ThresholdReport:
    """Critical β^A and β^D for game ``game`` of a scenario (module docstring).

    On a truncated matrix (rows m^A = 0..K) every line must lie where those rows decide the game
    (:mod:`.game.truncated`): the defender's line and ``along`` at the scenario's β^A, the
    attacker's line from just above β^A_K = :func:`~.game.truncated.lowest_beta` (or ρ^A). The
    closed form max_m −λ̂_G(m,0)/m is then exact when the held rows' best rate beats every proven
    bound on the rates of larger attacks, and otherwise given as a proven range.
    """
    require_exact_rows(matrix, "thresholds")
    state = energy_state_of(matrix, attacker, defender, game)
    p = player_parameters(attacker, defender)
    e_a, e_d = available_energies(p, state)
    truncated = not matrix.is_complete
    # the defender's line runs at the scenario's β^A: its box decides whether the rows serve
    v = box_values(matrix, box_of(p), state, "thresholds (the defender's line runs at the scenario's β^A)")
    # attacker: β^A over (ρ^A, max(1, β^A*) + 1/4], on a truncated matrix from above β^A_K
    beta_star, ms = attack_threshold(v)
    beta_k = lowest_beta(matrix)
    lo_a = _just_above(p["rho_a"])
    hi_a = max(COROLLARY_BOUND["beta_a"], beta_star) + 0.25
    if truncated:
        lo_a = _attacker_line_start(matrix, p, state, max(lo_a, beta_k), hi_a)
    line_a = analyse_line(v, p, state, "beta_a", lo_a, hi_a)
    att = line_a.acting("attacker")
    crit_a = att[-1].hi if att else None
    entries_a = [{"m_attack": m, "m_recover": 0, "lambda_hat": int(v[m, 0])} for m in ms]
    # attacks larger than the held rows have rates at most tail_rate: the closed form is the held
    # rows' best rate when that is no smaller, else it lies in [held best, tail_rate]
    cf_range = None
    top_rate = tail_rate(matrix)
    if truncated and beta_star < top_rate:
        cf_range = (max(beta_star, p["rho_a"]), top_rate)
    if truncated and crit_a is None and cf_range is None and beta_star > p["rho_a"]:
        # Theorem 3.3 point 1: the attacker attacks iff β^A ≤ max_m −λ̂_G(m,0)/m, which the held
        # rows decide here; it lies at or just below the line's start
        crit_a = beta_star
    if crit_a is None and cf_range is not None:
        how_a = (
            f"never attacks for β^A > {lo_a:.10g}; below that the held rows m^A <= {matrix.max_attack} cannot tell "
            f"(attacks of more edges may pay up to β^A = {top_rate:.6g}): the critical β^A lies in "
            f"[{cf_range[0]:.6g}, {cf_range[1]:.6g}]"
        )
    elif crit_a is None:
        how_a = (
            f"never attacks for β^A > ρ^A = {p['rho_a']:g}: the best rate −λ̂_G(m,0)/m is {beta_star:.6g} (m = {ms[0]})"
        )
    else:
        how_a = (
            f"Û^A2a(m) = (−λ̂_G(m,0) − β^A m) Δ^A(m) turns negative for every m: β^A* = −λ̂_G({ms[-1]},0)/{ms[-1]}"
            f" = {-int(v[ms[-1], 0])}/{ms[-1]} (Theorem 3.3 point 1; the same for every β^D)"
        )
    crit_att = CriticalCost(
        "beta_a",
        {"beta_d": p["beta_d"]},
        crit_a,
        line_a,
        beta_star if (beta_star > p["rho_a"] and cf_range is None) else None,
        entries_a,
        COROLLARY_BOUND["beta_a"],
        how_a,
        _merge(att),
        closed_form_range=cf_range,
    )
    # defender: β^D over (ρ^D, max(2, β^D_resp) + 1/2]
    size = v.shape[0] - 1
    grid, _, _ = make_grid(v, p, state)
    answerable = np.zeros(size + 1, dtype=bool)
    answerable[1:] = grid.delta_attack[0, 1:] > grid.gamma_defend[0]
    resp, where = response_threshold(v, answerable)
    lo_d = _just_above(p["rho_d"])
    hi_d = max(COROLLARY_BOUND["beta_d"], resp or 0.0) + 0.5
    line_d = analyse_line(v, p, state, "beta_d", lo_d, hi_d)
    rec = line_d.acting("defender")
    crit_d = rec[-1].hi if rec else None
    entries_d = [
        {"m_attack": m, "m_recover": d, "lambda_hat": int(v[m, d]), "lambda_hat_attacked": int(v[m, 0])}
        for m, d in where
    ]
    if crit_d is None:
        how_d = "the defender never recovers in equilibrium on this line"
        if resp is None:
            how_d += " (no attack lasts beyond γ^D, so it never can)"
    else:
        last = rec[-1].label
        gain = (v[last.m_attack, last.m_recover] - v[last.m_attack, 0]) / last.m_recover
        after = next((q.label for q in line_d.pieces if q.lo >= crit_d - 1e-12), None)
        if abs(gain - crit_d) <= 1e-9 * (1 + abs(gain)):
            how_d = (
                f"the defender's gain φ = λ̂_G({last.m_attack},{last.m_recover}) − λ̂_G({last.m_attack},0) − "
                f"{last.m_recover} β^D reaches 0: β^D = ({int(v[last.m_attack, last.m_recover])} − "
                f"({int(v[last.m_attack, 0])}))/{last.m_recover}"
            )
        else:
            how_d = (
                f"the attacker's best reply changes from {last} to {after}: it stops making the attacks "
                "the defender would answer"
            )
    crit_def = CriticalCost(
        "beta_d",
        {"beta_a": p["beta_a"]},
        crit_d,
        line_d,
        resp,
        entries_d,
        COROLLARY_BOUND["beta_d"],
        how_d,
        _merge(rec),
        _merge([q for q in line_d.pieces if q.label.strategy == "2b"]),
    )
    extra = []
    for name, lo, hi in along or []:
        if truncated:
            box_values(matrix, box_of({**p, name: np.array([lo, hi])}), state, f"the line along {name}")
        extra.append(analyse_line(v, p, state, name, lo, hi))
    return ThresholdReport(
        matrix.network.name,
        state,
        p,
        float(e_a),
        float(e_d),
        crit_att,
        crit_def,
        extra,
        None if not truncated else matrix.max_attack,
    )
