"""The bitmask branch-and-bound for small augmentation problems against HiGHS."""

from __future__ import annotations

import numpy as np
import pytest

from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp import EngineOptions, highs, milp_matrix
from resgame_milp.matrix.milp.cover_bb import min_cover
from tests.conftest import small_networks


def _random_instance(rng: np.random.Generator) -> tuple[int, list[np.ndarray], np.ndarray]:
    n = int(rng.integers(1, 22))
    rows = []
    for _ in range(int(rng.integers(1, 10))):
        row = np.flatnonzero(rng.random(n) < rng.uniform(0.1, 0.8))
        rows.append(row if row.size else np.array([int(rng.integers(n))]))
    rhs = np.array([int(rng.integers(1, r.size + 1)) for r in rows], dtype=float)
    return n, rows, rhs


def test_min_cover_equals_highs_on_random_instances():
    rng = np.random.default_rng(11)
    for _ in range(400):
        n, rows, rhs = _random_instance(rng)
        x = min_cover(n, rows, rhs, node_limit=10**6)
        assert x is not None
        assert all(x[r].sum() >= h for r, h in zip(rows, rhs, strict=True))
        want = highs.solve_augmentation(n, rows, rhs, small_columns=0)  # the HiGHS path as the oracle
        assert want.status == "optimal"
        assert int(x.sum()) == round(want.objective), (n, rows, rhs)


def test_min_cover_gives_up_and_detects_infeasible_rows():
    rng = np.random.default_rng(3)
    gave_up = 0
    for _ in range(200):
        n, rows, rhs = _random_instance(rng)
        x = min_cover(n, rows, rhs, node_limit=1)
        if x is None:
            gave_up += 1
        else:  # finished within one node: the greedy cover met the root's bound
            assert all(x[r].sum() >= h for r, h in zip(rows, rhs, strict=True))
    assert gave_up > 0
    with pytest.raises(ValueError):
        min_cover(4, [np.array([0, 1])], np.array([3.0]))
    out = highs.solve_augmentation(4, [np.array([0, 1])], np.array([3.0]))
    assert out.status == "infeasible"


def test_engine_without_the_small_cover_path():
    opts = EngineOptions(small_cover_columns=0)
    nets = small_networks(5, 15, max_nodes=7, max_edges=12) + [load_graph("petersen")]
    for net in nets:
        assert (milp_matrix(net, options=opts).values == enumerate_matrix(net).values).all(), net.edges
