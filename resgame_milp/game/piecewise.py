"""Where the equilibrium of one game changes along one parameter: exact breakpoints.

Along one parameter θ (β^A, β^D, κ^p, ρ^p, γ^p or Δ^p(1)), with everything else fixed, every
quantity Theorem 3.3 compares is a *rational function* of θ: Δ^A(m) = E^A/(β^A m − ρ^A) and
Δ^D(m) (eq. (en.a)) are, E^A and E^D are affine in κ, ρ, γ, Δ(1), and the candidate utilities
(eqs. (hoa), (hoa4), (ho3), (hoa3)) are sums and products of those with the integer entries
of λ̂_G. The closed form (:func:`~.closed_form.solve_game_closed_form`) is a decision tree over
comparisons of such quantities, so its outcome is constant on every interval on which none of
the comparisons it made changes sign.

That gives an exact algorithm (docs/theory.md, "Exact critical costs"): run the closed form
itself on :class:`Traced` numbers — floats that also carry their rational function of θ and
record every comparison made on them — at a point θ₀; the outcome is the same up to the
nearest root of a recorded difference; continue from there. The roots are found in closed form
(the numerators have degree ≤ 4, solved as polynomials), not by scanning. Because the very
code of Theorem 3.3 is traced, no comparison can be forgotten.

>>> import numpy as np
>>> from resgame_milp.game.params import EnergyState
>>> v = np.array([[1.0, 0.0], [-1.0, 1.0]])          # n = 2 (Proposition 3.7)
>>> p = dict(beta_a=0.4, kappa_a=0.5, rho_a=0.3, gamma_a=0.1, beta_d=0.6, kappa_d=1.0, rho_d=0.1, gamma_d=0.3)
>>> pieces = pieces_along(v, p, EnergyState(), "beta_a", 0.31, 1.5)
>>> [(round(q.lo, 6), round(q.hi, 6), q.label.strategy) for q in pieces]
[(0.31, 0.376069, '3'), (0.376069, 1.0, '2b'), (1.0, 1.5, '1')]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .closed_form import defender_recovery, solve_game_closed_form
from .instance import argmax_more_edges, game_utilities, tied
from .params import NO_ENERGY_DURATION, EnergyState, available_energies, model_rules

_ONE = np.ones(1)


def _pmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if a.size == 1:
        return a[0] * b
    if b.size == 1:
        return b[0] * a
    return np.convolve(a, b)


def _padd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if a.size < b.size:
        a, b = b, a
    out = a.copy()
    out[: b.size] += b
    return out


class Traced:
    """A float that is also p(θ)/q(θ) (coefficients lowest degree first) and records the
    differences of every comparison made on it into a shared list.

    Arithmetic on the value is done with the same float operations as plain code would do, so
    the traced program takes exactly the branches the float program takes at θ₀.
    """

    __slots__ = ("value", "num", "den", "log")
    __array_ufunc__ = None  # numpy scalars defer to our reflected operators

    def __init__(self, value: float, num: np.ndarray, den: np.ndarray, log: list):
        self.value = value
        self.num = num
        self.den = den
        self.log = log

    @classmethod
    def variable(cls, theta: float, log: list) -> Traced:
        return cls(float(theta), np.array([0.0, 1.0]), _ONE, log)

    # -- arithmetic --------------------------------------------------------------------
    def _lift(self, other: Any) -> tuple[float, np.ndarray, np.ndarray]:
        if isinstance(other, Traced):
            return other.value, other.num, other.den
        return other, np.array([float(other)]), _ONE

    def _new(self, value: float, num: np.ndarray, den: np.ndarray) -> Traced:
        return Traced(value, num, den, self.log)

    def _sum(self, other: Any, sign: float, value: float) -> Traced:
        _, n2, d2 = self._lift(other)
        if d2 is self.den or (d2.size == self.den.size and np.array_equal(d2, self.den)):
            return self._new(value, _padd(self.num, sign * n2), self.den)
        return self._new(value, _padd(_pmul(self.num, d2), sign * _pmul(n2, self.den)), _pmul(self.den, d2))

    def __add__(self, other: Any) -> Traced:
        return self._sum(other, 1.0, self.value + self._lift(other)[0])

    def __radd__(self, other: Any) -> Traced:
        return self._sum(other, 1.0, self._lift(other)[0] + self.value)

    def __sub__(self, other: Any) -> Traced:
        return self._sum(other, -1.0, self.value - self._lift(other)[0])

    def __rsub__(self, other: Any) -> Traced:
        neg = self._new(-self.value, -self.num, self.den)
        return neg._sum(other, 1.0, self._lift(other)[0] - self.value)

    def __neg__(self) -> Traced:
        return self._new(-self.value, -self.num, self.den)

    def __mul__(self, other: Any) -> Traced:
        v2, n2, d2 = self._lift(other)
        if not isinstance(other, Traced):
            return self._new(self.value * v2, self.num * float(other), self.den)
        return self._new(self.value * v2, _pmul(self.num, n2), _pmul(self.den, d2))

    def __rmul__(self, other: Any) -> Traced:
        v2 = self._lift(other)[0]
        return self._new(v2 * self.value, self.num * float(other), self.den)

    def __truediv__(self, other: Any) -> Traced:
        v2, n2, d2 = self._lift(other)
        if not isinstance(other, Traced):
            return self._new(self.value / v2, self.num, self.den * float(other))
        return self._new(self.value / v2, _pmul(self.num, d2), _pmul(self.den, n2))

    def __rtruediv__(self, other: Any) -> Traced:
        v2 = self._lift(other)[0]
        return self._new(v2 / self.value, float(other) * self.den, self.num)

    def __float__(self) -> float:
        return float(self.value)

    # -- comparisons (recorded) -------------------------------------------------------------
    def _record(self, other: Any) -> None:
        if not isinstance(other, Traced) and not np.isfinite(other):
            return  # against ±inf (an empty candidate set) the answer never changes
        diff = self - other
        self.log.append(diff.num)
        if diff.den.size > 1:
            self.log.append(diff.den)  # a sign change of the denominator flips the comparison too

    def _cmp(self, other: Any, op: Callable[[float, float], bool]) -> bool:
        self._record(other)
        return op(self.value, self._lift(other)[0])

    def __lt__(self, other: Any) -> bool:
        return self._cmp(other, lambda a, b: a < b)

    def __le__(self, other: Any) -> bool:
        return self._cmp(other, lambda a, b: a <= b)

    def __gt__(self, other: Any) -> bool:
        return self._cmp(other, lambda a, b: a > b)

    def __ge__(self, other: Any) -> bool:
        return self._cmp(other, lambda a, b: a >= b)

    def __eq__(self, other: Any) -> bool:  # type: ignore[override]
        return self._cmp(other, lambda a, b: a == b)

    __hash__ = None  # type: ignore[assignment]

    @staticmethod
    def traced_argmax(values: Mapping[int, Any]) -> tuple[int, Any]:
        """instance.argmax_more_edges on traced numbers: scan the values, record the winner's
        differences to every other candidate."""
        best, _ = argmax_more_edges({m: float(u) for m, u in values.items()})
        win = values[best]
        for m, u in values.items():
            if m == best:
                continue
            if isinstance(u, Traced):
                u._record(win)
            elif isinstance(win, Traced):
                win._record(u)
        return best, win

    @staticmethod
    def traced_tied(u: Any, v: Any) -> bool:
        """instance.tied on traced numbers: record u − v, decide on the values."""
        if isinstance(u, Traced):
            u._record(v)
        else:
            v._record(u)
        return tied(float(u), float(v))


class Label(NamedTuple):
    """What a piece of the parameter line shows: the combined strategy and edge counts
    (``strategy`` is None where the parameters break the model)."""

    strategy: str | None
    m_attack: int
    m_recover: int

    def to_json(self) -> dict[str, Any]:
        return {"strategy": self.strategy, "m_attack": self.m_attack, "m_recover": self.m_recover}

    def __str__(self) -> str:
        if self.strategy is None:
            return "invalid"
        return f"{self.strategy} (m^A = {self.m_attack}, m^D = {self.m_recover})"


INVALID = Label(None, 0, 0)


@dataclass
class _Game:
    """Duck-typed GameInstance (lists of durations; floats or traced numbers)."""

    values: np.ndarray
    delta_attack: list[Any]
    delta_defend: list[Any]
    beta_attack: Any
    beta_defend: Any
    gamma_defend: Any

    @property
    def size(self) -> int:
        return self.values.shape[0] - 1

    def utilities(self, m_a: int, d_a: Any, m_d: int, d_d: Any) -> tuple[Any, Any]:
        return game_utilities(self.values, m_a, d_a, m_d, d_d, self.beta_attack, self.beta_defend)


def _game_at(values: np.ndarray, p: Mapping[str, Any], state: EnergyState) -> _Game | None:
    """The game for parameters ``p`` (floats or traced numbers), or None where they break the
    model: the rules of params.validity and the durations of eq. (en.a), computed as
    GameInstance.from_energies computes them (on traced numbers every test is recorded)."""
    e_a, e_d = available_energies(p, state)
    if not all(bool(ok) for _, ok in model_rules(p, e_a, e_d)):
        return None
    size = values.shape[0] - 1
    ba, ra, bd, rd = p["beta_a"], p["rho_a"], p["beta_d"], p["rho_d"]
    da: list[Any] = [0.0] + [max(e_a, 0.0) / (ba * float(m) - ra) for m in range(1, size + 1)]
    no_energy = e_d == 0
    dd: list[Any] = [0.0] + [
        NO_ENERGY_DURATION if no_energy else max(e_d, 0.0) / (bd * float(m) - rd) for m in range(1, size + 1)
    ]
    return _Game(values, da, dd, ba, bd, p["gamma_d"])


def _roots(polys: list[np.ndarray], lo: float, hi: float) -> np.ndarray:
    """Sorted distinct real roots in (lo, hi] of the polynomials (coefficients lowest first):
    degree ≤ 2 in closed form for all of them at once, higher degrees by companion matrix."""
    uniq: dict[bytes, np.ndarray] = {}
    for c in polys:
        if c.size > 1:
            uniq.setdefault(c.tobytes(), c)
    by_size: dict[int, list[np.ndarray]] = {}
    for c in uniq.values():
        by_size.setdefault(c.size, []).append(c)
    found: list[np.ndarray] = []
    for size, group in by_size.items():
        arr = np.array(group, dtype=float)
        scale = np.max(np.abs(arr), axis=1, keepdims=True)
        arr = np.where(np.abs(arr) > 1e-13 * scale, arr, 0.0)  # float noise of cancelled terms
        if size > 3:
            for c in arr:
                nz = np.flatnonzero(c)
                if nz.size and nz[-1] >= 1:
                    found.append(_poly_roots(c[: nz[-1] + 1]))
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            if size == 3:
                a, b, cc = arr[:, 2], arr[:, 1], arr[:, 0]
                quad = a != 0
                disc = b * b - 4 * a * cc
                real = quad & (disc >= -1e-12 * (b * b + np.abs(4 * a * cc)))
                q = -0.5 * (b + np.copysign(np.sqrt(np.maximum(disc, 0.0)), b))  # stable formula
                found.append(np.where(real, q / a, np.nan))
                found.append(np.where(real & (q != 0), cc / q, np.nan))
                found.append(np.where(~quad & (b != 0), -cc / b, np.nan))
            else:
                found.append(np.where(arr[:, 1] != 0, -arr[:, 0] / arr[:, 1], np.nan))
    if not found:
        return np.zeros(0)
    allr = np.concatenate(found)
    return np.unique(allr[np.isfinite(allr) & (allr > lo) & (allr <= hi)])


def _poly_roots(c: np.ndarray) -> np.ndarray:
    """Real roots of one polynomial of degree ≥ 2 (companion matrix, Newton-polished)."""
    r = np.roots(c[::-1])
    cand = np.array([z.real for z in r if abs(z.imag) <= 1e-9 * (1 + abs(z))], dtype=float)
    poly = np.polynomial.Polynomial(c)
    deriv = poly.deriv()
    for _ in range(2):
        with np.errstate(divide="ignore", invalid="ignore"):
            step = poly(cand) / deriv(cand)
        small = np.isfinite(step) & (np.abs(step) < 1e-6 * (1 + np.abs(cand)))
        cand = np.where(small, cand - step, cand)
    return cand


class ParameterLine:
    """Theorem 3.3 along one parameter ``name`` ∈ [lo, hi], everything else fixed.

    :meth:`run` is one traced run of the closed form; :meth:`pieces` walks a sub-interval.
    Runs reuse each defender response
    (closed_form.defender_recovery for one m) over the interval where it is proven to keep
    its form: a response is traced on its own log, and its nearest events left and right of
    the point become its interval of validity. Only responses whose interval ends are traced
    again, so a run costs O(|E|) traced operations instead of O(|E|²)."""

    def __init__(self, values: np.ndarray, params: Mapping[str, float], state: EnergyState, name: str, lo, hi):
        self.values, self.params, self.state, self.name = values, params, state, name
        self.lo, self.hi = lo, hi
        self.memo: dict[int, tuple[float, float, Any]] = {}

    def run(self, theta: float) -> tuple[Label, np.ndarray]:
        """(outcome at θ, sorted event points in (lo, hi]): where some comparison this run made
        changes sign, or a reused response stops being proven."""
        self.theta = theta
        self.log: list[np.ndarray] = []
        self.events: list[float] = []
        game = _game_at(self.values, {**self.params, self.name: Traced.variable(theta, self.log)}, self.state)
        if game is None:
            return INVALID, _roots(self.log, self.lo, self.hi)
        self.float_game = _game_at(self.values, {**self.params, self.name: theta}, self.state)
        self.game = game
        game.recovery = self.recovery  # type: ignore[attr-defined]  # closed_form's hook
        res = solve_game_closed_form(game)  # type: ignore[arg-type]
        points = np.concatenate([_roots(self.log, self.lo, self.hi), np.asarray(self.events, dtype=float)])
        points = points[(points > self.lo) & (points <= self.hi)]
        return Label(res.strategy, int(res.m_attack), int(res.m_recover)), np.unique(points)

    def pieces(self, lo: float, hi: float, stats: PieceSearch | None = None) -> list[Piece]:
        """Maximal pieces of [lo, hi] ⊆ the line's interval (see :func:`pieces_along`).

        Walk from lo: a run at p proves its outcome up to its first event point; if an event
        lies between the start e and p, look again closer to e. Events are finitely many
        (roots of a finite family of rational functions), so the walk ends.
        """
        stats = stats if stats is not None else PieceSearch()
        eps = 1e-12 * (1.0 + abs(lo) + abs(hi))
        raw: list[Piece] = []
        e, guess = lo, hi
        while e < hi - eps:
            p = e + 0.5 * (guess - e)
            while True:
                label, points = self.run(p)
                stats.evaluations += 1
                points = points[points > e + eps]
                nxt = float(points[0]) if points.size else hi
                if nxt >= p or p - e <= eps:
                    break
                p = e + 0.5 * (nxt - e)  # something changes between e and p: look closer to e
            end = min(nxt, hi)
            raw.append(Piece(e, end, label))
            later = points[points > end + eps]
            guess = min(float(later[0]), hi) if later.size else hi
            e = end
        stats.pieces += len(raw)
        merged: list[Piece] = []
        for q in raw:
            if merged and merged[-1].label == q.label:
                merged[-1] = Piece(merged[-1].lo, q.hi, q.label)
            else:
                merged.append(q)
        return merged

    def _attach(self, plain: Any, forms: Any) -> Any:
        """The response at θ: values from the float run, functions from the proven trace."""
        if forms is None:
            return None
        d, (xn, xd), (un, ud) = forms
        return d, Traced(plain[1], xn, xd, self.log), Traced(plain[2], un, ud, self.log)

    def recovery(self, m: int) -> Any:
        """The defender's response to m attacked edges (closed_form.defender_recovery), its
        value from the float code at θ and its functions proven over an interval.

        The proof is a set of sign conditions (docs/theory.md, "Exact critical costs"): the
        window W = Δ^A(m) − γ^D keeps its sign; the winner d* keeps its branch of
        ξ = min(Δ^D(d*), W); and every other d stays a loser. For a loser, min(a, b) ≤ a gives
        u(d) ≤ max(φ_d a_d + C, C) with a_d the branch active at θ and C = λ̂_G(m,0)Δ^A(m), so
        "φ_d a_d + C < u(d*) and C < u(d*)" keeps it a loser whichever branch it is on. Where
        the defender does not recover (φ_{d*} ≤ 0) the proof is instead that every φ_d stays
        negative; which d is then the argmax does not matter to Theorem 3.3.
        """
        plain = defender_recovery(self.float_game, m)  # type: ignore[arg-type]
        entry = self.memo.get(m)
        if entry is not None:
            lo, hi, forms = entry
            same = (forms is None) == (plain is None) and (forms is None or forms[0] == plain[0])
            if lo < self.theta < hi and same:
                self.events += [lo, hi]
                return self._attach(plain, forms)
        sub: list[np.ndarray] = []
        g = self.game

        def own(x: Any) -> Any:
            return Traced(x.value, x.num, x.den, sub) if isinstance(x, Traced) else x

        da, gd, bd = own(g.delta_attack[m]), own(g.gamma_defend), own(g.beta_defend)
        window = da - gd
        _sign_condition(window)
        forms = None
        if plain is not None:
            v = g.values
            v0 = float(v[m, 0])
            d_star = plain[0]
            dd = {d: own(g.delta_defend[d]) for d in range(1, m + 1)}
            # ξ's branch as min(Δ^D(d), W) picks it: the first argument unless W is smaller
            active = {d: window if float(window) < float(dd[d]) else dd[d] for d in dd}
            phi = {d: float(v[m, d]) - v0 - bd * d for d in dd}
            c = v0 * da
            xi = active[d_star]
            u_star = phi[d_star] * xi + c  # as defender_recovery writes it
            _sign_condition(dd[d_star] - window)
            if float(phi[d_star]) > 0:
                _sign_condition(u_star - c)
                for d in dd:
                    if d != d_star:
                        _sign_condition(phi[d] * active[d] + c - u_star)
            else:
                for d in dd:
                    _sign_condition(phi[d])
            forms = (d_star, _form(xi), _form(u_star))
        pts = _roots(sub, self.lo, self.hi)
        eps = 1e-12 * (1.0 + abs(self.theta))
        below, above = pts[pts < self.theta - eps], pts[pts > self.theta + eps]
        lo = float(below[-1]) if below.size else self.lo
        hi = float(above[0]) if above.size else self.hi
        if np.any(np.abs(pts - self.theta) <= eps):
            lo = hi = self.theta  # θ sits on one of its events: prove nothing, reuse never
        self.memo[m] = (lo, hi, forms)
        self.events += [lo, hi]
        return self._attach(plain, forms)


def _sign_condition(x: Any) -> None:
    """Record that the proof needs x to keep its sign (a no-op on constants)."""
    if isinstance(x, Traced):
        x._record(0.0)


def _form(x: Any) -> tuple[np.ndarray, np.ndarray]:
    """(numerator, denominator) of a traced number, or of a constant."""
    if isinstance(x, Traced):
        return x.num, x.den
    return np.array([float(x)]), _ONE


def traced_label(
    values: np.ndarray, params: Mapping[str, float], state: EnergyState, name: str, theta: float
) -> tuple[Label, np.ndarray]:
    """The closed form's outcome at ``name`` = θ and the event points of that one run."""
    ev = ParameterLine(np.asarray(values, dtype=float), params, state, name, -np.inf, np.inf)
    return ev.run(theta)


@dataclass(frozen=True)
class Piece:
    """The interval (lo, hi) of the parameter on which the equilibrium is ``label``."""

    lo: float
    hi: float
    label: Label

    def to_json(self) -> dict[str, Any]:
        return {"from": self.lo, "to": self.hi, **self.label.to_json()}


@dataclass
class PieceSearch:
    """Statistics of one :func:`pieces_along` run."""

    evaluations: int = 0
    pieces: int = 0


def pieces_along(
    values: np.ndarray,
    params: Mapping[str, float],
    state: EnergyState,
    name: str,
    lo: float,
    hi: float,
    stats: PieceSearch | None = None,
) -> list[Piece]:
    """The equilibrium of Theorem 3.3 along ``name`` ∈ [lo, hi], as maximal pieces.

    Adjacent pieces have different labels; the boundaries between them are exact roots of the
    rational functions the theorem compares (module docstring). A piece's label is the outcome
    on its interior; at a boundary itself the tie rule of :mod:`.instance` decides
    (:func:`label_at`).
    """
    if not hi > lo:
        raise ValueError(f"need lo < hi, got [{lo}, {hi}]")
    line = ParameterLine(np.asarray(values, dtype=float), params, state, name, lo, hi)
    return line.pieces(lo, hi, stats)


def label_at(values: np.ndarray, params: Mapping[str, float], state: EnergyState, name: str, theta: float) -> Label:
    """The outcome exactly at θ (at a boundary the tie rule decides)."""
    return traced_label(values, params, state, name, theta)[0]
