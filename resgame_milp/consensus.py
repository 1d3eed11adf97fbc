"""Consensus under attacks (Section IV).

Agents follow ẋ_i = Σ_{j ∈ N_i(t)} (x_j − x_i) (eq. (state)), i.e. ẋ = −L(t) x with L(t)
piecewise constant over each game's intervals [t_k, τ^A), [τ^A, τ^D), [τ^D, τ̄^D), [τ̄^D, τ̄^A].
We propagate exactly with matrix exponentials (dense ``scipy.linalg.expm`` for small n,
``scipy.sparse.linalg.expm_multiply`` above ``SPARSE_FROM`` agents). The spread
V(x) = max_i x_i − min_i x_i (eq. (Vdef)) never increases, so the approximate consensus time
T*(x0) = inf{t : V(x(t)) ≤ ε} is found by root finding inside the one interval where V crosses ε.

>>> import numpy as np
>>> t = attack_free_consensus_time(4, [(0, 1), (0, 2), (1, 2), (2, 3), (0, 3)], np.array([1., 2., -1., -2.]), 0.5)
>>> round(t, 2)
1.04
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq
from scipy.sparse import csr_matrix, diags
from scipy.sparse.linalg import expm_multiply

from .energy import PlayerParams
from .errors import InputError

Edge = tuple[int, int]
SPARSE_FROM = 200


#: |x0_i| at most this; ε at least EPS_RELATIVE × max|x0_i| (a smaller spread is below what
#: double precision can decide after the matrix exponentials).
MAX_STATE = 1e12
EPS_RELATIVE = 1e-10


def validate_consensus_inputs(n: int, x0: Sequence[float], epsilon: float) -> np.ndarray:
    """The one validator for x0 and ε (types, shape, ranges)."""
    from .energy import real_number

    eps = real_number("epsilon", epsilon)
    if not math.isfinite(eps) or eps <= 0:
        raise InputError(f"epsilon must be > 0, got {epsilon}")
    if isinstance(x0, str | bytes) or not hasattr(x0, "__len__"):
        raise TypeError(f"x0 must be a sequence of numbers, got {type(x0).__name__}")
    vals = [real_number(f"x0[{i}]", v) for i, v in enumerate(np.asarray(x0, dtype=object).ravel().tolist())]
    if len(vals) != n or np.ndim(x0) != 1:
        raise InputError(f"x0 must have one value per agent (n = {n}), got {len(vals)} values")
    x = np.asarray(vals, dtype=float)
    if not np.all(np.isfinite(x)):
        raise InputError("x0 must be finite")
    big = np.flatnonzero(np.abs(x) > MAX_STATE)
    if big.size:
        raise InputError(f"x0[{int(big[0])}] must be within ±{MAX_STATE:g}, got {x[big[0]]:g}")
    floor = EPS_RELATIVE * float(np.max(np.abs(x)))
    if spread(x) > eps and eps < floor:
        raise InputError(
            f"epsilon must be at least {EPS_RELATIVE:g} × max|x0_i| = {floor:g} (double precision cannot decide a smaller spread), got {eps:g}"
        )
    return x


def laplacian(n: int, edges: Sequence[Edge], weights: Sequence[float] | None = None) -> np.ndarray:
    """Graph Laplacian L = D − A (dense); with ``weights`` (one per edge, ≥ 0) the weighted
    Laplacian Σ_e w_e (1_u − 1_v)(1_u − 1_v)ᵀ of ẋ_i = Σ_j w_ij (x_j − x_i)."""
    lap = np.zeros((n, n))
    for i, (u, v) in enumerate(edges):
        w = 1.0 if weights is None else float(weights[i])
        lap[u, v] -= w
        lap[v, u] -= w
        lap[u, u] += w
        lap[v, v] += w
    return lap


def spread(x: np.ndarray) -> float:
    """V(x) = max_i x_i − min_i x_i (eq. (Vdef))."""
    return float(np.max(x) - np.min(x))


class Propagator:
    """x(t + s) = exp(−L s) x(t) for one fixed graph (weighted when ``weights`` is given)."""

    def __init__(self, n: int, edges: Sequence[Edge], weights: Sequence[float] | None = None):
        self.n = n
        self.lap = laplacian(n, edges, weights)
        self.sparse = n >= SPARSE_FROM
        if self.sparse:
            a = csr_matrix(self.lap)
            self.neg = -(a)
        self._cache: dict[float, np.ndarray] = {}

    def __call__(self, x: np.ndarray, s: float) -> np.ndarray:
        if s <= 0:
            return x.copy()
        if self.sparse:
            return np.asarray(expm_multiply(self.neg * s, x))
        key = round(s, 15)
        mat = self._cache.get(key)
        if mat is None:
            mat = expm(-self.lap * s)
            if len(self._cache) < 64:
                self._cache[key] = mat
        return mat @ x


def crossing_time(prop: Propagator, x: np.ndarray, duration: float, epsilon: float) -> float | None:
    """First s ∈ (0, duration] with V(exp(−L s)x) ≤ ε, or None (V is nonincreasing)."""
    if spread(x) <= epsilon:
        return 0.0
    if spread(prop(x, duration)) > epsilon:
        return None
    return float(brentq(lambda s: spread(prop(x, s)) - epsilon, 0.0, duration, xtol=1e-12, rtol=1e-12))


def attack_free_consensus_time(
    n: int, edges: Sequence[Edge], x0: np.ndarray, epsilon: float, weights: Sequence[float] | None = None
) -> float:
    """T*(x0) with no attacks (L constant)."""
    x0 = validate_consensus_inputs(n, x0, epsilon)
    prop = Propagator(n, edges, weights)
    if spread(x0) <= epsilon:
        return 0.0
    hi = 1.0
    while spread(prop(x0, hi)) > epsilon:
        hi *= 2.0
        if hi > 1e9:
            raise RuntimeError("no consensus: is the graph connected?")
    t = crossing_time(prop, x0, hi, epsilon)
    assert t is not None
    return t


def proposition_41_bound(
    n: int,
    edges: Sequence[Edge],
    x0: np.ndarray,
    epsilon: float,
    attacker: PlayerParams,
    gamma_defend: float,
    weights: Sequence[float] | None = None,
) -> float:
    """Proposition 4.1 (eq. (proposition-result)) upper bound on T*(x0).

    With P = exp(−γ^A L), p̲ = max_j min_i P_ij and
    k* = ⌈(ln ε − ln V(x0)) / ln(1 − p̲)⌉:  T* ≤ (β^A(γ^A + γ^D) k* + κ^A) / (β^A − ρ^A).
    Returns 0 when V(x0) ≤ ε (x0 already in D_ε; the proposition assumes it is not). With link
    weights L is the weighted Laplacian: the proof only uses that exp(−γ^A L) is a stochastic
    matrix applied over the attack-free γ^A of every game, which holds for any weights ≥ 0.
    """
    x0 = validate_consensus_inputs(n, x0, epsilon)
    v0 = spread(x0)
    if v0 <= epsilon:
        return 0.0
    p = expm(-attacker.gamma * laplacian(n, edges, weights))
    p_low = float(np.max(np.min(p, axis=0)))
    k_star = math.ceil((math.log(epsilon) - math.log(v0)) / math.log(1.0 - p_low))
    return (attacker.beta * (attacker.gamma + gamma_defend) * k_star + attacker.kappa) / (attacker.beta - attacker.rho)


def laplacian_sparse(n: int, edges: Sequence[Edge]) -> csr_matrix:
    """Sparse L (for users with large graphs)."""
    arr = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    adj = csr_matrix((np.ones(2 * len(arr)), (np.r_[arr[:, 0], arr[:, 1]], np.r_[arr[:, 1], arr[:, 0]])), shape=(n, n))
    return diags(np.asarray(adj.sum(axis=1)).ravel()) - adj
