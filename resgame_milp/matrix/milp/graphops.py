"""Fast connectivity primitives on edge masks, used inside the MILP loops.

A subgraph H of G is a boolean mask over the canonical edge list. k-edge-connectivity is
decided by unit-capacity augmenting paths (at most k BFS per vertex pair: k ≤ λ is small,
and a plain BFS over an adjacency list beats a general max-flow call with its input checks
by an order of magnitude here). Dropping one edge e = (u, w) from a k-edge-connected H keeps
it k-edge-connected iff there are still k edge-disjoint u–w paths in H − e (any cut that
loses e separates u and w), so reverse-delete costs one path search per edge.
"""

from __future__ import annotations

import numpy as np

from ...graphs import Network

#: Above this many nodes λ(G) comes from path searches along a spanning tree
#: (:meth:`EdgeGraph._lambda_by_tree_edges`) instead of n − 1 compiled max-flows.
LOCAL_LAMBDA_NODES = 1000

#: λ(G) of recent graphs, keyed by (n, edges): each level builds its own EdgeGraph of G.
_LAMBDA: dict[tuple[int, tuple[tuple[int, int], ...]], int] = {}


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
        source side of a minimum cut (Ford–Fulkerson), and either serves as the deficient set."""
        flow = [0] * self.m
        adj = self.adj
        n = self.n
        ends = self._ends

        def grow(layer: list[int], mine: list[int], other: list[int], sign: int) -> tuple[list[int], int]:
            """One BFS layer of one side: mine[y] = the tree edge that reached y. The forward side
            (sign 1) moves x -> y where the residual capacity allows; the backward side (sign -1)
            looks for x with capacity x -> y. Returns the next layer and a meeting node or -1."""
            nxt: list[int] = []
            for x in layer:
                for y, e, d in adj[x]:
                    if mine[y] != -2 or not alive[e] or sign * d * flow[e] >= 1:
                        continue
                    mine[y] = e
                    if other[y] != -2:
                        return nxt, y
                    nxt.append(y)
            return nxt, -1

        def push(node: int, stop: int, tree: list[int], sign: int) -> None:
            """One unit of flow along a tree path between node and stop, toward t: into node on the
            forward tree (sign 1), out of node on the backward tree (sign -1)."""
            while node != stop:
                e = tree[node]
                a, b = ends[e]
                flow[e] += 1 if (node == b) == (sign == 1) else -1
                node = a if node == b else b

        for found in range(k):
            # prev_f[x]: edge into x on the forward tree (-1 at s); next_b[x]: edge out of x on
            # the backward tree (-1 at t); -2 = not reached
            prev_f = [-2] * n
            next_b = [-2] * n
            prev_f[s] = -1
            next_b[t] = -1
            front, back = [s], [t]
            meet = -1
            while front and back and meet < 0:
                if len(front) <= len(back):
                    front, meet = grow(front, prev_f, next_b, 1)
                else:
                    back, meet = grow(back, next_b, prev_f, -1)
            if meet < 0:
                if not front:
                    return found, [p != -2 for p in prev_f]
                return found, [b == -2 for b in next_b]
            push(meet, s, prev_f, 1)
            push(meet, t, next_b, -1)
        return k, None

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

    def edge_connectivity(self) -> int:
        """λ(G) of the whole graph (G is connected, so λ ≥ 1); computed once per graph."""
        cached = getattr(self, "_lambda", None)
        if cached is not None:
            return int(cached)
        key = (self.n, tuple(self._ends))
        k = _LAMBDA.get(key)
        if k is None:  # compiled max-flows (scipy), kept for the other EdgeGraphs of this graph
            from ...connectivity import edge_connectivity

            degree = np.bincount(np.r_[self.u, self.v], minlength=self.n)
            # a vertex of degree 1 settles it (G is connected): no n − 1 max-flows on a leafy graph
            if self.n >= 2 and degree.min() == 1:
                k = 1
            elif self.n > LOCAL_LAMBDA_NODES and degree.min() <= 3:
                # a bridge or a 2-edge cut, found through the cut labels, decides it
                from .kcut_bounds import lambda_at_most_three

                k = lambda_at_most_three(self, int(degree.min()))
            elif self.n > LOCAL_LAMBDA_NODES:
                k = self._lambda_by_tree_edges(int(degree.min()))
            else:
                k = edge_connectivity(self.n, self._ends)
            if len(_LAMBDA) >= 16:
                _LAMBDA.pop(next(iter(_LAMBDA)))
            _LAMBDA[key] = k
        self._lambda = k
        return k

    def _lambda_by_tree_edges(self, min_degree: int) -> int:
        """λ(G) of a connected graph as the minimum of λ(a, b) over the edges ab of one spanning tree.

        Every minimum cut δ(S) is crossed by some tree edge ab (the tree connects S to its
        complement), so λ(a, b) ≤ λ(G), and λ(a, b) ≥ λ(G) for any pair. The ends of an edge are
        joined by short paths in a sparse graph, so the bidirectional search finds up to
        ``min_degree`` of them by exploring small balls (grid:150x150: 9.9 s against 97 s of
        n − 1 compiled max-flows, each paying for a 45,000-edge sparse matrix; the engine takes
        the cut labels there instead, as for every minimum degree ≤ 3)."""
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import breadth_first_order

        adj = coo_matrix((np.ones(self.m), (self.u, self.v)), shape=(self.n, self.n)).tocsr()
        _, parent = breadth_first_order(adj + adj.T, 0, directed=False, return_predecessors=True)
        alive = [True] * self.m
        best = min_degree
        for child in range(1, self.n):
            got, _ = self._paths(alive, int(parent[child]), child, best)
            if got < best:
                best = got
                if best <= 1:
                    break
        return best

    def min_cut_side(self, lam: int) -> np.ndarray:
        """A node set S with |δ(S)| = λ(G) = ``lam`` (computed once per EdgeGraph): a node of
        degree λ when there is one, else the first deficient set of the (λ + 1)-search."""
        cached = getattr(self, "_min_cut", None)
        if cached is None:
            degree = np.bincount(np.r_[self.u, self.v], minlength=self.n)
            if int(degree.min()) == lam:
                cached = np.zeros(self.n, dtype=bool)
                cached[int(np.argmin(degree))] = True
            else:
                cached = self.deficient_cuts(np.ones(self.m, dtype=bool), lam + 1, limit=1)[0]
            self._min_cut = cached
        return cached

    def is_k_connected(self, mask: np.ndarray, k: int) -> bool:
        return not self.deficient_cuts(mask, k, limit=1)

    def reverse_delete(self, mask: np.ndarray, k: int, order: np.ndarray) -> np.ndarray:
        """Drop edges of ``mask`` in ``order`` while the graph stays k-edge-connected."""
        alive = mask.tolist()
        # an end of degree k keeps its edge (without it that end has fewer than k edges):
        # no path search needed, and on a k-regular graph none at all
        degree = (np.bincount(self.u[mask], minlength=self.n) + np.bincount(self.v[mask], minlength=self.n)).tolist()
        for e in order.tolist():
            if not alive[e]:
                continue
            a, b = self._ends[e]
            if degree[a] <= k or degree[b] <= k:
                continue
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

    def merging_edges(self, attacked_mask: np.ndarray, order: list[int]) -> list[int]:
        """The edges of ``order`` (attacked ones) that, restored one after another, each join two
        components of G minus the attacked edges."""
        uf = UnionFind(self.n)
        uu, vv = self._ends_u, self._ends_v  # plain ints: numpy scalars cost more than the search
        for e in np.flatnonzero(~attacked_mask).tolist():
            uf.union(uu[e], vv[e])
        return [e for e in order if uf.union(uu[e], vv[e])]
