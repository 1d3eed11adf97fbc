"""Strategy maps: one game of a scenario over a grid of parameters (the paper's Figs. 2, 9, 10).

A sweep takes game K of a scenario — its energy state (start time t_K and the energy both
players spent in games 1..K−1, from the scenario played with its own parameters, as
``resgame game`` reads energies) — and solves that one game for every cell of a grid over one
or two parameters (:data:`~resgame_milp.game.params.AXES`): β^A, β^D, κ^p, ρ^p, γ^p, or the
maximum durations Δ^A(1), Δ^D(1) of one edge (Fig. 9). A cell changes the parameters of game K
only, not the history that led to it.

Cells are solved all at once (:mod:`~resgame_milp.game.vectorized`), by Theorem 3.3 and by
backward induction, and the two are compared cell by cell. Where the map's label (combined
strategy, m^A, m^D) differs between neighbouring cells, the exact crossing on that grid line is
found by the piecewise analysis of :mod:`~resgame_milp.game.piecewise`, and the crossings are
joined into boundary polylines (marching squares on exact points).

A truncated λ̂_G (rows m^A = 0..K) serves when those rows decide every game of the box spanned by
the parameters' ranges (:mod:`.game.truncated`); otherwise the sweep is refused, naming the K it
needs.

>>> from resgame_milp.matrix import lambda_hat_matrix
>>> from resgame_milp.scenarios import load_scenario
>>> scen = load_scenario("paper-fig1-set1")
>>> mat = lambda_hat_matrix(scen.graph, use_cache=False)
>>> res = sweep(mat, scen.attacker, scen.defender, Axis.parse("beta_a:0.35:0.95:7"))
>>> [res.strategy_name(0, i) for i in range(7)]
['2b', '2a', '2a', '1', '1', '1', '1']
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .energy import PlayerParams
from .errors import InputError
from .game.params import AXES, SYMBOLS, EnergyState, axis_key, make_grid, player_parameters
from .game.piecewise import Label, ParameterLine, Piece, PieceSearch, pieces_along
from .game.truncated import box_of, box_values
from .game.vectorized import STRATEGIES, GridResult, solve_grid_backward_induction, solve_grid_closed_form
from .matrix.result import LambdaHatMatrix

#: Largest number of grid points per axis (a 2001 × 2001 map is 4 million games).
MAX_POINTS = 2001
#: Largest game index K a sweep will play up to.
MAX_GAME = 100_000
#: At most this many grid lines per direction are searched for exact boundary crossings.
BOUNDARY_LINES = 101
#: Axes that have no effect when swept together (the first sets what the second feeds).
_NO_EFFECT = {("delta_a", "kappa_a"), ("delta_a", "gamma_a"), ("delta_d", "kappa_d")}


@dataclass(frozen=True)
class Axis:
    """One swept parameter and its grid values."""

    name: str
    values: np.ndarray

    @classmethod
    def parse(cls, text: str, option: str = "--x") -> Axis:
        """``NAME:START:STOP:NUM`` (NUM evenly spaced values, both ends included)."""
        parts = str(text).split(":")
        if len(parts) != 4:
            raise InputError(f"{option} must be NAME:START:STOP:NUM, got {text!r}")
        name, start, stop, num = parts
        name = axis_key(name)
        if name not in AXES:
            raise InputError(f"{option}: unknown parameter {name!r}; choose from {', '.join(AXES)}")
        try:
            a, b = float(start), float(stop)
        except ValueError:
            raise InputError(f"{option}: START and STOP must be numbers, got {start!r}, {stop!r}") from None
        if not (math.isfinite(a) and math.isfinite(b)):
            raise InputError(f"{option}: START and STOP must be finite, got {start}, {stop}")
        try:
            k = int(num)
        except ValueError:
            raise InputError(f"{option}: NUM must be an integer, got {num!r}") from None
        if not 1 <= k <= MAX_POINTS:
            raise InputError(f"{option}: NUM must be in 1..{MAX_POINTS}, got {k}")
        if k > 1 and a == b:
            raise InputError(f"{option}: START and STOP must differ when NUM > 1, got {a} twice")
        return cls(name, np.linspace(a, b, k))

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "symbol": SYMBOLS[self.name], "values": self.values.tolist()}


def check_axes(x: Axis, y: Axis | None) -> None:
    """The one validator for a pair of axes."""
    if y is None:
        return
    if x.name == y.name:
        raise InputError(f"--x and --y must be different parameters, got {x.name} twice")
    for a, b in _NO_EFFECT:
        if {x.name, y.name} == {a, b}:
            raise InputError(f"{b} has no effect when {a} is swept ({a} sets that player's energy directly)")


def energy_state_of(matrix: LambdaHatMatrix, attacker: PlayerParams, defender: PlayerParams, game: int) -> EnergyState:
    """Game ``game``'s energy state in the scenario played with its own parameters."""
    from .repeated import iter_games

    if not isinstance(game, int) or isinstance(game, bool) or not 1 <= game <= MAX_GAME:
        raise InputError(f"game must be an integer in 1..{MAX_GAME}, got {game!r}")
    if game == 1:
        return EnergyState()
    for rec in iter_games(matrix, attacker, defender):
        if rec.k == game:
            return EnergyState(game, rec.start, rec.spent_attacker, rec.spent_defender)
    raise AssertionError("unreachable")  # pragma: no cover - iter_games never ends


@dataclass(frozen=True)
class Boundary:
    """A polyline separating two labels of a map (points exact where they lie on grid lines)."""

    between: tuple[Label, Label]
    points: list[tuple[float, float]]

    def to_json(self) -> dict[str, Any]:
        return {"between": [b.to_json() for b in self.between], "points": [list(p) for p in self.points]}


@dataclass(frozen=True)
class SweepResult:
    """A strategy map; arrays are indexed [y][x] (one row when there is no y axis)."""

    matrix: LambdaHatMatrix
    params: Mapping[str, float]
    state: EnergyState
    x: Axis
    y: Axis | None
    result: GridResult
    valid: np.ndarray
    broken: Mapping[str, int]
    agrees: np.ndarray | None
    boundaries: list[Boundary] = field(default_factory=list)
    breakpoints: list[Piece] = field(default_factory=list)
    proposition_37: np.ndarray | None = None
    stats: Mapping[str, Any] = field(default_factory=dict)
    #: for n = 2, the continuous functions whose zero sets are Proposition 3.7's boundaries:
    #: β^A − 1, β^D − 2 and β^A − (1 − 2ξ/(Δ^A − γ^D)), per cell (NaN where they do not apply)
    proposition_37_lines: Mapping[str, np.ndarray] | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return (1 if self.y is None else self.y.values.size, self.x.values.size)

    def _grid(self, arr: np.ndarray) -> np.ndarray:
        return np.asarray(arr).reshape(self.shape)

    def codes(self) -> np.ndarray:
        """Strategy codes (index into STRATEGIES), −1 for invalid cells, shape [y][x]."""
        return np.where(self.valid.reshape(self.shape), self._grid(self.result.strategy), -1)

    def strategy_name(self, j: int, i: int) -> str | None:
        c = int(self.codes()[j, i])
        return None if c < 0 else STRATEGIES[c]

    def labels(self) -> np.ndarray:
        """(strategy code, m^A, m^D) per cell, invalid cells (−1, 0, 0): shape [y][x][3]."""
        c = self.codes()
        ma = np.where(c >= 0, self._grid(self.result.m_attack), 0)
        md = np.where(c >= 0, self._grid(self.result.m_recover), 0)
        return np.stack([c, ma, md], axis=-1)

    def to_json(self) -> dict[str, Any]:
        ok = self.valid.reshape(self.shape)

        def rows(arr: np.ndarray, kind: type) -> list[list[Any]]:
            g = self._grid(arr)
            return [[kind(g[j, i]) if ok[j, i] else None for i in range(g.shape[1])] for j in range(g.shape[0])]

        code = self._grid(self.result.strategy)
        doc: dict[str, Any] = {
            "graph": self.matrix.network.name,
            "max_attack": None if self.matrix.is_complete else self.matrix.max_attack,
            "game": self.state.game,
            "energy_state": self.state.to_json(),
            "parameters": dict(self.params),
            "x": self.x.to_json(),
            "y": self.y.to_json() if self.y is not None else None,
            "strategy": [
                [STRATEGIES[int(code[j, i])] if ok[j, i] else None for i in range(code.shape[1])]
                for j in range(code.shape[0])
            ],
            "m_attack": rows(self.result.m_attack, int),
            "m_recover": rows(self.result.m_recover, int),
            "attack_duration": rows(self.result.attack_duration, float),
            "recover_duration": rows(self.result.recover_duration, float),
            "utility_attack": rows(self.result.utility_attacker, float),
            "utility_defend": rows(self.result.utility_defender, float),
            "invalid_cells": int((~ok).sum()),
            "invalid_reasons": dict(self.broken),
            "backward_induction_agrees": None if self.agrees is None else bool(self.agrees[self.valid].all()),
            "boundaries": [b.to_json() for b in self.boundaries],
            "breakpoints": [p.to_json() for p in self.breakpoints],
        }
        if self.proposition_37 is not None:
            p37 = self.proposition_37.reshape(self.shape)
            doc["proposition_3_7"] = [
                [STRATEGIES[int(p37[j, i])] if p37[j, i] >= 0 else None for i in range(p37.shape[1])]
                for j in range(p37.shape[0])
            ]
        return doc


def _cell_parameters(base: Mapping[str, float], x: Axis, y: Axis | None) -> dict[str, Any]:
    p: dict[str, Any] = dict(base)
    if y is None:
        p[x.name] = x.values
    else:
        xx, yy = np.meshgrid(x.values, y.values)
        p[x.name] = xx
        p[y.name] = yy
    return p


def proposition_37_lines(grid: Any, valid: np.ndarray) -> dict[str, np.ndarray]:
    """Proposition 3.7's boundaries as zero sets of continuous functions of the cell (n = 2)."""
    ba, bd = grid.beta_attack, grid.beta_defend
    da, dd, gd = grid.delta_attack[:, 1], grid.delta_defend[:, 1], grid.gamma_defend
    window = da - gd
    with np.errstate(divide="ignore", invalid="ignore"):
        line = 1 - 2 * np.minimum(dd, window) / window
    attack = valid & (ba <= 1)
    return {
        "beta_a = 1": np.where(valid, ba - 1, np.nan),
        "beta_d = 2": np.where(attack, bd - 2, np.nan),
        "3 | 2b": np.where(attack & (bd <= 2) & (window > 0), ba - line, np.nan),
    }


def proposition_37_prediction(p: Mapping[str, np.ndarray], grid: Any) -> np.ndarray:
    """Proposition 3.7's strategy code per cell (n = 2), −1 where its assumption Δ^A > γ^D fails.

    1 if β^A > 1; 2a if β^A ≤ 1 and β^D > 2; 2b if 1 − 2ξ/(Δ^A − γ^D) < β^A ≤ 1 and β^D ≤ 2;
    3 if β^A ≤ 1 − 2ξ/(Δ^A − γ^D) and β^D ≤ 2, with ξ = min{Δ^D, Δ^A − γ^D} (eq. (xi)).
    """
    ba, bd = grid.beta_attack, grid.beta_defend
    da, dd, gd = grid.delta_attack[:, 1], grid.delta_defend[:, 1], grid.gamma_defend
    window = da - gd
    with np.errstate(divide="ignore", invalid="ignore"):
        line = 1 - 2 * np.minimum(dd, window) / window
    code = np.where(ba > 1, 0, np.where(bd > 2, 1, np.where(ba > line, 2, 3)))
    return np.where((ba <= 1) & (window <= 0), -1, code)


def sweep(
    matrix: LambdaHatMatrix,
    attacker: PlayerParams,
    defender: PlayerParams,
    x: Axis,
    y: Axis | None = None,
    game: int = 1,
    solver: str = "closed_form",
    check: bool = True,
    boundaries: bool = True,
    progress: bool = False,
) -> SweepResult:
    """Solve game ``game`` of the scenario for every cell of the grid (module docstring).

    Parameters
    ----------
    solver : {"closed_form", "backward_induction"}
        Which solution the map shows; with ``check`` the other one is computed too and
        compared cell by cell (``SweepResult.agrees``).
    boundaries : bool
        Also compute the exact boundary polylines (2-D) or breakpoints (1-D).
    """
    if solver not in ("closed_form", "backward_induction"):
        raise InputError(f"solver must be 'closed_form' or 'backward_induction', got {solver!r}")
    check_axes(x, y)
    state = energy_state_of(matrix, attacker, defender, game)
    base = player_parameters(attacker, defender)
    p = _cell_parameters(base, x, y)
    # a truncated matrix serves when its rows decide every game of the box (game/truncated.py);
    # the box holds the cells and every line the boundary search walks between them
    values = box_values(require_exact_rows(matrix, "sweep"), box_of(p), state, "the sweep")
    grid, valid, broken = make_grid(values, p, state)
    if not valid.any():
        rules = "; ".join(f"{rule} ({k} cells)" for rule, k in broken.items())
        raise InputError(f"every cell of the sweep breaks the model: {rules}")
    cf = solve_grid_closed_form(grid)
    bi = solve_grid_backward_induction(grid) if (check or solver == "backward_induction") else None
    shown = cf if solver == "closed_form" else bi
    agrees = cf.same_outcome(bi) if (check and bi is not None) else None
    p37 = p37_lines = None
    if matrix.size == 1:
        flat = {k: np.asarray(v, dtype=float).ravel() for k, v in p.items()}
        p37 = np.where(valid, proposition_37_prediction(flat, grid), -1)
        p37_lines = proposition_37_lines(grid, valid)
    res = SweepResult(
        matrix, base, state, x, y, shown, valid, broken, agrees, proposition_37=p37, proposition_37_lines=p37_lines
    )  # type: ignore[arg-type]
    if not boundaries or solver != "closed_form":
        return res
    stats = PieceSearch()
    if y is None:
        lo, hi = float(x.values.min()), float(x.values.max())
        pieces = pieces_along(values, base, state, x.name, lo, hi, stats) if hi > lo else []
        bps = pieces
        lines: list[Boundary] = []
    else:
        bps = []
        lines = boundary_polylines(values, base, state, x, y, res.labels(), stats, progress)
    return SweepResult(
        matrix,
        base,
        state,
        x,
        y,
        shown,  # type: ignore[arg-type]
        valid,
        broken,
        agrees,
        lines,
        bps,
        p37,
        {"traced_evaluations": stats.evaluations},
        p37_lines,
    )


def require_exact_rows(matrix: LambdaHatMatrix, what: str) -> LambdaHatMatrix:
    """``matrix`` if every row it holds is exact; otherwise an InputError that says why
    (:meth:`~resgame_milp.matrix.result.LambdaHatMatrix.values_up_to` names the status)."""
    if not matrix.rows_exact:
        try:
            matrix.values_up_to(matrix.max_attack)
        except InputError as err:
            raise InputError(f"{what} needs exact rows: {err}") from None
    return matrix


def _subsample(n: int, k: int) -> np.ndarray:
    """At most k indices of 0..n-1, evenly spread, both ends included."""
    if n <= k:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, k)).astype(int))


def _label_of(row: np.ndarray) -> Label:
    c, ma, md = (int(v) for v in row)
    return Label(None, 0, 0) if c < 0 else Label(STRATEGIES[c], ma, md)


def _crossings_on_line(
    values: np.ndarray,
    base: Mapping[str, float],
    state: EnergyState,
    along: str,
    coords: np.ndarray,
    fixed: tuple[str, float],
    labels: np.ndarray,
    stats: PieceSearch,
) -> dict[int, list[tuple[float, Label, Label]]]:
    """Exact crossings on the segments [coords[i], coords[i+1]] of one grid line whose end
    labels differ: {i: [(position, label before, label after), ...]}."""
    params = {**base, fixed[0]: fixed[1]}
    lo, hi = float(coords[0]), float(coords[-1])
    line = ParameterLine(values, params, state, along, lo, hi)  # one memo for the whole line
    out: dict[int, list[tuple[float, Label, Label]]] = {}
    for i in range(coords.size - 1):
        if (labels[i] == labels[i + 1]).all():
            continue
        lo_i, hi_i = float(coords[i]), float(coords[i + 1])
        pieces = line.pieces(lo_i, hi_i, stats)
        found = [(a.hi, a.label, b.label) for a, b in zip(pieces, pieces[1:], strict=False)]
        # a crossing within rounding of a grid point can fall just outside the segment the
        # traced game sees (one piece with the far end's label): it lies at that end
        first, last = _label_of(labels[i]), _label_of(labels[i + 1])
        if pieces and pieces[0].label != first:
            found.insert(0, (lo_i, first, pieces[0].label))
        if pieces and pieces[-1].label != last:
            found.append((hi_i, pieces[-1].label, last))
        out[i] = found
    return out


def boundary_polylines(
    values: np.ndarray,
    base: Mapping[str, float],
    state: EnergyState,
    x: Axis,
    y: Axis,
    labels: np.ndarray,
    stats: PieceSearch,
    progress: bool = False,
) -> list[Boundary]:
    """Region boundaries of a 2-D map as polylines.

    On at most :data:`BOUNDARY_LINES` grid lines per direction, every segment whose end cells
    differ gets its exact crossings (piecewise analysis along that line); inside each grid
    cell, crossings of the same pair of labels are joined (marching squares), crossings whose
    pair appears an odd number of times meet at the cell's centre (where three regions meet).
    A region narrower than a grid cell can be missed by the picture, never by ``thresholds``.
    """
    from tqdm import tqdm

    xi = _subsample(x.values.size, BOUNDARY_LINES)
    yi = _subsample(y.values.size, BOUNDARY_LINES)
    xs, ys = x.values[xi], y.values[yi]
    lab = labels[np.ix_(yi, xi)]
    if xs.size < 2 or ys.size < 2 or (xs[0] == xs[-1]) or (ys[0] == ys[-1]):
        return []
    order_x = np.argsort(xs)
    order_y = np.argsort(ys)
    xs, ys, lab = xs[order_x], ys[order_y], lab[np.ix_(order_y, order_x)]
    horiz: dict[tuple[int, int], list[tuple[float, Label, Label]]] = {}
    vert: dict[tuple[int, int], list[tuple[float, Label, Label]]] = {}
    bar = tqdm(total=ys.size + xs.size, desc="exact boundaries", unit="line", disable=not progress, file=sys.stderr)
    try:
        for j in range(ys.size):
            found = _crossings_on_line(values, base, state, x.name, xs, (y.name, float(ys[j])), lab[j], stats)
            for i, cr in found.items():
                horiz[j, i] = cr
            bar.update(1)
        for i in range(xs.size):
            found = _crossings_on_line(values, base, state, y.name, ys, (x.name, float(xs[i])), lab[:, i], stats)
            for j, cr in found.items():
                vert[j, i] = cr
            bar.update(1)
    finally:
        bar.close()
    segments: dict[frozenset, list[tuple[tuple[float, float], tuple[float, float]]]] = {}
    for j in range(ys.size - 1):
        for i in range(xs.size - 1):
            pts: dict[frozenset, list[tuple[float, float]]] = {}
            for (jj, ii), horizontal in (((j, i), True), ((j + 1, i), True), ((j, i), False), ((j, i + 1), False)):
                table = horiz if horizontal else vert
                for pos, a, b in table.get((jj, ii), []):
                    key = frozenset((a, b))
                    pt = (pos, float(ys[jj])) if horizontal else (float(xs[ii]), pos)
                    pts.setdefault(key, []).append(pt)
            centre = (0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]))
            for key, group in pts.items():
                segs = segments.setdefault(key, [])
                if len(group) % 2:
                    segs.extend((p, centre) for p in group)
                    continue
                rest = list(group)
                while rest:
                    p = rest.pop()
                    k = min(range(len(rest)), key=lambda t: (rest[t][0] - p[0]) ** 2 + (rest[t][1] - p[1]) ** 2)
                    segs.append((p, rest.pop(k)))
    out: list[Boundary] = []
    for key, segs in segments.items():
        pair = tuple(sorted(key, key=lambda lb: (lb.strategy or "", lb.m_attack, lb.m_recover)))
        if len(pair) == 1:
            continue
        for line in _chain(segs):
            out.append(Boundary(pair, line))  # type: ignore[arg-type]
    return out


def _chain(segs: Iterable[tuple[tuple[float, float], tuple[float, float]]]) -> list[list[tuple[float, float]]]:
    """Join segments that share end points into polylines."""
    ends: dict[tuple[float, float], list[int]] = {}
    seg_list = list(segs)
    for k, (a, b) in enumerate(seg_list):
        ends.setdefault(a, []).append(k)
        ends.setdefault(b, []).append(k)
    used = [False] * len(seg_list)
    lines = []
    for k in range(len(seg_list)):
        if used[k]:
            continue
        used[k] = True
        line = [seg_list[k][0], seg_list[k][1]]
        for forward in (True, False):
            while True:
                tip = line[-1] if forward else line[0]
                nxt = next((q for q in ends.get(tip, []) if not used[q]), None)
                if nxt is None:
                    break
                used[nxt] = True
                a, b = seg_list[nxt]
                other = b if a == tip else a
                if forward:
                    line.append(other)
                else:
                    line.insert(0, other)
        lines.append([(float(px), float(py)) for px, py in line])
    return lines
