"""Benchmark of the vectorised game solver: a (β^A, β^D) map of the first game of a scenario.

For each graph, times in the same run:

* the vectorised map (Theorem 3.3 over all cells, ``sweep(..., check=False, boundaries=False)``),
* the same map with the cell-by-cell backward-induction check (the CLI default without
  boundaries),
* the exact boundary polylines on top (the CLI default),
* the baseline: ``solve_game_closed_form`` called per cell, timed on a random sample of cells
  and scaled to the whole grid (calling it on all 40,401 cells of hypercube:4 takes minutes).

The ratio is baseline / vectorised map. Usage::

    python benchmarks/bench_sweep.py [--points 201] [--sample 2000] [GRAPH ...]
"""

from __future__ import annotations

import argparse
import platform
import random
import time

from resgame_milp.energy import PlayerParams
from resgame_milp.game import GameInstance, solve_game_closed_form
from resgame_milp.game.params import EnergyState, available_energies, player_parameters
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.scenarios import load_scenario
from resgame_milp.sweeps import Axis, sweep

GRAPHS = ["paper-fig1", "hypercube:4"]


def per_cell_seconds(values, scen, x: Axis, y: Axis, sample: int) -> float:
    """Seconds per cell of the scalar Theorem 3.3 (GameInstance built per cell)."""
    rng = random.Random(0)
    cells = [(rng.choice(x.values), rng.choice(y.values)) for _ in range(sample)]
    p = player_parameters(scen.attacker, scen.defender)
    t0 = time.perf_counter()
    for ba, bd in cells:
        att = PlayerParams(ba, p["kappa_a"], p["rho_a"], p["gamma_a"], "A")
        de = PlayerParams(bd, p["kappa_d"], p["rho_d"], p["gamma_d"], "D")
        e_a, e_d = available_energies({**p, "beta_a": ba, "beta_d": bd}, EnergyState())
        solve_game_closed_form(GameInstance.from_energies(values, att, de, e_a, e_d))
    return (time.perf_counter() - t0) / sample


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("graphs", nargs="*", default=GRAPHS)
    ap.add_argument("--scenario", default="paper-fig1-set1")
    ap.add_argument("--points", type=int, default=201)
    ap.add_argument("--sample", type=int, default=2000)
    args = ap.parse_args()
    scen = load_scenario(args.scenario)
    k = args.points
    x = Axis.parse(f"beta_a:0.31:1.2:{k}")
    y = Axis.parse(f"beta_d:0.11:2.5:{k}", "--y")
    print(
        f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}, {k}x{k} cells, game 1 of {args.scenario}"
    )
    print(
        f"{'graph':14s} {'M':>4s} {'map s':>8s} {'+check s':>9s} {'+bounds s':>10s} {'per-cell s':>11s} {'ratio':>8s}"
    )
    for spec in args.graphs:
        mat = lambda_hat_matrix(spec)
        values = mat.values
        sweep(mat, scen.attacker, scen.defender, Axis.parse("beta_a:0.4:0.5:3"), boundaries=False)  # warm-up
        t0 = time.perf_counter()
        sweep(mat, scen.attacker, scen.defender, x, y, check=False, boundaries=False)
        t_map = time.perf_counter() - t0
        t0 = time.perf_counter()
        sweep(mat, scen.attacker, scen.defender, x, y, check=True, boundaries=False)
        t_check = time.perf_counter() - t0
        t0 = time.perf_counter()
        sweep(mat, scen.attacker, scen.defender, x, y, check=True, boundaries=True)
        t_bounds = time.perf_counter() - t0
        per = per_cell_seconds(values, scen, x, y, args.sample) * x.values.size * y.values.size
        print(
            f"{spec:14s} {mat.size:4d} {t_map:8.3f} {t_check:9.3f} {t_bounds:10.3f} {per:11.2f} {per / t_map:8.1f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
