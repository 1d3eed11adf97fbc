"""Graph automorphisms as edge permutations, and orbit separation of certificate rows.

An automorphism g of G maps every k-certificate S (a spanning subgraph with λ(V, S) ≥ k) to
a k-certificate g(S), so every image of a pooled certificate is a valid covering row of the
attacker's master (``docs/theory.md`` F5). On symmetric graphs (hypercubes: 384 and 3840
automorphisms; the dodecahedron: 120; grids: 8) the master otherwise rediscovers the same
certificate in every position, one re-solve at a time. Validity never depends on having the
whole group: any set of automorphisms gives valid rows, so the search is capped in time
(networkx's VF2 has no time limit and took 39 s on a random 5-regular graph with 200 nodes,
so the generators are found here by individualisation and refinement instead).

|g(S) ∩ A| = Σ_{e∈S} A[g(e)], so for a master solution y all pooled rows under all group
elements are checked at once as the product Y C^T with Y[i, e] = y[g_i(e)] and C the
certificate incidence matrix.
"""

from __future__ import annotations

import functools
import time
from typing import Any

import numpy as np

from ...graphs import Network

#: Most automorphisms kept (the closure stops there).
MAX_GROUP = 4096
#: Most entries (group elements × M) the closure may store: complete:447 (M = 99,681, a
#: symmetric group) held 4,096 permutations as Python tuples, 18 GB; capped, at most 80 MB of
#: int32, and only graphs with M > 4,882 keep fewer than MAX_GROUP elements.
MAX_GROUP_CELLS = 20_000_000
#: Most multiply-adds of one orbit check (group size × rows × M); above it a random part of
#: the group is checked each time.
MAX_CHECK = 30_000_000
#: Seconds the generator search may take (checked before every refinement).
SEARCH_SECONDS = 0.3


class _Budget(Exception):
    """The search ran out of time: keep the generators found so far."""


def _refine(nbrs: list[np.ndarray], colors: np.ndarray, stop: float) -> np.ndarray:
    """Colour refinement (1-WL) to the coarsest equitable partition finer than ``colors``.

    New colours are ranks of (colour, sorted neighbour colours), so the result does not
    depend on vertex names: isomorphic inputs give corresponding colourings.
    """
    count = len(np.unique(colors))
    while True:
        if time.perf_counter() > stop:
            raise _Budget
        sig = [(int(colors[v]), tuple(sorted(colors[nb].tolist()))) for v, nb in enumerate(nbrs)]
        rank = {x: i for i, x in enumerate(sorted(set(sig)))}
        colors = np.array([rank[x] for x in sig], dtype=np.int64)
        if len(rank) == count:
            return colors
        count = len(rank)


def _individualise(colors: np.ndarray, v: int) -> np.ndarray:
    out = colors * 2
    out[v] += 1
    return out


def _target(colors: np.ndarray) -> np.ndarray:
    """The vertices of the first colour class with more than one vertex (empty: discrete)."""
    counts = np.bincount(colors)
    big = np.flatnonzero(counts > 1)
    return np.flatnonzero(colors == big[0]) if big.size else np.zeros(0, dtype=np.int64)


def vertex_automorphism_generators(net: Network, seconds: float = SEARCH_SECONDS) -> list[np.ndarray]:
    """Generators of (a subgroup of) Aut(G) as vertex permutations, by individualisation and
    refinement (the scheme of nauty, without its pruning by invariants): a first path of
    individualised vertices down to a discrete colouring, then, level by level from the
    bottom, a search for an automorphism fixing the earlier path vertices and moving the
    path vertex to each other vertex of its cell not yet in its orbit. The time budget is
    checked before every refinement; on expiry the generators found so far are returned.
    """
    n = net.n
    nbrs: list[list[int]] = [[] for _ in range(n)]
    for a, b in net.edges:
        nbrs[a].append(b)
        nbrs[b].append(a)
    nb = [np.asarray(x, dtype=np.int64) for x in nbrs]
    edge_set = set(net.edges)
    stop = time.perf_counter() + seconds
    gens: list[np.ndarray] = []

    def is_auto(p: np.ndarray) -> bool:
        return all((min(p[a], p[b]), max(p[a], p[b])) in edge_set for a, b in net.edges)

    try:
        colors = _refine(nb, np.zeros(n, dtype=np.int64), stop)
        path: list[tuple[np.ndarray, np.ndarray, int]] = []  # (colouring, target cell, chosen)
        while True:
            cell = _target(colors)
            if cell.size == 0:
                break
            v = int(cell[0])
            path.append((colors, cell, v))
            colors = _refine(nb, _individualise(colors, v), stop)
        leaf0 = colors
        sizes0 = [len(c) for _, c, _ in path]

        def search(cols: np.ndarray, depth: int) -> np.ndarray | None:
            """A leaf below ``cols`` equivalent to leaf0 (DFS over the target cells)."""
            cell = _target(cols)
            if cell.size == 0:
                perm = np.empty(n, dtype=np.int64)
                perm[np.argsort(leaf0)] = np.argsort(cols)  # same colour ↦ same colour
                return perm if is_auto(perm) else None
            if depth >= len(sizes0) or cell.size != sizes0[depth]:
                return None
            for u in cell.tolist():
                found = search(_refine(nb, _individualise(cols, u), stop), depth + 1)
                if found is not None:
                    return found
            return None

        for depth in range(len(path) - 1, -1, -1):
            cols, cell, v = path[depth]
            level_gens = list(gens)  # generators found below fix the path vertices above
            for w in cell.tolist():
                if w == v or _in_orbit(level_gens, v, w, n):
                    continue
                perm = search(_refine(nb, _individualise(cols, w), stop), depth + 1)
                if perm is not None:
                    gens.append(perm)
                    level_gens.append(perm)
    except _Budget:
        pass
    return gens


def _in_orbit(gens: list[np.ndarray], v: int, w: int, n: int) -> bool:
    if not gens:
        return False
    seen = {v}
    stack = [v]
    while stack:
        x = stack.pop()
        for g in gens:
            y = int(g[x])
            if y == w:
                return True
            if y not in seen:
                seen.add(y)
                stack.append(y)
    return False


def nauty_generators(net: Network) -> list[np.ndarray] | None:
    """Generators of Aut(G) from nauty (B. D. McKay and A. Piperno, "Practical graph isomorphism,
    II", J. Symbolic Comput. 60 (2014)) through pynauty, or None when pynauty is not installed."""
    try:
        import pynauty
    except ImportError:
        return None
    adj: dict[int, list[int]] = {i: [] for i in range(net.n)}
    for a, b in net.edges:
        adj[a].append(b)
        adj[b].append(a)
    colours = stable_colouring(net.n, adj)
    if len(set(colours)) == net.n:  # every vertex told apart: only the identity
        return []
    classes: dict[int, set[int]] = {}
    for v, c in enumerate(colours):
        classes.setdefault(c, set()).add(v)
    graph = pynauty.Graph(net.n, directed=False, adjacency_dict=adj, vertex_coloring=list(classes.values()))
    gens, *_ = pynauty.autgrp(graph)
    return [np.asarray(g, dtype=np.int64) for g in gens]


def stable_colouring(n: int, adj: dict[int, list[int]], depth: int = 3, rounds: int = 50) -> list[int]:
    """A vertex colouring that every automorphism preserves, as fine as cheaply possible.

    Start: degree and the sizes of the BFS layers at distances 1..``depth`` (equal for a vertex
    and its image under any automorphism); then colour refinement (a vertex's new colour is its
    colour with the multiset of its neighbours' colours) until stable. Automorphisms map each
    colour class onto itself, so nauty may search within the classes only: on a random
    3-regular graph with 2,000 vertices, where the plain call took 15 s, the classes are
    singletons and no search is needed at all.
    """
    m = sum(len(x) for x in adj.values()) // 2
    if m > 10 * n:  # dense: BFS layers cost O(n·m); degrees and refinement only
        depth = 0
    start = []
    for v in range(n):
        seen = {v}
        layer = [v]
        sizes = [len(adj[v])]
        for _ in range(depth):
            nxt = []
            for x in layer:
                for y in adj[x]:
                    if y not in seen:
                        seen.add(y)
                        nxt.append(y)
            sizes.append(len(nxt))
            layer = nxt
        start.append(tuple(sizes))
    colours = _renumber(start)
    for _ in range(rounds):
        sig = [(colours[v], tuple(sorted(colours[w] for w in adj[v]))) for v in range(n)]
        new = _renumber(sig)
        if len(set(new)) == len(set(colours)):
            break
        colours = new
    return colours


def _renumber(keys: list[Any]) -> list[int]:
    """Colours 0, 1, ... by sorted key (the same keys get the same colour)."""
    table = {k: i for i, k in enumerate(sorted(set(keys)))}
    return [table[k] for k in keys]


@functools.lru_cache(maxsize=8)
def vertex_generators(net: Network, method: str = "auto", seconds: float = SEARCH_SECONDS) -> list[np.ndarray]:
    """Generators of Aut(G) as vertex permutations: nauty ("auto" when pynauty is installed, or
    "nauty") or our time-bounded search ("search", and "auto" without pynauty)."""
    found = nauty_generators(net) if method in ("auto", "nauty") else None
    if found is None and method == "nauty":
        from ...errors import InputError

        raise InputError("automorphisms 'nauty' needs pynauty (pip install pynauty)")
    return found if found is not None else vertex_automorphism_generators(net, seconds)


def edge_automorphisms(
    net: Network, max_group: int = MAX_GROUP, seconds: float = SEARCH_SECONDS, method: str = "auto"
) -> np.ndarray:
    """Automorphisms of ``net`` as edge permutations, shape (g, M), identity first (read-only).

    Generators come from nauty (``method`` "auto" or "nauty"; pynauty is a dependency) or from
    :func:`vertex_automorphism_generators` (time-bounded; "search", and "auto" without pynauty);
    the group they generate is closed under composition up to ``max_group`` elements (a subgroup
    at worst, which is enough: every element gives valid rows). Cached per process, so the
    levels of one matrix search once, not once each.
    """
    # a vertex permutation moves edge (a, b) to (p[a], p[b]); its index comes from a sorted key
    # array (vectorised: a symmetric group on 447 nodes has 446 generators of 99,681 edges each)
    ends = np.asarray(net.edges, dtype=np.int64).reshape(-1, 2)
    keys = ends[:, 0] * net.n + ends[:, 1]
    by_key = np.argsort(keys, kind="stable")
    sorted_keys = keys[by_key]
    gens = []
    for p in vertex_generators(net, method, seconds):
        pa, pb = np.asarray(p, dtype=np.int64)[ends[:, 0]], np.asarray(p, dtype=np.int64)[ends[:, 1]]
        moved = np.minimum(pa, pb) * net.n + np.maximum(pa, pb)
        gens.append(by_key[np.searchsorted(sorted_keys, moved)].astype(np.int32))
    cap = max(1, min(max_group, MAX_GROUP_CELLS // max(net.m, 1)))
    perms = _closure(gens, cap) if gens else np.arange(net.m, dtype=np.int32)[None, :]
    perms.setflags(write=False)  # shared through the cache
    return perms


def _closure(gens: list[np.ndarray], max_group: int) -> np.ndarray:
    """The group generated by ``gens`` (breadth first, capped at ``max_group`` elements), shape
    (g, M) int32: the identity first, then the others in lexicographic order (as sorted tuples
    would be). Elements are kept as int32 rows keyed by their bytes: 4 bytes per entry where a
    tuple of Python ints took about 36."""
    m = len(gens[0])
    ident = np.arange(m, dtype=np.int32)
    gens32 = [np.asarray(q, dtype=np.int32) for q in gens]
    seen = {ident.tobytes()}
    found = [ident]
    frontier = [ident]
    while frontier and len(found) < max_group:
        nxt = []
        for p in frontier:
            for q in gens32:
                r = q[p]  # e ↦ q(p(e))
                key = r.tobytes()
                if key not in seen:
                    seen.add(key)
                    found.append(r)
                    nxt.append(r)
                    if len(found) >= max_group:
                        break
            if len(found) >= max_group:
                break
        frontier = nxt
    rest = np.asarray(found[1:], dtype=np.int32).reshape(-1, m)
    if len(rest) > 1:
        rest = rest[np.lexsort(rest.T[::-1])]
    return np.concatenate([ident[None, :], rest])


class OrbitPool:
    """Certificates of one level and their images under a group of edge permutations."""

    def __init__(self, perms: np.ndarray, m: int):
        self.perms = perms
        self.m = m
        self.rows: list[np.ndarray] = []
        self.keys: set[bytes] = set()
        self._buf = np.zeros((0, m))  # the incidence rows, with room to grow
        self._filled = 0
        self._calls = 0

    def _key(self, idx: np.ndarray) -> bytes:
        return np.sort(idx).astype(np.int32).tobytes()

    def known(self, idx: np.ndarray) -> bool:
        return self._key(idx) in self.keys

    def add(self, idx: np.ndarray) -> bool:
        """Record a pooled certificate; False if it (as an edge set) is already there."""
        key = self._key(idx)
        if key in self.keys:
            return False
        self.keys.add(key)
        self.rows.append(np.sort(idx).astype(np.int32))
        return True

    def incidence(self) -> np.ndarray:
        """The rows as a 0/1 matrix (rows × M), a view of a buffer that doubles when full (a
        copy of the whole matrix per added row cost hypercube:5's level 2 2.5 s in 90)."""
        n = len(self.rows)
        if self._filled != n:
            if n > self._buf.shape[0]:
                grown = np.zeros((max(2 * self._buf.shape[0], n, 64), self.m))
                grown[: self._filled] = self._buf[: self._filled]
                self._buf = grown
            for i, r in enumerate(self.rows[self._filled :], start=self._filled):
                self._buf[i, r] = 1.0
            self._filled = n
        return self._buf[:n]

    def violated(self, y: np.ndarray, tau: float, limit: int, eps: float = 1e-6) -> list[np.ndarray]:
        """Up to ``limit`` new images g(S) with y(g(S)) < τ, most violated first."""
        if len(self.perms) <= 1 or not self.rows:
            return []
        perms = self.perms
        inc = self.incidence()
        if perms.shape[0] * inc.size > MAX_CHECK:  # a random part of the group per call
            self._calls += 1
            rng = np.random.default_rng(self._calls)
            keep = max(1, MAX_CHECK // max(inc.size, 1))
            perms = perms[rng.choice(perms.shape[0], size=min(keep, perms.shape[0]), replace=False)]
        counts = y[perms] @ inc.T  # (g, p): y(g(S_j))
        gi, sj = np.nonzero(counts < tau - eps)
        if gi.size == 0:
            return []
        order = np.argsort(counts[gi, sj], kind="stable")
        out: list[np.ndarray] = []
        for o in order.tolist():
            img = np.sort(perms[gi[o]][self.rows[sj[o]]])
            key = img.astype(np.int32).tobytes()
            if key in self.keys:
                continue
            self.keys.add(key)
            self.rows.append(img.astype(np.int32))
            out.append(img.astype(np.int32))
            if len(out) >= limit:
                break
        return out


def orbit_of(perms: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """The distinct images g(S) of the edge set ``idx`` under ``perms``, one sorted row each."""
    return np.unique(np.sort(perms[:, idx], axis=1), axis=0).astype(np.int32)


def invariant_certificates(
    is_certificate: Any, perms: np.ndarray, tries: int, seed: int = 0, deadline: float | None = None
) -> list[tuple[int, np.ndarray]]:
    """The smallest certificates found that cyclic subgroups of the group fix, each with its whole
    orbit.

    For a random element g, the edges fall into the cycles of g; removing whole cycles (in random
    order) while ``is_certificate(mask)`` holds ends with a certificate S that g maps onto
    itself. Its orbit under the group then has at most |group| / order(g) members instead of up
    to |group|: the covering master gets every position of S in few rows, and the row set is
    closed under the group (docs/theory.md, "Symmetry: seeding a level with whole orbits").
    Returns (|S|, orbit) pairs for the distinct orbits of the smallest |S| met in ``tries``
    elements, smaller orbits first. (Only those get their orbit computed: on hypercube:5 the
    orbit, 3,840 images sorted, costs more than the removals.)
    """
    rng = np.random.default_rng(seed)
    m = perms.shape[1]
    found: dict[bytes, np.ndarray] = {}
    best = m + 1
    for _ in range(tries):
        if len(perms) <= 1 or (deadline is not None and time.time() >= deadline):
            break
        g = perms[int(rng.integers(1, len(perms)))]
        mask = np.ones(m, dtype=bool)
        label = edge_orbits(g[None, :])  # the cycles of g: its orbits on the edges
        cycles = [np.flatnonzero(label == c) for c in range(int(label.max()) + 1)]
        for i in rng.permutation(len(cycles)).tolist():
            c = cycles[i]
            mask[c] = False
            if not is_certificate(mask):
                mask[c] = True
        size = int(mask.sum())
        if size > best:
            continue
        if size < best:
            best, found = size, {}
        orbit = orbit_of(perms, np.flatnonzero(mask))
        found.setdefault(orbit[0].tobytes(), orbit)
    return sorted(((best, orbit) for orbit in found.values()), key=lambda x: len(x[1]))


def stabiliser(perms: np.ndarray, ones: np.ndarray, zeros: np.ndarray) -> np.ndarray:
    """The elements of ``perms`` that map the edge sets ``ones`` and ``zeros`` onto themselves."""
    m = perms.shape[1]
    keep = np.ones(len(perms), dtype=bool)
    for fixed in (ones, zeros):
        if len(fixed):
            member = np.zeros(m, dtype=bool)
            member[fixed] = True
            keep &= member[perms[:, fixed]].all(axis=1)
    return perms[keep]


def edge_orbits(perms: np.ndarray) -> np.ndarray:
    """Orbit label of every edge under the group generated by ``perms``."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    m = perms.shape[1]
    src = np.tile(np.arange(m), len(perms))
    graph = coo_matrix((np.ones(src.size), (src, perms.ravel())), shape=(m, m))
    return connected_components(graph, directed=False)[1]


#: lex_leader_pairs of recent groups: every level of one matrix asks for the same group's pairs
#: (the perms array from the edge_automorphisms cache; kept here so that its id is not reused).
_LEX_CACHE: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def lex_leader_pairs(perms: np.ndarray, deadline: float | None = None) -> np.ndarray:
    """:func:`lex_leader_pairs_of`, computed once per perms array (a list cut short by the
    deadline is valid but not kept)."""
    hit = _LEX_CACHE.get(id(perms))
    if hit is not None and hit[0] is perms:
        return hit[1]
    pairs, complete = lex_leader_pairs_of(perms, deadline)
    if not complete:
        return pairs
    pairs.setflags(write=False)  # shared by the levels
    if len(_LEX_CACHE) >= 8:
        _LEX_CACHE.pop(next(iter(_LEX_CACHE)))
    _LEX_CACHE[id(perms)] = (perms, pairs)
    return pairs


def lex_leader_pairs_of(perms: np.ndarray, deadline: float | None = None) -> tuple[np.ndarray, bool]:
    """Pairs (i, j), i < j, with y_i ≥ y_j valid for the lexicographically largest point of
    every orbit: shape (p, 2), and whether the list is complete (``deadline``, a time.time()
    value, stops it between edges: the pairs of every edge handled are valid on their own).

    For g in the pointwise stabiliser of edges 0..i−1, y ≥_lex g(y) compares first at i, so
    y_i ≥ y_{g(i)} for every j = g(i) in the orbit of i under that stabiliser (the
    "first moved point" form of lex-leader symmetry breaking; Margot, "Symmetry in integer
    linear programming", 2010). Any set of group elements gives valid pairs; orbits are taken
    under the group the kept elements generate, so a capped closure still gives whole orbits
    of a subgroup.
    """
    m = perms.shape[1]
    pairs: list[tuple[int, int]] = []
    cur = np.asarray(perms)
    for i in range(m):
        if len(cur) <= 1:
            break
        if deadline is not None and time.time() > deadline:
            return np.asarray(pairs, dtype=np.int32).reshape(-1, 2), False
        label = edge_orbits(cur)
        pairs.extend((i, int(j)) for j in np.flatnonzero(label == label[i]) if j != i)
        cur = cur[cur[:, i] == i]
    return np.asarray(pairs, dtype=np.int32).reshape(-1, 2), True
