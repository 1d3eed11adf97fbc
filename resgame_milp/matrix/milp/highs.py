"""Thin HiGHS (highspy) layer: the MILPs of the exact scheme (written once in :mod:`.arrays`),
passed to HiGHS in bulk.

* :class:`CoverMaster` — the attacker's master problem for one connectivity level t:
  minimise Σ_e y_e subject to Σ_{e ∈ S} y_e ≥ τ for every pooled certificate S and
  Σ_e y_e ≥ lb, y binary (or continuous for the LP phase). One ``Highs`` object per level,
  rows appended with ``addRows`` and right-hand sides moved with ``changeRowsBounds``.
* :func:`solve_augmentation` — the defender's separation problem: the fewest attacked edges
  to restore so that the graph is (t+1)-edge-connected, with cut rows
  Σ_{e ∈ δ(U) ∩ A} x_e ≥ (t+1) − |δ(U) \\ A| (passed once, then grown by ``addRows``).

HiGHS prints a banner from C code the first time a ``Highs`` object is created in a process;
:func:`new_highs` sends it to /dev/null: the library is silent and stdout stays machine-readable.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any

import highspy
import numpy as np

from ... import background
from .arrays import ArrayMILP, covering_model, kcut_model, kcut_partition, kcut_start, row_matrix
from .cover_bb import min_cover
from .options import DEFAULT
from .reductions import ChainKernel

INF = highspy.kHighsInf
_banner_done = False

OPTIMAL = "optimal"
INFEASIBLE = "infeasible"
TIME_LIMIT = "time_limit"
OBJECTIVE_BOUND = "objective_bound"  # no solution better than the cutoff (a HiGHS that honours it)


def new_highs(time_limit: float | None = None) -> highspy.Highs:
    """A silent, single-threaded HiGHS instance (threads=1 halves the time of small MILPs).

    HiGHS's C code prints a two-line banner to file descriptor 1 when the first ``Highs`` of a
    process is created, before ``output_flag`` can act; descriptor 1 points at /dev/null for that
    moment, so the library stays silent and stdout machine-readable.
    """
    global _banner_done
    if not _banner_done:
        sys.stdout.flush()
        saved = devnull = -1
        try:
            saved = os.dup(1)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
        except OSError:  # no real stdout: nothing to protect
            pass
        try:
            h = highspy.Highs()
        finally:
            if saved >= 0:
                os.dup2(saved, 1)
                os.close(saved)
            if devnull >= 0:
                os.close(devnull)
        _banner_done = True
    else:
        h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    # every objective here counts edges: a gap below 1 already proves optimality
    h.setOptionValue("mip_abs_gap", 0.999)
    if time_limit is not None:
        h.setOptionValue("time_limit", max(float(time_limit), 1e-3))
    return h


def run_plain(h: highspy.Highs) -> None:
    """``h.run()`` on this thread, recovering from a task scheduler made for another thread count.

    HiGHS keeps one task scheduler per thread, created by the first solve with that solve's
    ``threads`` option. Ours ask for one thread (new_highs); a solve through another front end
    in the same process first (Pyomo's appsi_highs asks for the default, here 2) leaves a
    scheduler that every later solve of ours refuses to use: the run returns an error with no
    model status ("Option 'threads' is set to 1 but the scheduler has already been initialized
    to use 2 threads"), and the matrix came back not proven (found when a Pyomo test ran before
    a MILP test). The message names the cure: reset this thread's scheduler and run again. A
    second failure keeps its status, which every caller treats as unproven.
    """
    status = h.run()
    if status == highspy.HighsStatus.kError and h.getModelStatus() == highspy.HighsModelStatus.kNotset:
        highspy.Highs.resetThreadScheduler(False)
        h.run()


def run(h: highspy.Highs) -> None:
    """``h.run()``, but a Ctrl-C or SIGTERM during a long solve is not held back until it ends.

    Python runs signal handlers in the main thread between bytecodes, and inside ``h.run()`` that
    thread is in C++: an interruption waited for the solve to finish (a hard MIP, in
    ``tests/test_hardening_processes.py``, ran on past its Ctrl-C until the test's timeout; the
    engine's MIPs are usually short, but a master MIP near a gap-of-one proof need not be). So in
    the main thread the solve runs in a helper thread (highspy releases the GIL while
    HiGHS works) and the main thread waits in short slices; an exception raised there (the
    KeyboardInterrupt, or the CLI's SIGTERM exception) asks HiGHS to stop through its interrupt
    callbacks, waits for it, and is raised again. Elsewhere no signal can arrive: plain ``run``.
    HiGHS can go long between callbacks (grid:12x12's partition MILP: up to 25 s inside its root
    LP and cut rounds), so the command line waits only :data:`resgame_milp.background.GRACE` seconds and
    then leaves the solve running and ends the process hard (``resgame_milp/background.py``).

    The thread and the callbacks cost about 1 ms per solve (measured on 300 small LPs: 0.4–0.7 ms
    plain, 1.2–2.2 ms here), so the engine uses it for its MIPs — the level masters, the
    partition MILP of column 0 and the seed models of symmetric levels (``solve_augmentation``
    with ``interruptible=True``), few and possibly long — and keeps the plain call for the many
    short LPs and separation problems.
    """
    if threading.current_thread() is not threading.main_thread():
        run_plain(h)
        return
    stop = threading.Event()

    def poll(event: Any) -> None:  # HiGHS asks at every simplex iteration and MIP node
        if stop.is_set():
            event.interrupt()

    def solve() -> None:  # in the helper thread of background.run
        try:
            run_plain(h)
        finally:
            # HiGHS has returned: the callbacks go now, also for a solve the command line left
            # behind (removed from the main thread, they could race with HiGHS still calling
            # them); and HiGHS keeps a task scheduler per thread, so this one's is released
            # before the thread ends (as highspy's own threaded solve does)
            h.cbSimplexInterrupt -= poll
            h.cbMipInterrupt -= poll
            h.cbIpmInterrupt -= poll
            highspy.Highs.resetThreadScheduler(False)

    h.cbSimplexInterrupt += poll
    h.cbMipInterrupt += poll
    h.cbIpmInterrupt += poll
    # HiGHS stops at its next callback once ``stop`` is set; the command line waits for it only
    # briefly, then leaves it behind and ends the process hard (resgame_milp/background.py)
    background.run(solve, "HiGHS", stop=stop.set)


def _status(h: highspy.Highs) -> str:
    st = h.getModelStatus()
    if st == highspy.HighsModelStatus.kOptimal:
        return OPTIMAL
    if st == highspy.HighsModelStatus.kInfeasible:
        return INFEASIBLE
    if st in (highspy.HighsModelStatus.kTimeLimit, highspy.HighsModelStatus.kInterrupt):
        return TIME_LIMIT
    if st == highspy.HighsModelStatus.kObjectiveBound:
        return OBJECTIVE_BOUND
    return h.modelStatusToString(st)


@dataclass
class Solve:
    status: str
    objective: float
    bound: float
    x: np.ndarray


def highs_lp(milp: ArrayMILP) -> highspy.HighsLp:
    """The model of :mod:`.arrays` as a HiGHS LP (column-wise, in bulk)."""
    mat = milp.matrix.tocsc()
    lp = highspy.HighsLp()
    lp.num_col_ = milp.num_cols
    lp.num_row_ = milp.num_rows
    lp.col_cost_ = milp.cost
    lp.col_lower_ = milp.lower
    lp.col_upper_ = milp.upper
    lp.row_lower_ = milp.row_lower
    lp.row_upper_ = milp.row_upper
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.num_col_ = milp.num_cols
    lp.a_matrix_.num_row_ = milp.num_rows
    lp.a_matrix_.start_ = mat.indptr.astype(np.int32)
    lp.a_matrix_.index_ = mat.indices.astype(np.int32)
    lp.a_matrix_.value_ = mat.data.astype(float)
    kinds = (highspy.HighsVarType.kContinuous, highspy.HighsVarType.kInteger)
    lp.integrality_ = [kinds[int(i)] for i in milp.integer]
    return lp


class CoverMaster:
    """min Σ y  s.t.  y(S) ≥ τ (pooled S),  Σ y ≥ lb,  y ∈ {0,1}^M."""

    def __init__(self, m: int):
        self.m = m
        self.h = new_highs()
        # row 0 is Σ y ≥ lb; the certificate rows follow
        self.h.passModel(highs_lp(covering_model(m, [np.arange(m)], [0.0])))
        self.n_rows = 1
        self.target_rows: list[int] = []
        self.order_rows = np.zeros(0, dtype=np.int32)
        self.order_active = False
        self.tau = 0.0
        self.integer = True

    def add_order(self, pairs: np.ndarray) -> None:
        """Symmetry-breaking rows y_i − y_j ≥ 0 for the pairs (i, j) (see
        :func:`~.symmetry.lex_leader_pairs`), added switched off: :meth:`use_order` switches
        them on and off."""
        k = len(pairs)
        if not k:
            return
        starts = np.arange(0, 2 * k, 2, dtype=np.int32)
        index = np.asarray(pairs, dtype=np.int32).ravel()
        value = np.tile([1.0, -1.0], k)
        self.h.addRows(k, np.full(k, -INF), np.full(k, INF), index.size, starts, index, value)
        self.order_rows = np.arange(self.n_rows, self.n_rows + k, dtype=np.int32)
        self.n_rows += k

    def use_order(self, active: bool) -> None:
        """Switch the symmetry-breaking rows on (lower bound 0) or off (−∞)."""
        k = self.order_rows.size
        self.order_active = active
        if k:
            lower = np.zeros(k) if active else np.full(k, -INF)
            self.h.changeRowsBounds(k, self.order_rows, lower, np.full(k, INF))

    def add(self, rows: list[np.ndarray]) -> None:
        """Certificate rows Σ_{e∈S} y_e ≥ τ (their right-hand side follows :meth:`set_targets`)."""
        if not rows:
            return
        a = row_matrix(self.m, rows)
        k = len(rows)
        starts, index = a.indptr[:-1].astype(np.int32), a.indices.astype(np.int32)
        self.h.addRows(k, np.full(k, self.tau), np.full(k, INF), index.size, starts, index, a.data)
        self.target_rows.extend(range(self.n_rows, self.n_rows + k))
        self.n_rows += k

    def drop(self, positions: np.ndarray) -> None:
        """Delete the certificate rows at these positions of :attr:`target_rows` (the order
        of the others is kept). Rows that are basic (slack) leave the basis valid."""
        if not len(positions):
            return
        rows = np.asarray(self.target_rows, dtype=np.int32)
        gone = np.sort(rows[positions])
        self.h.deleteRows(gone.size, gone)
        keep = np.delete(rows, positions)
        # every row index moves down by the number of deleted rows before it
        self.target_rows = (keep - np.searchsorted(gone, keep)).tolist()
        self.order_rows = self.order_rows - np.searchsorted(gone, self.order_rows)
        self.n_rows -= gone.size

    def set_fixings(self, ones: np.ndarray, zeros: np.ndarray) -> None:
        """Bounds y_e = 1 on ``ones``, y_e = 0 on ``zeros``, 0 ≤ y_e ≤ 1 elsewhere."""
        lower = np.zeros(self.m)
        upper = np.ones(self.m)
        lower[ones] = 1.0
        upper[zeros] = 0.0
        self.h.changeColsBounds(self.m, np.arange(self.m, dtype=np.int32), lower, upper)

    def set_targets(self, tau: float, lb: float) -> None:
        self.tau = float(tau)
        idx = np.array([0, *self.target_rows], dtype=np.int32)
        lower = np.full(idx.size, self.tau)
        lower[0] = lb
        self.h.changeRowsBounds(idx.size, idx, lower, np.full(idx.size, INF))

    def _set_integer(self, integer: bool) -> None:
        if integer != self.integer:
            kind = highspy.HighsVarType.kInteger if integer else highspy.HighsVarType.kContinuous
            self.h.changeColsIntegrality(self.m, np.arange(self.m, dtype=np.int32), np.array([kind] * self.m))
            self.integer = integer

    def solve(self, integer: bool, time_limit: float | None = None) -> Solve:
        # no MIP start: HiGHS 1.16 can hand a start back as the solution (solve_kcut)
        self._set_integer(integer)
        # HiGHS 1.16 measures the two kinds of solve differently (tools/check_highs_clock.py):
        # the simplex compares time_limit with this object's run clock, which accumulates over all
        # earlier runs, so an LP's budget goes on top of what was used so far (found when a level
        # stopped with "time_limit" 55 s before its deadline); the MIP solver counts from the
        # start of its own run, so adding the used time there gave every MIP that much extra
        # (hypercube:5, --time-limit 120 --jobs 2 on a busy machine: 170.7 s)
        budget = INF if time_limit is None else max(time_limit, 1e-3)
        self.h.setOptionValue("time_limit", budget if integer else self.h.getRunTime() + budget)
        if integer:  # the few long solves; the many short LPs keep the plain call (run: ~1 ms more each)
            run(self.h)
        else:
            run_plain(self.h)
        st = _status(self.h)
        info = self.h.getInfo()
        x = (
            np.asarray(self.h.getSolution().col_value, dtype=float)
            if st == OPTIMAL or st == TIME_LIMIT
            else np.zeros(self.m)
        )
        bound = info.mip_dual_bound if integer else info.objective_function_value
        return Solve(st, info.objective_function_value, bound, x)


def solution_cost(x: np.ndarray, cost: np.ndarray | None, objective: float) -> float:
    """A solution's cost for comparing with a cutoff. With unit costs it is the number of chosen
    columns: HiGHS's objective sums values within its integrality tolerance of 0/1, and 19 chosen
    columns reported 18.999999999999986, below a cutoff of 19 (hypercube:5, level 1, τ = 7): a
    proof that no solution is below the cutoff was read as a solution."""
    return float(np.count_nonzero(x > 0.5)) if cost is None else objective


def solve_augmentation(
    m_attacked: int,
    cut_rows: list[np.ndarray],
    rhs: np.ndarray,
    time_limit: float | None = None,
    cost: np.ndarray | None = None,
    cutoff: float | None = None,
    small_columns: int = DEFAULT.small_cover_columns,
    small_nodes: int = DEFAULT.small_cover_nodes,
    order: np.ndarray | None = None,
    interruptible: bool = False,
) -> Solve:
    """min Σ c_i x_i  s.t.  Σ_{i ∈ row} x_i ≥ rhs_row,  x ∈ {0,1}^{m_attacked} (columns = attacked
    edges; c = 1 unless ``cost`` is given, as in the LP phase's weighted separation).

    With ``cutoff`` only solutions of cost below it are wanted: the cheapest one is returned with
    status "optimal" (the deepest row for the LP phase), and "infeasible" means proven that none
    exists. The cutoff is applied to HiGHS's proven optimum: HiGHS 1.16 ignores its
    ``objective_bound`` option in the MIP solver (its log: "The objective_bound option is for the
    dual simplex solver, and is currently interpreted incorrectly in the MIP solver", and it resets
    it to infinity for the solve), so the MIP is solved to optimality. The option is still passed,
    since a HiGHS that honours it stops with status "objective_bound", read the same way.
    ``order``: symmetry-breaking pairs x_i ≥ x_j (:func:`.arrays.covering_model`). ``interruptible``: solve through :func:`run`, so that a
    Ctrl-C or SIGTERM stops it at once; for the few calls that may run for minutes (the seed
    models of a symmetric level), not for the many short separations."""
    if not cut_rows:  # nothing to repair (HiGHS reports an empty model as "empty", not optimal)
        return Solve(OPTIMAL if cutoff is None or cutoff > 0 else INFEASIBLE, 0.0, 0.0, np.zeros(m_attacked))
    if m_attacked == 0:  # rows to satisfy and no column to do it
        return Solve(INFEASIBLE, np.inf, np.inf, np.zeros(0))
    if cost is None and cutoff is None and order is None and m_attacked <= small_columns:
        try:
            got = min_cover(m_attacked, cut_rows, rhs, node_limit=small_nodes)
        except ValueError:
            return Solve(INFEASIBLE, np.inf, np.inf, np.zeros(m_attacked))
        if got is not None:
            size = float(got.sum())
            return Solve(OPTIMAL, size, size, got.astype(float))
    h = new_highs()
    if cost is not None:  # fractional costs: the edge-count gap of new_highs does not apply
        h.setOptionValue("mip_abs_gap", 1e-7)
    if cutoff is not None:
        h.setOptionValue("objective_bound", float(cutoff))
    lp = highs_lp(covering_model(m_attacked, cut_rows, rhs, cost, order))
    h.passModel(lp)
    h.setOptionValue("time_limit", INF if time_limit is None else max(time_limit, 1e-3))
    # a separation is small: no helper thread (see run); a seed model's proof can take minutes
    # (hypercube:5, level 1: a SIGTERM waited 71 s for one to end before this was passed)
    (run if interruptible else run_plain)(h)
    st = _status(h)
    info = h.getInfo()
    x = np.asarray(h.getSolution().col_value, dtype=float)
    if cutoff is not None and st in (OPTIMAL, INFEASIBLE, OBJECTIVE_BOUND):
        # a solution below the cutoff: found; otherwise the bound proved that none exists
        found = info.primal_solution_status == 2 and solution_cost(x, cost, info.objective_function_value) < cutoff
        st = OPTIMAL if found else INFEASIBLE
    x = x if st in (OPTIMAL, TIME_LIMIT) else np.zeros(m_attacked)
    return Solve(st, info.objective_function_value, info.mip_dual_bound, x)


def solve_kcut(
    n: int,
    edges: np.ndarray,
    k: int,
    lower: int,
    start: np.ndarray | None = None,
    time_limit: float | None = None,
    kernel: ChainKernel | None = None,
) -> tuple[Solve, np.ndarray]:
    """Minimum k-way cut λ_k by the partition MILP of :func:`.arrays.kcut_model` (on G, or on
    its chain ``kernel``), started from ``start`` (a part label per node of G) when given.
    Returns the solve, with the cut as a 0/1 vector over G's edges, and the part label of
    every node of G (the smallest node of its part)."""
    began = time.perf_counter()
    m = len(edges)
    model = kcut_model(n, edges, k, lower, kernel)
    nv = model.milp.num_cols
    h = new_highs()
    h.passModel(highs_lp(model.milp))
    h.setOptionValue("time_limit", INF if time_limit is None else max(time_limit, 1e-3))
    if start is not None:
        sol = highspy.HighsSolution()
        sol.col_value = list(kcut_start(model, np.asarray(start), edges, kernel))
        sol.value_valid = True
        h.setSolution(sol)
    run(h)
    st = _status(h)
    info = h.getInfo()
    x = np.asarray(h.getSolution().col_value) if st in (OPTIMAL, TIME_LIMIT) else np.zeros(nv)
    if st == OPTIMAL and abs(float(model.milp.cost @ x) - info.objective_function_value) > 0.5:
        # HiGHS 1.16 can return the MIP start itself, with the optimum's objective, when its
        # presolve maps the start to a better point of the reduced model (its log: "MIP start
        # solution is feasible: objective value is 9 / ... in the reduced space: objective value
        # is 8"; found by a random check). Solve again without the start; if the solution still
        # disagrees with its objective, report it as a failure, so only proven bounds are kept.
        if start is not None:
            rest = None if time_limit is None else time_limit - (time.perf_counter() - began)
            if rest is None or rest > 0:
                return solve_kcut(n, edges, k, lower, None, rest, kernel)
            return Solve(TIME_LIMIT, np.inf, info.mip_dual_bound, np.zeros(m)), np.zeros(n, dtype=np.int64)
        return Solve("inconsistent solution", np.inf, info.mip_dual_bound, np.zeros(m)), np.zeros(n, dtype=np.int64)
    if st not in (OPTIMAL, TIME_LIMIT):
        return Solve(st, info.objective_function_value, info.mip_dual_bound, np.zeros(m)), np.zeros(n, dtype=np.int64)
    cut, labels = kcut_partition(model, n, edges, kernel, x)
    return Solve(st, info.objective_function_value, info.mip_dual_bound, cut), labels
