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

from .connectivity import _adjacency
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

    The proof holds with any p ∈ (0, p̲] in place of p̲ (V(Px) ≤ (1 − p̲)V(x) ≤ (1 − p)V(x)), and a
    smaller p gives a larger bound, so p may be a proven lower bound (:func:`mixing_lower_bound`):
    on large or long graphs p̲ is far below what ``expm`` resolves (it would return 0 or a
    rounding error). ``math.inf`` when the bound is beyond double precision.
    """
    x0 = validate_consensus_inputs(n, x0, epsilon)
    v0 = spread(x0)
    if v0 <= epsilon:
        return 0.0
    log_p = mixing_lower_bound(n, edges, attacker.gamma, weights)
    gap = math.log(v0) - math.log(epsilon)  # > 0
    # k* = ⌈gap / −ln(1 − p)⌉. Since −ln(1 − p) ≥ p, ln(gap / p) ≥ ln k*, and the two agree to
    # double precision once they are large (p is tiny): decided in logs, where p may underflow
    log_k = math.log(gap) - log_p
    if log_k > 690.0:  # k* alone is beyond 1e299
        return math.inf
    k_real = gap / -math.log1p(-math.exp(log_p))
    k_star = math.ceil(k_real) if k_real < 2.0**52 else k_real
    return (attacker.beta * (attacker.gamma + gamma_defend) * k_star + attacker.kappa) / (attacker.beta - attacker.rho)


#: Above this many agents, and whenever ``expm`` gives p̲ below RELIABLE_P, Proposition 4.1 uses
#: the path bound of :func:`mixing_lower_bound` instead of a dense matrix exponential.
DENSE_BOUND_UP_TO = 2000
RELIABLE_P = 1e-6


def mixing_lower_bound(n: int, edges: Sequence[Edge], gamma: float, weights: Sequence[float] | None = None) -> float:
    """ln p with 0 < p ≤ p̲ = max_j min_i exp(−γL)_ij (Proposition 4.1), or −inf.

    ``expm`` computes P = exp(−γL) with an absolute error near 1e-16 (P is stochastic), so its p̲
    is used when it is at least RELIABLE_P (relative error ≤ 1e-10) and n ≤ DENSE_BOUND_UP_TO.
    Otherwise a proven bound in logs: with c the largest weighted degree, B = cI − L ≥ 0
    entrywise and P = e^{−γc} Σ_k γ^k B^k / k!. For i at distance d from j along edges of
    positive weight (at least w each), (B^d)_ij ≥ w^d, so P_ij ≥ e^{−γc} f(d) with
    f(d) = (γw)^d / d!. f is log-concave, so its minimum over d = 0..ecc(j) is min(1, f(ecc(j))),
    and p̲ ≥ e^{−γc} min(1, f(ecc(j))) for every j; j is the candidate of smallest eccentricity
    among a double sweep's ends and midpoints and a seeded sample (a centre gives the radius).
    (The positive-weight edges connect G: see ``simulation.check_weights``; else −inf.)
    """
    if n <= DENSE_BOUND_UP_TO:
        p_low = float(np.max(np.min(expm(-gamma * laplacian(n, edges, weights)), axis=0)))
        if p_low >= RELIABLE_P:
            return math.log(p_low)
    from scipy.sparse.csgraph import shortest_path

    w = np.ones(len(edges)) if weights is None else np.asarray(weights, dtype=float)
    arr = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    degree = np.zeros(n)
    np.add.at(degree, arr[:, 0], w)
    np.add.at(degree, arr[:, 1], w)
    keep = w > 0
    if not keep.any():
        return -math.inf
    adj = _adjacency(n, arr[keep])
    # any j gives a valid bound; the best is a centre. Candidates: a double sweep's far ends and
    # the nodes halfway between them along a shortest path, plus a seeded sample
    dist0 = shortest_path(adj, unweighted=True, indices=[0])[0]
    if not np.all(np.isfinite(dist0)):
        return -math.inf
    a = int(np.argmax(dist0))
    dist_a, pred = shortest_path(adj, unweighted=True, indices=[a], return_predecessors=True)
    b = int(np.argmax(dist_a[0]))
    path = [b]
    while path[-1] != a:
        path.append(int(pred[0, path[-1]]))
    rng = np.random.default_rng(0)
    cands = {
        path[len(path) // 2],
        path[(len(path) - 1) // 2],
        0,
        a,
        b,
        *rng.choice(n, size=min(n, 24), replace=False).tolist(),
    }
    radius = int(min(shortest_path(adj, unweighted=True, indices=sorted(cands)).max(axis=1)))
    c = float(degree.max())
    gw = gamma * float(w[keep].min())
    log_f = radius * math.log(gw) - math.lgamma(radius + 1)
    return -gamma * c + min(0.0, log_f)


def laplacian_sparse(n: int, edges: Sequence[Edge]) -> csr_matrix:
    """Sparse L (for users with large graphs)."""
    adj = _adjacency(n, edges).astype(float)
    return diags(np.asarray(adj.sum(axis=1)).ravel()) - adj
