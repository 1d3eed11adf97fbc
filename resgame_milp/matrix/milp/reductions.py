"""Exact reductions before the MILP: pendant vertices (docs/theory.md, "Reductions"), chains of
degree-2 vertices (the kernel) and blocks (docs/theory.md, "Reductions: blocks": a graph with a
cut vertex is solved block by block, every level, and the blocks' staircases are convolved).

If v has degree 1, with edge e, then for τ ≥ 1 the fewest attacked edges that leave τ + 1
components satisfy α_0^G(τ) = 1 + α_0^{G−v}(τ − 1): an optimal attack either contains e (drop it:
an attack on G − v with one component fewer) or does not (put back any other edge: at most one
component fewer, then cut e: one more). Peeling leaves until none is left (the 2-core; nothing
but one node when G is a tree) with p peeled edges gives

    α_0(τ) = τ                     for τ ≤ p   (the first τ peeled edges),
    α_0(τ) = p + α_0^{core}(τ − p)   for τ > p   (all peeled edges and a core attack).

A graph with a pendant vertex has λ = 1, so column 0 is its only level: the whole matrix of a
graph with many leaves is solved on its core.

Chains of degree-2 vertices have no such closed form (docs/theory.md, "Degree-2 chains"), but
they reduce the partition MILP of column 0 exactly to the graph's *kernel*: the nodes of degree
at least 3, joined by one link per chain (:func:`chain_kernel`; the model is
:func:`.highs.solve_kcut` with ``kernel``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ...graphs import Network


@dataclass(frozen=True)
class Peeling:
    """Edges peeled off in order (edge indices of G), the core and its edge map."""

    peeled: tuple[int, ...]
    core: Network | None  # None when the core is a single node (G is a tree)
    core_edges: tuple[int, ...]  # core edge index -> edge index of G


def peel_leaves(net: Network) -> Peeling:
    """Remove degree-1 vertices repeatedly (module docstring)."""
    adj: list[set[int]] = [set() for _ in range(net.n)]
    for e, (a, b) in enumerate(net.edges):
        adj[a].add(e)
        adj[b].add(e)
    alive = [True] * net.n
    stack = [v for v in range(net.n) if len(adj[v]) == 1]
    peeled: list[int] = []
    left = net.n
    while stack and left > 1:
        v = stack.pop()
        if not alive[v] or len(adj[v]) != 1:
            continue
        (e,) = adj[v]
        a, b = net.edges[e]
        u = b if a == v else a
        alive[v] = False
        left -= 1
        adj[v].clear()
        adj[u].discard(e)
        peeled.append(e)
        if len(adj[u]) == 1:
            stack.append(u)
    if not peeled:
        return Peeling((), net, tuple(range(net.m)))
    if left <= 1:
        return Peeling(tuple(peeled), None, ())
    gone = set(peeled)
    keep = [e for e in range(net.m) if e not in gone]
    # the core keeps the original node indices as labels, so its canonical edge order is G's
    core = Network(
        labels=tuple(v for v in range(net.n) if alive[v]),
        edges=(),
        name=f"{net.name} (2-core)",
    )
    index = {v: i for i, v in enumerate(core.labels)}
    pairs = sorted((index[net.edges[e][0]], index[net.edges[e][1]]) for e in keep)
    core = Network(labels=core.labels, edges=tuple(pairs), name=core.name)
    by_pair = {(index[net.edges[e][0]], index[net.edges[e][1]]): e for e in keep}
    return Peeling(tuple(peeled), core, tuple(by_pair[p] for p in core.edges))


@dataclass(frozen=True)
class ChainKernel:
    """The kernel of a graph of minimum degree 2: its nodes of degree ≥ 3 (``nodes``, node ids
    of G; kernel index i is ``nodes[i]``) and one *link* per maximal path whose inner nodes all
    have degree 2 (an edge between two kernel nodes is a link without inner nodes).

    Link c runs from kernel index ``ends[c][0]`` to ``ends[c][1]`` (equal for a cycle hanging
    at one node) through the G edges ``path[c]`` and the inner nodes ``inner[c]``, both in that
    order: ``path[c][i]`` joins the i-th and (i + 1)-th node of the walk
    ``nodes[ends[c][0]], *inner[c], nodes[ends[c][1]]``.
    """

    nodes: tuple[int, ...]
    ends: tuple[tuple[int, int], ...]
    path: tuple[tuple[int, ...], ...]
    inner: tuple[tuple[int, ...], ...]


def chain_kernel(n: int, edges: Sequence[tuple[int, int]]) -> ChainKernel | None:
    """The kernel (:class:`ChainKernel`) of a graph with degree-2 nodes, or None when there is
    nothing to reduce: no degree-2 node, no node of degree ≥ 3 (a cycle), or a node of degree
    below 2 (pendant vertices are peeled first, :func:`peel_leaves`)."""
    adj: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for e, (a, b) in enumerate(edges):
        adj[a].append((b, e))
        adj[b].append((a, e))
    deg = [len(x) for x in adj]
    if n == 0 or min(deg) < 2 or 2 not in deg or max(deg) < 3:
        return None
    nodes = tuple(v for v in range(n) if deg[v] >= 3)
    index = {v: i for i, v in enumerate(nodes)}
    seen = [False] * len(edges)
    ends: list[tuple[int, int]] = []
    paths: list[tuple[int, ...]] = []
    inners: list[tuple[int, ...]] = []
    for s in nodes:
        for w, e in adj[s]:
            if seen[e]:
                continue
            seen[e] = True
            path, inner, cur = [e], [], w
            while deg[cur] == 2:  # walk on through the other edge of a degree-2 node
                inner.append(cur)
                (a, ea), (b, eb) = adj[cur]
                cur, nxt = (b, eb) if ea == path[-1] else (a, ea)
                path.append(nxt)
                seen[nxt] = True
            ends.append((index[s], index[cur]))
            paths.append(tuple(path))
            inners.append(tuple(inner))
    # every degree-2 node lies on a path between kernel nodes: a component that is a cycle of
    # degree-2 nodes only would have been missed, but G is connected and has a kernel node
    return ChainKernel(nodes, tuple(ends), tuple(paths), tuple(inners))


@dataclass(frozen=True)
class Block:
    """One block (a maximal 2-connected subgraph, or a bridge) as a graph of its own: node i of
    ``net`` is node ``net.labels[i]`` of G, block edge j is G's edge ``edges[j]``."""

    net: Network
    edges: tuple[int, ...]


def blocks(net: Network) -> list[Block]:
    """The blocks of a connected graph (docs/theory.md, "Reductions: blocks"), largest first;
    one block when G is 2-connected (nothing to reduce)."""
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(range(net.n))
    index = {}
    for e, (a, b) in enumerate(net.edges):
        g.add_edge(a, b)
        index[a, b] = e
    out = []
    for part in nx.biconnected_component_edges(g):
        ids = sorted(index[min(a, b), max(a, b)] for a, b in part)
        nodes = sorted({v for e in ids for v in net.edges[e]})
        pos = {v: i for i, v in enumerate(nodes)}
        # G's edge order is sorted by node pairs and the relabelling keeps the node order, so the
        # block's canonical (sorted) edge list is G's edges in the same order
        pairs = tuple((pos[net.edges[e][0]], pos[net.edges[e][1]]) for e in ids)
        out.append(Block(Network(labels=tuple(nodes), edges=pairs, name=f"{net.name} (block)"), tuple(ids)))
    out.sort(key=lambda b: -b.net.m)
    return out
