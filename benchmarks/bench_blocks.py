"""Graphs with cut vertices: solved block by block against the engine without that reduction,
in the same run.

Networks built from small 2-connected pieces (random cubic graphs, cycles, dense random graphs of
6-12 nodes) glued to one another at single nodes (rings sharing a node, as in telecom ring
networks) or joined by bridges. For each case the whole matrix is computed

* ``blocks``: with the default options (each block's levels on their own, then the min-plus
  convolution of docs/theory.md, "Reductions: blocks");
* ``plain``: with ``EngineOptions(blocks=False)`` (every other reduction still on),

each under ``--time-limit``, and the script prints both times, the entries left open (proven
intervals) and the ratio plain / blocks. The matrices are compared where both are exact.
Usage::

    python benchmarks/bench_blocks.py [--time-limit 120]
"""

from __future__ import annotations

import argparse
import platform
import random
import time

import networkx as nx
import numpy as np

from resgame_milp.graphs import as_network
from resgame_milp.matrix.milp import EngineOptions, milp_matrix


def glued(pieces: int, seed: int, share_node: bool) -> nx.Graph:
    """``pieces`` 2-connected pieces, each glued at one node (``share_node``) or by a bridge to a
    random node of the graph built so far."""
    rng = random.Random(seed)
    g = nx.Graph()
    for b in range(pieces):
        kind = rng.choice(["cubic", "cycle", "dense"])
        if kind == "cubic":
            h = nx.random_regular_graph(3, rng.choice([8, 10, 12]), seed=rng.randrange(10**6))
        elif kind == "cycle":
            h = nx.cycle_graph(rng.randint(4, 9))
        else:
            while True:
                h = nx.gnm_random_graph(rng.randint(6, 10), rng.randint(12, 20), seed=rng.randrange(10**6))
                if nx.is_biconnected(h):
                    break
        off = g.number_of_nodes()
        h = nx.relabel_nodes(h, {v: v + off for v in h})
        if b and share_node:
            h = nx.relabel_nodes(h, {off: rng.randrange(off)})
        elif b:
            g.add_edge(rng.randrange(off), off)
        g.add_edges_from(h.edges())
        g = nx.convert_node_labels_to_integers(g)
    return g


CASES = [
    ("15 pieces sharing nodes", 15, 1, True),
    ("15 pieces and bridges", 15, 2, False),
    ("30 pieces and bridges", 30, 3, False),
    ("30 pieces sharing nodes", 30, 4, True),
]


def run(net, options: EngineOptions, limit: float) -> tuple[float, int, object]:
    began = time.perf_counter()
    res = milp_matrix(net, time_limit=limit, options=options)
    seconds = time.perf_counter() - began
    return seconds, int((np.asarray(res.lower) < np.asarray(res.upper)).sum()), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time-limit", type=float, default=120.0)
    args = ap.parse_args()
    print(f"python {platform.python_version()}, time limit {args.time_limit:g} s")
    print(
        f"{'graph':28} {'n':>4} {'M':>4} {'λ':>2} {'blocks s':>9} {'open':>6} {'plain s':>9} {'open':>6} {'ratio':>6}"
    )
    for name, pieces, seed, share in CASES:
        g = glued(pieces, seed, share)
        net = as_network(g)
        fast, fast_open, a = run(net, EngineOptions(), args.time_limit)
        slow, slow_open, b = run(net, EngineOptions(blocks=False), args.time_limit)
        if a.is_exact and b.is_exact:
            assert (a.values == b.values).all(), name
        print(
            f"{name:28} {net.n:4d} {net.m:4d} {nx.edge_connectivity(g):2d} {fast:9.2f} {fast_open:6d} "
            f"{slow:9.2f} {slow_open:6d} {slow / fast:6.1f}" + ("" if slow_open == 0 else "  (plain at its limit)")
        )


if __name__ == "__main__":
    main()
