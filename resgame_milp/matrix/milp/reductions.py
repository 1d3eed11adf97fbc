"""Exact reductions before the MILP: pendant vertices (docs/theory.md, "Reductions").

If v has degree 1, with edge e, then for τ ≥ 1 the fewest attacked edges that leave τ + 1
components satisfy α_0^G(τ) = 1 + α_0^{G−v}(τ − 1): an optimal attack either contains e (drop it:
an attack on G − v with one component fewer) or does not (put back any other edge: at most one
component fewer, then cut e: one more). Peeling leaves until none is left (the 2-core; nothing
but one node when G is a tree) with p peeled edges gives

    α_0(τ) = τ                     for τ ≤ p   (the first τ peeled edges),
    α_0(τ) = p + α_0^{core}(τ − p)   for τ > p   (all peeled edges and a core attack).

A graph with a pendant vertex has λ = 1, so column 0 is its only level: the whole matrix of a
graph with many leaves is solved on its core.
"""

from __future__ import annotations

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
