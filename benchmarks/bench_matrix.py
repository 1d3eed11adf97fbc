"""Benchmark of the λ̂_G engines on named graphs (cold cache, full matrix with witnesses).

Prints n, M, λ, seconds for the MILP engine, whether the result is exact (a time limit can
stop it), and for M ≤ 20 the enumeration time measured in the same run and the ratio
enumeration / MILP. ``--against NAME=VALUE`` (repeatable) also runs the engine with those
:class:`~resgame_milp.matrix.milp.EngineOptions` right after each default run, and prints its
seconds, its open entries and the ratio variant / default. "open" counts the entries
m^D ≤ m^A left with bounds. Usage::

    python benchmarks/bench_matrix.py [--time-limit S] [--jobs N] [--against NAME=VALUE ...] [GRAPH ...]
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions, milp_matrix

GRAPHS = [
    "random-regular:4:10:1",  # M = 20: the enumeration ratio the issue asks for
    "cycle:20",  # M = 20
    "petersen",
    "grid:4x4",
    "dodecahedron",
    "hypercube:4",
    "random-regular:3:20:1",
    "grid:5x5",
    "karate",
    "grid:6x6",
    "hypercube:5",
    "grid:8x8",
    # dense graphs (not in the list): high λ means many levels and large certificates
    "complete:7",
    "icosahedron",
]


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("graphs", nargs="*", default=GRAPHS)
    p.add_argument("--time-limit", type=float, default=600.0)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--against", action="append", default=[], metavar="NAME=VALUE", help="an engine option")
    args = p.parse_args()
    variant = EngineOptions.with_changes(**dict(_option(a) for a in args.against)) if args.against else None
    print(f"# {platform.processor() or platform.machine()}, {platform.python_version()}, jobs={args.jobs}")
    head = f"{'graph':24s} {'n':>4s} {'M':>4s} {'λ':>2s} {'milp s':>9s} {'exact':>6s} {'open':>6s} {'enum s':>8s} {'ratio':>8s}"
    print(head + (f" {'variant s':>9s} {'open var':>8s} {'var/def':>7s}" if variant else ""))
    for spec in args.graphs:
        net = load_graph(spec)
        t0 = time.perf_counter()
        res = milp_matrix(net, time_limit=args.time_limit, jobs=args.jobs)
        t_milp = time.perf_counter() - t0
        extra = ""
        if variant is not None:
            t2 = time.perf_counter()
            other = milp_matrix(net, time_limit=args.time_limit, jobs=args.jobs, options=variant)
            t_var = time.perf_counter() - t2
            extra = f" {t_var:9.2f} {_open(other):8d} {t_var / t_milp:7.2f}"
        enum_s = ratio = ""
        if net.m <= 20:
            t1 = time.perf_counter()
            ref = enumerate_matrix(net)
            t_enum = time.perf_counter() - t1
            assert (ref.values == res.values).all(), f"{spec}: MILP differs from enumeration"
            enum_s, ratio = f"{t_enum:8.2f}", f"{t_enum / t_milp:8.1f}"
        lam = int(res.lower[0, 0])
        print(
            f"{spec:24s} {net.n:4d} {net.m:4d} {lam:2d} {t_milp:9.2f} {str(res.is_exact):>6s} {_open(res):6d} {enum_s:>8s} {ratio:>8s}"
            + extra,
            flush=True,
        )


def _option(text: str) -> tuple[str, object]:
    """ "name=value" with value read as a bool, int, float or string."""
    name, _, value = text.partition("=")
    low = value.lower()
    if low in ("true", "false"):
        return name, low == "true"
    for kind in (int, float):
        try:
            return name, kind(value)
        except ValueError:
            pass
    return name, value


def _open(res) -> int:
    """Entries m^D ≤ m^A whose value is not proven (lower < upper)."""
    lo, hi = np.asarray(res.lower), np.asarray(res.upper)
    return int(((lo != hi) & np.tril(np.ones_like(lo, dtype=bool))).sum())


if __name__ == "__main__":
    main()
