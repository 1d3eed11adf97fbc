"""Fast connectivity primitives on edge masks, used inside the MILP loops.

A subgraph H of G is a boolean mask over the canonical edge list. k-edge-connectivity is
decided by unit-capacity augmenting paths (at most k BFS per vertex pair: k ≤ λ is small,
and a plain BFS over an adjacency list beats a general max-flow call with its input checks
by an order of magnitude here). Dropping one edge e = (u, w) from a k-edge-connected H keeps
it k-edge-connected iff there are still k edge-disjoint u–w paths in H − e (any cut that
loses e separates u and w), so reverse-delete costs one path search per edge.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from functools import cached_property

import numpy as np

from ...graphs import Network

#: Above this many nodes λ(G) comes from path searches between dominating pairs
#: (:meth:`EdgeGraph._lambda_by_dominating_pairs`) or cut labels instead of compiled max-flows.
LOCAL_LAMBDA_NODES = 1000

#: The λ(G) loops check the deadline before every this many flows or path searches, and not
#: before the first batch: a small graph's λ (a few ms) is always finished.
LAMBDA_CHECK_EVERY = 32

#: λ(G) of recent graphs, keyed by (n, edges): each level builds its own EdgeGraph of G.
_LAMBDA: dict[tuple[int, tuple[tuple[int, int], ...]], int] = {}


class LambdaUnfinished(Exception):
    """λ(G) was not settled before the deadline; ``upper`` is a proven upper bound on it."""

    def __init__(self, upper: int):
        super().__init__(f"edge connectivity not settled before the deadline (λ ≤ {upper})")
        self.upper = upper


class UnionFind:
    """Disjoint sets over nodes 0..n-1 (path halving)."""

    def __init__(self, n: int):
        self.parent = list(range(n))

    def find(self, x: int) -> int:
        parent = self.parent
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    def union(self, a: int, b: int) -> bool:
        """Merge the sets of a and b; False if they were already one."""
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.parent[ra] = rb
        return True


#: at most this many edges are checked by a path search in :meth:`EdgeGraph.min_cut_edges` (each
#: takes up to λ augmenting paths between the ends of an edge; 3,000 edges with λ = 3 take 0.1 s)
MIN_CUT_SCAN_EDGES = 100_000


class EdgeGraph:
    """G as index arrays and an adjacency list, with helpers over edge masks."""

    def __init__(self, net: Network):
        self.n = net.n
        self.m = net.m
        self.u = np.array([e[0] for e in net.edges], dtype=np.int32)
        self.v = np.array([e[1] for e in net.edges], dtype=np.int32)
        self._ends = [(int(a), int(b)) for a, b in net.edges]  # plain ints: the path loops index these
        self._ends_u = [a for a, _ in self._ends]
        self._ends_v = [b for _, b in self._ends]
        self.adj: list[list[tuple[int, int, int]]] = [[] for _ in range(self.n)]
        for e, (a, b) in enumerate(net.edges):
            self.adj[a].append((b, e, 1))
            self.adj[b].append((a, e, -1))
        # path-search arrays, allocated on first use and kept (see _paths)
        self._flow: list[int] | None = None
        self._fwd: list[int] = []
        self._bwd: list[int] = []
        self._base = 0
        #: a time.time() value after which :meth:`reverse_delete` stops deleting (None: never)
        self.stop_at: float | None = None

    @cached_property
    def degree(self) -> np.ndarray:
        """Each node's degree in G (read-only: computed once and shared by every caller)."""
        deg = np.bincount(np.r_[self.u, self.v], minlength=self.n)
        deg.setflags(write=False)
        return deg

    # -- path searches ---------------------------------------------------------------
    def _paths(self, alive: list[bool], s: int, t: int, k: int) -> tuple[int, list[bool] | None]:
        """Up to k edge-disjoint s–t paths in the alive subgraph; an s-side of a minimum s–t cut
        if fewer.

        Each augmenting path is found by a bidirectional BFS in the residual graph (unit
        capacities both ways): the two searches grow the smaller frontier a whole layer at a time
        and stop when they meet, so on a large sparse graph a path of length L explores two balls
        of radius about L/2 instead of one of radius L (profiled: the single BFS was 85–95 % of a
        truncated run on 3,000-edge graphs). When either search runs out, no augmenting path is
        left: the forward search's set, or the complement of the backward search's set, is the
        source side of a minimum cut (Ford–Fulkerson), and either serves as the deficient set.

        The search trees and the flow live in arrays kept between calls, so a search costs what it
        explores, not O(n + m) to set up (on a 20,000-node graph fresh arrays were about a third
        of the time): a tree entry counts as set in this round when it is ≥ ``base``, a number that grows
        by m + 1 every round, and it then holds base + 1 + the edge that reached the node (base
        alone at the root); the flow of the edges a call used is reset to 0 before it returns."""
        if self._flow is None:
            self._flow = [0] * self.m
            self._fwd = [-1] * self.n
            self._bwd = [-1] * self.n
        flow, prev_f, next_b = self._flow, self._fwd, self._bwd
        used: list[int] = []
        adj = self.adj
        ends = self._ends
        step = self.m + 1
        base = self._base

        def grow(layer: list[int], mine: list[int], other: list[int], sign: int) -> tuple[list[int], int]:
            """One BFS layer of one side: mine[y] = base + 1 + the tree edge that reached y. The
            forward side (sign 1) moves x -> y where the residual capacity allows; the backward
            side (sign -1) looks for x with capacity x -> y. Returns the next layer and a meeting
            node or -1."""
            nxt: list[int] = []
            for x in layer:
                for y, e, d in adj[x]:
                    if mine[y] >= base or not alive[e] or sign * d * flow[e] >= 1:
                        continue
                    mine[y] = base + 1 + e
                    if other[y] >= base:
                        return nxt, y
                    nxt.append(y)
            return nxt, -1

        def push(node: int, stop: int, tree: list[int], sign: int) -> None:
            """One unit of flow along a tree path between node and stop, toward t: into node on the
            forward tree (sign 1), out of node on the backward tree (sign -1)."""
            while node != stop:
                e = tree[node] - base - 1
                a, b = ends[e]
                flow[e] += 1 if (node == b) == (sign == 1) else -1
                used.append(e)
                node = a if node == b else b

        try:
            for found in range(k):
                # a new round: every tree entry below the new base reads as "not reached"
                base += step
                prev_f[s] = base
                next_b[t] = base
                front, back = [s], [t]
                meet = -1
                while front and back and meet < 0:
                    if len(front) <= len(back):
                        front, meet = grow(front, prev_f, next_b, 1)
                    else:
                        back, meet = grow(back, next_b, prev_f, -1)
                if meet < 0:
                    if not front:
                        return found, [p >= base for p in prev_f]
                    return found, [b < base for b in next_b]
                push(meet, s, prev_f, 1)
                push(meet, t, next_b, -1)
            return k, None
        finally:
            self._base = base
            for e in used:
                flow[e] = 0

    def components(self, mask: np.ndarray) -> tuple[int, np.ndarray]:
        uf = UnionFind(self.n)
        for e in np.flatnonzero(mask):
            uf.union(int(self.u[e]), int(self.v[e]))
        roots = np.array([uf.find(x) for x in range(self.n)])
        _, labels = np.unique(roots, return_inverse=True)
        return int(labels.max()) + 1, labels

    def crossing(self, side: np.ndarray) -> np.ndarray:
        """Edge mask of δ(U) for the node mask ``side``."""
        return side[self.u] != side[self.v]

    def deficient_cuts(self, mask: np.ndarray, k: int, limit: int | None = None) -> list[np.ndarray]:
        """Node sets U (masks containing node 0) with |δ_H(U)| < k; empty iff λ(H) ≥ k."""
        c, lab = self.components(mask)
        if c > 1:
            comps = [lab == i for i in range(c)]
            comps = [x if x[0] else ~x for x in comps]
            return comps[: limit or c]
        if k <= 1:
            return []
        alive = mask.tolist()
        cuts: list[np.ndarray] = []
        seen: set[bytes] = set()

        def add(side: list[bool], flip: bool = False) -> bool:
            """Keep a new deficient side (as the set holding node 0); True when ``limit`` is reached."""
            arr = np.array(side, dtype=bool)
            if flip and not arr[0]:
                arr = ~arr
            key = arr.tobytes()
            if key not in seen:
                seen.add(key)
                cuts.append(arr)
            return limit is not None and len(cuts) >= limit

        removed = np.flatnonzero(~mask)
        if removed.size < self.n - 1 and k <= self.edge_connectivity():
            # G itself is k-edge-connected, so a set S with |δ_H(S)| < k ≤ |δ_G(S)| is crossed by
            # an edge of G missing from H: only the ends of the removed edges need k paths
            # (docs/theory.md, "Checking a subgraph of a k-connected graph"), and pairs already
            # known to be k-connected are skipped (λ_H(a, c) ≥ min(λ_H(a, b), λ_H(b, c))).
            joined = UnionFind(self.n)
            for e in removed.tolist():
                a, b = self._ends[e]
                if joined.find(a) == joined.find(b):
                    continue
                got, side = self._paths(alive, a, b, k)
                if side is None:
                    joined.union(a, b)
                elif add(side, flip=True):
                    break
            return cuts
        for t in range(1, self.n):
            got, side = self._paths(alive, 0, t, k)
            if side is not None and add(side):
                break
        return cuts

    def edge_connectivity(self, deadline: float | None = None) -> int:
        """λ(G) of the whole graph (G is connected, so λ ≥ 1); computed once per graph.

        The max-flow and path-search methods watch ``deadline`` (they raise
        :class:`LambdaUnfinished` with an upper bound); the others (a leaf, a high minimum degree,
        the cut labels) are near-linear: 0.3 s on a 30,000-node cubic graph."""
        cached = getattr(self, "_lambda", None)
        if cached is not None:
            return int(cached)
        key = (self.n, tuple(self._ends))
        k = _LAMBDA.get(key)
        if k is None:
            degree = self.degree
            low = int(degree.min()) if self.n >= 2 else 0
            if self.n < 2:
                k = 0
            elif low == 1 or 2 * low >= self.n - 1:
                # a leaf settles it (G is connected); so does δ ≥ (n − 1)/2: both sides of a cut
                # smaller than δ have more than δ nodes (docs/theory.md, "λ(G) of a large graph")
                k = low
            elif self.n > LOCAL_LAMBDA_NODES:
                # a bridge or a 2-edge cut, found through the cut labels, decides it (for any
                # minimum degree: a 96,002-edge graph of minimum degree 4 with a 2-edge cut took
                # 9.5 s of path searches); without one λ ≥ 3, which is δ when δ = 3
                from .kcut_bounds import lambda_at_most_three

                k = lambda_at_most_three(self, min(low, 3))
                if k == 3 < low:
                    k = self._lambda_by_dominating_pairs(low, deadline)
            else:
                k = self._lambda_by_flows(low, deadline)
            if len(_LAMBDA) >= 16:
                _LAMBDA.pop(next(iter(_LAMBDA)))
            _LAMBDA[key] = k
        self._lambda = k
        return k

    def dominating_pairs(self) -> tuple[list[int], list[tuple[int, int]]]:
        """A dominating set D (sorted) and pairs (a, b) of it that join all of D into one tree.

        D is greedy: each node not yet dominated is dominated by the member of its closed
        neighbourhood that dominates the most new nodes. Every node x gets an owner in D ∩ N[x],
        so each owner's cell is a star around it; G is connected, so the cells are joined by
        edges, and the pairs of owners of those edges (kept when they join two trees of a
        union-find) form a spanning tree on D whose pairs are at most three edges apart."""
        n = self.n
        nbrs = [[y for y, _, _ in row] for row in self.adj]
        owner = [-1] * n

        def gain(y: int) -> int:
            return (owner[y] < 0) + sum(owner[z] < 0 for z in nbrs[y])

        for x in range(n):
            if owner[x] >= 0:
                continue
            best = max([x, *nbrs[x]], key=gain)
            owner[best] = best
            for z in nbrs[best]:
                if owner[z] < 0:
                    owner[z] = best
        joined = UnionFind(n)
        pairs: list[tuple[int, int]] = []
        for x, y in self._ends:
            a, b = owner[x], owner[y]
            if a != b and joined.union(a, b):
                pairs.append((a, b))
        return sorted(set(owner)), pairs

    def _lambda_over_pairs(self, min_degree: int, deadline: float | None, local: Callable[[int, int, int], int]) -> int:
        """min(δ, λ(a, b) over the pairs of :meth:`dominating_pairs`), with λ(a, b) capped at the
        best value so far from ``local(a, b, cap)``; stops at 1. The deadline is checked before every
        LAMBDA_CHECK_EVERY pairs from the second batch on; past it :class:`LambdaUnfinished` carries
        the smallest λ(a, b) found so far, a proven upper bound."""
        best = min_degree
        every = LAMBDA_CHECK_EVERY
        for i, (a, b) in enumerate(self.dominating_pairs()[1]):
            if deadline is not None and i >= every and i % every == 0 and time.time() > deadline:
                raise LambdaUnfinished(best)
            best = min(best, local(a, b, best))
            if best <= 1:
                break
        return best

    def _lambda_by_flows(self, min_degree: int, deadline: float | None = None) -> int:
        """:meth:`_lambda_over_pairs` with a compiled max-flow (scipy) per pair, on the whole graph:
        graphs up to LOCAL_LAMBDA_NODES nodes, where one max-flow costs little."""
        from scipy.sparse.csgraph import maximum_flow

        from ...connectivity import _adjacency

        adj = _adjacency(self.n, self._ends)
        return self._lambda_over_pairs(min_degree, deadline, lambda a, b, _: int(maximum_flow(adj, a, b).flow_value))

    def _lambda_by_dominating_pairs(self, min_degree: int, deadline: float | None = None) -> int:
        """:meth:`_lambda_over_pairs` with the bidirectional path search per pair (capped at the best
        value so far): large graphs.

        docs/theory.md, "λ(G) of a large graph": when λ < δ, both sides of a minimum cut contain a
        node whose whole closed neighbourhood lies on that side, so D meets both sides and some
        pair of the tree on D crosses the cut. On a 4-regular graph D has about a quarter of the
        nodes, so this takes a quarter of the path searches of a spanning tree of G; the pairs are
        at most three edges apart, so the bidirectional searches stay local."""
        alive = [True] * self.m
        return self._lambda_over_pairs(min_degree, deadline, lambda a, b, cap: self._paths(alive, a, b, cap)[0])

    def min_cut_side(self, lam: int) -> np.ndarray:
        """A node set S with |δ(S)| = λ(G) = ``lam`` (computed once per EdgeGraph): a node of
        degree λ when there is one; for λ ≤ 2 a side of a bridge (cut label 0) or of two edges
        with equal cut labels (kcut_bounds.cut_labels: such edges are the only candidates, each
        checked by removing it, so a chance collision is never believed); else the first
        deficient set of the (λ + 1)-search, up to n path searches (two random cubic graphs of
        10,000 nodes joined by two edges: 16.7 s, where the labels take 0.1 s)."""
        cached = getattr(self, "_min_cut", None)
        if cached is None:
            degree = self.degree
            if int(degree.min()) == lam:
                cached = np.zeros(self.n, dtype=bool)
                cached[int(np.argmin(degree))] = True
            elif lam <= 2:
                cached = self._small_cut_side(lam)
            if cached is None:
                cached = self.deficient_cuts(np.ones(self.m, dtype=bool), lam + 1, limit=1)[0]
            self._min_cut = cached
        return cached

    def _small_cut_side(self, lam: int) -> np.ndarray | None:
        """The side holding node 0 of a bridge (λ = 1) or a 2-edge cut (λ = 2) found through the
        cut labels, or None when no candidate is a real cut (λ is then not ``lam``)."""
        from .kcut_bounds import _equal_label_pairs, cut_labels

        label = cut_labels(self)[0]
        if lam == 1:
            candidates: Iterable[tuple[int, ...]] = ((int(e),) for e in np.flatnonzero(label == 0))
        else:
            candidates = _equal_label_pairs(label)
        for cut in candidates:
            keep = np.ones(self.m, dtype=bool)
            keep[list(cut)] = False
            parts, lab = self.components(keep)
            if parts > 1:
                return lab == lab[0]
        return None

    def min_cut_edges(self, lam: int, need: int, enough: int) -> tuple[list[int], bool]:
        """The edges that lie in some minimum (λ-edge) cut of G, increasing, and whether the list
        is complete. docs/theory.md, "The top level: edges in minimum cuts": uv lies in a minimum
        cut iff λ(u, v) = λ, iff G − uv has fewer than λ edge-disjoint u–v paths (every u–v cut
        contains uv). An edge at a node of degree λ needs no search (its star is a minimum cut).
        For λ = 2 only the edges whose cut label (kcut_bounds.cut_labels) is shared by another
        edge are searched: the two edges of a 2-edge cut have equal labels, so no other edge lies
        in one (a chance collision costs a search, never a missed edge; 40,000 edges: 13 s of
        searches saved). The scan stops, incomplete, once ``enough`` are found or fewer than
        ``need`` are possible, past :attr:`stop_at`, or at once when more than MIN_CUT_SCAN_EDGES
        edges would need a search (then only the edges at nodes of degree λ are listed); every
        edge of a partial list still lies in a minimum cut."""
        deg = self.degree
        at_low = (deg[self.u] == lam) | (deg[self.v] == lam)
        if int((~at_low).sum()) > MIN_CUT_SCAN_EDGES:
            return np.flatnonzero(at_low).tolist(), False
        maybe = np.ones(self.m, dtype=bool)  # edges that may lie in a minimum cut
        if lam == 2:
            from .kcut_bounds import cut_labels

            label = cut_labels(self)[0]
            _, where, count = np.unique(label, return_inverse=True, return_counts=True)
            maybe = at_low | (count[where] >= 2)
        alive = [True] * self.m
        found: list[int] = []
        for e, (a, b) in enumerate(self._ends):
            if len(found) >= enough or len(found) + self.m - e < need or (e % 64 == 0 and self.past_stop()):
                return found, False
            if not maybe[e]:
                continue
            if not at_low[e]:
                alive[e] = False
                paths = self._paths(alive, a, b, lam)[0]
                alive[e] = True
                if paths >= lam:
                    continue
            found.append(e)
        return found, True

    def past_stop(self) -> bool:
        """Whether :attr:`stop_at` is set and has passed."""
        return self.stop_at is not None and time.time() > self.stop_at

    def is_k_connected(self, mask: np.ndarray, k: int) -> bool:
        return not self.deficient_cuts(mask, k, limit=1)

    def reverse_delete(self, mask: np.ndarray, k: int, order: np.ndarray) -> np.ndarray:
        """Drop edges of ``mask`` in ``order`` while the graph stays k-edge-connected.

        Past :attr:`stop_at` it stops deleting and returns what it has: a k-edge-connected
        superset of a minimal one, which every caller may use in its place (a certificate row
        that is still valid, a restoration that is still feasible), only weaker. On a
        30,000-node cubic graph one full pass at k = 2 took 27 s, as the remaining graph thins
        out and its cycles grow long."""
        alive = mask.tolist()
        # an end of degree k keeps its edge (without it that end has fewer than k edges):
        # no path search needed, and on a k-regular graph none at all
        degree = (np.bincount(self.u[mask], minlength=self.n) + np.bincount(self.v[mask], minlength=self.n)).tolist()
        stop_at = self.stop_at
        searches = 0
        for e in order.tolist():
            if not alive[e]:
                continue
            a, b = self._ends[e]
            if degree[a] <= k or degree[b] <= k:
                continue
            searches += 1
            if stop_at is not None and searches % 16 == 0 and time.time() > stop_at:
                break
            alive[e] = False
            got, _ = self._paths(alive, a, b, k)
            if got < k:
                alive[e] = True
            else:
                degree[a] -= 1
                degree[b] -= 1
        return np.array(alive, dtype=bool)

    def min_spanning_tree(self, weight: np.ndarray) -> np.ndarray:
        """Edge mask of a minimum-weight spanning tree (Kruskal; ties by edge index).

        The union-find is written out inline and the scan stops at n − 1 tree edges: this runs
        once per target and per witness, O(M²) calls on a large sparse graph."""
        parent = list(range(self.n))
        chosen: list[int] = []
        need = self.n - 1
        uu, vv = self._ends_u, self._ends_v
        for e in np.argsort(weight, kind="stable").tolist():
            a, b = uu[e], vv[e]
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            while parent[b] != b:
                parent[b] = parent[parent[b]]
                b = parent[b]
            if a != b:
                parent[a] = b
                chosen.append(e)
                if len(chosen) == need:
                    break
        tree = np.zeros(self.m, dtype=bool)
        tree[chosen] = True
        return tree

    def reconnecting(self, attacked: np.ndarray) -> np.ndarray:
        """Mask of the attacked edges in a spanning tree that prefers unattacked edges: the
        fewest restorations that reconnect G − A, c(G − A) − 1 of them (F3; ρ_0 in F6)."""
        return self.min_spanning_tree(attacked.astype(float)) & attacked

    def merging_edges(self, attacked_mask: np.ndarray, order: list[int]) -> list[int]:
        """The edges of ``order`` (attacked ones) that, restored one after another, each join two
        components of G minus the attacked edges."""
        uf = UnionFind(self.n)
        uu, vv = self._ends_u, self._ends_v  # plain ints: numpy scalars cost more than the search
        for e in np.flatnonzero(~attacked_mask).tolist():
            uf.union(uu[e], vv[e])
        return [e for e in order if uf.union(uu[e], vv[e])]
