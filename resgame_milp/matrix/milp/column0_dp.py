"""Column 0 of λ̂_G exactly by dynamic programming over a vertex ordering (``docs/theory.md`` F2).

k*(a), the largest number of components that deleting exactly a edges can leave, is computed
for every a at once. Nodes are processed in an order with a small *frontier* (processed
nodes that still have unprocessed neighbours). A DP state is the partition of the frontier
into blocks connected by kept edges; its value, for every number b of deleted edges, is the
largest number of already *closed* components (blocks that left the frontier). Each edge is
decided once (delete: b + 1; keep: merge two blocks); a node leaves the frontier when all
its neighbours are processed, closing its block if no other frontier node shares it.

The state count grows like the number of set partitions of the frontier, so this is for
graphs of small pathwidth (grids, the dodecahedron, karate, ...); :func:`column0_by_dp`
returns None when the frontier or the state count would be too large, and the caller falls
back to the k-cut MILP. Witness cut sets are recovered by backtracking the stored layers.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np

from .graphops import EdgeGraph


class DPStopped(Exception):
    """:attr:`EdgeGraph.stop_at` passed during the node order or the DP's forward pass: nothing is known yet."""


class DPCapped(Exception):
    """A truncated run with K ≤ :data:`SMALL_K` passed :data:`MAX_VISITS`: the DP may still apply
    to a larger K."""


MAX_FRONTIER = 11
MAX_STATES = 150_000
MAX_CELLS = 60_000_000  # stored (state, budget) cells over all layers, for backtracking
#: Most states visited over all layers (the Python work, about 5 µs each, and the backtracking
#: lists) in a truncated run with K ≤ SMALL_K. The cell cap does not bound a truncated run,
#: which keeps a few budgets per state, and for such K the other column-0 path (greedy splits
#: against the boundary bounds) is quick: grid:10x10 with K = 3 visited 2.6 M states in 33 s and
#: 1.25 GB, against 4.4 s and 112 MB without the DP. For larger K that path stops with bounds
#: (grid:9x9, K = 6: not exact in 60 s) and the DP is exact (6.6 s), so there is no cap.
#: grid:8x8's whole DP visits about 133,000 states.
MAX_VISITS = 400_000
SMALL_K = 4


def _growth(nb: set[int], done: list[bool], left: list[int], w: int) -> tuple[int, int]:
    """Change of the frontier when w is processed next (smaller first), then more done neighbours."""
    closes = sum(1 for x in nb if done[x] and left[x] == 1)
    return (int(left[w] > 0) - closes, -sum(1 for x in nb if done[x]))


#: Greedy starts tried by :func:`node_order`: 12 on graphs up to this many nodes, 2 above
#: (each start costs O(n·width·degree); grid:40x40 took 20 s with 12 starts).
NODE_ORDER_MANY_TRIES = 400

_ORDER_CACHE: dict[tuple[int, tuple[tuple[int, int], ...], int | None], tuple[list[int], int]] = {}


def node_order(
    n: int,
    edges: Iterable[tuple[int, int]],
    tries: int | None = None,
    give_up_above: int | None = None,
    stop_at: float | None = None,
) -> tuple[list[int], int]:
    """A node order with a small maximum frontier (greedy, several starts), and that width.

    With ``give_up_above`` a start is abandoned as soon as its frontier is wider (the callers
    only use orders up to a width cap; on a random 3-regular graph with 2,000 nodes the full
    greedy took 8 s); the width returned is then only known to exceed the cap.
    The last few results are kept: the frontier DP and the boundary DP ask for the same graph.
    Past ``stop_at`` (a time.time() value, checked every 1,024 nodes) it raises
    :class:`DPStopped`: on cycle:40000 the greedy takes 1.5 s.
    """
    edge_key = tuple((int(a), int(b)) for a, b in edges)
    default = 12 if n <= NODE_ORDER_MANY_TRIES else 2
    tries = default if tries is None else tries
    key = (n, edge_key, give_up_above) if tries == default else None
    if key is not None and key in _ORDER_CACHE:
        order, width = _ORDER_CACHE[key]
        return list(order), width
    result = _node_order(n, edge_key, tries, give_up_above, stop_at)
    if key is not None:
        if len(_ORDER_CACHE) >= 4:
            _ORDER_CACHE.pop(next(iter(_ORDER_CACHE)))
        _ORDER_CACHE[key] = (list(result[0]), result[1])
    return result


def _node_order(
    n: int,
    edges: tuple[tuple[int, int], ...],
    tries: int,
    give_up_above: int | None = None,
    stop_at: float | None = None,
) -> tuple[list[int], int]:
    nbrs: list[set[int]] = [set() for _ in range(n)]
    for a, b in edges:
        nbrs[a].add(b)
        nbrs[b].add(a)
    deg = np.array([len(x) for x in nbrs])
    starts = list(np.argsort(deg, kind="stable")[: tries // 2]) + list(
        np.argsort(-deg, kind="stable")[: tries - tries // 2]
    )
    best: tuple[list[int], int] | None = None
    for s in dict.fromkeys(int(x) for x in starts):
        done = [False] * n
        left = [len(x) for x in nbrs]  # unprocessed neighbours
        order = []
        frontier: set[int] = set()
        width = 0
        cur = s
        while True:
            done[cur] = True
            order.append(cur)
            for w in nbrs[cur]:
                left[w] -= 1
            frontier.add(cur)
            frontier = {x for x in frontier if left[x] > 0}
            width = max(width, len(frontier) + 1)
            if len(order) == n or (give_up_above is not None and width > give_up_above):
                break
            if stop_at is not None and len(order) % 1024 == 0 and time.time() > stop_at:
                raise DPStopped
            cand = {w for x in frontier for w in nbrs[x] if not done[w]} or {i for i in range(n) if not done[i]}

            cur = min(cand, key=lambda w: (_growth(nbrs[w], done, left, w), w))
        if best is None or width < best[1]:
            best = (order, width)
    assert best is not None
    return best


def _canon(lab: tuple[int, ...]) -> tuple[int, ...]:
    seen: dict[int, int] = {}
    return tuple(seen.setdefault(x, len(seen)) for x in lab)


def column0_by_dp(eg: EdgeGraph, limit: int | None = None) -> tuple[np.ndarray, list[np.ndarray]] | None:
    """(kmax, witnesses): kmax[a] = most components after deleting exactly a edges, and for
    every k = 2..n an edge mask of a minimum k-way cut. With ``limit``, kmax covers the budgets
    a ≤ limit + 1 only and the witnesses the k whose minimum cut has at most ``limit`` edges (a
    truncated matrix needs no other). None if the graph is too wide, :class:`DPCapped` past the
    visit cap of a small K (:data:`MAX_VISITS`); raises :class:`DPStopped`
    past ``eg.stop_at`` during the forward pass (checked once per layer: a layer of 150,000
    states takes about a second, and random-regular:7:16:2, narrow enough to be tried, needs 8 s
    in all); past it during the backtracking, the witnesses are those of the first k only."""
    m = eg.m
    from .kcut_bounds import MAX_BOUNDARY_WIDTH

    # the boundary DP's cap, not ours: both ask for this graph's order, and with one cap the
    # cached order serves both (the order is the same whenever its width is within our cap)
    cap = max(MAX_FRONTIER, MAX_BOUNDARY_WIDTH)
    order, width = node_order(
        eg.n, zip(eg.u.tolist(), eg.v.tolist(), strict=True), give_up_above=cap, stop_at=eg.stop_at
    )
    if width > MAX_FRONTIER:
        return None
    pos = {v: i for i, v in enumerate(order)}
    nbrs: list[list[tuple[int, int]]] = [[] for _ in range(eg.n)]
    for e, (a, b) in enumerate(zip(eg.u.tolist(), eg.v.tolist(), strict=True)):
        nbrs[a].append((b, e))
        nbrs[b].append((a, e))
    # budgets 0..top: a truncated run needs no budget above limit + 1 (whether λ_k > limit),
    # which keeps the tables (states × budgets) small on long path-like graphs
    top = m if limit is None else max(0, min(m, limit + 1))
    # a cell holds a component count (≤ n) or −1: one byte while n ≤ 126 halves the tables,
    # which are most of the memory of a DP that runs into MAX_CELLS (Les Misérables' core)
    cell = np.int8 if eg.n <= 126 else np.int16
    labels: list[tuple[int, ...]] = [()]
    values = np.full((1, top + 1), -1, dtype=cell)
    values[0, 0] = 0
    frontier: list[int] = []
    layers: list[tuple[np.ndarray, list[tuple[np.ndarray, int, np.ndarray, int]]]] = []
    cells = visits = 0
    small_k = limit is not None and limit <= SMALL_K
    for v in order:
        if eg.past_stop():
            raise DPStopped
        # introduce v as a block of its own
        labels = [_canon((*lab, len(lab) + 1000)) for lab in labels]
        frontier.append(v)
        for w, e in nbrs[v]:
            if pos[w] >= pos[v]:
                continue
            iv, iw = frontier.index(v), frontier.index(w)
            index: dict[tuple[int, ...], int] = {}
            new_labels: list[tuple[int, ...]] = []
            tgt_cut = np.empty(len(labels), dtype=np.int64)
            tgt_keep = np.empty(len(labels), dtype=np.int64)
            for s, lab in enumerate(labels):
                j = index.get(lab)
                if j is None:
                    j = index[lab] = len(new_labels)
                    new_labels.append(lab)
                tgt_cut[s] = j
                a, b = lab[iv], lab[iw]
                merged = lab if a == b else _canon(tuple(a if x == b else x for x in lab))
                j = index.get(merged)
                if j is None:
                    j = index[merged] = len(new_labels)
                    new_labels.append(merged)
                tgt_keep[s] = j
            visits += len(labels)
            if len(new_labels) > MAX_STATES:
                return None
            if small_k and visits > MAX_VISITS:
                raise DPCapped
            if eg.past_stop():
                raise DPStopped
            new_values = np.full((len(new_labels), top + 1), -1, dtype=cell)
            shifted = np.full_like(values, -1)
            shifted[:, 1:] = values[:, :-1]
            np.maximum.at(new_values, tgt_cut, shifted)
            np.maximum.at(new_values, tgt_keep, values)
            zero = np.zeros(len(labels), dtype=np.int16)
            layers.append((values, [(tgt_cut, 1, zero, e), (tgt_keep, 0, zero, -1)]))
            cells += values.size
            if cells > MAX_CELLS:
                return None
            labels, values = new_labels, new_values
        # forget nodes whose neighbours are all processed
        for x in [x for x in frontier if all(pos[w] <= pos[v] for w, _ in nbrs[x])]:
            i = frontier.index(x)
            index = {}
            new_labels = []
            tgt = np.empty(len(labels), dtype=np.int64)
            gain = np.zeros(len(labels), dtype=np.int16)
            for s, lab in enumerate(labels):
                rest = lab[:i] + lab[i + 1 :]
                gain[s] = lab[i] not in rest
                key = _canon(rest)
                j = index.get(key)
                if j is None:
                    j = index[key] = len(new_labels)
                    new_labels.append(key)
                tgt[s] = j
            new_values = np.full((len(new_labels), top + 1), -1, dtype=cell)
            src = np.where(values >= 0, values + gain[:, None], -1).astype(cell)
            np.maximum.at(new_values, tgt, src)
            layers.append((values, [(tgt, 0, gain, -1)]))
            cells += values.size
            frontier.pop(i)
            labels, values = new_labels, new_values
    assert labels == [()]
    kmax = values[0].astype(np.int64)
    # each layer's sources grouped by target state, built once for all the backtracks
    inverse = [
        (prev, [(_sources_by_target(tgt), cost, gain.tolist(), edge) for tgt, cost, gain, edge in choices])
        for prev, choices in layers
    ]
    witnesses = []
    for k in range(2, eg.n + 1):
        if eg.past_stop():
            # kmax is complete; the witnesses so far are a prefix, and the caller pauses the
            # level at the next k with its exact value as the bound (cycle:1162: 1,161
            # backtracks took 8 s)
            break
        reach = np.flatnonzero(kmax >= k)
        if reach.size == 0 or (limit is not None and reach[0] > limit):
            break  # (truncated: kmax covers budgets ≤ limit + 1 only)
        budget = int(reach[0])
        witnesses.append(_backtrack(inverse, budget, int(kmax[budget]), m))
    return kmax, witnesses


def _sources_by_target(tgt: np.ndarray) -> dict[int, list[int]]:
    out: dict[int, list[int]] = {}
    for s, j in enumerate(tgt.tolist()):
        out.setdefault(j, []).append(s)
    return out


def _backtrack(layers, budget: int, value: int, m: int) -> np.ndarray:
    """The cut edges of one optimal path back through the layers: at each layer the first
    source state (in index order) that reaches the current state with the current value."""
    cut = np.zeros(m, dtype=bool)
    cur, b, val = 0, budget, value
    for prev_values, choices in reversed(layers):
        for sources, cost, gain, edge in choices:
            if b - cost < 0:
                continue
            col = b - cost
            found = -1
            for s in sources.get(cur, ()):
                pv = int(prev_values[s, col])
                if pv >= 0 and pv + gain[s] >= val:
                    found = s
                    break
            if found >= 0:
                val = int(prev_values[found, col])
                b -= cost
                cur = found
                if edge >= 0:
                    cut[edge] = True
                break
        else:  # pragma: no cover - the forward pass guarantees a predecessor
            raise AssertionError("backtracking found no predecessor")
    return cut
