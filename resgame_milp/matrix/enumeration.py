"""Exhaustive enumeration of λ̂_G (eq. (lam)): the oracle every fast engine is tested against.

Restoring d of the a attacked edges is the same as the defender choosing which r = a − d of
them stay removed, so (``docs/theory.md``, F5)

    v(a, d) = min_{|A| = a} g_{a−d}(A),   g_r(A) = max_{F ⊆ A, |F| = r} w(F),   w(F) = λ̂(G − F).

All 2^M edge subsets are handled at once as bitmasks (bit e set = edge e removed):

1. components of G − F for every F by vectorised min-label propagation;
2. λ(G − F) for the connected ones by a superset DP: λ(G − F) = min over supersets F' ⊇ F
   with G − F' disconnected of |F' \\ F| (one min-plus pass per bit);
3. g_r for each r by a subset max DP (one pass per bit), with the arg-max kept for witnesses.

About M²·2^M vectorised steps: a few seconds at M = 20. The lexicographically smallest
attack mask (in canonical edge order) is the witness among equally good ones.
"""

from __future__ import annotations

import time

import numpy as np

from ..errors import InputError
from ..graphs import Network
from .result import OPTIMAL, LambdaHatMatrix
from .witnesses import WitnessBuilder

#: Largest |E| accepted by default (memory grows as n · 2^M).
MAX_EDGES = 22


def _popcount(x: np.ndarray) -> np.ndarray:
    x = x.astype(np.uint64)
    out = np.zeros(x.shape, dtype=np.uint8)
    while np.any(x):
        out += (x & np.uint64(1)).astype(np.uint8)
        x >>= np.uint64(1)
    return out


def _bits(mask: int) -> tuple[int, ...]:
    return tuple(e for e in range(mask.bit_length()) if (mask >> e) & 1)


def removal_values(net: Network) -> np.ndarray:
    """w(F) = λ̂(G − F) for every edge subset F (index = bitmask of removed edges)."""
    n, m = net.n, net.m
    size = 1 << m
    masks = np.arange(size, dtype=np.int64)
    present = [((masks >> e) & 1) == 0 for e in range(m)]
    labels = np.repeat(np.arange(n, dtype=np.int16)[:, None], size, axis=1)
    order = list(range(m))
    while True:
        for e in order:
            u, v = net.edges[e]
            low = np.minimum(labels[u], labels[v])
            np.copyto(labels[u], low, where=present[e])
            np.copyto(labels[v], low, where=present[e])
        order.reverse()  # alternate sweep direction: converges in a few sweeps
        if all(not np.any((labels[u] != labels[v]) & present[e]) for e, (u, v) in enumerate(net.edges)):
            break
    comps = np.zeros(size, dtype=np.int16)
    for i in range(n):
        comps += labels[i] == i
    del labels
    big = m + 1
    dist = np.where(comps > 1, 0, big).astype(np.int16)
    for e in range(m):
        view = dist.reshape(-1, 2, 1 << e)
        np.minimum(view[:, 0, :], view[:, 1, :] + 1, out=view[:, 0, :])
    return np.where(comps > 1, -(comps - 1), dist).astype(np.int16)


def enumerate_matrix(net: Network, max_edges: int = MAX_EDGES, protected: tuple[int, ...] = ()) -> LambdaHatMatrix:
    """λ̂_G by exhaustive enumeration, with witnesses for every entry.

    ``protected`` edges cannot be attacked (docs/theory.md, "Protected edges"): the minimum of
    eq. (lam) runs over attack sets of the other edges only, rows m^A = 0..|E| − |P|.

    Raises
    ------
    InputError
        if ``net.m > max_edges`` (use ``method="milp"``).
    """
    m = net.m
    if m > max_edges:
        raise InputError(
            f"method 'enumerate' handles graphs with at most {max_edges} edges, got {m}; use method 'milp'"
        )
    t0 = time.perf_counter()
    size = 1 << m
    masks = np.arange(size, dtype=np.int64)
    w = removal_values(net)
    pop = _popcount(masks)
    shield = sum(1 << e for e in set(protected))
    top = m - len(set(protected))  # the largest attack
    allowed = (masks & shield) == 0
    by_size = [np.flatnonzero((pop == a) & allowed) for a in range(top + 1)]
    neg = np.int16(-(net.n + 5))
    lower = np.zeros((top + 1, top + 1), dtype=np.int64)
    status = np.full((top + 1, top + 1), "", dtype=object)
    found = WitnessBuilder(m, top + 1, protected)
    joint = WitnessBuilder(m, top + 1, protected)
    j_value = np.zeros((top + 1, top + 1), dtype=np.int64)
    col0 = np.array([int(w[idx].min()) for idx in by_size])
    joint_sets = [idx[w[idx] == col0[a]] for a, idx in enumerate(by_size)]
    for r in range(top + 1):
        keep = pop == r
        h = np.where(keep, w, neg).astype(np.int16)
        arg = np.where(keep, masks, -1).astype(np.int64)
        for e in range(m):
            hv = h.reshape(-1, 2, 1 << e)
            av = arg.reshape(-1, 2, 1 << e)
            better = hv[:, 0, :] > hv[:, 1, :]
            hv[:, 1, :] = np.where(better, hv[:, 0, :], hv[:, 1, :])
            av[:, 1, :] = np.where(better, av[:, 0, :], av[:, 1, :])
        for a in range(r, top + 1):
            d = a - r
            idx = by_size[a]
            vals = h[idx]
            j = int(np.argmin(vals))
            amask = int(idx[j])
            lower[a, d] = int(vals[j])
            status[a, d] = OPTIMAL
            found.add(a, d, _bits(amask), _bits(amask & ~int(arg[amask])))
            js = joint_sets[a]
            jv = h[js]
            jj = int(np.argmin(jv))
            jmask = int(js[jj])
            joint.add(a, d, _bits(jmask), _bits(jmask & ~int(arg[jmask])))
            j_value[a, d] = int(jv[jj])
    return LambdaHatMatrix(
        network=net,
        lower=lower,
        upper=lower.copy(),
        status=status,
        witnesses=found.table(),
        joint=joint.table(),
        joint_values=j_value,
        method="enumerate",
        stats={"seconds": time.perf_counter() - t0, "subsets": size},
        protected=tuple(sorted(set(protected))),
    )
