"""Exact minimum-cardinality multicover by branch-and-bound on bitmasks (no solver call).

The defender's augmentation MILP of :func:`~.highs.solve_augmentation` with unit costs,

    min Σ x_i  s.t.  Σ_{i ∈ row} x_i ≥ rhs_row,  x ∈ {0, 1}^n,

is tiny on small graphs (tens of columns, a handful of cut rows, optimum below ten), and
there a HiGHS call costs more in set-up than the whole search (profiled on a random 4-regular
graph with 10 nodes: 84 calls at 2–6 ms each, most of the matrix's time). The search below
branches on the unmet row with the least slack, one child per column of that row (earlier
columns banned in later children, so no cover is visited twice), and prunes with
size + (largest unmet need) ≥ best. It gives up after ``node_limit`` nodes, and the caller
then asks HiGHS. The attacker's integer master on small graphs has the same form (rows =
pooled certificates, need τ; :func:`~.levels._small_master`) and uses it too.
"""

from __future__ import annotations

import numpy as np


class _GiveUp(Exception):
    pass


def min_cover(n: int, rows: list[np.ndarray], rhs: np.ndarray, node_limit: int = 4000) -> np.ndarray | None:
    """A minimum 0/1 cover (bool array of length ``n``), or None when it gave up.

    Raises ValueError when no cover exists (a row needs more columns than it has).
    """
    masks = [sum(1 << int(c) for c in set(r.tolist())) for r in rows]
    needs = [int(round(float(x))) for x in rhs]
    for mk, nd in zip(masks, needs, strict=True):
        if mk.bit_count() < nd:
            raise ValueError("a row cannot be covered")
    nodes = 0
    best_mask = _greedy(n, rows, needs)
    best_size = best_mask.bit_count()

    def search(chosen: int, size: int, banned: int) -> None:
        nonlocal best_size, best_mask, nodes
        nodes += 1
        if nodes > node_limit:
            raise _GiveUp
        pick_avail, pick_slack, most = 0, None, 0
        for mk, nd in zip(masks, needs, strict=True):
            short = nd - (chosen & mk).bit_count()
            if short <= 0:
                continue
            avail = mk & ~chosen & ~banned
            slack = avail.bit_count() - short
            if slack < 0:
                return  # this row can no longer be met
            most = max(most, short)
            if pick_slack is None or slack < pick_slack:
                pick_avail, pick_slack = avail, slack
        if pick_slack is None:  # every row met
            if size < best_size:
                best_size, best_mask = size, chosen
            return
        if size + most >= best_size:
            return
        avail = pick_avail
        while avail:
            low = avail & -avail
            search(chosen | low, size + 1, banned)
            banned |= low
            avail ^= low
            if size + most >= best_size:
                return

    try:
        search(0, 0, 0)
    except _GiveUp:
        return None
    return np.array([(best_mask >> i) & 1 for i in range(n)], dtype=bool)


def _greedy(n: int, rows: list[np.ndarray], needs: list[int]) -> int:
    """A cover by the usual greedy rule (the column in most unmet rows), as a bitmask: often
    already optimal, and then the search stops at its first bound."""
    inc = np.zeros((len(rows), n), dtype=np.int64)
    for i, r in enumerate(rows):
        inc[i, r] = 1
    short = np.asarray(needs, dtype=np.int64)
    free = np.ones(n, dtype=bool)
    chosen = 0
    while (short > 0).any():
        score = np.where(free, (inc * (short > 0)[:, None]).sum(axis=0), -1)
        c = int(np.argmax(score))
        free[c] = False
        chosen |= 1 << c
        short = short - inc[:, c]
    return chosen
