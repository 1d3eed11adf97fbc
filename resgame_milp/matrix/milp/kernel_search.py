"""Upper bounds on λ_k by a local search over partitions of the chain kernel's nodes.

Column 0's partition MILP (``highs.solve_kcut``) spends most of its time, on sparse graphs with
long degree-2 chains, *finding* a partition whose cut meets the lower bound that the convex hull
already proves (README, "where leafy:200's time goes"). The kernel model of docs/theory.md
("Degree-2 chains: the kernel model of column 0") splits λ_k into a partition P of the kernel
nodes and, for that P, a cheapest use of the links; the second part has a closed form
(:meth:`KernelSearch.cost`, docs/theory.md "Column 0: searching the kernel's partitions"). So a
search over P alone, with every P priced exactly, is small (the kernel of leafy:200's core has 62
nodes against its 120) and each price is a few array operations. Every partition it returns is
built explicitly (:meth:`KernelSearch.expand`) and checked by the caller through its cut value
and components: the search only ever supplies upper bounds and MILP starts; a target is settled
by it only where its cut meets a proven lower bound.
"""

from __future__ import annotations

import random
import time
from collections.abc import Sequence
from typing import Literal

import numpy as np

from .reductions import ChainKernel, chain_kernel

#: The least price of "no use of the links gives k components" (more than any cut).
INFEASIBLE = np.iinfo(np.int64).max // 4


class KernelSearch:
    """Partitions of the kernel nodes of a graph (its nodes of degree ≥ 3 with the links between
    them, :func:`~.reductions.chain_kernel`), priced by the fewest edges that give ``k``
    components. A graph without a kernel (no degree-2 node, a cycle, or a pendant node) is its
    own kernel: every node a kernel node, every edge a link without inner nodes."""

    def __init__(
        self, n: int, edges: Sequence[tuple[int, int]], kernel: ChainKernel | None | Literal["compute"] = "compute"
    ):
        # ``kernel``: the graph's chain_kernel when the caller has it (None: it has none)
        ker = chain_kernel(n, edges) if isinstance(kernel, str) else kernel
        if ker is None:
            ker = ChainKernel(
                tuple(range(n)),
                tuple((a, b) for a, b in edges),
                tuple((e,) for e in range(len(edges))),
                ((),) * len(edges),
            )
        self.kernel = ker
        self.n = n
        self.nodes = np.asarray(ker.nodes, dtype=np.int64)
        self.a = np.asarray([e[0] for e in ker.ends], dtype=np.int64)
        self.b = np.asarray([e[1] for e in ker.ends], dtype=np.int64)
        self.inner = np.asarray([len(x) for x in ker.inner], dtype=np.int64)
        self.size = len(ker.nodes)
        nbr: list[set[int]] = [set() for _ in range(self.size)]
        for a, b in zip(self.a.tolist(), self.b.tolist(), strict=True):
            if a != b:
                nbr[a].add(b)
                nbr[b].add(a)
        self.neighbours = [sorted(s) for s in nbr]

    def project(self, labels: np.ndarray) -> np.ndarray:
        """The kernel partition of a partition of G's nodes (labels 0..p−1 on the kernel nodes)."""
        return np.unique(np.asarray(labels)[self.nodes], return_inverse=True)[1].astype(np.int64)

    def _allocation(self, klab: np.ndarray, k: int, links: bool = True) -> tuple[int, np.ndarray | None]:
        """(price, s): the fewest edges over all uses of the links that give the kernel partition
        ``klab`` at least k components, and the extra components s_c taken from each link (only
        with ``links``: the search needs the price alone) (docs/theory.md, "Column 0: searching
        the kernel's partitions"). Crossing links are cut anyway, and each further cut on one
        buys a component for one edge: they go first. A link inside a part buys up to L_c
        components for L_c + 1 edges, one more than their number: the fewest such links,
        longest first."""
        cross = klab[self.a] != klab[self.b]
        parts = int(klab.max()) + 1 if klab.size else 0
        want = max(0, k - parts)
        s = np.zeros(self.a.size, dtype=np.int64) if links else None
        price = int(cross.sum()) + want
        if want == 0:
            return price, s
        cap = np.where(cross, self.inner, 0)
        total = int(cap.sum())
        if total >= want:
            if s is not None:  # fill the crossing links in index order
                room = np.cumsum(cap)
                s[:] = np.clip(want - (room - cap), 0, cap)
            return price, s
        left = want - total
        inside = np.flatnonzero(~cross & (self.inner > 0))
        inside = inside[np.argsort(-self.inner[inside], kind="stable")]
        got = np.cumsum(self.inner[inside])
        if not got.size or got[-1] < left:  # short by some components: priced above every cut,
            # less the fewer are missing, so that the search can climb towards k components
            return INFEASIBLE + left - (int(got[-1]) if got.size else 0), s
        used = int(np.searchsorted(got, left)) + 1  # the fewest longest links that cover the rest
        if s is not None:
            s[:] = cap
            take = inside[:used]
            s[take] = self.inner[take]
            s[take[-1]] -= int(got[used - 1]) - left  # the last one only as far as needed
        return price + used, s

    def cost(self, klab: np.ndarray, k: int) -> int:
        """The fewest edges whose removal leaves at least k components with the kernel nodes
        split as ``klab`` or finer (at least INFEASIBLE, plus the components still missing, when
        the links cannot make up the difference)."""
        return self._allocation(klab, k, links=False)[0]

    def expand(self, klab: np.ndarray, k: int) -> np.ndarray:
        """A partition of G's nodes with the price of ``klab`` as its cut and at least k parts:
        on each link with s_c extra components its first s_c inner nodes (from its first end)
        are parts of their own, the others join the part of its second end."""
        price, s = self._allocation(klab, k)
        if price >= INFEASIBLE or s is None:
            raise ValueError(f"no use of the links gives {k} components")
        labels = np.full(self.n, -1, dtype=np.int64)
        labels[self.nodes] = klab
        fresh = int(klab.max()) + 1 if klab.size else 0
        for c, run in enumerate(self.kernel.inner):
            if not run:
                continue
            j = int(s[c])
            if j:
                labels[list(run[:j])] = np.arange(fresh, fresh + j)
                fresh += j
            labels[list(run[j:])] = klab[self.b[c]]
        return labels

    def _descend(self, klab: np.ndarray, k: int, price: int, rng: random.Random, deadline: float | None) -> int:
        """First-improvement moves of one kernel node to a neighbour's part or a part of its own,
        in place, until none improves (or the deadline); returns the price reached."""
        improved = True
        while improved:
            improved = False
            order = list(range(self.size))
            rng.shuffle(order)
            for x in order:
                if deadline is not None and time.time() > deadline:
                    return price
                old = int(klab[x])
                for target in {int(klab[y]) for y in self.neighbours[x]} | {self.size}:
                    if target == old:
                        continue
                    klab[x] = target
                    canon = np.unique(klab, return_inverse=True)[1]
                    p = self.cost(canon, k)
                    if p < price:
                        klab[:] = canon
                        price, improved = p, True
                        break
                    klab[x] = old
        return price

    def search(
        self,
        starts: Sequence[np.ndarray],
        k: int,
        stop_at: int,
        rounds: int,
        seed: int = 0,
        deadline: float | None = None,
    ) -> np.ndarray | None:
        """The cheapest partition of G's nodes into at least k parts found from the G-partitions
        ``starts``: each is projected onto the kernel and improved by :meth:`_descend`; then up to
        ``rounds`` times the best so far is perturbed (three kernel nodes moved at random) and
        improved again, keeping the result when it is no worse. Stops once the price reaches
        ``stop_at`` (a proven lower bound: nothing can be cheaper) or at ``deadline``. Seeded,
        so the same inputs give the same partition when no deadline interferes. None without
        starts or when no start can reach k components."""
        rng = random.Random(seed)
        best: np.ndarray | None = None
        best_price = INFEASIBLE
        for start in starts:
            klab = self.project(start)
            price = self._descend(klab, k, self.cost(klab, k), rng, deadline)
            if price < best_price:
                best, best_price = klab.copy(), price
            if best_price <= stop_at:
                break
        if best is None or best_price >= INFEASIBLE:
            return None
        for _ in range(rounds):
            if best_price <= stop_at or (deadline is not None and time.time() > deadline):
                break
            klab = best.copy()
            for x in rng.sample(range(self.size), min(3, self.size)):
                klab[x] = rng.choice([self.size, int(klab[rng.randrange(self.size)])])
            klab = np.unique(klab, return_inverse=True)[1]
            price = self._descend(klab, k, self.cost(klab, k), rng, deadline)
            if price <= best_price:
                best, best_price = klab.copy(), price
        return self.expand(best, k)
