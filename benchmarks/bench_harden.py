"""Benchmark: the exact hardening search against evaluating every choice (same run, same engines).

    python benchmarks/bench_harden.py [--quick]

For each case, "search" is :func:`resgame_milp.harden.harden` (symmetry classes, proven bounds,
stop at the first class bounded below the best); "every choice" computes the matrix of every
K-subset with the same engine and takes the lexicographic maximum. Both must agree on the best
profile (checked here); the ratio is every-choice time / search time. Matrices are not cached
(``use_cache=False``), so both sides pay for every matrix they compute.
"""

from __future__ import annotations

import itertools
import sys
import time

from resgame_milp.graphs import as_network, load_graph
from resgame_milp.harden import ENUMERATE_MAX_EDGES, harden, profile_of
from resgame_milp.matrix import lambda_hat_matrix, protected_lambda_hat_matrix

CASES = [
    ("paper-fig1", "protect", 2),
    ("grid:3x3", "add", 2),
    ("ieee14", "protect", 1),
    ("ieee14", "add", 1),
    ("grid:4x4", "protect", 2),
    ("ieee30", "protect", 1),
]
QUICK = CASES[:3]


def get(g):
    return lambda_hat_matrix(g, use_cache=False)


def every_choice(net, mode, k):
    best = None
    if mode == "protect":
        method = "enumerate" if net.m <= ENUMERATE_MAX_EDGES else "milp"
        for s in itertools.combinations(range(net.m), k):
            prof = profile_of(protected_lambda_hat_matrix(net, s, method=method).values)
            best = prof if best is None else max(best, prof)
    else:
        have = set(net.edges)
        non = [(u, v) for u in range(net.n) for v in range(u + 1, net.n) if (u, v) not in have]
        for s in itertools.combinations(non, k):
            prof = profile_of(get(as_network([*net.edges, *s])).values)
            best = prof if best is None else max(best, prof)
    return best


def main() -> None:
    cases = QUICK if "--quick" in sys.argv else CASES
    print(
        f"{'graph':12s} {'mode':8s} {'K':>2s} {'choices':>8s} {'classes':>8s} {'evaluated':>9s} {'search s':>9s} {'every choice s':>15s} {'ratio':>7s}"
    )
    for spec, mode, k in cases:
        net = load_graph(spec)
        t0 = time.perf_counter()
        res = harden(net, mode, k, get_matrix=get)
        t_search = time.perf_counter() - t0
        t0 = time.perf_counter()
        best = every_choice(net, mode, k)
        t_all = time.perf_counter() - t0
        assert res.optimal and res.best.profile == best, (spec, mode, k)
        print(
            f"{spec:12s} {mode:8s} {k:2d} {res.subsets:8d} {res.classes:8d} {res.evaluated:9d} {t_search:9.2f} "
            f"{t_all:15.2f} {t_all / t_search:7.1f}"
        )


if __name__ == "__main__":
    main()
