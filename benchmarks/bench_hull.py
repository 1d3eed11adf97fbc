"""Column 0 with and without its convex hull (``EngineOptions.hull``; docs/theory.md, "Column
0's convex hull"), in the same run; ``--without kernel_search`` compares the kernel search
instead (docs/theory.md, "Column 0: searching the kernel's partitions"): any boolean engine
option can be switched off against the default engine.

Leafy graphs (``families.leafy``), λ = 1, whose column 0 is the bottleneck of their matrices.
Per graph and variant: column 0 alone (``solve_level`` at level 0) under ``--time-limit`` — seconds,
targets settled, partition MILPs solved — and the whole matrix under ``--matrix-limit`` — open
entries (m^D ≤ m^A with lower < upper) and their summed width. Prints the ratios without / with.
Both variants' column 0 must agree on every target both settled. Usage::

    python benchmarks/bench_hull.py [--time-limit 300] [--matrix-limit 60] [--sizes 100 150 200]
                                    [--without hull | kernel_search | ...]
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
from resgame_milp.matrix.milp.levels import new_level_state, solve_level


def column0(net, options: EngineOptions, limit: float) -> tuple[float, list[int], int]:
    state = new_level_state(0)
    t0 = time.perf_counter()
    solve_level(net, 0, state, deadline=time.time() + limit, options=options)
    core = state.get("core") or state
    masters = core["stats"]["master"] + sum(b["stats"]["master"] for b in core.get("blocks") or [])
    return time.perf_counter() - t0, list(state["alpha"]), masters


def open_and_width(res) -> tuple[int, int]:
    """The entries m^D ≤ m^A of a matrix result with lower < upper, and their summed width."""
    tri = np.tril(np.ones(np.shape(res.lower), dtype=bool))
    lo, up = np.asarray(res.lower), np.asarray(res.upper)
    return int(((lo < up) & tri).sum()), int(((up - lo) * tri).sum())


def matrix(net, options: EngineOptions, limit: float) -> tuple[int, int]:
    return open_and_width(milp_matrix(net, time_limit=limit, options=options))


def _ratio(plain: int, hull: int) -> str:
    if plain == hull == 0:
        return "-"  # both exact
    return "inf" if hull == 0 else f"{plain / hull:.1f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time-limit", type=float, default=300.0, help="seconds for column 0 alone")
    ap.add_argument("--matrix-limit", type=float, default=60.0, help="seconds for the whole matrix")
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 150, 200])
    ap.add_argument("--without", default="hull", help="the boolean engine option switched off (default: hull)")
    args = ap.parse_args()
    if not isinstance(getattr(EngineOptions(), args.without, None), bool):
        ap.error(f"--without must name a boolean field of EngineOptions, got {args.without!r}")
    print(
        f"python {platform.python_version()}, column 0 limit {args.time_limit:g} s, matrix limit {args.matrix_limit:g} s, "
        f"default engine against {args.without}=False"
    )
    print(
        f"{'graph':10} {'M':>4} | {'default s':>9} {'tgts':>4} {'MILPs':>5} {'open':>6} {'width':>7} | "
        f"{'without s':>9} {'tgts':>4} {'MILPs':>5} {'open':>6} {'width':>7} | {'time':>5} {'width':>5}"
    )
    on, off = EngineOptions(), dataclasses.replace(EngineOptions(), **{args.without: False})
    for n in args.sizes:
        net = as_network(leafy(n), name=f"leafy:{n}")
        s1, a1, k1 = column0(net, on, args.time_limit)
        s0, a0, k0 = column0(net, off, args.time_limit)
        both = min(len(a1), len(a0))
        assert a1[:both] == a0[:both], net.name
        o1, w1 = matrix(net, on, args.matrix_limit)
        o0, w0 = matrix(net, off, args.matrix_limit)
        print(
            f"{net.name:10} {net.m:4d} | {s1:9.1f} {len(a1):4d} {k1:5d} {o1:6d} {w1:7d} | "
            f"{s0:9.1f} {len(a0):4d} {k0:5d} {o0:6d} {w0:7d} | {s0 / s1:5.1f} {_ratio(w0, w1):>5}",
            flush=True,
        )


if __name__ == "__main__":
    main()
