"""Graph families the benchmarks share that are not named graphs of the package.

``leafy(n)``: a random connected sparse graph with many leaves, the kind social and
infrastructure data bring: a random labelled tree on n nodes (seed n) plus 0.3 n random
chords (seed n), so M ≈ 1.3 n. Used by ``bench_scaling.py`` (in its child processes) and
``bench_ahead.py``; the same n gives the same graph in both.
"""

from __future__ import annotations

import random

import networkx as nx


def leafy(n: int) -> nx.Graph:
    """A random tree on n nodes (seed n) plus 0.3 n chords (seed n); see the module docstring."""
    g = nx.random_labeled_tree(n, seed=n) if hasattr(nx, "random_labeled_tree") else nx.random_tree(n, seed=n)
    rng = random.Random(n)
    while g.number_of_edges() < n - 1 + int(0.3 * n):
        g.add_edge(*rng.sample(range(n), 2))
    return g
