"""Strategy maps on a truncated λ̂_G against the whole matrix, in the same run.

A meshed core (random 3- or 4-regular) with radial spurs (pendant vertices) is the shape where
small attacks pay best, so rows 0..K decide every game above some β^A (``lowest_beta``,
docs/theory.md, "Truncated matrices over a box of parameters"). For each case this times

* ``truncated``: the matrix with ``max_attack=K`` plus a (β^A, β^D) map with exact boundaries over
  β^A ∈ (β_K, 1.1], β^D ∈ [0.3, 2.5];
* ``whole``: the whole matrix (under ``--time-limit``; a run that stops there counts at the limit
  and says so; one that ends early with proven intervals, such as column 0's partition MILP
  beyond its size limit, says "open after ... s") plus the same map,

and prints the ratio whole / truncated, and whether the two maps agree (labels of every cell).
Usage::

    python benchmarks/bench_truncated_sweep.py [--points 101] [--time-limit 120]
"""

from __future__ import annotations

import argparse
import platform
import time

import networkx as nx
import numpy as np

from resgame_milp.game.truncated import lowest_beta
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.scenarios import load_scenario
from resgame_milp.sweeps import Axis, sweep

#: (degree of the core, core nodes, spurs, K)
CASES = [(3, 16, 10, 14), (3, 24, 12, 16), (3, 30, 15, 20), (4, 40, 15, 25), (4, 400, 60, 74)]


def feeder(degree: int, core: int, spurs: int) -> nx.Graph:
    rng = np.random.default_rng(core)
    g = nx.random_regular_graph(degree, core, seed=core)
    for leaf in range(core, core + spurs):
        g.add_edge(leaf, int(rng.integers(core)))
    return g


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=101)
    ap.add_argument("--time-limit", type=float, default=120.0)
    args = ap.parse_args()
    scen = load_scenario("paper-fig1-set1")
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}, {args.points}² cells")
    print(f"{'graph':28s} {'|E|':>5s} {'K':>4s} {'β_K':>7s} {'truncated':>10s} {'whole':>18s} {'ratio':>7s}  maps")
    for degree, core, spurs, k in CASES:
        g = feeder(degree, core, spurs)
        name = f"{degree}-regular {core} + {spurs} spurs"
        t0 = time.perf_counter()
        tr = lambda_hat_matrix(g, use_cache=False, max_attack=k)
        lb = lowest_beta(tr)
        x = Axis.parse(f"beta_a:{lb * 1.001}:1.1:{args.points}")
        y = Axis.parse(f"beta_d:0.3:2.5:{args.points}", "--y")
        a = sweep(tr, scen.attacker, scen.defender, x, y)
        t_tr = time.perf_counter() - t0
        t0 = time.perf_counter()
        full = lambda_hat_matrix(g, use_cache=False, time_limit=args.time_limit)
        agree = "-"
        if full.is_exact:
            b = sweep(full, scen.attacker, scen.defender, x, y)
            agree = "equal" if (a.labels() == b.labels()).all() else "DIFFER"
        t_full = time.perf_counter() - t0
        if full.is_exact:
            whole, ratio = f"{t_full:9.2f} s", f"{t_full / t_tr:.1f}"
        elif t_full >= 0.9 * args.time_limit:
            whole, ratio = f"> {args.time_limit:.0f} s", f"≥ {t_full / t_tr:.1f}"
        else:  # ended early with proven intervals (a model too large to build): no ratio
            whole, ratio = f"open after {t_full:.1f} s", "-"
        print(f"{name:28s} {g.number_of_edges():5d} {k:4d} {lb:7.4f} {t_tr:8.2f} s {whole:>18s} {ratio:>7s}  {agree}")


if __name__ == "__main__":
    main()
