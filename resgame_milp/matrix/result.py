"""The result type shared by every λ̂_G engine, and its validator.

λ̂_G(m^A, m^D) (eq. (lam)) is stored as the paper prints it: an (|E|+1) × (|E|+1)
lower-triangular integer matrix, row m^A, column m^D, zeros above the diagonal.

Every entry carries a status. ``"optimal"`` entries are exact (``lower == upper``);
anything else (``"time_limit"``, ``"interrupted"``) carries proven bounds
``lower <= λ̂_G(a, d) <= upper`` and is never presented as exact.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..connectivity import lambda_hat_after
from ..errors import InputError
from ..graphs import Network

Witness = tuple[int, ...]
OPTIMAL = "optimal"


@dataclass(frozen=True)
class LambdaHatMatrix:
    """λ̂_G with per-entry bounds, status and witnesses.

    Attributes
    ----------
    network : Network
        The canonical graph; edge indices in witnesses refer to ``network.edges``.
    lower, upper : ndarray of int, shape (M+1, M+1)
        Proven bounds per entry; equal where the entry is exact.
    status : ndarray of str, shape (M+1, M+1)
        ``"optimal"`` or the reason the entry is not exact; ``""`` above the diagonal.
    attack : dict (a, d) -> tuple of edge indices
        An attack set E^A with |E^A| = a attaining λ̂_G(a, d) (the min in eq. (lam)).
    recovery : dict (a, d) -> tuple of edge indices
        The defender's best recovery set E^D ⊆ E^A, |E^D| = d, for that attack.
    joint_attack, joint_recovery, joint_value : dict (a, d) -> ...
        For the simulation: an attack set attaining the column-0 value λ̂_G(a, 0) that, among
        those, leaves the defender the least; its best recovery; and the λ̂ it yields
        (``joint_value[a, d] > λ̂_G(a, d)`` is where the count-based game of the paper and
        the edge-level game differ).
    method : str
        The engine that produced it.
    stats : dict
        Solve statistics (time, subproblems, ...).
    """

    network: Network
    lower: np.ndarray
    upper: np.ndarray
    status: np.ndarray
    attack: Mapping[tuple[int, int], Witness]
    recovery: Mapping[tuple[int, int], Witness]
    joint_attack: Mapping[tuple[int, int], Witness] = field(default_factory=dict)
    joint_recovery: Mapping[tuple[int, int], Witness] = field(default_factory=dict)
    joint_value: Mapping[tuple[int, int], int] = field(default_factory=dict)
    method: str = "enumerate"
    stats: Mapping[str, Any] = field(default_factory=dict)

    @property
    def size(self) -> int:
        """|E| (the matrix has |E| + 1 rows)."""
        return self.lower.shape[0] - 1

    @property
    def is_exact(self) -> bool:
        """True when every entry on or below the diagonal is proven optimal."""
        tri = np.tril(np.ones_like(self.lower, dtype=bool))
        return bool(np.all(self.status[tri] == OPTIMAL))

    @property
    def values(self) -> np.ndarray:
        """The exact matrix (raises if any entry is only bounded)."""
        if not self.is_exact:
            bad = int(np.sum((self.status != OPTIMAL) & np.tril(np.ones_like(self.lower, dtype=bool))))
            raise InputError(
                f"λ̂_G is not exact: {bad} entries carry only bounds (see .lower/.upper/.status); "
                "rerun without --time-limit (finished work is resumed from the cache)"
            )
        return self.lower.copy()

    def __getitem__(self, key: tuple[int, int]) -> int:
        a, d = key
        if self.status[a, d] != OPTIMAL:
            raise InputError(f"entry ({a}, {d}) is not exact: {self.lower[a, d]} <= λ̂ <= {self.upper[a, d]}")
        return int(self.lower[a, d])

    def to_json(self) -> dict[str, Any]:
        """JSON document: "matrix" as the paper prints it, "edges", "witnesses", bounds, status."""
        m = self.size
        exact = self.is_exact
        witnesses = []
        for a in range(m + 1):
            for d in range(a + 1):
                entry: dict[str, Any] = {
                    "m_attack": a,
                    "m_recover": d,
                    "status": str(self.status[a, d]),
                    "lower": int(self.lower[a, d]),
                    "upper": int(self.upper[a, d]),
                }
                if (a, d) in self.attack:
                    entry["attacked_edges"] = [list(e) for e in self.network.edge_labels(self.attack[a, d])]
                    entry["recovered_edges"] = [list(e) for e in self.network.edge_labels(self.recovery[a, d])]
                if (a, d) in self.joint_attack:
                    entry["joint_attacked_edges"] = [list(e) for e in self.network.edge_labels(self.joint_attack[a, d])]
                    entry["joint_recovered_edges"] = [
                        list(e) for e in self.network.edge_labels(self.joint_recovery[a, d])
                    ]
                    entry["joint_value"] = int(self.joint_value[a, d])
                witnesses.append(entry)
        matrix = [[int(self.lower[a, d]) if d <= a else 0 for d in range(m + 1)] for a in range(m + 1)]
        return {
            "graph": self.network.to_json(),
            "method": self.method,
            "exact": exact,
            "matrix": matrix if exact else None,
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "status": [[str(s) for s in row] for row in self.status],
            "edges": [list(e) for e in self.network.edge_labels()],
            "witnesses": witnesses,
            "stats": dict(self.stats),
        }

    def dumps(self) -> str:
        return json.dumps(self.to_json(), default=_json_default, allow_nan=False)

    def table(self) -> str:
        """The matrix as text; entries that are only bounded print as ``[lo,hi]``."""
        m = self.size
        cells = []
        for a in range(m + 1):
            row = []
            for d in range(m + 1):
                if d > a:
                    row.append("0")
                elif self.status[a, d] == OPTIMAL:
                    row.append(str(int(self.lower[a, d])))
                else:
                    row.append(f"[{int(self.lower[a, d])},{int(self.upper[a, d])}]")
            cells.append(row)
        width = max(len(c) for row in cells for c in row)
        lines = [" ".join(c.rjust(width) for c in row) for row in cells]
        return "\n".join(lines)


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(type(obj).__name__)


#: Entry statuses an engine may write.
STATUSES = (OPTIMAL, "time_limit", "interrupted", "not_computed")


def _int_grid(data: Any, name: str, size: int) -> np.ndarray:
    if not isinstance(data, list) or len(data) != size or not all(isinstance(r, list) and len(r) == size for r in data):
        raise InputError(f"matrix document: {name!r} must be a {size} x {size} list of lists (|E| + 1 = {size})")
    for row in data:
        for x in row:
            if isinstance(x, bool) or not isinstance(x, int):
                raise InputError(f"matrix document: {name!r} entries must be integers, got {x!r}")
    return np.asarray(data, dtype=np.int64)


def _edge_pairs(data: Any, name: str) -> list[tuple[Any, Any]]:
    if not isinstance(data, list):
        raise InputError(f"matrix document: {name!r} must be a list of [u, v] pairs")
    out = []
    for e in data:
        if (
            not isinstance(e, list)
            or len(e) != 2
            or not all(isinstance(x, str | int) and not isinstance(x, bool) for x in e)
        ):
            raise InputError(f"matrix document: every entry of {name!r} must be a pair of node names, got {e!r}")
        out.append((e[0], e[1]))
    return out


def from_json(data: Any) -> LambdaHatMatrix:
    """Rebuild a matrix saved by :meth:`LambdaHatMatrix.to_json` (``resgame matrix --format json``).

    Everything is checked for type and shape (the one validator for matrix documents);
    problems raise :class:`~resgame_milp.errors.InputError`. The values themselves are checked by
    :func:`validate_matrix` (see :func:`~resgame_milp.matrix.load_matrix_file`).
    """
    from ..graphs import as_network

    if not isinstance(data, dict):
        raise InputError("matrix document must be a JSON object")
    g = data.get("graph")
    if not isinstance(g, dict):
        raise InputError("matrix document: 'graph' must be an object with 'edges'")
    name = g.get("name", "graph")
    net = as_network(_edge_pairs(g.get("edges"), "graph.edges"), name=name if isinstance(name, str) else "graph")
    size = net.m + 1
    lower = _int_grid(data.get("lower"), "lower", size)
    upper = _int_grid(data.get("upper"), "upper", size)
    status = data.get("status")
    if (
        not isinstance(status, list)
        or len(status) != size
        or not all(isinstance(r, list) and len(r) == size for r in status)
    ):
        raise InputError(f"matrix document: 'status' must be a {size} x {size} list of lists")
    for a, row in enumerate(status):
        for d, x in enumerate(row):
            allowed = STATUSES if d <= a else ("",)
            if not isinstance(x, str) or x not in allowed:
                raise InputError(f"matrix document: status ({a},{d}) must be one of {list(allowed)}, got {x!r}")
    index = {e: i for i, e in enumerate(net.edge_labels())}

    def idx(edges: Any, where: str) -> Witness:
        out = []
        for u, v in _edge_pairs(edges, where):
            if (u, v) in index:
                out.append(index[(u, v)])
            elif (v, u) in index:
                out.append(index[(v, u)])
            else:
                raise InputError(f"matrix document: {where} names an edge {u!r}-{v!r} that is not in the graph")
        return tuple(sorted(out))

    attack, recovery, j_att, j_rec, j_val = {}, {}, {}, {}, {}
    witnesses = data.get("witnesses", [])
    if not isinstance(witnesses, list):
        raise InputError("matrix document: 'witnesses' must be a list")
    for w in witnesses:
        if not isinstance(w, dict):
            raise InputError("matrix document: every witness must be an object")
        a, d = w.get("m_attack"), w.get("m_recover")
        if not all(isinstance(x, int) and not isinstance(x, bool) for x in (a, d)) or not 0 <= d <= a < size:
            raise InputError(
                f"matrix document: witness counts must satisfy 0 <= m_recover <= m_attack <= |E|, got {a}, {d}"
            )
        key = (a, d)
        if "attacked_edges" in w:
            attack[key] = idx(w["attacked_edges"], f"witness ({a},{d}) attacked_edges")
            recovery[key] = idx(w.get("recovered_edges", []), f"witness ({a},{d}) recovered_edges")
        if "joint_attacked_edges" in w:
            j_att[key] = idx(w["joint_attacked_edges"], f"witness ({a},{d}) joint_attacked_edges")
            j_rec[key] = idx(w.get("joint_recovered_edges", []), f"witness ({a},{d}) joint_recovered_edges")
            jv = w.get("joint_value")
            if isinstance(jv, bool) or not isinstance(jv, int):
                raise InputError(f"matrix document: witness ({a},{d}) joint_value must be an integer")
            j_val[key] = jv
    method = data.get("method", "json")
    stats = data.get("stats", {})
    return LambdaHatMatrix(
        network=net,
        lower=lower,
        upper=upper,
        status=np.asarray(status, dtype=object),
        attack=attack,
        recovery=recovery,
        joint_attack=j_att,
        joint_recovery=j_rec,
        joint_value=j_val,
        method=method if isinstance(method, str) else "json",
        stats=stats if isinstance(stats, dict) else {},
    )


class MatrixInvalid(AssertionError):
    """A matrix that breaks an invariant of λ̂_G (an engine bug, or a damaged or edited file)."""


def _require(cond: bool, message: str) -> None:
    if not cond:
        raise MatrixInvalid(message)


def validate_matrix(result: LambdaHatMatrix) -> None:
    """Check the invariants every engine must satisfy; raise :class:`MatrixInvalid` on the first
    breach (explicit checks, not ``assert``, so that ``python -O`` keeps them).

    * shapes, bounds ordered, exact entries have ``lower == upper``, every entry within
      [−(n − 1), λ] and λ̂_G(0, 0) = λ (recomputed from the graph);
    * every witnessed exact entry equals λ̂ recomputed from its witness edge sets
      (|E^A| = a, E^D ⊆ E^A, |E^D| = d);
    * monotonicity (docs/theory.md, F4) on exact entries: v(a,d) ≤ v(a,d+1), v(a+1,d) ≤ v(a,d),
      v(a,d) ≤ v(a+1,d+1), v(a,a) = λ, v(a,d) ≥ v(a−d,0).
    """
    from ..connectivity import edge_connectivity

    net = result.network
    m = result.size
    lo, hi, st = result.lower, result.upper, result.status
    _require(
        lo.shape == hi.shape == st.shape == (net.m + 1, net.m + 1),
        f"matrix shape must be (|E|+1)^2 = {(net.m + 1, net.m + 1)}",
    )
    lam_g = edge_connectivity(net.n, net.edges)
    for a in range(m + 1):
        for d in range(a + 1):
            _require(lo[a, d] <= hi[a, d], f"bounds crossed at ({a},{d}): {lo[a, d]} > {hi[a, d]}")
            _require(
                -(net.n - 1) <= lo[a, d] and hi[a, d] <= lam_g,
                f"entry ({a},{d}) outside [-(n-1), λ] = [{-(net.n - 1)}, {lam_g}]: [{lo[a, d]}, {hi[a, d]}]",
            )
            if st[a, d] == OPTIMAL:
                _require(lo[a, d] == hi[a, d], f"optimal entry ({a},{d}) has lower != upper")
            if (a, d) in result.attack:
                att, rec = result.attack[a, d], result.recovery[a, d]
                _require(len(set(att)) == a, f"witness at ({a},{d}) attacks {len(set(att))} edges, not {a}")
                _require(len(set(rec)) == d and set(rec) <= set(att), f"bad recovery witness at ({a},{d})")
                got = lambda_hat_after(net.n, net.edges, att, rec)
                if st[a, d] == OPTIMAL:
                    _require(got == lo[a, d], f"witness at ({a},{d}) gives λ̂ = {got}, the matrix says {lo[a, d]}")
    exact = st == OPTIMAL
    if exact[0, 0]:
        _require(lo[0, 0] == lam_g, f"λ̂_G(0,0) must be λ(G) = {lam_g}, got {lo[0, 0]}")
    lam = lo[0, 0]
    for a in range(m + 1):
        for d in range(a + 1):
            if not exact[a, d]:
                continue
            if a == d:
                _require(lo[a, d] == lam, f"v({a},{a}) != λ")
            if d < a and exact[a, d + 1]:
                _require(lo[a, d] <= lo[a, d + 1], f"F4 v(a,d) <= v(a,d+1) fails at ({a},{d})")
            if a < m and exact[a + 1, d]:
                _require(lo[a + 1, d] <= lo[a, d], f"F4 v(a+1,d) <= v(a,d) fails at ({a},{d})")
            if a < m and exact[a + 1, d + 1]:
                _require(lo[a, d] <= lo[a + 1, d + 1], f"F4 v(a,d) <= v(a+1,d+1) fails at ({a},{d})")
            if exact[a - d, 0]:
                _require(lo[a, d] >= lo[a - d, 0], f"F4 v(a,d) >= v(a-d,0) fails at ({a},{d})")
