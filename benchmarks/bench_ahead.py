"""Column 0 stopped inside a target: the entries' intervals with and without the bounds it
records on the later targets (``EngineOptions.ahead``; docs/theory.md, "Bounds on the later
targets of column 0"), in the same run.

Leafy graphs (``families.leafy``: a random labelled tree on n nodes with seed n plus 0.3 n random
chords, as in ``bench_scaling.py``), whose column-0 partition MILPs do not finish in the time limit. For each
graph the whole matrix is computed under ``--time-limit`` with ``ahead`` on and off, and the
script prints the seconds, the open entries (m^D ≤ m^A with lower < upper), the sum and the
largest of their widths (upper − lower), and the ratio off / on of the summed widths. Both
variants' bounds are checked to overlap entry by entry (each contains the true value, so they
must). Usage::

    python benchmarks/bench_ahead.py [--time-limit 30] [--sizes 150 200 300]
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import time

import numpy as np
from families import leafy  # benchmarks/families.py (scripts run from their own directory)

from resgame_milp.graphs import as_network
from resgame_milp.matrix.milp import EngineOptions, milp_matrix


def run(net, options: EngineOptions, limit: float) -> tuple[float, int, int, int, object]:
    began = time.perf_counter()
    res = milp_matrix(net, time_limit=limit, options=options)
    seconds = time.perf_counter() - began
    lo, hi = np.asarray(res.lower), np.asarray(res.upper)
    width = np.tril(hi - lo)  # m^D ≤ m^A
    return seconds, int((width > 0).sum()), int(width.sum()), int(width.max()), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--sizes", type=int, nargs="+", default=[150, 200, 300])
    args = ap.parse_args()
    print(f"python {platform.python_version()}, time limit {args.time_limit:g} s")
    print(
        f"{'graph':10} {'M':>4} {'ahead s':>8} {'open':>6} {'width':>8} {'max':>4} "
        f"{'plain s':>8} {'open':>6} {'width':>8} {'max':>4} {'ratio':>6}"
    )
    for n in args.sizes:
        net = as_network(leafy(n), name=f"leafy:{n}")
        on = run(net, EngineOptions(), args.time_limit)
        off = run(net, dataclasses.replace(EngineOptions(), ahead=False), args.time_limit)
        a, b = on[4], off[4]
        assert (np.maximum(a.lower, b.lower) <= np.minimum(a.upper, b.upper)).all(), net.name
        ratio = off[2] / on[2] if on[2] else float("inf") if off[2] else 1.0
        print(
            f"{net.name:10} {net.m:4d} {on[0]:8.1f} {on[1]:6d} {on[2]:8d} {on[3]:4d} "
            f"{off[0]:8.1f} {off[1]:6d} {off[2]:8d} {off[3]:4d} {ratio:6.1f}"
        )


if __name__ == "__main__":
    main()
