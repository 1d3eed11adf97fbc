"""Thin HiGHS (highspy) layer: the two MILPs of the exact scheme, built in bulk from arrays.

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
import time
from dataclasses import dataclass

import highspy
import numpy as np

from .cover_bb import min_cover
from .options import DEFAULT
from .reductions import ChainKernel

INF = highspy.kHighsInf
_banner_done = False

OPTIMAL = "optimal"
INFEASIBLE = "infeasible"
TIME_LIMIT = "time_limit"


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


def _status(h: highspy.Highs) -> str:
    st = h.getModelStatus()
    if st == highspy.HighsModelStatus.kOptimal:
        return OPTIMAL
    if st == highspy.HighsModelStatus.kInfeasible:
        return INFEASIBLE
    if st in (highspy.HighsModelStatus.kTimeLimit, highspy.HighsModelStatus.kInterrupt):
        return TIME_LIMIT
    return h.modelStatusToString(st)


@dataclass
class Solve:
    status: str
    objective: float
    bound: float
    x: np.ndarray


def _rows_arrays(rows: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    starts = np.zeros(len(rows), dtype=np.int32)
    if rows:
        starts[1:] = np.cumsum([len(r) for r in rows[:-1]])
        index = np.concatenate(rows).astype(np.int32)
    else:
        index = np.zeros(0, dtype=np.int32)
    return starts, index


class CoverMaster:
    """min Σ y  s.t.  y(S) ≥ τ (pooled S),  Σ y ≥ lb,  y ∈ {0,1}^M."""

    def __init__(self, m: int):
        self.m = m
        self.h = new_highs()
        lp = highspy.HighsLp()
        lp.num_col_ = m
        lp.num_row_ = 1
        lp.col_cost_ = np.ones(m)
        lp.col_lower_ = np.zeros(m)
        lp.col_upper_ = np.ones(m)
        lp.row_lower_ = np.zeros(1)
        lp.row_upper_ = np.full(1, INF)
        lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
        lp.a_matrix_.num_col_ = m
        lp.a_matrix_.num_row_ = 1
        lp.a_matrix_.start_ = np.array([0, m], dtype=np.int32)
        lp.a_matrix_.index_ = np.arange(m, dtype=np.int32)
        lp.a_matrix_.value_ = np.ones(m)
        lp.integrality_ = [highspy.HighsVarType.kInteger] * m
        self.h.passModel(lp)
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
        starts, index = _rows_arrays(rows)
        k = len(rows)
        self.h.addRows(k, np.full(k, self.tau), np.full(k, INF), index.size, starts, index, np.ones(index.size))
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

    def solve(self, integer: bool, time_limit: float | None = None, start: np.ndarray | None = None) -> Solve:
        self._set_integer(integer)
        # HiGHS 1.16 measures the two kinds of solve differently (tools/check_highs_clock.py):
        # the simplex compares time_limit with this object's run clock, which accumulates over all
        # earlier runs, so an LP's budget goes on top of what was used so far (found when a level
        # stopped with "time_limit" 55 s before its deadline); the MIP solver counts from the
        # start of its own run, so adding the used time there gave every MIP that much extra
        # (hypercube:5, --time-limit 120 --jobs 2 on a busy machine: 170.7 s)
        budget = INF if time_limit is None else max(time_limit, 1e-3)
        self.h.setOptionValue("time_limit", budget if integer else self.h.getRunTime() + budget)
        if integer and start is not None:
            sol = highspy.HighsSolution()
            sol.col_value = list(map(float, start))
            sol.value_valid = True
            self.h.setSolution(sol)
        self.h.run()
        st = _status(self.h)
        info = self.h.getInfo()
        x = (
            np.asarray(self.h.getSolution().col_value, dtype=float)
            if st == OPTIMAL or st == TIME_LIMIT
            else np.zeros(self.m)
        )
        bound = info.mip_dual_bound if integer else info.objective_function_value
        return Solve(st, info.objective_function_value, bound, x)


def solve_augmentation(
    m_attacked: int,
    cut_rows: list[np.ndarray],
    rhs: np.ndarray,
    time_limit: float | None = None,
    start=None,
    cost: np.ndarray | None = None,
    cutoff: float | None = None,
    small_columns: int = DEFAULT.small_cover_columns,
    small_nodes: int = DEFAULT.small_cover_nodes,
) -> Solve:
    """min Σ c_i x_i  s.t.  Σ_{i ∈ row} x_i ≥ rhs_row,  x ∈ {0,1}^{m_attacked} (columns = attacked
    edges; c = 1 unless ``cost`` is given, as in the LP phase's weighted separation).

    With ``cutoff`` only solutions of cost below it are wanted (HiGHS ``objective_bound``): the
    cheapest one is returned with status "optimal" (the deepest row for the LP phase), and
    "infeasible" means proven that none exists."""
    if not cut_rows:  # nothing to repair (HiGHS reports an empty model as "empty", not optimal)
        return Solve(OPTIMAL if cutoff is None or cutoff > 0 else INFEASIBLE, 0.0, 0.0, np.zeros(m_attacked))
    if m_attacked == 0:  # rows to satisfy and no column to do it
        return Solve(INFEASIBLE, np.inf, np.inf, np.zeros(0))
    if cost is None and cutoff is None and m_attacked <= small_columns:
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
    lp = highspy.HighsLp()
    lp.num_col_ = m_attacked
    lp.num_row_ = len(cut_rows)
    lp.col_cost_ = np.ones(m_attacked) if cost is None else np.asarray(cost, dtype=float)
    lp.col_lower_ = np.zeros(m_attacked)
    lp.col_upper_ = np.ones(m_attacked)
    lp.row_lower_ = np.asarray(rhs, dtype=float)
    lp.row_upper_ = np.full(len(cut_rows), INF)
    starts, index = _rows_arrays(cut_rows)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    lp.a_matrix_.num_col_ = m_attacked
    lp.a_matrix_.num_row_ = len(cut_rows)
    lp.a_matrix_.start_ = np.append(starts, index.size).astype(np.int32)
    lp.a_matrix_.index_ = index
    lp.a_matrix_.value_ = np.ones(index.size)
    lp.integrality_ = [highspy.HighsVarType.kInteger] * m_attacked
    h.passModel(lp)
    h.setOptionValue("time_limit", INF if time_limit is None else max(time_limit, 1e-3))
    if start is not None:
        sol = highspy.HighsSolution()
        sol.col_value = list(map(float, start))
        sol.value_valid = True
        h.setSolution(sol)
    h.run()
    st = _status(h)
    info = h.getInfo()
    if cutoff is not None and st != TIME_LIMIT:
        # a solution below the cutoff: found; otherwise the bound proved that none exists
        found = info.primal_solution_status == 2 and info.objective_function_value < cutoff
        st = OPTIMAL if found else INFEASIBLE
    x = np.asarray(h.getSolution().col_value, dtype=float) if st in (OPTIMAL, TIME_LIMIT) else np.zeros(m_attacked)
    return Solve(st, info.objective_function_value, info.mip_dual_bound, x)


def kcut_links(
    n: int, edges: np.ndarray, kernel: ChainKernel | None = None
) -> tuple[int, list[tuple[int, int]], list[int]]:
    """The partition MILP's nodes, links (u, w) and link capacities L: G itself (every edge a
    link with L = 0), or its chain kernel (:func:`.reductions.chain_kernel`: one link per chain,
    L its inner nodes)."""
    if kernel is None:
        return n, [(int(a), int(b)) for a, b in edges.tolist()], [0] * len(edges)
    return len(kernel.nodes), list(kernel.ends), [len(x) for x in kernel.inner]


def solve_kcut(
    n: int,
    edges: np.ndarray,
    k: int,
    lower: int,
    start: np.ndarray | None = None,
    time_limit: float | None = None,
    kernel: ChainKernel | None = None,
) -> tuple[Solve, np.ndarray]:
    """Minimum k-way cut λ_k (fewest edges whose removal leaves ≥ k components), as a MILP.

    Partition ("representative") formulation: y_{v,r} = 1 when node v joins the part whose
    smallest node is r (r ≤ v; y_{r,r} marks a part), x_e = 1 when edge e crosses parts:
    Σ_r y_{v,r} = 1, y_{v,r} ≤ y_{r,r}, x_e ≥ |y_{u,r} − y_{w,r}|, Σ_r y_{r,r} ≥ k,
    Σ_e x_e ≥ ``lower`` (λ_k is strictly increasing in k). Returns the solve and the part
    label of every node (the smallest node of its part).

    With ``kernel`` (a graph with degree-2 chains) the nodes are the kernel's and each link c
    has, besides x_c (the chain is cut somewhere), an integer s_c ∈ [0, L_c · x_c]: the chain's
    extra cuts, each splitting off one more segment of inner nodes. The objective and the
    ``lower`` row count Σ x_c + s_c edges, the parts row Σ_r y_{r,r} + Σ_c s_c components
    (docs/theory.md, "Degree-2 chains: the kernel model of column 0", with the proof that this
    is exact). The labels are then those of G's nodes, the extra cuts taken from each chain's
    first end.
    """
    from scipy.sparse import coo_matrix

    began = time.perf_counter()
    m = len(edges)
    nk, links, cap = kcut_links(n, edges, kernel)
    nl = len(links)
    sid = {c: nl + i for i, c in enumerate(c for c in range(nl) if cap[c] > 0)}
    pairs = [(v, r) for v in range(nk) for r in range(v + 1)]
    yid = {p: nl + len(sid) + i for i, p in enumerate(pairs)}
    nv = nl + len(sid) + len(pairs)
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    lo: list[float] = []
    hi: list[float] = []

    def row(entries: list[tuple[int, float]], lb: float, ub: float) -> None:
        i = len(lo)
        for c, a in entries:
            rows.append(i)
            cols.append(c)
            vals.append(a)
        lo.append(lb)
        hi.append(ub)

    for v in range(nk):
        row([(yid[v, r], 1.0) for r in range(v + 1)], 1.0, 1.0)
        for r in range(v):
            row([(yid[v, r], 1.0), (yid[r, r], -1.0)], -INF, 0.0)
    for e, (a, b) in enumerate(links):
        u, w = min(a, b), max(a, b)
        if e in sid:  # extra cuts only on a chain that is cut
            row([(sid[e], 1.0), (e, -float(cap[e]))], -INF, 0.0)
        if u == w:  # a chain hanging at one node: no part boundary to cross
            continue
        for r in range(u + 1):
            row([(e, 1.0), (yid[u, r], -1.0), (yid[w, r], 1.0)], 0.0, INF)
            row([(e, 1.0), (yid[u, r], 1.0), (yid[w, r], -1.0)], 0.0, INF)
        for r in range(u + 1, w + 1):
            row([(e, 1.0), (yid[w, r], -1.0)], 0.0, INF)
    row([(yid[r, r], 1.0) for r in range(nk)] + [(c, 1.0) for c in sid.values()], float(k), INF)
    row([(e, 1.0) for e in range(nl + len(sid))], float(lower), INF)
    mat = coo_matrix((vals, (rows, cols)), shape=(len(lo), nv)).tocsc()
    lp = highspy.HighsLp()
    lp.num_col_ = nv
    lp.num_row_ = len(lo)
    cost = np.zeros(nv)
    cost[: nl + len(sid)] = 1.0
    lp.col_cost_ = cost
    lp.col_lower_ = np.zeros(nv)
    upper = np.ones(nv)
    for c, j in sid.items():
        upper[j] = cap[c]
    lp.col_upper_ = upper
    lp.row_lower_ = np.asarray(lo)
    lp.row_upper_ = np.asarray(hi)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.num_col_ = nv
    lp.a_matrix_.num_row_ = len(lo)
    lp.a_matrix_.start_ = mat.indptr.astype(np.int32)
    lp.a_matrix_.index_ = mat.indices.astype(np.int32)
    lp.a_matrix_.value_ = mat.data
    lp.integrality_ = [highspy.HighsVarType.kInteger] * nv
    h = new_highs()
    h.passModel(lp)
    h.setOptionValue("time_limit", INF if time_limit is None else max(time_limit, 1e-3))
    if start is not None:  # start = part label (smallest node) per node of G
        sol = highspy.HighsSolution()
        sol.col_value = list(_kcut_start(np.asarray(start), edges, nv, sid, yid, kernel))
        sol.value_valid = True
        h.setSolution(sol)
    h.run()
    st = _status(h)
    info = h.getInfo()
    x = np.asarray(h.getSolution().col_value) if st in (OPTIMAL, TIME_LIMIT) else np.zeros(nv)
    if st == OPTIMAL and abs(float(cost @ x) - info.objective_function_value) > 0.5:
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
    labels = np.zeros(nk, dtype=np.int64)
    if st in (OPTIMAL, TIME_LIMIT):
        for v in range(nk):
            labels[v] = max(range(v + 1), key=lambda r: x[yid[v, r]])
    if kernel is None:
        return Solve(st, info.objective_function_value, info.mip_dual_bound, x[:m]), labels
    full = _labels_from_kernel(n, kernel, labels, x, sid)
    cut = (full[edges[:, 0]] != full[edges[:, 1]]).astype(float)
    return Solve(st, info.objective_function_value, info.mip_dual_bound, cut), full


def _kcut_start(
    lab: np.ndarray,
    edges: np.ndarray,
    nv: int,
    sid: dict[int, int],
    yid: dict[tuple[int, int], int],
    kernel: ChainKernel | None,
) -> np.ndarray:
    """The MILP point of a partition of G (a part label per node): with a kernel, a chain cut
    j ≥ 1 times has x_c = 1 and s_c = j − 1 (its inner segments), and a kernel node joins the
    part of the smallest kernel node with its label."""
    x0 = np.zeros(nv)
    crossing = lab[edges[:, 0]] != lab[edges[:, 1]]
    if kernel is None:
        x0[: len(edges)] = crossing
        nodes = list(range(len(lab)))
    else:
        nodes = list(kernel.nodes)
        for c, path in enumerate(kernel.path):
            j = int(crossing[list(path)].sum())
            x0[c] = float(j > 0)
            if c in sid:
                x0[sid[c]] = float(min(max(j - 1, 0), len(kernel.inner[c])))
    first: dict[int, int] = {}
    for i, v in enumerate(nodes):
        r = first.setdefault(int(lab[v]), i)
        x0[yid[i, r]] = 1.0
    return x0


def _labels_from_kernel(
    n: int, kernel: ChainKernel, labels: np.ndarray, x: np.ndarray, sid: dict[int, int]
) -> np.ndarray:
    """A part label for every node of G from a kernel solution: kernel nodes take the G id of
    their part's smallest kernel node; on a cut chain with s_c extra cuts the first s_c inner
    nodes (from its first end) are parts of their own and the rest join the far end's part; an
    uncut chain joins its ends' part (both ends are in one part: x_c ≥ the crossing)."""
    full = np.full(n, -1, dtype=np.int64)
    for i, v in enumerate(kernel.nodes):
        full[v] = kernel.nodes[int(labels[i])]
    for c, inner in enumerate(kernel.inner):
        far = full[kernel.nodes[kernel.ends[c][1]]]
        alone = int(round(x[sid[c]])) if c in sid and x[c] > 0.5 else 0
        for i, v in enumerate(inner):
            full[v] = v if i < alone else far
    return full
