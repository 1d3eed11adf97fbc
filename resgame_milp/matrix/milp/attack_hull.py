"""Column 0's lower convex hull, exactly, by max-flows: the principal sequence of partitions.

Column 0 of λ̂_G holds the minimum k-way cuts λ_k (docs/theory.md, F2). The points (k, λ_k) are
not convex in general, but their lower convex hull can be computed in polynomial time: for a
slope μ = p/q ≥ 0,

    H(p, q) = min over partitions P of V of  q·cut(P) − p·|P|,

the value of Cunningham's "optimal attack" problem, is a Dilworth truncation of the submodular
function X ↦ q·d(X) − 2p and comes out of n max-flow computations (:func:`attack_value`). Every
H gives a line below all the points, q·λ_k ≥ H + p·k for every k, and the partition that attains
H is an exact point of the hull: its cut is λ_k for its k = |P|. A search over slopes (the
Eisner–Severance method: the slope of the chord between two known hull points, then recurse)
finds every vertex of the hull (:func:`attack_hull`). docs/theory.md, "Column 0's convex hull"
has the proofs; tests/test_attack_hull.py checks H against all partitions of small graphs and the
hull against enumerated column 0.

Used by :func:`~.levels._solve_column0`: the lines raise the lower bounds λ_k ≥ ⌈(H + p·k)/q⌉
and the hull partitions are candidate attacks, so targets at or near the hull need no partition
MILP (on leafy graphs the rounded hull misses the true λ_k at only a few k).
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import breadth_first_order, maximum_flow


class HullOutOfTime(Exception):
    """The deadline passed inside a max-flow sweep (what was found before stays valid)."""


def attack_value(
    n: int, u: np.ndarray, v: np.ndarray, p: int, q: int, deadline: float | None = None
) -> tuple[int, np.ndarray]:
    """min over partitions P of the n nodes of ``q·cut(P) − p·|P|`` (integers p ≥ 0, q ≥ 1) and a
    partition attaining it, as part labels 0..|P|−1 per node.

    The greedy algorithm for the Dilworth truncation of F(X) = q·d(X) − 2p (docs/theory.md,
    "Column 0's convex hull"): nodes are added in index order; x(i) is the least
    F(X) − x(X − i) over the sets X ∋ i of nodes added so far, a minimum cut in the graph where
    the parts found so far are contracted to single nodes and the nodes not yet added to a sink.
    Σ_S F(S) over the final parts equals x(V), which equals 2·H.
    """
    # a part is named by the node that created it (the last one merged into it), so the parts
    # in increasing name are the contracted nodes 0..b−1; names stay put when other parts merge
    part = np.full(n, -1, dtype=np.int64)  # the part of each added node (parts are tight sets)
    xval = np.zeros(n, dtype=np.int64)  # x of each part (= F(part): tight), by name
    alive = np.zeros(n, dtype=bool)  # the names in use
    pos = np.full(n, -1, dtype=np.int64)  # name -> contracted node
    for i in range(n):
        if deadline is not None and time.time() > deadline:
            raise HullOutOfTime
        names = np.flatnonzero(alive)
        b = names.size  # contracted nodes: parts 0..b−1, i = b, sink = b + 1
        pos[names] = np.arange(b)
        src, snk = b, b + 1
        a = np.where(part[u] >= 0, pos[part[u]], np.where(u == i, src, snk))
        c = np.where(part[v] >= 0, pos[part[v]], np.where(v == i, src, snk))
        keep = a != c
        rows = [a[keep], c[keep]]
        cols = [c[keep], a[keep]]
        caps = [np.full(int(keep.sum()), q, dtype=np.int64)] * 2
        xv = xval[names]
        reward = np.flatnonzero(xv > 0)  # x > 0: a part worth taking in; costs x when left out
        cost = np.flatnonzero(xv < 0)  # x < 0: costs −x when taken in
        rows += [np.full(reward.size, src), cost]
        cols += [reward, np.full(cost.size, snk)]
        caps += [xv[reward], -xv[cost]]
        r, cc, cap = (np.concatenate(z).astype(np.int64) for z in (rows, cols, caps))
        graph = csr_array((cap, (r, cc)), shape=(b + 2, b + 2))  # duplicates are summed
        graph.sum_duplicates()
        if graph.data.size and int(graph.data.max()) > np.iinfo(np.int32).max:
            raise OverflowError("max-flow capacities beyond 32 bits")  # pragma: no cover - M·n ≫ 10⁹
        graph = csr_array((graph.data.astype(np.int32), graph.indices, graph.indptr), shape=graph.shape)
        flow = maximum_flow(graph, src, snk)
        # x(i) = min over X of F(X) − x(X − i) = cut − (Σ of the rewards) − 2p, the cut as above
        x_i = int(flow.flow_value) - int(xv[reward].sum()) - 2 * p
        # the nodes the source still reaches in the residual graph: the least minimiser
        residual = graph - flow.flow
        residual.data[residual.data < 0] = 0
        residual.eliminate_zeros()
        reach = breadth_first_order(residual, src, directed=True, return_predecessors=False)
        chosen = names[reach[reach < b]]  # the parts that join node i
        part[np.isin(part, chosen)] = i
        part[i] = i
        alive[chosen] = False
        alive[i] = True
        xval[i] = x_i + int(xval[chosen].sum())  # x of the new tight part
    total = int(xval[alive].sum())
    assert total % 2 == 0, "Σ_S F(S) = 2·(q·cut − p·|P|) is even"
    return total // 2, np.unique(part, return_inverse=True)[1]


def _cut_and_parts(u: np.ndarray, v: np.ndarray, labels: np.ndarray) -> tuple[int, int]:
    return int(np.sum(labels[u] != labels[v])), int(labels.max()) + 1


@dataclass
class AttackHull:
    """What :func:`attack_hull` found: ``lines`` (p, q, H) with q·λ_k ≥ H + p·k for every k,
    exact ``points`` {k: (λ_k, labels)} on the hull, and ``complete`` when every hull edge was
    confirmed (the lines then give the whole lower convex hull)."""

    n: int
    lines: list[tuple[int, int, int]] = field(default_factory=list)
    points: dict[int, tuple[int, np.ndarray]] = field(default_factory=dict)
    complete: bool = False
    oracle_calls: int = 0
    seconds: float = 0.0

    def lower(self) -> np.ndarray:
        """lower[k] (k = 0..n): the best proven lower bound on λ_k from the lines and the exact
        points (0 for k ≤ 1)."""
        k = np.arange(self.n + 1, dtype=np.int64)
        out = np.zeros(self.n + 1, dtype=np.int64)
        for p, q, h in self.lines:
            out = np.maximum(out, -((-(h + p * k)) // q))  # ⌈(H + p·k)/q⌉ in integers
        for j, (cut, _) in self.points.items():  # (a chord with no k inside was never tested)
            out[j] = max(out[j], cut)
        out[:2] = 0
        return out


def attack_hull(
    n: int, u: np.ndarray, v: np.ndarray, deadline: float | None = None, kmax: int | None = None
) -> AttackHull:
    """The lower convex hull of the points (k, λ_k), k = 1..n, of a connected graph with edges
    (u[e], v[e]): exact hull points with their partitions, and the supporting lines, for
    k ≤ ``kmax`` (default n). Stops at the deadline with what it has (all of it valid)."""
    t0 = time.perf_counter()
    m = int(u.size)
    hull = AttackHull(n)
    hull.points[1] = (0, np.zeros(n, dtype=np.int64))
    hull.points[n] = (m, np.arange(n, dtype=np.int64))
    hull.lines.append((0, 1, 0))  # λ_k ≥ 0
    kmax = n if kmax is None else min(n, kmax)
    todo = [(1, n)]
    try:
        while todo:
            k1, k2 = todo.pop()
            if k2 - k1 < 2 or k1 >= kmax:
                continue  # no k strictly between, or beyond what is asked
            g1, g2 = hull.points[k1][0], hull.points[k2][0]
            p, q = g2 - g1, k2 - k1
            d = math.gcd(p, q)
            p, q = p // d, q // d
            h, labels = attack_value(n, u, v, p, q, deadline)
            hull.oracle_calls += 1
            hull.lines.append((p, q, h))
            cut, k = _cut_and_parts(u, v, labels)
            assert q * cut - p * k == h, "the partition attains H"
            # every minimiser is exact: q·λ_k − p·k ≥ H = q·cut − p·k, and cut ≥ λ_k
            hull.points.setdefault(k, (cut, labels))
            if h < q * g1 - p * k1:  # strictly below the chord: a new hull vertex between
                assert k1 < k < k2
                todo += [(k1, k), (k, k2)]
        hull.complete = True
    except HullOutOfTime:
        pass
    hull.seconds = time.perf_counter() - t0
    return hull


def _merge_order(u: np.ndarray, v: np.ndarray, lab: np.ndarray, k: int) -> Iterator[tuple[int, int]]:
    """The merges of :func:`merges` as pairs (i, j) of part names, i < j, part j joining part i,
    until k parts are left. The parts of the compact labelling ``lab`` are named by their labels,
    and a merged part keeps the smaller name, so names order the parts as the compact labels of
    every later partition do, and ties (equal edge counts) go to the smallest pair of names, as
    the numpy formulation broke them. A heap of (−edges between, i, j) with stale entries skipped
    makes a merge cost the neighbours of one part instead of a pass over all edges (a 20,000-part
    partition of a 30,002-edge graph merged down to 5 parts: 20 s before)."""
    parts = int(lab.max()) + 1
    a, b = lab[u], lab[v]
    cross = a != b
    lo, hi = np.minimum(a[cross], b[cross]), np.maximum(a[cross], b[cross])
    keys, count = np.unique(lo.astype(np.int64) * parts + hi, return_counts=True)
    adj: list[dict[int, int] | None] = [{} for _ in range(parts)]
    heap: list[tuple[int, int, int]] = []
    for key, c in zip(keys.tolist(), count.tolist(), strict=True):
        i, j = divmod(key, parts)
        adj[i][j] = adj[j][i] = c  # type: ignore[index]
        heap.append((-c, i, j))
    heapq.heapify(heap)
    while parts > k and heap:
        c, i, j = heapq.heappop(heap)
        into, gone = adj[i], adj[j]
        if into is None or gone is None or into.get(j) != -c:
            continue  # a part merged away, or the pair's count has grown since (counts only grow)
        del into[j]
        for w, cw in gone.items():
            if w == i:
                continue
            other = adj[w]
            assert other is not None
            del other[j]
            total = into.get(w, 0) + cw
            into[w] = other[i] = total
            heapq.heappush(heap, (-total, min(i, w), max(i, w)))
        adj[j] = None
        parts -= 1
        yield i, j


def merges(u: np.ndarray, v: np.ndarray, labels: np.ndarray, k: int) -> Iterator[np.ndarray]:
    """Coarser and coarser partitions from a finer one, down to k parts: each merges the two parts
    with the most edges between them (that merge removes those edges from the cut; ties to the
    pair with the smallest labels). Yields the compact labelling after every merge (one part
    fewer each time)."""
    names = np.unique(labels, return_inverse=True)[1]
    for i, j in _merge_order(u, v, names, k):
        names[names == j] = i
        yield np.unique(names, return_inverse=True)[1]


def merge_to(u: np.ndarray, v: np.ndarray, labels: np.ndarray, k: int) -> np.ndarray:
    """A partition of k parts from a finer one by :func:`merges` (its last partition, without the
    ones between): an upper bound on λ_k from the next hull point above k (docs/theory.md,
    "Column 0's convex hull")."""
    names = np.unique(labels, return_inverse=True)[1]
    root = np.arange(int(names.max()) + 1)
    for i, j in _merge_order(u, v, names, k):
        root[j] = i  # j's part joins i's; i is alive, so follow chains at the end
    for x in range(root.size):  # increasing, and root[x] ≤ x, so root[root[x]] is final already
        root[x] = root[root[x]]
    return np.unique(root[names], return_inverse=True)[1]
