"""Consensus-optimal link weights for the graphs the equilibrium leaves (beyond the paper).

During a repeated game the agents run ẋ = −L_w(t)x on a few graphs only: G between attacks,
G − E^A while the attack is unanswered and G − E^A + E^D after the recovery (one pair per game
record of :func:`~resgame_milp.simulation.simulate`). The spread decays at least as fast as
exp(−λ₂(L_w(H)) t) on a connected phase H (λ₂ = algebraic connectivity; M. Fiedler, "Algebraic
connectivity of graphs", Czech. Math. J. 23 (1973)), so weights w ≥ 0 on the links with a total
budget B that maximise the smallest λ₂ over the connected phases speed up consensus in the
worst phase. That is the semidefinite programme

    maximise s  subject to  Qᵀ L_w(H) Q ⪰ s I  for every connected phase H,  Σ_e w_e = B,  w ≥ 0,

with Q an orthonormal basis of 1^⊥ (L_w(H) = Σ_{e ∈ H} w_e b_e b_eᵀ is linear in w, and its
eigenvalues on 1^⊥ are λ₂ ≤ ... ≤ λ_n), in the spirit of S. Boyd, "Convex optimization of graph
Laplacian eigenvalues", ICM 2006. A phase that is disconnected has λ₂ = 0 whatever the weights
and is left out (reported). The default budget B = |E| makes the unit weights of the paper one
feasible point, so the optimum is never worse than them in this measure.

cvxpy (``pip install "resgame_milp[design]"``: cvxpy-base with the Clarabel interior-point
solver) states and solves it; docs/design.md says why this is the one place cvxpy is used.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import background
from .consensus import laplacian
from .errors import InputError
from .graphs import Network, pair_text


def algebraic_connectivity(n: int, edges: Sequence[tuple[int, int]], weights: Sequence[float] | None = None) -> float:
    """λ₂ of the (weighted) Laplacian, by a dense symmetric eigensolver (0 when disconnected)."""
    if n < 2:
        return 0.0
    vals = np.linalg.eigvalsh(laplacian(n, edges, weights))
    return float(max(vals[1], 0.0))


@dataclass(frozen=True)
class WeightDesign:
    """The optimum of the SDP (module docstring).

    ``weights`` follow the canonical edge order of ``network``; ``lambda2`` is the smallest λ₂ over
    ``phases`` under them, recomputed by an eigensolver (not the solver's own value), and
    ``lambda2_unit`` the same for uniform weights B/|E| (unit weights at the default budget; when
    they are optimal too, within 1e-9, they are the weights reported). ``dropped`` counts the
    disconnected phases. ``status`` is Clarabel's ("optimal" or "optimal_inaccurate", of the first
    attempt that gave weights, ``_ATTEMPTS``), or "solver_failed (...)" when every attempt failed:
    then the weights are the uniform ones, not optimised, and ``solver_value`` is None."""

    network: Network
    weights: tuple[float, ...]
    budget: float
    phases: tuple[tuple[int, ...], ...]
    lambda2: float
    lambda2_unit: float
    solver_value: float | None
    dropped: int
    status: str

    def to_json(self) -> dict[str, Any]:
        return {
            "budget": self.budget,
            "weights": {pair_text(u, v): w for (u, v), w in zip(self.network.edge_labels(), self.weights, strict=True)},
            "phases": len(self.phases),
            "dropped_disconnected_phases": self.dropped,
            "lambda2_min": self.lambda2,
            "lambda2_min_uniform_weights": self.lambda2_unit,
            "solver_value": self.solver_value,
            "status": self.status,
        }


def _require_cvxpy() -> Any:
    try:
        import cvxpy as cp
    except ImportError:
        raise InputError(
            'the weights design needs cvxpy: pip install "resgame_milp[design]" (cvxpy-base and Clarabel)'
        ) from None
    return cp


#: At most this many semidefinite entries in the SDP: Σ over the connected phases of n(n − 1)/2,
#: one (n − 1) × (n − 1) matrix inequality each. One phase of grid:10x10 (n = 100, 4,950 entries)
#: took 40 s and 1.5 GB per attempt, grid:7x7 (1,176) 2 s and 220 MB: time grows about as the
#: entries squared and memory faster than linearly, so the limit (one phase of 141 nodes, two of
#: 100) keeps a solve within minutes and a few GB on the machines we measure.
SDP_ENTRY_LIMIT = 10_000


def check_sdp_size(n: int, phases: int) -> None:
    """Refuse an SDP above SDP_ENTRY_LIMIT before any work, naming the numbers and the rule."""
    entries = phases * n * (n - 1) // 2
    if entries > SDP_ENTRY_LIMIT:
        raise InputError(
            f"the weights SDP has {phases} connected phase graph{'s' if phases != 1 else ''} on {n} nodes: "
            f"{entries:,} semidefinite entries (phases × n(n − 1)/2), above the limit {SDP_ENTRY_LIMIT:,} "
            f"(one phase of grid:10x10, 4,950 entries, takes about 40 s and 1.5 GB)"
        )


#: The SDP's attempts, in order, until one gives weights ("optimal" or "optimal_inaccurate"; the
#: reported λ₂ is the eigensolver's for those weights either way): the basis of 1^⊥ and Clarabel's
#: tolerances. The orthonormal basis (a QR factor) carries rounding noise of about 1e-17 in most
#: of its entries, and Clarabel stopped at its first iteration with a numerical error on grids
#: (grid:3x8, grid:6x6, grid:10x10; found by a fuzz of `resgame weights`); the integer basis has
#: none. The default tolerances are the last resort. Only a failure moves on: on grid:10x10 one
#: attempt took 40 s and 1.5 GB, all four 96 s and 2.9 GB, and keeping the best of all four gained
#: at most 5e-8 in the eigensolver's λ₂ on eight graphs measured (karate; 0 on grids and hypercube:4).
_ATTEMPTS = (("integer", 1e-10), ("orthonormal", 1e-10), ("integer", 1e-8), ("orthonormal", 1e-8))


def _solve_sdp(
    cp: Any, net: Network, connected: list[tuple[int, ...]], budget: float, basis: str, tolerance: float
) -> tuple[np.ndarray, str, float] | str:
    """One solve of the SDP (module docstring) on the columns of a basis B of 1^⊥: λ₂(L) ≥ s iff
    Bᵀ L B − s BᵀB ⪰ 0, since B has full column rank with range 1^⊥ and L1 = 0 (for x = Bz,
    xᵀLx ≥ s xᵀx). "orthonormal": BᵀB = I. "integer": B = [I; −1ᵀ] (the last node as the
    reference), whose products with the incidence vectors are exact small integers, and
    BᵀB = I + 11ᵀ. Returns (w, status, s), or why it failed."""
    n = net.n
    if basis == "orthonormal":  # the last n − 1 columns of a Householder-completed basis
        q, _ = np.linalg.qr(np.c_[np.ones(n), np.eye(n)[:, : n - 1]])
        frame, gram = q[:, 1:], np.eye(n - 1)
    else:
        frame = np.vstack([np.eye(n - 1), -np.ones((1, n - 1))])
        gram = frame.T @ frame
    w = cp.Variable(net.m, nonneg=True)
    s = cp.Variable()
    cons = [cp.sum(w) == budget]
    for p in connected:
        inc = np.zeros((n, len(p)))
        for j, e in enumerate(p):
            u, v = net.edges[e]
            inc[u, j], inc[v, j] = 1.0, -1.0
        proj = frame.T @ inc  # (n−1) × |p|
        lap = proj @ cp.diag(w[list(p)]) @ proj.T
        cons.append((lap + lap.T) / 2 - s * gram >> 0)
    prob = cp.Problem(cp.Maximize(s), cons)

    def solve() -> None:
        with warnings.catch_warnings():  # an inaccurate solution is reported in the status, not as a warning
            warnings.simplefilter("ignore")
            prob.solve(
                solver=cp.CLARABEL, tol_gap_abs=tolerance, tol_gap_rel=tolerance, tol_feas=tolerance, max_iter=500
            )

    # Clarabel cannot be stopped (grid:9x9: 25 s a solve; SDP_ENTRY_LIMIT bounds it). On the
    # command line it runs in a helper thread that a Ctrl-C or SIGTERM leaves behind, and the
    # process then ends hard: a normal exit with Clarabel still running made its Python binding
    # (pyo3) panic on the finalized interpreter (seen in CI). A library call waits for it.
    try:
        background.run(solve, "Clarabel")
    except cp.error.SolverError:
        return f"{basis} basis, tolerance {tolerance:g}: Clarabel failed"
    if prob.status not in ("optimal", "optimal_inaccurate") or w.value is None:
        return f"{basis} basis, tolerance {tolerance:g}: {prob.status}"
    return np.asarray(w.value, dtype=float), str(prob.status), float(s.value)


def optimal_weights(net: Network, phases: Sequence[Sequence[int]], budget: float | None = None) -> WeightDesign:
    """Solve the SDP of the module docstring for the phase graphs ``phases`` (edge-index sets of
    ``net``; G itself is always included). ``budget`` defaults to |E|.

    >>> from resgame_milp.graphs import load_graph
    >>> d = optimal_weights(load_graph("path:3"), [])  # one phase, G: both links equally
    >>> [round(w, 3) for w in d.weights], round(d.lambda2, 3)
    ([1.0, 1.0], 1.0)
    """
    from .connectivity import components

    cp = _require_cvxpy()
    b = float(net.m if budget is None else budget)
    if not (math.isfinite(b) and 0 < b <= 1e6):
        raise InputError(f"budget must be in (0, 1e6], got {budget}")
    allp = {tuple(range(net.m))}
    for p in phases:
        idx = tuple(sorted({int(e) for e in p}))
        if any(not 0 <= e < net.m for e in idx):
            raise InputError(f"phase edge indices must be in 0..{net.m - 1}")
        allp.add(idx)
    connected = []
    dropped = 0
    for p in sorted(allp, key=lambda x: (-len(x), x)):
        c, _ = components(net.n, [net.edges[e] for e in p])
        if c == 1:
            connected.append(p)
        else:
            dropped += 1
    n = net.n
    check_sdp_size(n, len(connected))

    def worst(ws: Sequence[float] | None) -> float:
        return min(
            algebraic_connectivity(n, [net.edges[e] for e in p], None if ws is None else [ws[e] for e in p])
            for p in connected
        )

    uniform = worst(None) * b / net.m  # every weight b/|E|: the paper's unit weights, scaled
    # the first attempt that gives weights (_ATTEMPTS): (λ₂ by the eigensolver, w, status, s)
    chosen: tuple[float, np.ndarray, str, float | None] | None = None
    failures: list[str] = []
    for basis, tolerance in _ATTEMPTS:
        got = _solve_sdp(cp, net, connected, b, basis, tolerance)
        if isinstance(got, str):
            failures.append(got)
            continue
        w_value, status, s_value = got
        # interior-point solutions are accurate to about 1e-8: weights that small are zeros, and
        # the rest is rescaled to the exact budget
        w_value = np.clip(w_value, 0.0, None)
        w_value[w_value < 1e-6 * b] = 0.0
        if w_value.sum() <= 0:
            failures.append(f"{basis} basis: no weights")
            continue
        w_value *= b / w_value.sum()
        value = worst(w_value.tolist())
        chosen = (value, w_value, status, s_value)
        break
    if chosen is None:
        # every attempt failed numerically: the uniform weights are still a valid design, and the
        # status says that they were not optimised (never a silent wrong optimum)
        chosen = (uniform, np.full(net.m, b / net.m), "solver_failed (" + "; ".join(failures) + ")", None)
    value, weights, status, s_value = chosen
    if uniform >= value - 1e-9 * max(1.0, abs(value)):  # uniform weights are optimal too: report them
        weights, value = np.full(net.m, b / net.m), uniform
    return WeightDesign(
        network=net,
        weights=tuple(float(x) for x in weights),
        budget=b,
        phases=tuple(connected),
        lambda2=value,
        lambda2_unit=uniform,
        solver_value=s_value,
        dropped=dropped,
        status=status,
    )


def equilibrium_phases(sim: Any) -> list[tuple[int, ...]]:
    """The phase graphs of a simulation (edge-index sets): G − E^A and G − E^A + E^D per game."""
    net = sim.matrix.network
    out = set()
    for g in sim.games:
        gone_a = set(g.attacked_edges)
        gone_d = gone_a - set(g.recovered_edges)
        out.add(tuple(e for e in range(net.m) if e not in gone_a))
        out.add(tuple(e for e in range(net.m) if e not in gone_d))
    return sorted(out)
