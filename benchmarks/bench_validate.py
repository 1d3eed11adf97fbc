"""Benchmark of :func:`~resgame_milp.matrix.validate_matrix` (run whenever a matrix file is loaded).

For each graph, times in the same run:

* ``validate_matrix(res, require_witnesses=True)``: every witnessed entry's λ̂ recomputed, each
  distinct remaining edge set once, max-flows only where min(λ(G), min degree) ≥ 2
  (``connectivity.lambda_hat_within``);
* the baseline: one ``lambda_hat_after`` (components plus n − 1 max-flows) per witnessed entry,
  the check as it was before.

The ratio is baseline / validate_matrix. Usage::

    python benchmarks/bench_validate.py [GRAPH ...]
"""

from __future__ import annotations

import argparse
import platform
import time

from resgame_milp.connectivity import lambda_hat_after
from resgame_milp.matrix import lambda_hat_matrix, validate_matrix

GRAPHS = ["path:200", "grid:3x6", "paper-fig1", "hypercube:3"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("graphs", nargs="*", default=GRAPHS)
    args = ap.parse_args()
    print(f"python {platform.python_version()}, {platform.machine()}")
    print(f"{'graph':<14} {'|E|':>5} {'witnessed':>10} {'validate s':>11} {'per-entry s':>12} {'ratio':>7}")
    for name in args.graphs:
        res = lambda_hat_matrix(name, method="milp", use_cache=False, progress=False)
        net = res.network
        t0 = time.perf_counter()
        validate_matrix(res, require_witnesses=True)
        fast = time.perf_counter() - t0
        t0 = time.perf_counter()
        count = 0
        for a in range(res.rows):
            for d in range(a + 1):
                w = res.witness(a, d)
                if w is not None:
                    lambda_hat_after(net.n, net.edges, *w)
                    count += 1
        slow = time.perf_counter() - t0
        print(f"{name:<14} {net.m:>5} {count:>10} {fast:>11.3f} {slow:>12.3f} {slow / fast:>6.1f}x")


if __name__ == "__main__":
    main()
