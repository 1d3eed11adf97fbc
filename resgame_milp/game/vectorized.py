"""One game over a whole grid of parameters at once: Theorem 3.3 and backward induction.

Every cell of the grid is one game instance (the same λ̂_G, its own Δ^A(m), Δ^D(m), β^A,
β^D, γ^D). The code follows :mod:`.closed_form` and :mod:`.backward_induction` step by step,
with numpy arrays over the cells and Python loops only over the edge counts m ≤ |E|; the tie
rule is the one of :mod:`.instance` (:func:`~.instance.tied_array`, :func:`~.instance.better_array`:
the same rule and the same floating-point operations as the scalar functions). So every
cell equals :func:`~.closed_form.solve_game_closed_form` on the same inputs, and
``tests/test_sweeps.py`` checks that on random grids and graphs, cells that tie exactly
included.

>>> import numpy as np
>>> v = np.array([[1.0, 0.0], [-1.0, 1.0]])          # n = 2, |E| = 1 (Proposition 3.7)
>>> da = np.array([[0.0, 4.0], [0.0, 4.0]])
>>> dd = np.array([[0.0, 1.0], [0.0, 1.0]])
>>> grid = GameGrid(v, da, dd, np.array([0.5, 1.2]), np.array([1.0, 1.0]), np.array([0.5, 0.5]))
>>> solve_grid_closed_form(grid).strategy_names()
['2b', '1']
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .instance import PRIORITY, better_array, game_utilities, tied_array

#: Strategy codes of the arrays below (index = code).
STRATEGIES = ("1", "2a", "2b", "3", "other")
CODE = {s: i for i, s in enumerate(STRATEGIES)}
_PRIORITY_OF_CODE = np.array([PRIORITY[s] for s in STRATEGIES])


@dataclass(frozen=True)
class GameGrid:
    """C game instances sharing one λ̂_G.

    Attributes
    ----------
    values : ndarray (M+1, M+1)
        λ̂_G(m^A, m^D), exact.
    delta_attack, delta_defend : ndarray (C, M+1)
        Δ^A(m), Δ^D(m) of eq. (en.a) per cell (column 0 unused).
    beta_attack, beta_defend, gamma_defend : ndarray (C,)
        β^A, β^D, γ^D per cell.
    """

    values: np.ndarray
    delta_attack: np.ndarray
    delta_defend: np.ndarray
    beta_attack: np.ndarray
    beta_defend: np.ndarray
    gamma_defend: np.ndarray

    def __post_init__(self) -> None:
        v = np.asarray(self.values)
        if v.ndim != 2 or v.shape[0] != v.shape[1] or v.shape[0] < 2:
            raise InputError(f"values must be a square (M+1)x(M+1) matrix with M >= 1, got shape {v.shape}")
        cells = np.asarray(self.beta_attack).shape
        if len(cells) != 1:
            raise InputError(f"beta_attack must be one value per cell (1-D), got shape {cells}")
        for name in ("delta_attack", "delta_defend"):
            if np.asarray(getattr(self, name)).shape != (cells[0], v.shape[0]):
                raise InputError(f"{name} must have shape (cells, M+1) = {(cells[0], v.shape[0])}")
        for name in ("beta_defend", "gamma_defend"):
            if np.asarray(getattr(self, name)).shape != cells:
                raise InputError(f"{name} must have one value per cell, shape {cells}")

    @property
    def size(self) -> int:
        """|E|."""
        return int(np.asarray(self.values).shape[0] - 1)

    @property
    def cells(self) -> int:
        return int(np.asarray(self.beta_attack).shape[0])


@dataclass(frozen=True)
class GridResult:
    """The equilibrium of every cell (arrays of length C); ``strategy`` holds codes into
    :data:`STRATEGIES`."""

    strategy: np.ndarray
    m_attack: np.ndarray
    attack_duration: np.ndarray
    m_recover: np.ndarray
    recover_duration: np.ndarray
    utility_attacker: np.ndarray
    utility_defender: np.ndarray

    def strategy_names(self) -> list[str]:
        return [STRATEGIES[int(c)] for c in self.strategy]

    def same_outcome(self, other: GridResult) -> np.ndarray:
        """Per cell: the :meth:`~.instance.GameResult.same_outcome` rule."""
        return (
            (self.strategy == other.strategy)
            & (self.m_attack == other.m_attack)
            & (self.m_recover == other.m_recover)
            & tied_array(self.attack_duration, other.attack_duration)
            & tied_array(self.recover_duration, other.recover_duration)
            & tied_array(self.utility_attacker, other.utility_attacker)
            & tied_array(self.utility_defender, other.utility_defender)
        )


def _take(arr: np.ndarray, col: np.ndarray) -> np.ndarray:
    """arr[c, col[c]] for every cell c."""
    return np.take_along_axis(arr, col[:, None], axis=1)[:, 0]


def _finish(grid: GameGrid, code: np.ndarray, m: np.ndarray, dur: np.ndarray, d: np.ndarray, ddur: np.ndarray):
    """Utilities of the chosen strategies (eqs. (ua), (ud)); Comb. Str. 1 scores (0, 0)."""
    v = np.asarray(grid.values, dtype=float)
    ua = np.zeros(grid.cells)
    ud = np.zeros(grid.cells)
    for a in np.unique(m):
        if a == 0:
            continue
        sel = m == a
        for dd in np.unique(d[sel]):
            s = sel & (d == dd)
            ua[s], ud[s] = game_utilities(v, int(a), dur[s], int(dd), ddur[s], grid.beta_attack[s], grid.beta_defend[s])
    return GridResult(code, m, dur, d, ddur, ua, ud)


def _defender_recovery(grid: GameGrid, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """closed_form.defender_recovery for every cell: (valid, d, ξ, Û^{D3}) for δ^A = Δ^A(m)."""
    v = np.asarray(grid.values, dtype=float)
    da = grid.delta_attack[:, m]
    window = da - grid.gamma_defend
    valid = ~((window <= 0) | tied_array(window, 0.0))
    v0 = float(v[m, 0])
    best_d = np.zeros(grid.cells, dtype=np.int64)
    best_xi = np.zeros(grid.cells)
    best_u = np.full(grid.cells, -np.inf)
    for d in range(1, m + 1):
        xi = np.minimum(grid.delta_defend[:, d], window)
        phi = float(v[m, d]) - v0 - grid.beta_defend * d
        u = phi * xi + v0 * da
        take = (best_d == 0) | better_array(u, best_u, True)  # a larger d wins ties
        best_d = np.where(take, d, best_d)
        best_xi = np.where(take, xi, best_xi)
        best_u = np.where(take, u, best_u)
    return valid, best_d, best_xi, best_u


def _argmax_m(u: dict[int, np.ndarray], allowed: dict[int, np.ndarray], cells: int) -> tuple[np.ndarray, np.ndarray]:
    """closed_form._argmax_m per cell over the m with ``allowed[m]`` (ties: more edges)."""
    best_m = np.zeros(cells, dtype=np.int64)
    best_u = np.full(cells, -np.inf)
    for m in sorted(u):
        take = allowed[m] & ((best_m == 0) | better_array(u[m], best_u, True))
        best_m = np.where(take, m, best_m)
        best_u = np.where(take, u[m], best_u)
    return best_m, best_u


def _subset(grid: GameGrid, idx: np.ndarray) -> GameGrid:
    return GameGrid(
        grid.values,
        grid.delta_attack[idx],
        grid.delta_defend[idx],
        grid.beta_attack[idx],
        grid.beta_defend[idx],
        grid.gamma_defend[idx],
    )


def _recovers(grid: GameGrid, m: int, rec: tuple[np.ndarray, ...]) -> np.ndarray:
    """closed_form._recovers: the defender's best response to m is to recover (tie: recover)."""
    valid, _, _, u = rec
    u_no = float(np.asarray(grid.values)[m, 0]) * grid.delta_attack[:, m]
    return valid & ((u > u_no) | tied_array(u, u_no))


def solve_grid_closed_form(grid: GameGrid) -> GridResult:
    """Theorem 3.3 in every cell (see :func:`~.closed_form.solve_game_closed_form`).

    Like the scalar code, a cell stops at point 1 (no attack) or point 2a (no recovery against
    m^{A2a*}) before any other defender response is computed: the responses to every m are only
    computed for the cells that reach the later points.
    """
    v = np.asarray(grid.values, dtype=float)
    size, cells = grid.size, grid.cells
    da, ba = grid.delta_attack, grid.beta_attack
    everywhere = np.ones(cells, dtype=bool)
    u2a = {m: (-float(v[m, 0]) - ba * m) * da[:, m] for m in range(1, size + 1)}
    m2a, c2a = _argmax_m(u2a, dict.fromkeys(u2a, everywhere), cells)
    with np.errstate(invalid="ignore"):
        no_attack = (c2a < 0) & ~tied_array(c2a, 0.0)
    code = np.full(cells, CODE["1"], dtype=np.int64)
    m = np.zeros(cells, dtype=np.int64)
    d = np.zeros(cells, dtype=np.int64)
    ddur = np.zeros(cells)
    # point 2a: no recovery against m^{A2a*}
    later = np.zeros(cells, dtype=bool)
    for a in np.unique(m2a[~no_attack]):
        idx = np.flatnonzero(~no_attack & (m2a == a))
        rec = _recovers(_subset(grid, idx), int(a), _defender_recovery(_subset(grid, idx), int(a)))
        code[idx[~rec]], m[idx[~rec]] = CODE["2a"], a
        later[idx[rec]] = True
    idx = np.flatnonzero(later)
    if idx.size:
        sub = _subset(grid, idx)
        c, mm, dd, xx = _later_points(sub, {k: u[idx] for k, u in u2a.items()})
        code[idx], m[idx], d[idx], ddur[idx] = c, mm, dd, xx
    dur = np.zeros(cells)
    for a in np.unique(m[m > 0]):
        sel = m == a
        dur[sel] = da[sel, a]
    s2b = code == CODE["2b"]
    dur[s2b] = grid.gamma_defend[s2b]
    return _finish(grid, code, m, dur, d, ddur)


def _later_points(grid: GameGrid, u2a: dict[int, np.ndarray]) -> tuple[np.ndarray, ...]:
    """Points 2)b), 3) and 4) of Theorem 3.3 for cells where the defender answers m^{A2a*}:
    (strategy code, m^A, m^D, δ^D) per cell."""
    v = np.asarray(grid.values, dtype=float)
    size, cells = grid.size, grid.cells
    da, gd, ba = grid.delta_attack, grid.gamma_defend, grid.beta_attack
    recovery = {m: _defender_recovery(grid, m) for m in range(1, size + 1)}
    recovers = {m: _recovers(grid, m, rec) for m, rec in recovery.items()}
    m0, c0 = _argmax_m(u2a, {m: ~recovers[m] for m in u2a}, cells)
    u2b = {m: (-float(v[m, 0]) - ba * m) * gd for m in range(1, size + 1)}
    m2b, c2b = _argmax_m(u2b, {m: (da[:, m] > gd) & ~tied_array(da[:, m], gd) for m in u2b}, cells)
    u3 = {}
    for m, (_, d, xi, _) in recovery.items():
        # eq. (hoa3) with the defender's best response m^{D3*}(m), ξ (the d differs per cell),
        # written as game_utilities writes it so that the floating-point operations match
        vd = v[m, :][d]
        u3[m] = -float(v[m, 0]) * (da[:, m] - xi) - vd * xi - ba * m * da[:, m]
    m3, c3 = _argmax_m(u3, recovers, cells)

    def geq(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        with np.errstate(invalid="ignore"):
            return (x > y) | tied_array(x, y)

    with np.errstate(invalid="ignore"):
        c0_over_c3 = (c0 > c3) & ~tied_array(c0, c3)
    three_vs_2b = geq(c3, c2b)
    code = np.full(cells, CODE["2b"], dtype=np.int64)
    m = m2b.copy()
    sel = ~three_vs_2b & geq(c0, c2b)  # 2)b)I)
    code[sel], m[sel] = CODE["2a"], m0[sel]
    sel = three_vs_2b & ~c0_over_c3  # 4)
    code[sel], m[sel] = CODE["3"], m3[sel]
    sel = three_vs_2b & c0_over_c3  # 2)b)II)
    code[sel], m[sel] = CODE["2a"], m0[sel]
    d = np.zeros(cells, dtype=np.int64)
    ddur = np.zeros(cells)
    for a in np.unique(m[code == CODE["3"]]):
        s3 = (code == CODE["3"]) & (m == a)
        _, dbest, xi, _ = recovery[int(a)]
        d[s3], ddur[s3] = dbest[s3], xi[s3]
    return code, m, d, ddur


def _defender_best_response(grid: GameGrid, m: int, d_a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """backward_induction.defender_best_response for every cell: (m^D*, δ^D*, U^D)."""
    v = np.asarray(grid.values, dtype=float)
    best_d = np.zeros(grid.cells, dtype=np.int64)
    best_dur = np.zeros(grid.cells)
    best_u = game_utilities(v, m, d_a, 0, 0.0, grid.beta_attack, grid.beta_defend)[1]
    window = d_a - grid.gamma_defend
    can = (window > 0) & ~tied_array(window, 0.0)
    for d in range(1, m + 1):
        dur = np.minimum(grid.delta_defend[:, d], window)
        u = game_utilities(v, m, d_a, d, dur, grid.beta_attack, grid.beta_defend)[1]
        take = can & better_array(u, best_u, True)  # key (d, δ^D) grows with d
        best_d = np.where(take, d, best_d)
        best_dur = np.where(take, dur, best_dur)
        best_u = np.where(take, u, best_u)
    return best_d, best_dur, best_u


def solve_grid_backward_induction(grid: GameGrid) -> GridResult:
    """Backward induction over the paper's durations {Δ^A(m), γ^D} in every cell (see
    :func:`~.backward_induction.solve_game_backward_induction` with ``durations="paper"``)."""
    v = np.asarray(grid.values, dtype=float)
    size, cells = grid.size, grid.cells
    da, gd = grid.delta_attack, grid.gamma_defend
    best_u = np.zeros(cells)
    best_p = np.full(cells, PRIORITY["1"], dtype=np.int64)
    best_m = np.zeros(cells, dtype=np.int64)
    best_dur = np.zeros(cells)
    best_d = np.zeros(cells, dtype=np.int64)
    best_ddur = np.zeros(cells)
    best_code = np.full(cells, CODE["1"], dtype=np.int64)
    for m in range(1, size + 1):
        dam = da[:, m]
        short_ok = (dam > gd) & ~tied_array(dam, gd)
        # sorted breakpoints: γ^D first (where it is one), then Δ^A(m)
        for dur, present in ((gd, short_ok), (dam, np.ones(cells, dtype=bool))):
            d, ddur, _ = _defender_best_response(grid, m, dur)
            ua = game_utilities(v, m, dur, 0, 0.0, grid.beta_attack, grid.beta_defend)[0]
            for dd in np.unique(d[present]):
                s = present & (d == dd)
                ua[s] = game_utilities(v, m, dur[s], int(dd), ddur[s], grid.beta_attack[s], grid.beta_defend[s])[0]
            code = np.where(
                tied_array(dur, dam),
                np.where(d > 0, CODE["3"], CODE["2a"]),
                np.where(tied_array(dur, gd), CODE["2b"], CODE["other"]),
            )
            prio = _PRIORITY_OF_CODE[code]
            # key (priority, m, δ^A) against the best so far; (m, δ^A) only grows in this loop
            key_greater = (prio > best_p) | ((prio == best_p) & ((m > best_m) | ((m == best_m) & (dur > best_dur))))
            take = present & better_array(ua, best_u, key_greater)
            best_u = np.where(take, ua, best_u)
            best_p = np.where(take, prio, best_p)
            best_m = np.where(take, m, best_m)
            best_dur = np.where(take, dur, best_dur)
            best_d = np.where(take, d, best_d)
            best_ddur = np.where(take, ddur, best_ddur)
            best_code = np.where(take, code, best_code)
    best_dur = np.where(best_m > 0, best_dur, 0.0)
    return _finish(grid, best_code, best_m, best_dur, best_d, best_ddur)
