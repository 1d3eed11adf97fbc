"""The engine's MILPs written once, as solver-neutral arrays.

An :class:`ArrayMILP` is min cost·x subject to row_lower ≤ A x ≤ row_upper, lower ≤ x ≤ upper,
x integer where ``integer`` is set. :mod:`.highs` hands it to HiGHS in bulk and
:mod:`.pyomo_backend` builds the same model for any solver Pyomo drives, so both back ends solve
the same model by construction:

* :func:`covering_model` — min Σ c_i x_i subject to Σ_{i ∈ row} x_i ≥ rhs_row, x ∈ {0, 1}: the
  defender's augmentation problem (columns = attacked edges, rows = cuts) and, for the Pyomo
  back end, the attacker's master (columns = edges, rows = certificates, docs/theory.md F6);
* :func:`kcut_model` — the partition MILP of the minimum k-way cut λ_k (column 0, F2), on G or on
  its chain kernel (docs/theory.md, "Degree-2 chains: the kernel model of column 0"), with
  :func:`kcut_start` (a partition as a MILP point) and :func:`kcut_partition` (a MILP point back
  to a partition of G and its cut).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix

from .reductions import ChainKernel

INF = np.inf


@dataclass(frozen=True)
class ArrayMILP:
    """min cost·x  s.t.  row_lower ≤ matrix·x ≤ row_upper,  lower ≤ x ≤ upper,  x_j ∈ ℤ where integer[j]."""

    cost: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    integer: np.ndarray
    matrix: csr_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray

    @property
    def num_cols(self) -> int:
        return int(self.cost.size)

    @property
    def num_rows(self) -> int:
        return int(self.row_lower.size)


def row_matrix(m: int, rows: Sequence[np.ndarray]) -> csr_matrix:
    """The 0/1 matrix (len(rows) × m) with row j's ones at the indices ``rows[j]``."""
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum([len(r) for r in rows], out=indptr[1:])
    index = np.concatenate([np.asarray(r, dtype=np.int64) for r in rows]) if rows else np.zeros(0, dtype=np.int64)
    return csr_matrix((np.ones(index.size), index, indptr), shape=(len(rows), m))


def covering_model(
    m: int,
    rows: Sequence[np.ndarray],
    rhs: Sequence[float] | np.ndarray,
    cost: np.ndarray | None = None,
    order: np.ndarray | None = None,
) -> ArrayMILP:
    """min Σ c_i x_i  s.t.  Σ_{i ∈ rows[j]} x_i ≥ rhs[j],  x ∈ {0, 1}^m (c = 1 unless ``cost``),
    and x_i ≥ x_j for each pair (i, j) of ``order`` (symmetry-breaking rows from
    symmetry.lex_leader_pairs; whoever passes them says why they keep the answer valid)."""
    matrix = row_matrix(m, rows)
    row_lower = np.asarray(rhs, dtype=float)
    if order is not None and len(order):
        from scipy.sparse import coo_matrix, vstack

        pairs = np.asarray(order, dtype=np.int64).reshape(-1, 2)
        k = len(pairs)
        extra = coo_matrix((np.tile([1.0, -1.0], k), (np.repeat(np.arange(k), 2), pairs.ravel())), shape=(k, m)).tocsr()
        matrix = vstack([matrix, extra]).tocsr()
        row_lower = np.concatenate([row_lower, np.zeros(k)])
    return ArrayMILP(
        cost=np.ones(m) if cost is None else np.asarray(cost, dtype=float),
        lower=np.zeros(m),
        upper=np.ones(m),
        integer=np.ones(m, dtype=bool),
        matrix=matrix,
        row_lower=row_lower,
        row_upper=np.full(len(row_lower), INF),
    )


def kcut_links(
    n: int, edges: np.ndarray, kernel: ChainKernel | None = None
) -> tuple[int, list[tuple[int, int]], list[int]]:
    """The partition MILP's nodes, links (u, w) and link capacities L: G itself (every edge a
    link with L = 0), or its chain kernel (:func:`.reductions.chain_kernel`: one link per chain,
    L its inner nodes)."""
    if kernel is None:
        return n, [(int(a), int(b)) for a, b in edges.tolist()], [0] * len(edges)
    return len(kernel.nodes), list(kernel.ends), [len(x) for x in kernel.inner]


@dataclass(frozen=True)
class KcutModel:
    """The partition MILP of :func:`kcut_model` and where its variables are.

    Columns: x_c for each link c (0..links−1), then s_c for each link with capacity L_c > 0
    (``extra[c]``), then y_{v,r} for the kernel nodes r ≤ v (``pair[v, r]``).
    """

    milp: ArrayMILP
    nodes: int
    links: int
    extra: dict[int, int]
    pair: dict[tuple[int, int], int]

    def labels(self, x: np.ndarray) -> np.ndarray:
        """The part of every (kernel) node: the r with the largest y_{v,r}."""
        return np.array(
            [max(range(v + 1), key=lambda r: x[self.pair[v, r]]) for v in range(self.nodes)], dtype=np.int64
        )


def kcut_model(n: int, edges: np.ndarray, k: int, lower: int, kernel: ChainKernel | None = None) -> KcutModel:
    """Minimum k-way cut λ_k (fewest edges whose removal leaves ≥ k components), as a MILP.

    Partition ("representative") formulation: y_{v,r} = 1 when node v joins the part whose
    smallest node is r (r ≤ v; y_{r,r} marks a part), x_e = 1 when edge e crosses parts:
    Σ_r y_{v,r} = 1, y_{v,r} ≤ y_{r,r}, x_e ≥ |y_{u,r} − y_{w,r}|, Σ_r y_{r,r} ≥ k,
    Σ_e x_e ≥ ``lower`` (λ_k is strictly increasing in k).

    With ``kernel`` (a graph with degree-2 chains) the nodes are the kernel's and each link c
    has, besides x_c (the chain is cut somewhere), an integer s_c ∈ [0, L_c · x_c]: the chain's
    extra cuts, each splitting off one more segment of inner nodes. The objective and the
    ``lower`` row count Σ x_c + s_c edges, the parts row Σ_r y_{r,r} + Σ_c s_c components
    (docs/theory.md, "Degree-2 chains: the kernel model of column 0", with the proof that this
    is exact).
    """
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
    cost = np.zeros(nv)
    cost[: nl + len(sid)] = 1.0
    upper = np.ones(nv)
    for c, j in sid.items():
        upper[j] = cap[c]
    milp = ArrayMILP(
        cost=cost,
        lower=np.zeros(nv),
        upper=upper,
        integer=np.ones(nv, dtype=bool),
        matrix=coo_matrix((vals, (rows, cols)), shape=(len(lo), nv)).tocsr(),
        row_lower=np.asarray(lo),
        row_upper=np.asarray(hi),
    )
    return KcutModel(milp, nk, nl, sid, yid)


def kcut_start(model: KcutModel, lab: np.ndarray, edges: np.ndarray, kernel: ChainKernel | None) -> np.ndarray:
    """The MILP point of a partition of G (a part label per node): with a kernel, a chain cut
    j ≥ 1 times has x_c = 1 and s_c = j − 1 (its inner segments), and a kernel node joins the
    part of the smallest kernel node with its label."""
    x0 = np.zeros(model.milp.num_cols)
    crossing = lab[edges[:, 0]] != lab[edges[:, 1]]
    if kernel is None:
        x0[: len(edges)] = crossing
        nodes = list(range(len(lab)))
    else:
        nodes = list(kernel.nodes)
        for c, path in enumerate(kernel.path):
            j = int(crossing[list(path)].sum())
            x0[c] = float(j > 0)
            if c in model.extra:
                x0[model.extra[c]] = float(min(max(j - 1, 0), len(kernel.inner[c])))
    first: dict[int, int] = {}
    for i, v in enumerate(nodes):
        r = first.setdefault(int(lab[v]), i)
        x0[model.pair[i, r]] = 1.0
    return x0


def kcut_partition(
    model: KcutModel, n: int, edges: np.ndarray, kernel: ChainKernel | None, x: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """A MILP point back on G: (the cut as a 0/1 vector over G's edges, a part label per node).

    Without a kernel the labels are the smallest node of each part. With one, kernel nodes take
    the G id of their part's smallest kernel node; on a cut chain with s_c extra cuts the first
    s_c inner nodes (from its first end) are parts of their own and the rest join the far end's
    part; an uncut chain joins its ends' part (both ends are in one part: x_c ≥ the crossing)."""
    labels = model.labels(x)
    if kernel is None:
        return np.asarray(x[: len(edges)], dtype=float), labels
    full = np.full(n, -1, dtype=np.int64)
    for i, v in enumerate(kernel.nodes):
        full[v] = kernel.nodes[int(labels[i])]
    for c, inner in enumerate(kernel.inner):
        far = full[kernel.nodes[kernel.ends[c][1]]]
        alone = int(round(x[model.extra[c]])) if c in model.extra and x[c] > 0.5 else 0
        for i, v in enumerate(inner):
            full[v] = v if i < alone else far
    return (full[edges[:, 0]] != full[edges[:, 1]]).astype(float), full
