"""Generalized edge connectivity of one graph (Section II).

    λ̂(G') = λ(G')        if G' is connected (edge connectivity),
    λ̂(G') = −λ̃(G')       otherwise, where λ̃(G') + 1 is the number of connected components.

The functions work on index graphs (``n`` nodes ``0..n-1`` and a list of ``(i, j)`` edges) so
that the matrix engines can call them in tight loops; max-flows and components come from
``scipy.sparse.csgraph`` (compiled), not from Python loops.

>>> lambda_hat(4, [(0, 1), (0, 2), (1, 2), (2, 3), (0, 3)])
2
>>> lambda_hat(4, [(0, 1), (2, 3)])
-1
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components, maximum_flow

Edge = tuple[int, int]


def _adjacency(n: int, edges: Sequence[Edge]) -> csr_matrix:
    if len(edges) == 0:
        return csr_matrix((n, n), dtype=np.int32)
    arr = np.asarray(edges, dtype=np.int32)
    rows = np.concatenate([arr[:, 0], arr[:, 1]])
    cols = np.concatenate([arr[:, 1], arr[:, 0]])
    data = np.ones(rows.size, dtype=np.int32)
    return csr_matrix((data, (rows, cols)), shape=(n, n))


def components(n: int, edges: Sequence[Edge]) -> tuple[int, np.ndarray]:
    """Number of connected components and a label per node."""
    count, labels = connected_components(_adjacency(n, edges), directed=False)
    return int(count), labels


def _cut_side(adj: csr_matrix, flow: csr_matrix, source: int) -> np.ndarray:
    residual = adj - flow
    residual.data[residual.data < 0] = 0
    residual.eliminate_zeros()
    order = breadth_first_order(residual, source, directed=True, return_predecessors=False)
    side = np.zeros(adj.shape[0], dtype=bool)
    side[order] = True
    return side


def deficient_cut(n: int, edges: Sequence[Edge], k: int) -> np.ndarray | None:
    """A node set U (boolean mask, containing node 0) with |δ(U)| < k, or None if λ ≥ k.

    For a disconnected graph this returns a component. λ(G) ≥ k is decided by the max-flows
    from node 0 to every other node (Menger), stopping at the first deficient one.
    """
    count, labels = components(n, edges)
    if count > 1:
        return labels == labels[0]
    if k <= 1:
        return None
    adj = _adjacency(n, edges)
    for v in range(1, n):
        res = maximum_flow(adj, 0, v)
        if res.flow_value < k:
            return _cut_side(adj, res.flow, 0)
    return None


def edge_connectivity(n: int, edges: Sequence[Edge]) -> int:
    """λ(G): minimum number of edges whose removal disconnects G (0 if already disconnected)."""
    count, _ = components(n, edges)
    if count > 1:
        return 0
    adj = _adjacency(n, edges)
    best = len(edges)
    for v in range(1, n):
        best = min(best, int(maximum_flow(adj, 0, v).flow_value))
    return best


def lambda_hat(n: int, edges: Sequence[Edge]) -> int:
    """Generalized edge connectivity λ̂ of the graph ``(range(n), edges)`` (Section II)."""
    count, _ = components(n, edges)
    if count > 1:
        return -(count - 1)
    return edge_connectivity(n, edges)


def lambda_hat_within(n: int, edges: Sequence[Edge], lam_parent: int) -> int:
    """λ̂ of a spanning subgraph ``(range(n), edges)`` of a graph whose edge connectivity is
    ``lam_parent``: the same value as :func:`lambda_hat`, found without max-flows when the bound
    λ(G') ≤ min(λ(G), min degree of G') (removing edges never raises λ) meets λ(G') ≥ 1.

    >>> lambda_hat_within(4, [(0, 1), (1, 2), (2, 3)], lam_parent=1)
    1
    """
    count, _ = components(n, edges)
    if count > 1:
        return -(count - 1)
    if n >= 2:
        degree = np.bincount(np.asarray(edges, dtype=np.int64).ravel(), minlength=n) if edges else np.zeros(n)
        if min(lam_parent, int(degree.min())) <= 1:  # connected, so λ(G') ≥ 1
            return 1
    return edge_connectivity(n, edges)


def lambda_hat_after(n: int, edges: Sequence[Edge], attacked: Sequence[int], recovered: Sequence[int] = ()) -> int:
    """λ̂((V, (E \\ E^A) ∪ E^D)) for edge-index sets E^A (attacked) and E^D ⊆ E^A (recovered)."""
    gone = set(attacked) - set(recovered)
    return lambda_hat(n, [e for i, e in enumerate(edges) if i not in gone])
