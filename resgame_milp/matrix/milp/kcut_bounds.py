"""Combinatorial bounds on the minimum k-way cuts λ_k (column 0 of λ̂_G, ``docs/theory.md`` F2).

Lower bound. In a partition of V into k connected parts, 2|δ(P)| = Σ_i |δ(V_i)|, so
λ_k ≥ ⌈½ min_{s_1+…+s_k = n} Σ_i β(s_i)⌉ for any β(s) ≤ min{|δ(S)| : |S| = s}. We use
* β(s) exact over connected sets for s ≤ s_0 (enumerated), and the cheapest composition of
  connected pieces for sets that need not be connected;
* β(s) = β(n − s) for s ≥ n − s_0 (a set and its complement share their boundary);
* otherwise max(λ, ⌈μ_2 s (n − s) / n⌉) with μ_2 the algebraic connectivity (Fiedler).
The minimum over part sizes is a small dynamic programme, one pass for every k.

Upper bound. Split one small connected set (up to three nodes) off a part of the previous
optimal partition: λ_k ≤ λ_{k−1} + (edges between the set and the rest of its part).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from .graphops import EdgeGraph

#: Cap on the number of connected node sets enumerated for the bounds.
MAX_SETS = 60_000


def _bitmask_adjacency(eg: EdgeGraph) -> tuple[list[int], list[int]]:
    """Each node's neighbours as a bitmask, and its degree."""
    nbr = [0] * eg.n
    for a, b in eg._ends:
        nbr[a] |= 1 << b
        nbr[b] |= 1 << a
    return nbr, [x.bit_count() for x in nbr]


def connected_sets(eg: EdgeGraph, max_size: int, cap: int = MAX_SETS) -> dict[int, list[int]]:
    """Connected node sets as bitmasks, by size (stops growing when ``cap`` is reached)."""
    nbr, _ = _bitmask_adjacency(eg)
    layers = {1: [1 << v for v in range(eg.n)]}
    total = eg.n
    for size in range(2, min(max_size, eg.n - 1) + 1):
        nxt: set[int] = set()
        for s in layers[size - 1]:
            frontier = 0
            x = s
            while x:
                low = x & -x
                frontier |= nbr[low.bit_length() - 1]
                x ^= low
            frontier &= ~s
            while frontier:
                low = frontier & -frontier
                nxt.add(s | low)
                frontier ^= low
            if len(nxt) + total > cap:
                return layers
        if not nxt:
            break
        layers[size] = list(nxt)
        total += len(nxt)
    return layers


def _boundary(nbr: list[int], deg: list[int], mask: int) -> int:
    """|δ(S)| for the node bitmask S: its degree sum less twice its internal edges."""
    total = 0
    x = mask
    while x:
        low = x & -x
        v = low.bit_length() - 1
        total += deg[v] - (nbr[v] & mask).bit_count()
        x ^= low
    return total


#: Largest graph whose Fiedler value μ₂ (dense eigensolver, O(n³)) enters the bounds; above it
#: the spectral bound is dropped, which only weakens the bounds (2,000 nodes: about 2 s).
MAX_SPECTRAL_NODES = 2000


#: Most pairs of edges :func:`nontrivial_min_cut` checks before it answers "unknown".
MAX_CUT_PAIRS = 20_000


def cut_labels(eg: EdgeGraph, seed: int = 0) -> tuple[np.ndarray, dict[int, int], np.ndarray]:
    """Random cut-space labels of the edges: (label, tree edge -> node below it, subtree sizes).

    A BFS spanning tree from node 0; each non-tree edge gets a random 64-bit label, each tree
    edge the XOR of the labels of the non-tree edges crossing its fundamental cut. The labels
    of the edges of any cut XOR to 0: a bridge has label 0, and two edges of a 2-edge cut (of a
    bridgeless graph) have equal labels (docs/theory.md, "Lower bounds for column 0").
    Computed once per EdgeGraph and seed (λ, the minimum-cut side and the top level's scan all
    ask: 0.33 s each on 96,000 edges); the arrays are read-only."""
    memo = eg.__dict__.setdefault("_cut_labels", {})
    if seed not in memo:
        label, child_of, size = _cut_labels(eg, seed)
        label.setflags(write=False)
        size.setflags(write=False)
        memo[seed] = (label, child_of, size)
    return memo[seed]


def _cut_labels(eg: EdgeGraph, seed: int) -> tuple[np.ndarray, dict[int, int], np.ndarray]:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import breadth_first_order

    n, m = eg.n, eg.m
    adj = coo_matrix((np.ones(m), (eg.u, eg.v)), shape=(n, n)).tocsr()
    order, parent = breadth_first_order(adj + adj.T, 0, directed=False, return_predecessors=True)
    child_of: dict[int, int] = {}  # tree edge -> the node below it
    for e, (a, b) in enumerate(zip(eg.u.tolist(), eg.v.tolist(), strict=True)):
        if parent[b] == a:
            child_of[e] = b
        elif parent[a] == b:
            child_of[e] = a
    in_tree = np.zeros(m, dtype=bool)
    in_tree[list(child_of)] = True
    rng = np.random.default_rng(seed)
    label = np.zeros(m, dtype=np.uint64)
    x = np.zeros(n, dtype=np.uint64)
    for e in np.flatnonzero(~in_tree):
        r = np.uint64(rng.integers(1, 2**63, dtype=np.int64))
        label[e] = r
        x[eg.u[e]] ^= r
        x[eg.v[e]] ^= r
    sub = x.copy()  # XOR over each subtree, children before parents
    size = np.ones(n, dtype=np.int64)
    for v in order[::-1]:
        p = parent[v]
        if p >= 0:
            sub[p] ^= sub[v]
            size[p] += size[v]
    for e, c in child_of.items():
        label[e] = sub[c]
    return label, child_of, size


def _part_sizes_without(eg: EdgeGraph, removed: list[int]) -> np.ndarray:
    """Sizes of the components of G minus the edges ``removed`` (one entry per component)."""
    from ...connectivity import components

    keep = np.ones(eg.m, dtype=bool)
    keep[removed] = False
    _, lab = components(eg.n, np.stack([eg.u, eg.v], axis=1)[keep])
    return np.bincount(lab)


def _equal_label_pairs(label: np.ndarray):
    """Every pair of edges (e, f), e < f, with equal labels: the candidate 2-edge cuts."""
    classes: dict[int, list[int]] = {}
    for e, lab in enumerate(label.tolist()):
        classes.setdefault(lab, []).append(e)
    for members in classes.values():
        for i, e in enumerate(members):
            for f in members[i + 1 :]:
                yield e, f


def lambda_at_most_three(eg: EdgeGraph, min_degree: int = 3) -> int:
    """λ(G) of a connected graph whose minimum degree is 2 or 3, from the cut labels: 1 if some
    edge has label 0 and is a bridge, else the minimum degree if it is 2, else 2 if two edges
    with equal labels form a cut, else 3.
    Each candidate is checked by removing it, so a chance label collision is never believed;
    a real bridge or 2-cut always has such labels, so none is missed."""
    label, _, _ = cut_labels(eg)
    if any(len(_part_sizes_without(eg, [int(e)])) > 1 for e in np.flatnonzero(label == 0)):
        return 1
    if min_degree <= 2:
        return min_degree
    # a class of real 2-cuts answers at its first pair
    return 2 if any(len(_part_sizes_without(eg, [e, f])) > 1 for e, f in _equal_label_pairs(label)) else 3


#: Most edge pairs whose labels the λ = 3 search XORs (M(M − 1)/2); above it
#: :func:`three_cuts` answers "unknown" (measured: 3,000 edges 1.4 s, 6,000 edges 7.1 s, so the
#: cap, about 6,300 edges, keeps it under 10 s; it also stops at the EdgeGraph's deadline).
MAX_TRIPLE_PAIRS = 20_000_000


#: Complete results of :func:`three_cuts` and :func:`boundary_profile` for the last few graphs,
#: keyed by (what, n, edges, arguments): the engine's seeds work on the full graph's EdgeGraph and
#: column 0 on its own, and both ask for the same graph (three_cuts: 1.4 s each at 3,000 edges;
#: boundary_profile: up to 2 s on large graphs). Only results not cut short by a deadline are kept.
_MEMO: dict[tuple[Any, ...], Any] = {}
_MEMO_SIZE = 8


def _memo_key(what: str, eg: EdgeGraph, *args: Any) -> tuple[Any, ...]:
    return (what, eg.n, tuple(eg._ends), *args)


def _remember(key: tuple[Any, ...], value: Any) -> None:
    if len(_MEMO) >= _MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))  # the oldest entry
    _MEMO[key] = value


def _xor_triples(eg: EdgeGraph, label: np.ndarray):
    """Edge triples e < f < g with label[e] ^ label[f] == label[g], a chunk of 256 rows of pair
    XORs at a time looked up in the sorted labels; yields None before each chunk started past
    ``eg.stop_at`` (the caller gives up there)."""
    m = eg.m
    by_label = np.argsort(label, kind="stable")
    sorted_label = label[by_label]
    columns = np.arange(m)
    for start in range(0, m, 256):
        if eg.past_stop():
            yield None
        rows = np.arange(start, min(m, start + 256))
        want = label[rows, None] ^ label[None, :]
        pos = np.minimum(np.searchsorted(sorted_label, want), m - 1)
        hit = (sorted_label[pos] == want) & (columns[None, :] > rows[:, None])
        for i, f in zip(*np.nonzero(hit), strict=True):
            j = int(pos[i, f])
            while j < m and sorted_label[j] == want[i, f]:  # every edge g with that label
                g = int(by_label[j])
                j += 1
                if g > f:
                    yield int(rows[i]), int(f), g


def three_cuts(
    eg: EdgeGraph, label: np.ndarray | None = None, stop_at_nontrivial: bool = False
) -> tuple[list[tuple[int, ...]], list[tuple[int, ...]]] | None:
    """Every 3-edge cut of a 3-edge-connected graph as sorted edge triples: (the stars of the
    degree-3 nodes, the others, whose sides both have two or more nodes); None when the graph is
    too large for the search (:data:`MAX_TRIPLE_PAIRS`) or it has too many candidates. On a
    2-edge-connected graph it lists its 3-edge cuts too (:func:`small_cut_floors`): three edges
    whose labels XOR to 0 form a disjoint union of cuts, and without a bridge that is one cut.

    The labels of a cut XOR to 0 (:func:`cut_labels`), so every 3-edge cut {e, f, g} has
    label[g] = label[e] ^ label[f] (:func:`_xor_triples`). The stars of degree-3 nodes are cuts
    without a check; every other candidate is checked by removing it (a chance collision is
    rejected, a cut is never missed). With ``stop_at_nontrivial`` the search ends at the first cut
    with two or more nodes on each side, unless a complete list is cached. Past ``eg.stop_at``
    (a time.time() value) it gives up with None."""
    m = eg.m
    if m * (m - 1) // 2 > MAX_TRIPLE_PAIRS:
        return None
    key = _memo_key("three_cuts", eg)
    if key in _MEMO:
        return _MEMO[key]
    if label is None:
        label, _, _ = cut_labels(eg)
    degree = eg.degree.tolist()
    ends = eg._ends
    stars: dict[int, list[int]] = {}
    for e, (a, b) in enumerate(ends):
        for x in (a, b):
            if degree[x] == 3:
                stars.setdefault(x, []).append(e)
    trivial = [tuple(sorted(star)) for star in stars.values()]
    found: list[tuple[int, ...]] = []
    checked = 0
    for triple in _xor_triples(eg, label):
        if triple is None:
            return None
        e, f, g = triple
        common = set(ends[e]) & set(ends[f]) & set(ends[g])
        if common and degree[common.pop()] == 3:
            continue  # the star of a degree-3 node, already listed
        checked += 1
        if checked > MAX_CUT_PAIRS:
            return None
        # a real cut that is no star has two or more nodes on each side (a single node with 3 cut
        # edges has degree 3, and its star was skipped)
        if len(_part_sizes_without(eg, [e, f, g])) == 2:
            found.append(triple)
            if stop_at_nontrivial:
                return trivial, found
    _remember(key, (trivial, found))
    return trivial, found


#: Most edge pairs whose labels :func:`four_cuts` XORs and sorts (M(M − 1)/2; about 3,160 edges:
#: the pair arrays then take about 120 MB), and most 4-edge cuts it lists before it gives up.
MAX_QUAD_PAIRS = 5_000_000
MAX_FOUR_CUTS = 20_000


def four_cuts(eg: EdgeGraph) -> list[tuple[int, ...]] | None:
    """Every 4-edge cut of a 3-edge-connected graph as sorted edge quadruples, or None when the
    graph is too large (:data:`MAX_QUAD_PAIRS`), has too many (:data:`MAX_FOUR_CUTS`) or the
    EdgeGraph's deadline passed. docs/theory.md, "Level one at five edges (λ = 3)": the labels of
    a cut XOR to 0, so a 4-edge cut {a, b, c, d} has label[a] ^ label[b] = label[c] ^ label[d];
    all pair XORs are sorted and every two disjoint pairs with equal XORs are a candidate. Four
    edges whose labels XOR to 0 form a set of the cut space, which with λ = 3 is one cut (a union
    of two cuts would have 6 or more edges); the stars of degree-4 nodes are taken without a
    check and every other candidate is checked by removing it, so a chance collision is
    rejected and no cut is missed."""
    m = eg.m
    if m * (m - 1) // 2 > MAX_QUAD_PAIRS:
        return None
    key = _memo_key("four_cuts", eg)
    if key in _MEMO:
        return _MEMO[key]
    label = cut_labels(eg)[0]
    first, second = np.triu_indices(m, 1)
    xor = label[first] ^ label[second]
    order = np.argsort(xor, kind="stable")
    xor = xor[order]
    same = np.flatnonzero(xor[1:] == xor[:-1])  # position i: pairs order[i] and order[i + 1] agree
    if same.size > 3 * MAX_FOUR_CUTS:  # each cut gives its three pairings; collisions are rare
        return None
    degree = eg.degree
    ends = eg._ends
    found: set[tuple[int, ...]] = set()
    start = 0
    while start < same.size:  # one run of equal XORs: positions same[start] .. same[end] + 1
        end = start
        while end + 1 < same.size and same[end + 1] == same[end] + 1:
            end += 1
        run = order[same[start] : same[end] + 2]
        start = end + 1
        if eg.past_stop():
            return None
        pairs = [(int(first[i]), int(second[i])) for i in run]
        for i, (a, b) in enumerate(pairs):
            for c, d in pairs[i + 1 :]:
                quad = tuple(sorted({a, b, c, d}))
                if len(quad) < 4 or quad in found:
                    continue
                common = set(ends[a]) & set(ends[b]) & set(ends[c]) & set(ends[d])
                if not (common and degree[common.pop()] == 4) and len(_part_sizes_without(eg, list(quad))) < 2:
                    continue  # a chance collision, not a cut
                found.add(quad)
                if len(found) > MAX_FOUR_CUTS:
                    return None
    out = sorted(found)
    _remember(key, out)
    return out


#: Most anchor pairs times candidate triples :func:`five_edge_attack` examines before it gives up.
MAX_FIVE_WORK = 300_000


def _joined(cuts: list[tuple[int, ...]]) -> dict[int, set[int]]:
    """Edge -> the other edges that lie in a common cut of ``cuts`` with it (the *joined* pairs)."""
    out: dict[int, set[int]] = {}
    for cut in cuts:
        for e in cut:
            out.setdefault(e, set()).update(x for x in cut if x != e)
    return out


def disjoint_cut_attack(three: list[tuple[int, ...]]) -> tuple[list[int], tuple[int, int]] | None:
    """λ = 3, level 1, with no four edges pairwise in common 3-edge cuts: the five edges of
    :func:`five_edge_attack` from two disjoint 3-edge cuts of ``three`` (all three edges of one and
    two of the other, so each triple holds two edges of one cut), with a pair of them that no
    3-edge cut holds (one exists, or the five would hold four pairwise joined edges); None when
    no two of the first cuts tried (:data:`MAX_FIVE_WORK` pairs of cuts) are disjoint. No 4-edge
    cuts needed: on a cubic graph two non-adjacent nodes give it."""
    share = _joined(three)
    work = 0
    for i, first in enumerate(three):
        for second in three[i + 1 :]:
            work += 1
            if work > MAX_FIVE_WORK:
                return None
            if set(first).isdisjoint(second):
                attack = sorted({*first, *second[:2]})
                for e in first:
                    for g in second[:2]:
                        if g not in share[e]:
                            return attack, (min(e, g), max(e, g))
    return None


def five_edge_attack(
    three: list[tuple[int, ...]], four: list[tuple[int, ...]]
) -> tuple[list[int], tuple[int, int]] | bool | None:
    """λ = 3, level 1, when no four edges lie pairwise in common 3-edge cuts (α_1(3) ≥ 5): five
    edges A of which every three are *bad* (a 3-edge cut holds two of them, or a 4-edge cut all
    three), with a pair of A that no 3-edge cut holds; False when there are none; None when the
    search is too large (:data:`MAX_FIVE_WORK`). ``three`` and ``four`` are all the 3- and 4-edge
    cuts (:func:`disjoint_cut_attack` answers first on graphs with two disjoint ones).
    docs/theory.md, "Level one at five edges (λ = 3)": such an A makes α_1(3) = 5 (restoring all
    but the pair gives 2-edge-connectivity), and without one α_1(3) ≥ 6. Every such A holds an
    *anchor*, a pair no 3-edge cut holds that lies in a 4-edge cut or has both edges in 3-edge
    cuts, and its other three edges each share a bad triple with the anchor."""
    share = _joined(three)
    with_pair: dict[tuple[int, int], set[int]] = {}  # (e, g) -> h with {e, g, h} in a 4-edge cut
    for cut in four:
        for i, e in enumerate(cut):
            for g in cut[i + 1 :]:
                with_pair.setdefault((e, g), set()).update(x for x in cut if x != e and x != g)
    none: set[int] = set()

    def bad(a: int, b: int, c: int) -> bool:
        x, y, z = sorted((a, b, c))
        sa = share.get(x, none)
        return y in sa or z in sa or z in share.get(y, none) or z in with_pair.get((x, y), none)

    in_three = sorted(share)
    work = len(in_three) * (len(in_three) - 1) // 2  # the anchors inside E₃
    if work > MAX_FIVE_WORK:
        return None
    anchors = {pair for pair in with_pair if pair[1] not in share.get(pair[0], none)}
    anchors.update((e, g) for i, e in enumerate(in_three) for g in in_three[i + 1 :] if g not in share[e])
    for e, g in sorted(anchors):
        cand = sorted((share.get(e, none) | share.get(g, none) | with_pair.get((e, g), none)) - {e, g})
        work += 1 + len(cand) * (len(cand) - 1) // 2
        if work > MAX_FIVE_WORK:
            return None
        for i, h1 in enumerate(cand):
            for j in range(i + 1, len(cand)):
                h2 = cand[j]
                if not (bad(e, h1, h2) and bad(g, h1, h2)):
                    continue
                for h3 in cand[j + 1 :]:
                    if all(bad(*t) for t in ((e, h1, h3), (g, h1, h3), (e, h2, h3), (g, h2, h3), (h1, h2, h3))):
                        return sorted([e, g, h1, h2, h3]), (e, g)
    return False


def cocut_clique(cuts: list[tuple[int, ...]]) -> list[int] | None:
    """Four edges every two of which lie in a common cut of ``cuts`` (a 4-clique of the graph
    joining the edges of each cut), or None."""
    nbr = _joined(cuts)
    for e in sorted(nbr):
        for f in sorted(x for x in nbr[e] if x > e):
            both = nbr[e] & nbr[f]
            for g in sorted(x for x in both if x > f):
                rest = [h for h in both & nbr[g] if h > g]
                if rest:
                    return [e, f, g, min(rest)]
    return None


def nontrivial_min_cut(eg: EdgeGraph, lam: int, seed: int = 0) -> bool | None:
    """Whether some λ-edge cut δ(S) has 2 ≤ |S| ≤ n − 2 (docs/theory.md, "Lower bounds for
    column 0"); None when that is not decided (too many candidates, too much flow work, or past
    ``eg.stop_at``). Remembered per graph (see :data:`_MEMO`).

    λ = 1: a bridge whose sides both have two or more nodes. λ = 2: two edges e, f form a cut of a
    2-edge-connected graph iff they lie on exactly the same cycles; with random 64-bit labels on
    the non-tree edges of a spanning tree and each tree edge labelled by the XOR of the labels of
    the non-tree edges that cross its fundamental cut, every cut pair has equal labels, so the
    pairs within each label class are all the candidates (a chance collision is removed by
    checking the pair itself; a cut is never missed). λ = 3: :func:`three_cuts`. λ ≥ 4: maximum
    flows from λ + 1 disjoint root edges (:func:`_nontrivial_by_flows`)."""
    n = eg.n
    if n < 4:
        return False
    key = _memo_key("nontrivial_min_cut", eg, lam)
    if key in _MEMO:
        return _MEMO[key]
    if lam >= 4:
        found = _nontrivial_by_flows(eg, lam)
    else:
        found = _nontrivial_by_labels(eg, lam, seed)
    if found is not None:  # an undecided answer may be decided by a later call with more time
        _remember(key, found)
    return found


def _nontrivial_by_labels(eg: EdgeGraph, lam: int, seed: int) -> bool | None:
    """:func:`nontrivial_min_cut` for λ ≤ 3, through the cut labels."""
    n = eg.n
    label, child_of, size = cut_labels(eg, seed)
    if lam == 3:
        cuts = three_cuts(eg, label, stop_at_nontrivial=True)
        return None if cuts is None else bool(cuts[1])
    if lam == 1:  # bridges: tree edges that no non-tree edge crosses; subtree sizes give the sides
        return any(label[e] == 0 and 2 <= size[c] <= n - 2 for e, c in child_of.items())
    for pairs, (e, f) in enumerate(_equal_label_pairs(label), start=1):
        if pairs > MAX_CUT_PAIRS:
            return None
        parts = _part_sizes_without(eg, [e, f])
        if len(parts) == 2 and parts.min() >= 2:
            return True
    return False


#: Most work (root edges × flows per root × edges) :func:`_nontrivial_by_flows` takes on:
#: about 8 s (a 3,000-edge 4-regular graph is 1.4·10⁷).
MAX_FLOW_WORK = 2e7

#: Work units of :func:`_nontrivial_by_flows` per second, rounded down from this machine's
#: 2.2·10⁶ (random-regular:4:600:1) and 3.2·10⁶ (random-regular:4:1500:2); under a deadline the
#: flows are not started when they would take more than a quarter of the time left, which the
#: levels need more (random-regular:4:1500:2, K = 6, 2 s: 1.6 s of flows left column 0 unstarted).
FLOW_WORK_PER_SECOND = 2e6

#: Largest graph whose node sets :func:`_nontrivial_by_flows` enumerates when it finds no
#: λ + 1 disjoint root edges.
MAX_BRUTE_NODES = 16


def _nontrivial_by_flows(eg: EdgeGraph, lam: int) -> bool | None:
    """Whether a λ-cut δ(S) has 2 ≤ |S| ≤ n − 2, by maximum flows (docs/theory.md, "No nontrivial
    minimum cut, any λ").

    Take λ + 1 pairwise disjoint edges r₁r₂ (a greedy matching). Such a cut crosses at most λ of
    them, so both ends of some root edge lie on one side, say outside S. With r₁r₂ contracted into
    r, every node x of S has a minimum r–x cut of λ edges, and the nodes that cannot be reached
    from r in the residual graph of a maximum r–x flow form the largest sink side of a minimum
    r–x cut: it contains S. So it is enough to run, for each root edge and each x of a vertex
    cover (S is connected and has two nodes, so it has an edge and a cover node), one flow, and
    to look for a sink side of two or more nodes; one found is checked by counting its edges."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order, maximum_flow

    if eg.past_stop():
        return None
    n, u, v = eg.n, eg.u.astype(np.int64), eg.v.astype(np.int64)
    taken = np.zeros(n, dtype=bool)
    roots: list[tuple[int, int]] = []
    for a, b in eg._ends:
        if not taken[a] and not taken[b]:
            roots.append((a, b))
            taken[a] = taken[b] = True
            if len(roots) == lam + 1:
                break
    if len(roots) <= lam:
        return _nontrivial_by_enumeration(eg, lam) if n <= MAX_BRUTE_NODES else None
    degree = eg.degree
    independent = np.zeros(n, dtype=bool)
    blocked = np.zeros(n, dtype=bool)
    for x in np.argsort(degree, kind="stable").tolist():  # low degrees first: a large set
        if not blocked[x]:
            independent[x] = blocked[x] = True
            blocked[[y for y, _, _ in eg.adj[x]]] = True
    cover = np.flatnonzero(~independent).tolist()
    work = (lam + 1) * len(cover) * eg.m
    if work > MAX_FLOW_WORK:
        return None
    if eg.stop_at is not None and work / FLOW_WORK_PER_SECOND > (eg.stop_at - time.time()) / 4:
        return None
    flows = 0
    for r1, r2 in roots:
        a = np.where(u == r2, r1, u)  # contract r₂ into r₁ (r₂ keeps no edges)
        b = np.where(v == r2, r1, v)
        keep = a != b
        a, b = a[keep], b[keep]
        cap = csr_matrix((np.ones(2 * a.size, dtype=np.int32), (np.r_[a, b], np.r_[b, a])), shape=(n, n))
        cap.sum_duplicates()
        for x in cover:
            if x in (r1, r2):
                continue
            flows += 1
            if flows % 16 == 0 and eg.past_stop():
                return None
            res = maximum_flow(cap, r1, x)
            if res.flow_value > lam:
                continue
            residual = cap - res.flow
            residual.data[residual.data < 0] = 0
            residual.eliminate_zeros()
            reach = np.zeros(n, dtype=bool)
            reach[breadth_first_order(residual, r1, directed=True, return_predecessors=False)] = True
            reach[r2] = True
            if n - int(reach.sum()) >= 2:
                crossing = int(np.sum(reach[eg.u] != reach[eg.v]))
                assert crossing == lam, "a largest sink side of a minimum cut has λ edges"
                return True
    return False


def _nontrivial_by_enumeration(eg: EdgeGraph, lam: int) -> bool:
    """:func:`nontrivial_min_cut` over every node set with node 0 outside (small graphs)."""
    n = eg.n
    masks = np.arange(2 ** (n - 1), dtype=np.int64) << 1  # node 0 never in S
    crossing = np.zeros(masks.size, dtype=np.int64)
    for a, b in eg._ends:
        crossing += ((masks >> a) ^ (masks >> b)) & 1
    size = np.zeros(masks.size, dtype=np.int64)
    for x in range(1, n):
        size += (masks >> x) & 1
    return bool(np.any((crossing == lam) & (size >= 2) & (size <= n - 2)))


def boundary_profile(
    eg: EdgeGraph, lam: int, max_size: int = 7, small_cuts: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(β_conn, β_any): lower bounds on |δ(S)| for connected S and any S, by |S| = 0..n.

    When no λ-cut has two or more nodes on each side (:func:`nontrivial_min_cut`), every S with
    2 ≤ |S| ≤ n − 2 has |δ(S)| ≥ λ + 1. With ``small_cuts`` and λ = 2 the sizes of the sides of
    the 2- and 3-edge cuts raise that further (:func:`small_cut_floors`; about 1 s on 3,000
    edges, so the column-0 search asks for it only when the plain bounds leave a target open).
    Remembered per graph (see :data:`_MEMO`); the arrays returned are the caller's own."""
    key = _memo_key("boundary_profile", eg, lam, max_size, small_cuts)
    if key not in _MEMO:
        value = _boundary_profile(eg, lam, max_size, small_cuts)
        # a profile computed past the deadline may hold weaker bounds (nontrivial_min_cut gave
        # up): valid, but not worth keeping for a later call
        if not eg.past_stop():
            _remember(key, value)
    else:
        value = _MEMO[key]
    return value[0].copy(), value[1].copy()


def _boundary_profile(eg: EdgeGraph, lam: int, max_size: int, small_cuts: bool) -> tuple[np.ndarray, np.ndarray]:
    n = eg.n
    layers = connected_sets(eg, max_size)
    s0 = max(layers)
    conn = np.full(n + 1, np.inf)
    nbr, deg = _bitmask_adjacency(eg)
    for size, sets in layers.items():
        if size < n:
            conn[size] = min(_boundary(nbr, deg, s) for s in sets)
    anyset = np.full(n + 1, np.inf)
    anyset[0] = 0
    for size in range(1, s0 + 1):  # cheapest composition of connected pieces
        anyset[size] = min(anyset[size - j] + conn[j] for j in range(1, size + 1))
    mu2 = 0.0
    if 2 < n <= MAX_SPECTRAL_NODES:
        from scipy.linalg import eigh

        lap = np.zeros((n, n))
        np.add.at(lap, (eg.u, eg.v), -1)
        np.add.at(lap, (eg.v, eg.u), -1)
        lap[np.diag_indices(n)] = -lap.sum(axis=1)
        mu2 = float(eigh(lap, eigvals_only=True, subset_by_index=[1, 1])[0])
    floors = np.full(n + 1, float(lam + 1 if nontrivial_min_cut(eg, lam) is False else lam))
    if small_cuts and lam == 2 and not eg.past_stop():
        small = small_cut_floors(eg)
        if small is not None:
            floors = np.maximum(floors, small)
    for size in range(1, n):
        spectral = math.ceil(mu2 * size * (n - size) / n - 1e-9)
        bound = max(lam if size in (1, n - 1) else floors[size], spectral)
        if n - size <= s0:
            bound = max(bound, anyset[n - size])
        if size <= s0:
            anyset[size] = max(anyset[size], bound) if np.isfinite(anyset[size]) else bound
            conn[size] = max(conn[size], anyset[size])
        else:
            anyset[size] = bound
            conn[size] = bound
    conn[n] = 0
    return conn, anyset


#: Most 2-edge cuts (pairs of equal labels) :func:`small_cut_floors` checks one by one.
MAX_FLOOR_PAIRS = 2_000


def small_cut_floors(eg: EdgeGraph) -> np.ndarray | None:
    """For a graph with λ = 2: f[s] ≤ |δ(S)| for every S with 2 ≤ |S| ≤ n − 2, namely 2 when s is
    the size of a side of some 2-edge cut, else 3 when it is the size of a side of some 3-edge
    cut, else 4; None when the cuts are not all listed (more than MAX_FLOOR_PAIRS equal-label
    pairs, :func:`three_cuts` undecided, or past ``eg.stop_at``). docs/theory.md, "Lower bounds
    for column 0": a set S with |δ(S)| ≤ 3 has both sides connected (a side in two pieces with no
    edge between them has at least 2λ = 4 boundary edges), so δ(S) is one of the listed cuts."""
    n = eg.n
    label, _, _ = cut_labels(eg)
    _, counts = np.unique(label, return_counts=True)
    if int((counts * (counts - 1) // 2).sum()) > MAX_FLOOR_PAIRS:
        return None
    floors = np.full(n + 1, 4.0)
    for e, f in _equal_label_pairs(label):
        parts = _part_sizes_without(eg, [e, f])
        if len(parts) == 2:  # a cut, not a chance collision
            floors[parts] = 2
    if eg.past_stop():
        return None
    cuts = three_cuts(eg, label)
    if cuts is None:
        return None
    for triple in cuts[1]:  # the stars' sides have sizes 1 and n − 1, outside 2..n − 2
        parts = _part_sizes_without(eg, list(triple))
        floors[parts] = np.minimum(floors[parts], 3)
    return floors


def kcut_lower_bounds(conn: np.ndarray, degrees: np.ndarray, kmax: int | None = None) -> np.ndarray:
    """L[k] ≤ λ_k for k = 1..n from the part-size DP (L[1] = 0).

    Singleton parts are counted exactly: j of them have boundaries summing to at least the
    j smallest degrees. Parts of two or more nodes use ``conn``. With ``kmax`` only
    k ≤ kmax are computed (the rest are left 0, a valid but useless bound): the DP over p
    parts of two or more nodes then stops at p = kmax (:func:`_multi_part_bounds`).
    """
    n = len(conn) - 1
    kmax = n if kmax is None else max(1, min(n, kmax))
    big = np.inf
    small = np.concatenate([[0], np.cumsum(np.sort(degrees))])  # small[j] = j smallest degrees
    multi = _multi_part_bounds(np.asarray(conn, dtype=float), min(n // 2, kmax))
    out = np.zeros(n + 1)
    for k in range(2, kmax + 1):
        best = big
        for j in range(0, k + 1):  # j singletons, k - j larger parts
            p = k - j
            if p > min(n // 2, kmax) or j > n:
                continue
            rest = n - j
            if p == 0:
                val = small[j] if rest == 0 else big
            else:
                val = small[j] + multi[p, rest]
            best = min(best, val)
        out[k] = math.ceil(best / 2 - 1e-9)
    return out.astype(np.int64)


def kcut_floor(eg: EdgeGraph, lam: int) -> np.ndarray:
    """L[k] ≤ λ_k for every k = 0..n in O(n) after the boundary profile (L[0] = L[1] = 0).

    The closed form of :func:`kcut_lower_bounds` with one floor c for every part of two or more
    nodes, for graphs where the part-size DP over all k is too large (docs/theory.md, "Truncated
    matrices and the game"). Take an attack leaving k ≥ 3 components, its parts connected; each
    has at most n − 2 nodes, so a part of two or more has boundary ≥ c = min β_conn(2..n−2), a
    singleton {v} has boundary deg(v), and the cut edges are half the sum of the boundaries. With
    j singletons (j ≥ 2k − n, as the other k − j parts need two nodes each), the sum is at least
    S_j + (k − j)c, S_j the sum of the j smallest degrees. For k < n some part has two or more
    nodes, so j ≤ k − 1 (k = n: all n parts are singletons, the sum is 2|E|). S_j − jc is convex
    in j (its steps deg_(j) − c increase), so the minimum over the allowed j is at
    j0 = #{v : deg v < c} clipped to [max(0, 2k − n), k − 1]. Also λ_k ≥ k − 1 (strict increase
    from λ_1 = 0), λ_2 = λ, and λ_k is nondecreasing in k (a running maximum keeps it valid).
    """
    n = eg.n
    out = np.zeros(n + 1, dtype=np.int64)
    if n < 2:
        return out
    deg = np.sort(np.asarray(eg.degree, dtype=np.int64))
    small = np.concatenate([[0], np.cumsum(deg)])
    conn, _ = boundary_profile(eg, lam)
    mid = conn[2 : n - 1]
    c = float(mid.min()) if mid.size and np.isfinite(mid).all() else float(lam)
    c = max(c, float(lam))
    k = np.arange(n + 1)
    j = np.clip(int(np.searchsorted(deg, c, side="left")), np.maximum(0, 2 * k - n), np.maximum(k - 1, 0))
    j[n] = n
    total = small[j] + (k - j) * c
    out = np.maximum(np.ceil(total / 2 - 1e-9).astype(np.int64), k - 1)
    out[:2] = 0
    out[2] = lam
    return np.maximum.accumulate(out)


def _multi_part_bounds(conn: np.ndarray, pmax: int) -> np.ndarray:
    """multi[p, total] = min Σ conn[s_i] over p part sizes s_i ≥ 2 summing to ``total``, p ≤ pmax.

    A min-plus recursion over p. Part sizes are split into a middle interval [a, b] around n/2
    where ``conn`` is constant (c) and the rest ("special" sizes, near 2 and near n on large
    graphs, where the bounds are exact set enumerations). A special size is one shifted vector
    operation; the middle is c plus the minimum of multi[p − 1] over a window, and because
    b = n − (few) that window is a prefix for all but a few totals (prefix minima). So a
    truncated matrix on a 40,000-node graph costs O(pmax · n · specials), not O(pmax · n²)
    time and an n × n array (which is 12.8 GB at n = 40,000)."""
    n = len(conn) - 1
    multi = np.full((pmax + 1, n + 1), np.inf)
    multi[0, 0] = 0.0
    if n < 2 or pmax < 1:
        return multi
    c = conn[max(2, n // 2)]
    a = b = max(2, n // 2)
    while a - 1 >= 2 and conn[a - 1] == c:
        a -= 1
    while b + 1 <= n and conn[b + 1] == c:
        b += 1
    special = [x for x in range(2, n + 1) if x < a or x > b]
    for p in range(1, pmax + 1):
        prev = multi[p - 1]
        cur = np.full(n + 1, np.inf)
        for x in special:  # cur[total] = prev[total − x] + conn[x]
            np.minimum(cur[x:], prev[: n + 1 - x] + conn[x], out=cur[x:])
        # the middle sizes: c + min(prev[total − b .. total − a])
        mid = np.full(n + 1, np.inf)
        pref = np.minimum.accumulate(prev)
        tops = np.arange(a, n + 1)
        mid[a:] = pref[tops - a]  # window lower end total − b ≤ 0 for total ≤ b
        for total in range(b + 1, n + 1):  # the few totals whose window does not start at 0
            mid[total] = prev[total - b : total - a + 1].min()
        np.minimum(cur, mid + c, out=cur)
        multi[p] = cur
    return multi


#: Widest vertex-ordering frontier for the exact boundary profile (2^width states).
MAX_BOUNDARY_WIDTH = 16
#: Largest DP for the exact boundary profile, in table cells summed over the nodes
#: (n · 2^width · (n + 1)); cycle:40000 (6.4·10⁹) took 68 s, so above 5·10⁸ (a few seconds)
#: the profile keeps its other bounds.
MAX_BOUNDARY_CELLS = 5e8


class BoundaryDP:
    """β(s) = min{|δ(S)| : |S| = s} for every s exactly, with a witness set for each s.

    A dynamic programme over a vertex ordering with a small frontier (as in
    :mod:`.column0_dp`, but a state is only *which* frontier nodes lie in S: 2^width states
    instead of set partitions). Edges are charged when their second end is processed; a node
    leaves the frontier when all its neighbours are processed, and the choice made there is
    stored for backtracking. ``beta`` is None when the frontier is too wide.
    """

    def __init__(self, n: int, edges: list[tuple[int, int]], max_width: int = MAX_BOUNDARY_WIDTH):
        from .column0_dp import node_order

        self.n = n
        self.beta: np.ndarray | None = None
        nbrs: list[list[int]] = [[] for _ in range(n)]
        for a, b in edges:
            nbrs[a].append(b)
            nbrs[b].append(a)
        order, width = node_order(n, edges, give_up_above=max_width)
        if width > max_width or n * (n + 1) * 2.0**width > MAX_BOUNDARY_CELLS:
            return
        pos = {v: i for i, v in enumerate(order)}
        big = np.int32(1 << 24)
        frontier: list[int] = []
        vals = np.full((1, n + 1), big, dtype=np.int32)
        vals[0, 0] = 0
        ops: list[tuple] = []
        for v in order:
            w = len(frontier)
            new = np.full((2 * vals.shape[0], n + 1), big, dtype=np.int32)
            new[: vals.shape[0]] = vals
            new[vals.shape[0] :, 1:] = vals[:, :-1]  # v joins S: one more node
            frontier.append(v)
            states = np.arange(new.shape[0])
            bit_v = (states >> w) & 1
            cost = np.zeros(new.shape[0], dtype=np.int32)
            for x in nbrs[v]:
                if pos[x] < pos[v]:
                    cost += ((states >> frontier.index(x)) & 1) != bit_v
            vals = np.minimum(new + cost[:, None], big)
            ops.append(("intro", v, w))
            for x in [x for x in frontier if all(pos[y] <= pos[v] for y in nbrs[x])]:
                i = frontier.index(x)
                states = np.arange(vals.shape[0])
                bit = (states >> i) & 1
                target = (states & ((1 << i) - 1)) | ((states >> (i + 1)) << i)
                half = vals.shape[0] // 2
                out0 = np.full((half, n + 1), big, dtype=np.int32)
                out1 = out0.copy()
                out0[target[bit == 0]] = vals[bit == 0]
                out1[target[bit == 1]] = vals[bit == 1]
                choice = out1 < out0
                vals = np.where(choice, out1, out0)
                ops.append(("forget", x, i, choice))
                frontier.pop(i)
        self._ops = ops
        self.beta = vals[0].astype(np.int64)

    def witness(self, s: int) -> np.ndarray:
        """A node mask S with |S| = s and |δ(S)| = β(s)."""
        state, size = 0, s
        inside = np.zeros(self.n, dtype=bool)
        for op in reversed(self._ops):
            if op[0] == "forget":
                _, x, i, choice = op
                b = int(choice[state, size])
                inside[x] = bool(b)
                state = (state & ((1 << i) - 1)) | (b << i) | ((state >> i) << (i + 1))
            else:
                _, v, w = op
                size -= (state >> w) & 1
                state &= (1 << w) - 1
        assert size == 0 and state == 0, "backtracking lost its way"
        return inside


def best_split(
    eg: EdgeGraph,
    labels: np.ndarray,
    cache: dict[bytes, tuple[int, np.ndarray] | None],
    deadline: float | None = None,
):
    """The cheapest way to split one part of the partition ``labels`` in two: (cost, new labels).

    Each part's induced subgraph gets an exact :class:`BoundaryDP`; cost is β_part(s)
    minimised over 1 ≤ s < |part| (edges inside the part that the split cuts), which is the
    part's edge connectivity (a part is connected). A part too wide for the DP gets the same
    minimum from :func:`part_min_cut`. None when no part can be split (all singletons, or
    every part too large for both).
    """
    best: tuple[int, np.ndarray] | None = None
    for p in np.unique(labels):
        nodes = np.flatnonzero(labels == p)
        if nodes.size < 2:
            continue
        key = nodes.astype(np.int32).tobytes()
        if key not in cache:
            local = {int(v): i for i, v in enumerate(nodes)}
            sub = [
                (local[a], local[b])
                for a, b in zip(eg.u.tolist(), eg.v.tolist(), strict=True)
                if a in local and b in local
            ]
            dp = BoundaryDP(nodes.size, sub)
            if dp.beta is None:  # too wide for the DP: the same minimum as a minimum cut
                got = part_min_cut(nodes.size, sub, deadline)
                if got is None and deadline is not None and time.time() > deadline:
                    continue  # not known, not cached: a later run with more time may find it
                cache[key] = None if got is None else (got[0], nodes[got[1]])
            else:
                s = int(np.argmin(dp.beta[1 : nodes.size])) + 1
                cache[key] = (int(dp.beta[s]), nodes[dp.witness(s)])
        got = cache[key]
        if got is not None and (best is None or got[0] < best[0]):
            split = labels.copy()
            split[got[1]] = labels.max() + 1
            best = (got[0], split)
    return best


#: Largest part (nodes) whose minimum cut :func:`part_min_cut` finds by max-flows.
MAX_MINCUT_NODES = 20_000


def part_min_cut(n: int, edges: list[tuple[int, int]], deadline: float | None = None) -> tuple[int, np.ndarray] | None:
    """(λ(H), S) for a connected graph H = (range(n), edges) with n ≥ 2: its edge connectivity and
    a node mask S with |δ(S)| = λ(H); None when n > :data:`MAX_MINCUT_NODES` or when the
    deadline (a time.time() value) passes first.

    A bridge settles it at 1 (one DFS, :func:`networkx.bridges`). Otherwise λ(H) = min over
    v ≠ 0 of the maximum 0–v flow (every cut separates node 0 from some v), one compiled
    max-flow each, stopping at 2, the least value a bridgeless graph can have."""
    import networkx as nx
    from scipy.sparse.csgraph import maximum_flow

    from ...connectivity import _adjacency, _cut_side, components

    if n > MAX_MINCUT_NODES:
        return None
    h = nx.Graph()
    h.add_nodes_from(range(n))
    h.add_edges_from(edges)
    for a, b in nx.bridges(h):
        rest = [e for e in edges if {e[0], e[1]} != {a, b}]
        _, lab = components(n, rest)
        return 1, lab == lab[a]
    adj = _adjacency(n, edges)
    best: tuple[int, np.ndarray] | None = None
    for v in range(1, n):
        if deadline is not None and v % 64 == 0 and time.time() > deadline:
            return None
        res = maximum_flow(adj, 0, v)
        if best is None or res.flow_value < best[0]:
            best = (int(res.flow_value), _cut_side(adj, res.flow, 0))
            if best[0] <= 2:
                break
    return best


def cheapest_node_split(eg: EdgeGraph, labels: np.ndarray) -> tuple[int, int] | None:
    """(v, c): the node whose split from its part (of two or more nodes) cuts the fewest edges,
    c of them, for the node labelling ``labels``; None when every part is a single node."""
    same = labels[eg.u] == labels[eg.v]
    inside = np.bincount(eg.u[same], minlength=eg.n) + np.bincount(eg.v[same], minlength=eg.n)
    part_size = np.bincount(labels, minlength=eg.n)[labels]
    big = np.iinfo(np.int64).max
    inside = np.where(part_size >= 2, inside, big)  # a singleton cannot split
    v = int(np.argmin(inside))
    return None if inside[v] == big else (v, int(inside[v]))


#: Starting cuts tried by :func:`multistart_splits`.
MAX_STARTS = 32


#: Most parts a greedy run of :func:`multistart_splits` goes to (chains help the first few k).
MAX_START_PARTS = 64


def multistart_splits(
    eg: EdgeGraph, lam: int, kmax: int, max_starts: int = MAX_STARTS, deadline: float | None = None
) -> dict[int, np.ndarray]:
    """Upper bounds on λ_k for k = 2..kmax: the cheapest node labelling with at least k parts
    found by one-node splits from several starting cuts, as {k: labels}.

    The greedy of :func:`_solve_column0 <.levels._solve_column0>` continues from *one* optimal
    (k−1)-way cut, and which one decides where it can go: on a graph with long chains of
    degree-2 nodes, λ_k = λ_{k−1} + 1 is reached by cutting further into the chain that the
    first cut entered, and not from a cut elsewhere. The starts here are single nodes of degree
    λ (each a minimum cut), one from an end of each run of adjacent degree-λ nodes, longest runs
    first; each run is followed greedily (split off the node with the fewest edges into its part).
    Every labelling returned is checked by the caller through its cut value, so this is only a
    source of candidates, never of a claimed optimum. Runs stop at :data:`MAX_START_PARTS` parts
    and at the deadline (what was found by then is returned)."""
    n = eg.n
    kmax = min(kmax, MAX_START_PARTS)
    deg = eg.degree
    low = deg == lam
    if not low.any() or kmax < 2:
        return {}
    both = low[eg.u] & low[eg.v]
    _, run = eg.components(both)
    runs = np.unique(run[low])
    size = np.bincount(run, minlength=n)
    runs = runs[np.argsort(-size[runs], kind="stable")][:max_starts]
    low_nbrs = np.bincount(eg.u[both], minlength=n) + np.bincount(eg.v[both], minlength=n)
    best: dict[int, tuple[int, np.ndarray]] = {}
    for r in runs.tolist():
        if deadline is not None and time.time() > deadline:
            break
        members = np.flatnonzero(run == r)
        v = int(members[np.argmin(low_nbrs[members])])
        labels = np.zeros(n, dtype=np.int64)
        labels[v] = 1
        cost = int(deg[v])
        k = 2
        while True:
            if k not in best or cost < best[k][0]:
                best[k] = (cost, labels.copy())
            if k >= kmax:
                break
            step = cheapest_node_split(eg, labels)
            if step is None:
                break
            w, extra = step
            cost += extra
            labels[w] = k
            k += 1
    return {k: lab for k, (_, lab) in best.items()}


#: Largest connected sets :func:`shattered_sets` tries (all of them, up to :data:`MAX_SETS`).
MAX_SHATTER_SIZE = 5


def shattered_sets(eg: EdgeGraph, max_size: int = MAX_SHATTER_SIZE) -> dict[int, np.ndarray]:
    """Upper bounds on λ_k for k = 2..max_size + 1 from small clusters, as {k: labels}.

    Cutting every edge at a connected set S of s nodes (its e(S) inner edges and its |δ(S)|
    boundary edges, (Σ_{v ∈ S} deg v + |δ(S)|) / 2 in all) leaves each node of S alone and the
    rest in at least one more component: at least s + 1 parts. The greedy splits of
    :func:`_solve_column0 <.levels._solve_column0>` continue from one optimal cut and need not
    reach a dense cluster elsewhere: a cubic graph with a triangle has λ_4 = 6 (its three nodes
    alone), while the greedy from two adjacent nodes (λ_3 = 5) finds 7. The cheapest set of each
    size, over every connected set up to ``max_size`` nodes (:func:`connected_sets`, capped), is
    returned as a labelling; the caller checks it through its cut value, so these are candidates,
    never a claimed optimum."""
    layers = connected_sets(eg, max_size)
    nbr, deg = _bitmask_adjacency(eg)
    out: dict[int, np.ndarray] = {}
    for size, sets in layers.items():
        if size >= eg.n - 1:
            continue
        best, best_cost = 0, None
        for s in sets:
            total = 0
            x = s
            while x:
                low = x & -x
                total += deg[low.bit_length() - 1]
                x ^= low
            cost = (total + _boundary(nbr, deg, s)) // 2
            if best_cost is None or cost < best_cost:
                best, best_cost = s, cost
        labels = np.zeros(eg.n, dtype=np.int64)
        members = [v for v in range(eg.n) if (best >> v) & 1]
        labels[members] = np.arange(1, size + 1)
        out[size + 1] = labels
    return out
