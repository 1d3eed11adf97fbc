"""Combinatorial bounds on the minimum k-way cuts λ_k (column 0 of λ̂_G, ``lamhat.md`` F2).

Lower bound. In a partition of V into k connected parts, 2|δ(P)| = Σ_i |δ(V_i)|, so
λ_k ≥ ⌈½ min_{s_1+…+s_k = n} Σ_i β(s_i)⌉ for any β(s) ≤ min{|δ(S)| : |S| = s}. We use
* β(s) exact over connected sets for s ≤ s_0 (enumerated), and the cheapest composition of
  connected pieces for sets that need not be connected;
* β(s) = β(n − s) for s ≥ n − s_0 (a set and its complement share their boundary);
* otherwise max(λ, ⌈μ_2 s (n − s) / n⌉) with μ_2 the algebraic connectivity (Fiedler).
The minimum over part sizes is a small dynamic programme, one pass for every k.

Upper bound. Split one small connected set (up to three nodes) off a part of the previous
optimal partition: λ_k ≤ λ_{k−1} + (edges between the set and the rest of its part).
"""

from __future__ import annotations

import math

import numpy as np

from .graphops import EdgeGraph

#: Cap on the number of connected node sets enumerated for the bounds.
MAX_SETS = 60_000


def connected_sets(eg: EdgeGraph, max_size: int, cap: int = MAX_SETS) -> dict[int, list[int]]:
    """Connected node sets as bitmasks, by size (stops growing when ``cap`` is reached)."""
    nbr = [0] * eg.n
    for a, b in zip(eg.u.tolist(), eg.v.tolist(), strict=True):
        nbr[a] |= 1 << b
        nbr[b] |= 1 << a
    layers = {1: [1 << v for v in range(eg.n)]}
    total = eg.n
    for size in range(2, min(max_size, eg.n - 1) + 1):
        nxt: set[int] = set()
        for s in layers[size - 1]:
            frontier = 0
            x = s
            while x:
                low = x & -x
                frontier |= nbr[low.bit_length() - 1]
                x ^= low
            frontier &= ~s
            while frontier:
                low = frontier & -frontier
                nxt.add(s | low)
                frontier ^= low
            if len(nxt) + total > cap:
                return layers
        if not nxt:
            break
        layers[size] = list(nxt)
        total += len(nxt)
    return layers


def _boundary(eg: EdgeGraph, mask: int) -> int:
    inside = np.array([(mask >> int(a)) & 1 for a in range(eg.n)], dtype=bool)
    return int(np.sum(inside[eg.u] != inside[eg.v]))


def boundary_profile(eg: EdgeGraph, lam: int, max_size: int = 7) -> tuple[np.ndarray, np.ndarray]:
    """(β_conn, β_any): lower bounds on |δ(S)| for connected S and any S, by |S| = 0..n."""
    n = eg.n
    layers = connected_sets(eg, max_size)
    s0 = max(layers)
    conn = np.full(n + 1, np.inf)
    for size, sets in layers.items():
        if size < n:
            conn[size] = min(_boundary(eg, s) for s in sets)
    anyset = np.full(n + 1, np.inf)
    anyset[0] = 0
    for size in range(1, s0 + 1):  # cheapest composition of connected pieces
        anyset[size] = min(anyset[size - j] + conn[j] for j in range(1, size + 1))
    mu2 = 0.0
    if n > 2:
        from scipy.linalg import eigh

        lap = np.zeros((n, n))
        np.add.at(lap, (eg.u, eg.v), -1)
        np.add.at(lap, (eg.v, eg.u), -1)
        lap[np.diag_indices(n)] = -lap.sum(axis=1)
        mu2 = float(eigh(lap, eigvals_only=True, subset_by_index=[1, 1])[0])
    for size in range(1, n):
        spectral = math.ceil(mu2 * size * (n - size) / n - 1e-9)
        bound = max(lam, spectral)
        if n - size <= s0:
            bound = max(bound, anyset[n - size])
        if size <= s0:
            anyset[size] = max(anyset[size], bound) if np.isfinite(anyset[size]) else bound
            conn[size] = max(conn[size], anyset[size])
        else:
            anyset[size] = bound
            conn[size] = bound
    conn[n] = 0
    return conn, anyset


def kcut_lower_bounds(conn: np.ndarray, degrees: np.ndarray) -> np.ndarray:
    """L[k] ≤ λ_k for k = 1..n from the part-size DP (L[1] = 0).

    Singleton parts are counted exactly: j of them have boundaries summing to at least the
    j smallest degrees. Parts of two or more nodes use ``conn``.
    """
    n = len(conn) - 1
    big = np.inf
    small = np.concatenate([[0], np.cumsum(np.sort(degrees))])  # small[j] = j smallest degrees
    # multi[p][total]: p parts of size >= 2 covering `total` nodes
    multi = np.full((n + 1, n + 1), big)
    multi[0, 0] = 0
    for p in range(1, n // 2 + 1):
        for total in range(2 * p, n + 1):
            s = np.arange(2, total - 2 * (p - 1) + 1)
            multi[p, total] = np.min(multi[p - 1, total - s] + conn[s])
    out = np.zeros(n + 1)
    for k in range(2, n + 1):
        best = big
        for j in range(0, k + 1):  # j singletons, k - j larger parts
            p = k - j
            if p > n // 2 or j > n:
                continue
            rest = n - j
            if p == 0:
                val = small[j] if rest == 0 else big
            else:
                val = small[j] + multi[p, rest]
            best = min(best, val)
        out[k] = math.ceil(best / 2 - 1e-9)
    return out.astype(np.int64)
