"""The same three MILPs as :mod:`.highs` (written once in :mod:`.arrays`), as Pyomo models, for
any solver Pyomo drives.

``--solver gurobi`` (or cplex, scip, cbc, glpk, highs, appsi_highs, ...) builds each model
with Pyomo and hands it to ``SolverFactory(name)``. It is slower than the default highspy path
(Pyomo adds about 10 ms per model and nothing is kept between solves) but lets users with a
commercial solver run the exact scheme unchanged. Needs the ``pyomo`` extra.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from .arrays import ArrayMILP, covering_model, kcut_model, kcut_partition
from .highs import INFEASIBLE, OPTIMAL, TIME_LIMIT, Solve, solution_cost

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


def _model(milp: ArrayMILP) -> tuple[Any, Any]:
    """The model of :mod:`.arrays` as a Pyomo ConcreteModel with variables ``x[j]``."""
    import pyomo.environ as pyo

    mdl = pyo.ConcreteModel()
    mdl.I = pyo.RangeSet(0, milp.num_cols - 1)

    def domain(_: Any, j: int) -> Any:
        if not milp.integer[j]:
            return pyo.Reals
        return pyo.Binary if (milp.lower[j], milp.upper[j]) == (0.0, 1.0) else pyo.Integers

    mdl.x = pyo.Var(mdl.I, domain=domain, bounds=lambda _, j: (float(milp.lower[j]), float(milp.upper[j])))
    mdl.rows = pyo.ConstraintList()
    a = milp.matrix
    for i in range(milp.num_rows):
        lo, hi = a.indptr[i], a.indptr[i + 1]
        expr = sum(float(v) * mdl.x[int(j)] for j, v in zip(a.indices[lo:hi], a.data[lo:hi], strict=True))
        low, up = float(milp.row_lower[i]), float(milp.row_upper[i])
        if low == up:
            mdl.rows.add(expr == low)
        else:
            if math.isfinite(low):
                mdl.rows.add(expr >= low)
            if math.isfinite(up):
                mdl.rows.add(expr <= up)
    mdl.obj = pyo.Objective(expr=sum(float(c) * mdl.x[j] for j, c in enumerate(milp.cost) if c), sense=pyo.minimize)
    return pyo, mdl


def _solve(name: str, milp: ArrayMILP, time_limit: float | None) -> tuple[str, float, float, np.ndarray]:
    """Build, solve and read back: (status, objective, bound, x)."""
    pyo, mdl = _model(milp)
    status, obj, bound = _run(name, mdl, time_limit)
    x = np.array([pyo.value(mdl.x[j]) or 0.0 for j in mdl.I]) if status == OPTIMAL else np.zeros(milp.num_cols)
    return status, obj, bound, x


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

    def solve(self, integer: bool, time_limit: float | None = None) -> Solve:
        milp = covering_model(self.m, [np.arange(self.m), *self.rows], [self.lb] + [self.tau] * len(self.rows))
        if not integer:
            milp = replace(milp, integer=np.zeros(self.m, dtype=bool))
        return Solve(*_solve(self.solver, milp, time_limit))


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
        cost=None,
        cutoff=None,
        order=None,
        interruptible=False,
    ) -> Solve:
        """:func:`.highs.solve_augmentation` through Pyomo (a cutoff is applied after the solve).
        ``interruptible`` is accepted and has no effect: the solve runs inside the solver
        interface chosen through Pyomo, which this backend does not reach into."""
        if not cut_rows:
            return Solve(OPTIMAL if cutoff is None or cutoff > 0 else INFEASIBLE, 0.0, 0.0, np.zeros(m_attacked))
        if m_attacked == 0:
            return Solve(INFEASIBLE, np.inf, np.inf, np.zeros(0))
        status, obj, bound, x = _solve(solver, covering_model(m_attacked, cut_rows, rhs, cost, order), time_limit)
        if cutoff is not None and status == OPTIMAL and solution_cost(x, cost, obj) >= cutoff:
            status = INFEASIBLE  # the cheapest is not below the cutoff: none is
        return Solve(status, obj, bound, x if status == OPTIMAL else np.zeros(m_attacked))

    return solve


def make_pyomo_kcut(solver: str):
    def solve(n: int, edges: np.ndarray, k: int, lower: int, start=None, time_limit=None, kernel=None):
        """:func:`.highs.solve_kcut` through Pyomo: the same model (:func:`.arrays.kcut_model`),
        without the start (solver-specific in Pyomo)."""
        model = kcut_model(n, edges, k, lower, kernel)
        status, obj, bound, x = _solve(solver, model.milp, time_limit)
        if status != OPTIMAL:
            return Solve(status, obj, bound, np.zeros(len(edges))), np.zeros(n, dtype=np.int64)
        cut, labels = kcut_partition(model, n, edges, kernel, x)
        return Solve(status, obj, bound, cut), labels

    return solve
