"""The same three MILPs as :mod:`.highs`, as Pyomo models, for any solver Pyomo drives.

``--solver gurobi`` (or cplex, scip, cbc, glpk, highs, appsi_highs, ...) builds each model
with Pyomo and hands it to ``SolverFactory(name)``. It is slower than the default highspy path
(Pyomo adds about 10 ms per model and nothing is kept between solves) but lets users with a
commercial solver run the exact scheme unchanged. Needs the ``pyomo`` extra.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .highs import INFEASIBLE, OPTIMAL, TIME_LIMIT, Solve

_TIME_OPTION = {"gurobi": "TimeLimit", "cplex": "timelimit", "cbc": "sec", "glpk": "tmlim", "scip": "limits/time"}


def _solver(name: str):
    from ...errors import InputError

    try:
        import pyomo.environ as pyo
    except ImportError:  # pragma: no cover - depends on the environment
        raise InputError("--solver other than highspy needs Pyomo: pip install 'resgame_milp[pyomo]'") from None
    opt = pyo.SolverFactory(name)
    if opt is None or not opt.available(exception_flag=False):
        raise InputError(f"solver {name!r} is not available to Pyomo on this machine")
    return pyo, opt


def check_solver(name: str) -> None:
    """InputError unless Pyomo and its solver ``name`` are available (checked before any work:
    a matrix whose levels are all settled without a solve would otherwise never ask)."""
    _solver(name)


def _run(name: str, model: Any, time_limit: float | None) -> tuple[str, float, float]:
    pyo, opt = _solver(name)
    if time_limit is not None:
        if hasattr(opt, "config") and hasattr(opt.config, "time_limit"):
            opt.config.time_limit = max(time_limit, 1e-3)
        elif name in _TIME_OPTION:
            opt.options[_TIME_OPTION[name]] = max(time_limit, 1e-3)
    from pyomo.opt import TerminationCondition as TC

    try:
        res = opt.solve(model, load_solutions=False)
    except TypeError:  # appsi solvers take no load_solutions keyword
        res = opt.solve(model)
    tc = getattr(res.solver, "termination_condition", None) if hasattr(res, "solver") else None
    if tc is None and hasattr(res, "termination_condition"):
        tc = res.termination_condition
    text = str(tc).lower()
    if tc == TC.optimal or text.endswith("optimal"):
        if hasattr(model, "solutions") and hasattr(res, "solution") and len(res.solution) > 0:
            model.solutions.load_from(res)
        obj = float(pyo.value(model.obj))
        return OPTIMAL, obj, obj
    if tc == TC.infeasible or "infeasible" in text:
        return INFEASIBLE, math.inf, math.inf
    return TIME_LIMIT, math.nan, -math.inf


def _binary_model(n_vars: int):
    import pyomo.environ as pyo

    mdl = pyo.ConcreteModel()
    mdl.I = pyo.RangeSet(0, n_vars - 1)
    mdl.x = pyo.Var(mdl.I, domain=pyo.Binary)
    mdl.rows = pyo.ConstraintList()
    return pyo, mdl


class PyomoCoverMaster:
    """:class:`~.highs.CoverMaster` rebuilt for each solve as a Pyomo model."""

    def __init__(self, m: int, solver: str):
        self.m, self.solver = m, solver
        self.rows: list[np.ndarray] = []
        self.tau, self.lb = 0.0, 0.0

    def add(self, rows: list[np.ndarray]) -> None:
        self.rows.extend(np.asarray(r, dtype=np.int64) for r in rows)

    def set_targets(self, tau: float, lb: float) -> None:
        self.tau, self.lb = float(tau), float(lb)

    def solve(self, integer: bool, time_limit: float | None = None, start: np.ndarray | None = None) -> Solve:
        pyo, mdl = _binary_model(self.m)
        if not integer:
            for i in mdl.I:
                mdl.x[i].domain = pyo.UnitInterval
        mdl.obj = pyo.Objective(expr=sum(mdl.x[i] for i in mdl.I), sense=pyo.minimize)
        mdl.rows.add(sum(mdl.x[i] for i in mdl.I) >= self.lb)
        for r in self.rows:
            mdl.rows.add(sum(mdl.x[int(i)] for i in r) >= self.tau)
        status, obj, bound = _run(self.solver, mdl, time_limit)
        x = np.array([pyo.value(mdl.x[i]) or 0.0 for i in mdl.I]) if status == OPTIMAL else np.zeros(self.m)
        return Solve(status, obj, bound, x)


def make_pyomo_master(solver: str):
    _solver(solver)  # fail early with a clear message

    def factory(m: int) -> PyomoCoverMaster:
        return PyomoCoverMaster(m, solver)

    return factory


def make_pyomo_augmentation(solver: str):
    def solve(
        m_attacked: int,
        cut_rows: list[np.ndarray],
        rhs: np.ndarray,
        time_limit=None,
        start=None,
        cost=None,
        cutoff=None,
    ) -> Solve:
        pyo, mdl = _binary_model(max(m_attacked, 1))
        c = np.ones(max(m_attacked, 1)) if cost is None else np.append(np.asarray(cost, dtype=float), 0.0)
        mdl.obj = pyo.Objective(expr=sum(float(c[i]) * mdl.x[i] for i in mdl.I), sense=pyo.minimize)
        for r, b in zip(cut_rows, rhs, strict=True):
            mdl.rows.add(sum(mdl.x[int(i)] for i in r) >= float(b))
        status, obj, bound = _run(solver, mdl, time_limit)
        if cutoff is not None and status == OPTIMAL and obj >= cutoff:
            status = INFEASIBLE  # the cheapest is not below the cutoff: none is
        x = (
            np.array([pyo.value(mdl.x[i]) or 0.0 for i in mdl.I])[:m_attacked]
            if status == OPTIMAL
            else np.zeros(m_attacked)
        )
        return Solve(status, obj, bound, x)

    return solve


def make_pyomo_kcut(solver: str):
    def solve(n: int, edges: np.ndarray, k: int, lower: int, start=None, time_limit=None, kernel=None):
        """The partition MILP of :func:`.highs.solve_kcut` (the same model, kernel included)."""
        import pyomo.environ as pyo

        from .highs import _labels_from_kernel, kcut_links

        nk, links, cap = kcut_links(n, edges, kernel)
        chains = [c for c in range(len(links)) if cap[c] > 0]
        mdl = pyo.ConcreteModel()
        pairs = [(v, r) for v in range(nk) for r in range(v + 1)]
        mdl.x = pyo.Var(range(len(links)), domain=pyo.Binary)
        mdl.s = pyo.Var(chains, domain=pyo.NonNegativeIntegers)
        mdl.y = pyo.Var(pairs, domain=pyo.Binary)
        mdl.c = pyo.ConstraintList()
        for v in range(nk):
            mdl.c.add(sum(mdl.y[v, r] for r in range(v + 1)) == 1)
            for r in range(v):
                mdl.c.add(mdl.y[v, r] <= mdl.y[r, r])
        for c in chains:
            mdl.c.add(mdl.s[c] <= cap[c] * mdl.x[c])
        for e, (a, b) in enumerate(links):
            u, w = min(a, b), max(a, b)
            if u == w:
                continue
            for r in range(u + 1):
                mdl.c.add(mdl.x[e] >= mdl.y[u, r] - mdl.y[w, r])
                mdl.c.add(mdl.x[e] >= mdl.y[w, r] - mdl.y[u, r])
            for r in range(u + 1, w + 1):
                mdl.c.add(mdl.x[e] >= mdl.y[w, r])
        mdl.c.add(sum(mdl.y[r, r] for r in range(nk)) + sum(mdl.s[c] for c in chains) >= k)
        total = sum(mdl.x[e] for e in range(len(links))) + sum(mdl.s[c] for c in chains)
        mdl.c.add(total >= lower)
        mdl.obj = pyo.Objective(expr=total, sense=pyo.minimize)
        status, obj, bound = _run(solver, mdl, time_limit)
        labels = np.zeros(nk, dtype=np.int64)
        x = np.zeros(len(links) + len(chains))
        if status == OPTIMAL:
            x[: len(links)] = [pyo.value(mdl.x[e]) or 0.0 for e in range(len(links))]
            for i, c in enumerate(chains):
                x[len(links) + i] = pyo.value(mdl.s[c]) or 0.0
            for v in range(nk):
                labels[v] = max(range(v + 1), key=lambda r: pyo.value(mdl.y[v, r]) or 0.0)
        if kernel is None:
            return Solve(status, obj, bound, x), labels
        sid = {c: len(links) + i for i, c in enumerate(chains)}
        full = _labels_from_kernel(n, kernel, labels, x, sid)
        return Solve(status, obj, bound, (full[edges[:, 0]] != full[edges[:, 1]]).astype(float)), full

    return solve
