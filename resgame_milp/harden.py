"""Network hardening: which K links to protect, or to add, so that the attacker gains least.

The paper measures resilience by λ̂_G (graphs with a larger generalized edge connectivity are
more resilient) but does not say how to raise it. Two design moves are searched exactly:

* **protect** K links: the attacker cannot jam them (λ̂_G with protected edges, docs/theory.md,
  "Protected edges"; :func:`~resgame_milp.matrix.protected_lambda_hat_matrix`);
* **add** K links from a candidate list (default: every non-edge).

Objectives:

* ``"profile"`` (default): the λ̂ profile, maximised lexicographically: column 0 first
  (λ̂_G(0,0), λ̂_G(1,0), ... — the attacker's best damage for each m^A), then the recovery
  columns m^D = 1, 2, ... in the same order. Every choice of one mode and K gives a matrix of the
  same shape, so the profiles compare entry by entry.
* ``"consensus"``: the consensus time T* of a scenario's repeated game played on the hardened
  network (its players, ε and x0), minimised; ties go to the better profile.

Exactness (docs/theory.md, "Hardening bounds"). Choices related by an automorphism of G have
the same matrix, so for the profile objective one choice per class is evaluated (classes from
the automorphism generators of nauty). Before a class is evaluated it gets a proven entrywise
upper bound U on its matrix from the unprotected matrix of G alone; any matrix ≤ U entrywise is
≤ U lexicographically, so a class whose U is lexicographically below the best profile found is
skipped unevaluated. Classes are visited in decreasing order of U (under a time limit the bounds
get half of it; classes it did not reach share one coarse bound and come last). When ``time_limit`` cuts the search (or a candidate's matrix is not exact in the time left)
the result is the best choice found with status "time_limit" and ``upper``: the lexicographic
maximum of the bounds still open, a proven bound on every choice's profile, never called optimal.
The consensus objective has no such bound (T* is not monotone in the graph); a cut search says so.
"""

from __future__ import annotations

import itertools
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InputError
from .graphs import Network, as_network
from .matrix.result import OPTIMAL, LambdaHatMatrix

MODES = ("protect", "add")
OBJECTIVES = ("profile", "consensus")
#: Most K-subsets of candidates a search enumerates (choose fewer candidates or a smaller K).
MAX_SUBSETS = 200_000
#: Graphs up to this many edges get their protected matrices by enumeration (the oracle), larger
#: ones by the protected MILP engine.
ENUMERATE_MAX_EDGES = 14

Pair = tuple[Any, Any]


def profile_columns(profile: Sequence[int]) -> list[list[int]]:
    """The inverse of :func:`profile_of`: column d (m^A = d..rows−1) for d = 0..rows−1, with
    rows(rows + 1)/2 = len(profile)."""
    rows = (math.isqrt(8 * len(profile) + 1) - 1) // 2
    out, i = [], 0
    for d in range(rows):
        out.append(list(profile[i : i + rows - d]))
        i += rows - d
    return out


def profile_of(values: np.ndarray) -> tuple[int, ...]:
    """The λ̂ profile of a (lower-triangular) matrix: column 0 from m^A = 0 down, then column 1
    from m^A = 1 down, and so on (the module docstring's lexicographic order)."""
    rows = values.shape[0]
    return tuple(int(values[a, d]) for d in range(rows) for a in range(d, rows))


@dataclass(frozen=True)
class Choice:
    """One evaluated design: the links (node-label pairs), its exact matrix and, for the
    consensus objective, the simulated consensus time (None = not reached)."""

    links: tuple[Pair, ...]
    matrix: LambdaHatMatrix
    consensus_time: float | None = None
    consensus_time_attack_free: float | None = None

    @property
    def profile(self) -> tuple[int, ...]:
        return profile_of(self.matrix.values)

    def column0(self) -> list[int]:
        return [int(x) for x in self.matrix.values[:, 0]]

    def to_json(self) -> dict[str, Any]:
        v = self.matrix.values
        return {
            "links": [list(p) for p in self.links],
            "lambda": int(v[0, 0]),
            "column0": self.column0(),
            "matrix": v.tolist(),
            "consensus_time": self.consensus_time,
            "consensus_time_attack_free": self.consensus_time_attack_free,
        }


@dataclass(frozen=True)
class HardenResult:
    """The outcome of :func:`harden` (module docstring).

    ``status`` is "optimal" when every class of choices was evaluated or excluded by its proven
    bound, else "time_limit"; then ``upper`` (profile objective) bounds every choice's profile
    lexicographically. ``ties`` counts the classes (profile) or choices (consensus) as good as
    ``best``; ``evaluated`` counts the choices whose matrix was finished (one cut short by the
    time limit is not counted)."""

    network: Network
    mode: str
    k: int
    objective: str
    status: str
    best: Choice | None
    baseline: Choice
    upper: tuple[int, ...] | None
    ties: int
    subsets: int
    classes: int
    evaluated: int
    pruned: int
    seconds: float
    scenario: str | None = None
    x0_rule: str | None = None
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def optimal(self) -> bool:
        return self.status == OPTIMAL

    def to_json(self) -> dict[str, Any]:
        return {
            "graph": self.network.name,
            "mode": self.mode,
            "k": self.k,
            "objective": self.objective,
            "status": self.status,
            "best": None if self.best is None else self.best.to_json(),
            "baseline": self.baseline.to_json(),
            "upper_profile": None if self.upper is None else list(self.upper),
            "ties": self.ties,
            "subsets": self.subsets,
            "classes": self.classes,
            "evaluated": self.evaluated,
            "pruned": self.pruned,
            "seconds": self.seconds,
            "scenario": self.scenario,
            "x0_rule": self.x0_rule,
        }


def _classes(subsets: list[tuple[int, ...]], items: list[tuple[int, int]], gens: list[np.ndarray]) -> list[list[int]]:
    """Subsets (of item indices) joined when a generator maps one onto the other: each class lies in
    one orbit of Aut(G), so all its members have the same matrix (a generator whose image leaves the
    candidate list joins nothing, which only makes the classes finer, never wrong)."""
    from .matrix.milp.graphops import UnionFind

    where = {s: i for i, s in enumerate(subsets)}
    item_of = {p: i for i, p in enumerate(items)}
    uf = UnionFind(len(subsets))
    maps = []
    for g in gens:
        img = []
        for u, v in items:
            a, b = int(g[u]), int(g[v])
            img.append(item_of.get((min(a, b), max(a, b)), -1))
        maps.append(img)
    for i, s in enumerate(subsets):
        for img in maps:
            t = tuple(sorted(img[x] for x in s))
            if t and t[0] < 0:
                continue
            j = where.get(t)
            if j is not None:
                uf.union(i, j)
    out: dict[int, list[int]] = {}
    for i in range(len(subsets)):
        out.setdefault(uf.find(i), []).append(i)
    return list(out.values())


class _ProtectBounds:
    """Entrywise bounds on λ̂_G with a protected set P, |P| = K (docs/theory.md, "Hardening
    bounds"): v_P(a, d) ≤ v(a, min(a, d + K)) always (H2, P's edges act as K free restorations), and
    v_P(a, d) = v(a, d) when the base witness attack of (a, d) avoids P (H1, it is still an attack).
    The witness attacks are read once, as bitmasks, for every P the search bounds."""

    def __init__(self, base: LambdaHatMatrix, k: int):
        self.coarse = _coarse_upper(base, "protect", k)
        rows = self.coarse.shape[0]
        self.values = base.values[:rows, :rows]
        self.entries: list[tuple[int, int, int]] = []  # (a, d, attack bitmask)
        for a in range(rows):
            for d in range(a + 1):
                w = base.witness(a, d)
                if w is not None:
                    self.entries.append((a, d, sum(1 << e for e in w[0])))

    def upper(self, chosen: set[int]) -> np.ndarray:
        mask = sum(1 << e for e in chosen)
        out = self.coarse.copy()
        for a, d, att in self.entries:
            if not att & mask:
                out[a, d] = self.values[a, d]
        return out


def _protect_upper(base: LambdaHatMatrix, chosen: set[int], k: int) -> np.ndarray:
    """:class:`_ProtectBounds` for one protected set."""
    return _ProtectBounds(base, k).upper(chosen)


class _AddBounds:
    """Entrywise bounds on λ̂ of G + X, |X| = K (docs/theory.md, "Hardening bounds"): everything
    ≤ λ(G + X). Column 0 is exact when the frontier DP applies to G + X (minimum k-way cuts, F2);
    otherwise it is λ(G + X) − a below λ(G + X) (F1) and at most −1 from there, attacking X too
    gives v_{G+X}(a, 0) ≤ v_G(a − K, 0), and a base witness whose components X does not join still
    leaves them. The components of G minus each column-0 witness are found once per search."""

    def __init__(self, base: LambdaHatMatrix, k: int):
        self.base = base
        self.k = k
        self._labels: dict[int, np.ndarray | None] = {}

    def _components_after(self, a: int) -> np.ndarray | None:
        """Component labels of G minus the witness attack of (a, 0), or None without a witness."""
        from .connectivity import components

        if a not in self._labels:
            net = self.base.network
            w = self.base.witness(a, 0)
            lab = None
            if w is not None:
                gone = set(w[0])
                _, lab = components(net.n, [e for i, e in enumerate(net.edges) if i not in gone])
            self._labels[a] = lab
        return self._labels[a]

    def upper(self, net2: Network, added: list[tuple[int, int]]) -> np.ndarray:
        from .connectivity import edge_connectivity
        from .matrix.milp.column0_dp import column0_by_dp
        from .matrix.milp.graphops import EdgeGraph

        v = self.base.values
        m, k = self.base.network.m, self.k
        lam2 = edge_connectivity(net2.n, net2.edges)
        rows = net2.m + 1
        out = np.full((rows, rows), lam2, dtype=np.int64)
        out[np.triu_indices(rows, 1)] = 0
        found = column0_by_dp(EdgeGraph(net2))  # column 0 exactly when G + X has a narrow vertex order
        if found is not None:
            kmax = np.asarray(found[0])
            out[:, 0] = np.where(kmax[:rows] >= 2, 1 - kmax[:rows], lam2 - np.arange(rows))
            return out
        for a in range(rows):
            if a < lam2:
                out[a, 0] = lam2 - a
                continue
            bound = -1
            if a >= k:
                bound = min(bound, int(v[a - k, 0]))
            if a <= m and v[a, 0] < 0:
                lab = self._components_after(a)
                if lab is not None and all(lab[x] == lab[y] for x, y in added):
                    bound = min(bound, int(v[a, 0]))
            out[a, 0] = bound
        return out


def _add_upper(base: LambdaHatMatrix, net2: Network, added: list[tuple[int, int]], k: int) -> np.ndarray:
    """:class:`_AddBounds` for one added set."""
    return _AddBounds(base, k).upper(net2, added)


def _coarse_upper(base: LambdaHatMatrix, mode: str, k: int) -> np.ndarray:
    """An entrywise bound for every choice at once (when there is no time for per-choice bounds):
    protect — H2 alone; add — λ(G + X) ≤ λ + K, so v'(a, d) ≤ λ + K, v'(a, 0) ≤ λ + K − a below it
    and ≤ −1 from there, and v'(a, 0) ≤ v(a − K, 0) (docs/theory.md, "Hardening bounds")."""
    v = base.values
    m = base.network.m
    if mode == "protect":
        rows = m - k + 1
        out = np.zeros((rows, rows), dtype=np.int64)
        for a in range(rows):
            for d in range(a + 1):
                out[a, d] = v[a, min(a, d + k)]
        return out
    lam_hi = int(v[0, 0]) + k
    rows = m + k + 1
    out = np.full((rows, rows), lam_hi, dtype=np.int64)
    out[np.triu_indices(rows, 1)] = 0
    for a in range(rows):
        col = lam_hi - a if a < lam_hi else -1
        out[a, 0] = min(col, int(v[a - k, 0])) if a >= k else col
    return out


def _check(mode: str, k: int, objective: str) -> None:
    if mode not in MODES:
        raise InputError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    if objective not in OBJECTIVES:
        raise InputError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise InputError(f"k (the number of links to {mode}) must be an integer >= 1, got {k!r}")


def candidate_items(net: Network, mode: str, candidates: Sequence[Pair] | None) -> list[tuple[int, int]]:
    """Node-index pairs that may be chosen: edges (protect) or non-edges (add); ``candidates``
    restricts them (label pairs; an InputError for a pair of the wrong kind)."""
    from .graphs import node_index

    edges = set(net.edges)
    if candidates is None:
        if mode == "protect":
            return list(net.edges)
        return [(u, v) for u in range(net.n) for v in range(u + 1, net.n) if (u, v) not in edges]
    out = set()
    for p in candidates:
        if not (isinstance(p, tuple | list) and len(p) == 2):
            raise InputError(f"candidates: every candidate must be a pair of nodes, got {p!r}")
        u, v = (node_index(net, x, "candidates") for x in p)
        if u == v:
            raise InputError(f"candidates: {p[0]}-{p[1]} is a loop (the paper's graphs are simple)")
        pair = (min(u, v), max(u, v))
        if mode == "protect" and pair not in edges:
            raise InputError(f"candidates: {p[0]}-{p[1]} is not an edge of {net.name!r}, so it cannot be protected")
        if mode == "add" and pair in edges:
            raise InputError(f"candidates: {p[0]}-{p[1]} is already an edge of {net.name!r}")
        out.add(pair)
    return sorted(out)


def protected_for_search(
    g: Network,
    chosen: tuple[int, ...],
    rem: float | None,
    parent: LambdaHatMatrix,
    method: str = "auto",
    use_cache: bool = True,
    cache_dir: Any = None,
) -> LambdaHatMatrix:
    """λ̂ of ``g`` with ``chosen`` protected, as the search evaluates it: enumeration up to
    :data:`ENUMERATE_MAX_EDGES` edges ("auto"), and the protected MILP reusing ``parent``'s staircases."""
    from .matrix import protected_lambda_hat_matrix

    if method == "auto":
        method = "enumerate" if g.m <= ENUMERATE_MAX_EDGES else "milp"
    return protected_lambda_hat_matrix(
        g, chosen, method=method, time_limit=rem, use_cache=use_cache, cache_dir=cache_dir, base=parent
    )


def harden(
    net: Network,
    mode: str,
    k: int,
    *,
    objective: str = "profile",
    candidates: Sequence[Pair] | None = None,
    get_matrix: Callable[[Network], LambdaHatMatrix] | None = None,
    get_protected: Callable[[Network, tuple[int, ...], float | None, LambdaHatMatrix], LambdaHatMatrix] | None = None,
    scenario: Any = None,
    x0_seed: int = 0,
    time_limit: float | None = None,
    progress: bool = False,
) -> HardenResult:
    """Search the K-subsets of the candidates exactly (module docstring).

    ``get_matrix`` computes λ̂ of a graph (default: :func:`~resgame_milp.matrix.lambda_hat_matrix`,
    cached) and ``get_protected(net, edge_indices, time_limit, base)`` λ̂ with protected edges (default:
    :func:`protected_for_search`); ``scenario`` (a :class:`~resgame_milp.scenarios.Scenario`) is needed for
    ``objective="consensus"``.
    """
    from tqdm import tqdm

    from .compare import initial_state
    from .graphs import load_graph
    from .matrix import lambda_hat_matrix

    _check(mode, k, objective)
    if objective == "consensus" and scenario is None:
        raise InputError("the consensus objective needs a scenario (--scenario)")
    t0 = time.perf_counter()
    deadline = None if time_limit is None else time.time() + time_limit
    get = get_matrix if get_matrix is not None else (lambda g: lambda_hat_matrix(g))
    get_prot = get_protected if get_protected is not None else protected_for_search
    items = candidate_items(net, mode, candidates)
    if k > len(items):
        why = " (the graph is complete)" if mode == "add" and candidates is None and not items else ""
        raise InputError(f"k = {k} is more than the {len(items)} candidate links to {mode}{why}")
    subsets_total = math.comb(len(items), k)
    if subsets_total > MAX_SUBSETS:
        raise InputError(
            f"{subsets_total:,} choices of {k} among {len(items)} candidates; at most {MAX_SUBSETS:,} are searched "
            "(give fewer --candidates or a smaller K)"
        )
    base = get(net)
    if not base.is_exact:
        raise InputError(
            f"λ̂_G of {net.name} itself was not finished within the time limit, and every bound of the search "
            "needs it: rerun with more time (its finished levels are cached and resumed, unless --no-cache)"
        )
    x0: list[float] | None = None
    x0_rule = None
    if scenario is not None:
        x0, x0_rule = initial_state(scenario, net, load_graph(scenario.graph), x0_seed)

    def remaining() -> float | None:
        return None if deadline is None else deadline - time.time()

    def consensus(mat: LambdaHatMatrix) -> tuple[float | None, float | None]:
        if scenario is None:
            return None, None
        from .simulation import simulate

        if mat.attackable == 0:  # every link protected: the attacker has nothing to jam, no game is played
            from .consensus import attack_free_consensus_time

            free = attack_free_consensus_time(mat.network.n, mat.network.edges, np.asarray(x0), scenario.epsilon)
            return free, free
        sim = simulate(mat, scenario.attacker, scenario.defender, x0, scenario.epsilon, scenario.horizon)
        return sim.consensus_time, sim.consensus_time_attack_free

    def labels(s: tuple[int, ...]) -> tuple[Pair, ...]:
        return tuple((net.labels[items[i][0]], net.labels[items[i][1]]) for i in s)

    edge_index = {e: i for i, e in enumerate(net.edges)}

    def protected_edges(s: tuple[int, ...]) -> tuple[int, ...]:
        return tuple(edge_index[items[i]] for i in s)

    def net_plus(s: tuple[int, ...]) -> Network:
        return as_network([*net.edge_labels(), *labels(s)], name=f"{net.name}+{len(s)}")

    def evaluate(s: tuple[int, ...]) -> LambdaHatMatrix:
        if mode == "protect":  # the protected engine reuses G's staircases
            return get_prot(net, protected_edges(s), remaining(), base)
        return get(net_plus(s))

    t_base, free_base = consensus(base)
    baseline = Choice((), base, t_base, free_base)
    subsets = list(itertools.combinations(range(len(items)), k))
    stats: dict[str, Any] = {}
    best: Choice | None = None
    best_key: Any = None
    ties = 0
    evaluated = pruned = 0
    open_uppers: list[tuple[int, ...]] = []
    cut = False
    if objective == "profile":
        from .matrix.milp.symmetry import vertex_generators

        gens = vertex_generators(net)
        classes = _classes(subsets, items, gens)
        stats["automorphism_generators"] = len(gens)
        bounded = []
        coarse = profile_of(_coarse_upper(base, mode, k))  # valid for every choice, costs nothing
        bounds = _ProtectBounds(base, k) if mode == "protect" else _AddBounds(base, k)
        # under a time limit the per-class bounds get half of it, so that some choices are evaluated
        rem0 = remaining()
        bound_until = None if rem0 is None else time.time() + rem0 / 2
        bar = tqdm(total=len(classes), desc="bounds", unit="class", disable=not progress, file=sys.stderr)
        try:
            for cls in classes:
                s = subsets[cls[0]]
                if bound_until is not None and time.time() >= bound_until:  # the rest keep the coarse bound
                    bounded.append((coarse, s, False))
                    continue
                if isinstance(bounds, _ProtectBounds):
                    ub = bounds.upper(set(protected_edges(s)))
                else:
                    ub = bounds.upper(net_plus(s), [items[i] for i in s])
                bounded.append((profile_of(ub), s, True))
                bar.update(1)
        finally:
            bar.close()
        # classes with their own bound first, in decreasing order of it, then those that only got the
        # coarse bound (a time limit cut the bounding short): the order the search stops in
        bounded.sort(key=lambda x: (x[2], x[0]), reverse=True)
        bar = tqdm(total=len(bounded), desc=f"harden {mode} {k}", unit="class", disable=not progress, file=sys.stderr)
        try:
            for i, (ub, s, _) in enumerate(bounded):
                if best is not None and ub < best_key:  # proven no better than the best found
                    pruned += 1
                    continue
                rem = remaining()
                if rem is not None and rem <= 0:
                    open_uppers.extend(u for u, _, _ in bounded[i:])
                    cut = True
                    break
                mat = evaluate(s)
                bar.update(1)
                if not mat.is_exact:  # out of time inside this candidate: its proven upper matrix stays open
                    open_uppers.append(profile_of(mat.upper))
                    open_uppers.extend(u for u, _, _ in bounded[i + 1 :])
                    cut = True
                    break
                evaluated += 1  # (finished ones only: the report says "none evaluated" otherwise)
                prof = profile_of(mat.values)
                if best is None or prof > best_key:
                    best, best_key, ties = Choice(labels(s), mat), prof, 1
                elif prof == best_key:
                    ties += 1
        finally:
            bar.close()
        n_classes = len(classes)
        upper = None
        if cut:
            upper = max([*open_uppers, *([best_key] if best_key is not None else [])])
        if best is not None and scenario is not None:
            ct, cf = consensus(best.matrix)
            best = Choice(best.links, best.matrix, ct, cf)
    else:
        n_classes = len(subsets)  # x0 is not symmetric under Aut(G) in general: no classes
        upper = None
        times: list[float] = []
        bar = tqdm(total=len(subsets), desc=f"harden {mode} {k}", unit="choice", disable=not progress, file=sys.stderr)
        try:
            for s in subsets:
                rem = remaining()
                if rem is not None and rem <= 0:
                    cut = True
                    break
                mat = evaluate(s)
                bar.update(1)
                if not mat.is_exact:
                    cut = True
                    break
                evaluated += 1
                ct, cf = consensus(mat)
                times.append(math.inf if ct is None else ct)
                key = (-times[-1], profile_of(mat.values))  # faster first, then the better profile
                if best is None or key > best_key:
                    best, best_key = Choice(labels(s), mat, ct, cf), key
        finally:
            bar.close()
        ties = sum(1 for x in times if best is not None and x == -best_key[0])
    return HardenResult(
        network=net,
        mode=mode,
        k=k,
        objective=objective,
        status="time_limit" if cut else OPTIMAL,
        best=best,
        baseline=baseline,
        upper=upper,
        ties=ties,
        subsets=subsets_total,
        classes=n_classes,
        evaluated=evaluated,
        pruned=pruned,
        seconds=time.perf_counter() - t0,
        scenario=None if scenario is None else scenario.name,
        x0_rule=x0_rule,
        stats=stats,
    )
