"""λ̂_G when some edges cannot be attacked (``harden --protect``; docs/theory.md, "Protected edges").

With a protected set P the minimum of eq. (lam) runs over attacks A ⊆ E \\ P only. Every fact the
level scheme uses still holds with that restriction (the proofs in docs/theory.md only ever
remove edges from an attack or pick the attack's own edges), except the shortcuts that read
an attack off a minimum cut: α_t(1) = λ − t (F1), pendant peeling, the k-cut dynamic programme and
graph automorphisms all assume that every edge can be attacked. This engine therefore solves
each level by plain row generation on the covering MILP of F6 with the protected columns fixed
to zero:

    α_t^P(τ) = min Σ y_e  s.t.  y(S) ≥ τ for every (t+1)-certificate S,  y_e = 0 on P,

exact separation by :func:`.levels.exact_restore` (ρ_t of the master's attack, with the
certificate it leaves as the new row), except level 0 when the frontier DP applies to the
contracted multigraph G/P (:func:`column0_contracted`). A level ends at τ_max = ρ_t(E \\ P), the most
restorations an attack of every free edge forces: beyond it no attack exists (α = ∞). It is
meant for the graphs ``harden`` evaluates (tens of edges); the unprotected engine
(:func:`.milp_matrix`) stays the fast path when P is empty.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ...graphs import Network
from ..result import OPTIMAL, LambdaHatMatrix
from .graphops import EdgeGraph
from .highs import INFEASIBLE, CoverMaster
from .levels import _remaining, exact_restore, fill_column0, local_candidate, local_seed, minimalise, new_level_state
from .options import DEFAULT, EngineOptions
from .symmetry import OrbitPool


def column0_contracted(eg: EdgeGraph, shield: np.ndarray, state: dict[str, Any]) -> bool:
    """Level 0 with protected edges by the frontier DP on G/P (docs/theory.md, "Protected edges"):
    an attack avoiding P leaves k components iff it contains every edge between the parts of a
    partition into k parts that no protected edge crosses, i.e. a k-way cut of the multigraph G/P
    (protected edges contracted, parallel edges kept, loops dropped). False when the DP does not
    apply (too wide); the caller then uses row generation."""
    from ...graphs import Network
    from .column0_dp import column0_by_dp
    from .graphops import UnionFind

    uf = UnionFind(eg.n)
    for e in np.flatnonzero(shield):
        uf.union(int(eg.u[e]), int(eg.v[e]))
    roots = sorted({uf.find(v) for v in range(eg.n)})
    comp = {r: i for i, r in enumerate(roots)}
    cu = [comp[uf.find(int(x))] for x in eg.u]
    cv = [comp[uf.find(int(x))] for x in eg.v]
    keep = [e for e in range(eg.m) if not shield[e] and cu[e] != cv[e]]
    if len(roots) == 1:  # P connects G: no attack disconnects it
        state["alpha"], state["attack"], state["restore"], state["done"] = [], [], [], True
        return True
    # a Network built directly, not through as_network: G/P has parallel edges, which the DP
    # handles one by one (each is cut or kept), and as_network would reject
    multi = Network(labels=tuple(range(len(roots))), edges=tuple((min(cu[e], cv[e]), max(cu[e], cv[e])) for e in keep))
    found = column0_by_dp(EdgeGraph(multi))
    if found is None:
        return False
    cuts = []
    for cut in found[1]:  # back from G/P's edges to G's
        amask = np.zeros(eg.m, dtype=bool)
        amask[[keep[i] for i in np.flatnonzero(cut)]] = True
        cuts.append(amask)
    fill_column0(eg, state, cuts, "dp-contracted")
    return True


#: parent_staircase of recent base matrices: a hardening search asks for the same base's
#: staircases once per candidate (the base is kept here so that its id is not reused).
_PARENT_CACHE: dict[tuple[int, int], tuple[LambdaHatMatrix, list[tuple[int, tuple[int, ...] | None]]]] = {}


def parent_staircase(base: LambdaHatMatrix, t: int) -> list[tuple[int, tuple[int, ...] | None]]:
    """(α_t(τ), a witness attack) for τ = 1, 2, ... of the unprotected graph, read off its exact
    matrix (F6): D_t(a) = max{d : v(a, d) ≤ t}, α_t(τ) = min{a : D_t(a) ≥ τ − 1}, and the witness
    attack of entry (α_t(τ), τ − 1), whose value is ≤ t, forces at least τ restorations."""
    hit = _PARENT_CACHE.get((id(base), t))
    if hit is not None and hit[0] is base:
        return hit[1]
    if len(_PARENT_CACHE) >= 64:
        _PARENT_CACHE.pop(next(iter(_PARENT_CACHE)))
    out = _parent_staircase(base, t)
    _PARENT_CACHE[(id(base), t)] = (base, out)
    return out


def _parent_staircase(base: LambdaHatMatrix, t: int) -> list[tuple[int, tuple[int, ...] | None]]:
    v = base.values
    rows = v.shape[0]
    out: list[tuple[int, tuple[int, ...] | None]] = []
    tau = 1
    for a in range(rows):
        ok = np.flatnonzero(v[a, : a + 1] <= t)
        d_t = int(ok.max()) if ok.size else -1
        while d_t >= tau - 1:
            w = base.witness(a, tau - 1)
            out.append((a, None if w is None else tuple(w[0])))
            tau += 1
    return out


def solve_protected_level(
    eg: EdgeGraph,
    t: int,
    shield: np.ndarray,
    state: dict[str, Any],
    deadline: float | None,
    parent: list[tuple[int, tuple[int, ...] | None]] | None = None,
    perms: np.ndarray | None = None,
    local_steps: int = DEFAULT.local_steps,
) -> None:
    """Level t with the edges in ``shield`` unattackable (mutates ``state``, the format of
    :func:`.levels.new_level_state`; "pending" keeps a proven lower bound when time runs out).

    ``parent`` is the unprotected graph's staircase (:func:`parent_staircase`): α_t^P(τ) ≥ α_t(τ)
    (fewer attacks to choose from), with equality when the parent's witness avoids P (it is still
    an attack; docs/theory.md, "Hardening bounds", H1), so such targets need no solve, and the others
    start from that lower bound. ``perms`` (automorphisms of G as edge permutations) lets the
    parent's witness be replaced by an image that avoids P."""
    k = t + 1
    stats = state["stats"]
    t0 = time.perf_counter()
    if k > 1 and not state["cuts"]:
        state["cuts"] = [[v] for v in range(eg.n)]
    if t == 0 and column0_contracted(eg, shield, state):
        stats["seconds"] = stats.get("seconds", 0.0) + time.perf_counter() - t0
        return
    free = ~shield
    status, tau_max, _, _ = exact_restore(eg, free, k, state["cuts"], deadline, stats)
    if status != OPTIMAL:
        return
    master = CoverMaster(eg.m)
    master.set_fixings(np.zeros(0, dtype=np.int64), np.flatnonzero(shield))
    rows = OrbitPool(np.arange(eg.m)[None, :], eg.m)  # the pooled rows as a 0/1 matrix, for the local search
    for cert in state["pool"]:
        rows.add(np.asarray(cert, dtype=np.int32))
    try:
        while len(state["alpha"]) < tau_max:
            tau = len(state["alpha"]) + 1
            lb = max(tau, state["alpha"][-1] + 1 if state["alpha"] else 0)  # ρ_t(A) ≤ |A|; α strictly increasing
            if parent is not None and tau <= len(parent):
                size, att0 = parent[tau - 1]
                lb = max(lb, size)
                if att0 is not None and perms is not None and len(att0) == lb:
                    # an automorphism maps an optimal attack to an optimal attack: take an image
                    # that avoids P, if there is one
                    images = perms[:, list(att0)]
                    clear = np.flatnonzero(~shield[images].any(axis=1))
                    att0 = tuple(int(e) for e in images[clear[0]]) if clear.size else None
                if att0 is not None and not shield[list(att0)].any() and len(att0) == lb:
                    amask = np.zeros(eg.m, dtype=bool)
                    amask[list(att0)] = True
                    status, rho, rmask, _ = exact_restore(eg, amask, k, state["cuts"], deadline, stats)
                    if status != OPTIMAL:
                        state["pending"] = {"tau": tau, "lower": lb}
                        return
                    if rho >= tau:  # the parent's attack is allowed and meets the lower bound
                        state["alpha"], state["attack"], state["restore"] = (
                            [*state["alpha"], lb],
                            [*state["attack"], sorted(att0)],
                            [*state["restore"], np.flatnonzero(rmask).tolist()],
                        )
                        state["pending"] = None
                        stats["reused"] = stats.get("reused", 0) + 1
                        continue
            master.set_targets(tau, lb)
            last: np.ndarray | None = None  # the last candidate that failed, and local misses on lb
            misses = 0
            while True:
                rem = _remaining(deadline)
                if rem is not None and rem <= 0:
                    state["pending"] = {"tau": tau, "lower": lb}
                    return
                attacked = None
                if local_steps and misses < 2:
                    # lb is proven, so lb free edges meeting every pooled row are an optimal
                    # master solution (levels.local_candidate); checked exactly below
                    inc = rows.incidence()
                    seed = local_seed(k, tau, lb)
                    attacked = local_candidate(inc, tau, lb, last, local_steps, seed, allowed=free, deadline=deadline)
                    misses += attacked is None
                    stats["local"] = stats.get("local", 0) + (attacked is not None)
                if attacked is None:
                    sol = master.solve(True, rem)
                    stats["master"] += 1
                    if sol.status == INFEASIBLE:  # cannot happen for τ ≤ τ_max: a bug, never a silent value
                        raise RuntimeError(
                            f"protected level {t}: no attack forces {tau} restorations, but τ_max = {tau_max}"
                        )
                    if sol.status != OPTIMAL:
                        bound = sol.bound if math.isfinite(sol.bound) else lb
                        state["pending"] = {"tau": tau, "lower": max(lb, math.ceil(bound - 1e-6))}
                        return
                    attacked = (sol.x > 0.5) & free
                    if int(attacked.sum()) > lb:  # the master's optimum is a proven lower bound
                        lb = int(attacked.sum())
                    misses = 0
                status, rho, rmask, _ = exact_restore(eg, attacked, k, state["cuts"], deadline, stats)
                stats["separations"] += 1
                if status != OPTIMAL:
                    state["pending"] = {"tau": tau, "lower": lb}
                    return
                if rho >= tau:  # of lb edges, and lb is proven: α_t^P(τ)
                    att = np.flatnonzero(attacked).tolist()
                    state["alpha"], state["attack"], state["restore"] = (
                        [*state["alpha"], len(att)],
                        [*state["attack"], att],
                        [*state["restore"], np.flatnonzero(rmask).tolist()],
                    )
                    state["pending"] = None
                    break
                # (E \ A) ∪ R is a k-certificate meeting A in ρ < τ edges: a violated row
                cert = np.flatnonzero(minimalise(eg, ~attacked | rmask, k, attacked)).astype(np.int32)
                state["pool"].append(cert.tolist())
                master.add([cert])
                rows.add(cert)
                last = attacked
        state["done"] = True
    finally:
        stats["seconds"] = stats.get("seconds", 0.0) + time.perf_counter() - t0


def protected_matrix(
    net: Network,
    protected: tuple[int, ...],
    time_limit: float | None = None,
    base: LambdaHatMatrix | None = None,
    options: EngineOptions = DEFAULT,
) -> LambdaHatMatrix:
    """Exact λ̂_G with the edges ``protected`` unattackable, rows m^A = 0..|E| − |P|, witnesses
    for every exact entry (their attacks avoid P); bounds otherwise, with the status of
    ``milp.open_status`` ("time_limit" under a time limit).
    Of ``options`` only ``local_steps`` applies here."""
    from . import assemble

    t0 = time.perf_counter()
    deadline = None if time_limit is None else time.time() + time_limit
    eg = EdgeGraph(net)
    lam = eg.edge_connectivity()
    m = net.m
    shield = np.zeros(m, dtype=bool)
    shield[list(protected)] = True
    top = int(m - shield.sum())
    states = []
    use_base = base is not None and base.is_exact and base.network.edges == net.edges and not base.protected
    perms = None
    if use_base and lam > 1:
        from .symmetry import edge_automorphisms

        perms = edge_automorphisms(net)
    for t in range(lam):
        st = new_level_state(t)
        parent = parent_staircase(base, t) if use_base and t > 0 else None  # level 0: the DP is faster
        solve_protected_level(eg, t, shield, st, deadline, parent, perms, options.local_steps)
        states.append(st)
    lower, upper, status, table, _, skipped = assemble(net, states, lam, top + 1, deadline, avoid=set(protected))
    stats = {
        "seconds": time.perf_counter() - t0,
        "lambda": lam,
        "levels": [
            {
                "alpha": list(st["alpha"]),
                "done": st["done"],
                "master": st["stats"]["master"],
                "local": st["stats"].get("local", 0),
                "reused": st["stats"].get("reused", 0),
            }
            for st in states
        ],
        "protected": len(set(protected)),
        "exact_without_witness": skipped,
    }
    return LambdaHatMatrix(
        network=net,
        lower=lower,
        upper=upper,
        status=status,
        witnesses=table,
        method="milp-protected",
        stats=stats,
        protected=tuple(sorted(set(protected))),
    )
