"""Which clock HiGHS compares ``time_limit`` with, for LPs and for MIPs (run after upgrading highspy).

:meth:`resgame_milp.matrix.milp.highs.CoverMaster.solve` re-solves one ``Highs`` object many
times and relies on this: the simplex compares ``time_limit`` with the object's run clock, which
accumulates over earlier runs, while the MIP solver counts from the start of its own run. The
script accumulates run time on one object and then asks each kind of solve for a budget of
``--budget`` seconds; it prints how long each took. Usage::

    python tools/check_highs_clock.py [--budget 1.0]
"""

from __future__ import annotations

import argparse
import time

import highspy
import numpy as np


def _covering(rng: np.random.Generator, n: int, m: int, integer: bool, per_row: int = 8) -> highspy.Highs:
    """A random covering MILP with a gap HiGHS needs seconds to close (rows need two hits)."""
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = n, m
    lp.col_cost_ = np.ones(n) if integer else rng.random(n)
    lp.col_lower_, lp.col_upper_ = np.zeros(n), np.ones(n)
    lp.row_lower_, lp.row_upper_ = np.full(m, 2.0), np.full(m, highspy.kHighsInf)
    rows = [np.sort(rng.choice(n, size=per_row, replace=False)) for _ in range(m)]
    lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = n, m
    lp.a_matrix_.start_ = np.arange(0, per_row * m + 1, per_row, dtype=np.int32)
    lp.a_matrix_.index_ = np.concatenate(rows).astype(np.int32)
    lp.a_matrix_.value_ = rng.random(per_row * m) + 0.5
    if integer:
        lp.integrality_ = [highspy.HighsVarType.kInteger] * n
    h.passModel(lp)
    return h


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--budget", type=float, default=1.0)
    args = p.parse_args()
    rng = np.random.default_rng(0)
    h = _covering(rng, 120, 400, integer=True)
    h.setOptionValue("time_limit", 3 * args.budget)
    h.run()
    used = h.getRunTime()
    print(f"HiGHS {highspy.Highs().version()}: first MIP run stopped at {used:.2f} s of run time")
    for label, limit in (("budget", args.budget), ("run clock + budget", used + args.budget)):
        h.changeColCost(0, 1.0 + 1e-3 * rng.random())  # a changed model: the next run solves again
        h.setOptionValue("time_limit", limit)
        t0 = time.perf_counter()
        h.run()
        print(f"MIP, time_limit = {label} ({limit:.2f}): took {time.perf_counter() - t0:.2f} s")
    # LPs: one object solved again and again with new costs, as CoverMaster's LP phase does
    g = _covering(rng, 1500, 1500, integer=False, per_row=75)
    g.run()
    for label in ("budget", "run clock + budget"):
        used = g.getRunTime()
        limit = args.budget / 2 if label == "budget" else used + args.budget
        g.changeColsCost(1500, np.arange(1500, dtype=np.int32), rng.random(1500))
        g.setOptionValue("time_limit", limit)
        t0 = time.perf_counter()
        g.run()
        status = g.modelStatusToString(g.getModelStatus())
        print(
            f"LP after {used:.2f} s of run time, time_limit = {label} ({limit:.2f}): {status} in {time.perf_counter() - t0:.2f} s"
        )


if __name__ == "__main__":
    main()
