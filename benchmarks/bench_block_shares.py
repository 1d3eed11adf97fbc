"""Blocks under a time limit with and without equal first shares (``EngineOptions.block_shares``;
levels._by_blocks), in the same run.

Graphs with cut vertices whose blocks are hard: the largest block of the 2-core of
``families.leafy(n)`` (λ = 2, column 0 the bottleneck: about 60 s alone for n = 110 on this
machine), two of them glued at one node (``pair:n1+n2``); and, as controls, leafy:n itself (one
large block plus small ones) and bench_blocks' graph of 30 small pieces. Per graph and variant,
the whole matrix under ``--time-limit``: seconds, G's column-0 targets settled, open entries
(m^D ≤ m^A with lower < upper) and their summed width. Where both variants settle a target, they
must agree. Usage::

    python benchmarks/bench_block_shares.py [--time-limit 60] [--pairs 110+110 110+120] [--leafy 200]
"""

from __future__ import annotations

import argparse
import platform
import time

import networkx as nx
from bench_blocks import glued  # benchmarks/bench_blocks.py (scripts run from their own directory)
from bench_hull import open_and_width
from families import leafy

from resgame_milp.graphs import as_network
from resgame_milp.matrix.milp import EngineOptions, milp_matrix


def core_block(n: int) -> nx.Graph:
    """The largest block of the 2-core of leafy(n), nodes renumbered 0..k−1."""
    core = nx.k_core(leafy(n), 2)
    edges = max(nx.biconnected_component_edges(core), key=len)
    return nx.convert_node_labels_to_integers(nx.Graph(list(edges)))


def pair(n1: int, n2: int) -> nx.Graph:
    """core_block(n1) and core_block(n2) sharing node 0 of each."""
    a, b = core_block(n1), core_block(n2)
    off = a.number_of_nodes() - 1
    b = nx.relabel_nodes(b, {v: (0 if v == 0 else v + off) for v in b})
    return nx.compose(a, b)


def run(net, options: EngineOptions, limit: float) -> tuple[float, list[int], int, int]:
    began = time.perf_counter()
    res = milp_matrix(net, time_limit=limit, options=options)
    seconds = time.perf_counter() - began
    return seconds, list(res.stats["levels"][0]["alpha"]), *open_and_width(res)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time-limit", type=float, default=60.0)
    ap.add_argument("--pairs", nargs="+", default=["110+110", "110+120"])
    ap.add_argument("--leafy", type=int, nargs="*", default=[200])
    args = ap.parse_args()
    print(f"python {platform.python_version()}, time limit {args.time_limit:g} s")
    cases: list[tuple[str, nx.Graph]] = []
    for spec in args.pairs:
        n1, n2 = (int(x) for x in spec.split("+"))
        cases.append((f"pair:{n1}+{n2}", pair(n1, n2)))
    cases += [(f"leafy:{n}", leafy(n)) for n in args.leafy]
    cases.append(("30 pieces sharing nodes", glued(30, 4, True)))
    print(
        f"{'graph':24} {'M':>4} | {'shares s':>8} {'tgts':>4} {'open':>6} {'width':>7} | "
        f"{'serial s':>8} {'tgts':>4} {'open':>6} {'width':>7} | {'open':>5} {'width':>5}"
    )
    for name, g in cases:
        net = as_network(g)
        a = run(net, EngineOptions(), args.time_limit)
        b = run(net, EngineOptions(block_shares=False), args.time_limit)
        both = min(len(a[1]), len(b[1]))
        assert a[1][:both] == b[1][:both], name
        ratio = [("-" if y == x == 0 else "inf" if x == 0 else f"{y / x:.1f}") for x, y in ((a[2], b[2]), (a[3], b[3]))]
        print(
            f"{name:24} {net.m:4d} | {a[0]:8.1f} {len(a[1]):4d} {a[2]:6d} {a[3]:7d} | "
            f"{b[0]:8.1f} {len(b[1]):4d} {b[2]:6d} {b[3]:7d} | {ratio[0]:>5} {ratio[1]:>5}",
            flush=True,
        )


if __name__ == "__main__":
    main()
