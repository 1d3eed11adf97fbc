"""Column 0 (minimum k-way cuts, lamhat.md F2): the frontier DP, the partition MILP, the
spanning-tree row generation and the combinatorial bounds, all against enumeration."""

from __future__ import annotations

import numpy as np
import pytest

import resgame_milp.matrix.milp.levels as levels
from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.milp.column0_dp import column0_by_dp
from resgame_milp.matrix.milp.graphops import EdgeGraph
from resgame_milp.matrix.milp.kcut_bounds import boundary_profile, kcut_lower_bounds
from resgame_milp.matrix.milp.levels import new_level_state, solve_level
from tests.conftest import small_networks

NETS = small_networks(77, 40, max_nodes=8, max_edges=14)


def min_kcuts_from_enumeration(net) -> list[int]:
    col = enumerate_matrix(net).values[:, 0]
    # λ_k = fewest edges whose deletion leaves >= k components: v(a,0) <= -(k-1)
    return [int(np.flatnonzero(col <= -(k - 1))[0]) for k in range(2, net.n + 1)]


@pytest.mark.parametrize("net", NETS, ids=lambda n: n.name)
def test_frontier_dp_equals_enumeration(net):
    eg = EdgeGraph(net)
    found = column0_by_dp(eg)
    assert found is not None
    kmax, cuts = found
    col = enumerate_matrix(net).values[:, 0]
    lam = int(col[0])
    for a in range(net.m + 1):
        if a >= lam:
            assert col[a] == -(kmax[a] - 1)
    assert [int(c.sum()) for c in cuts] == min_kcuts_from_enumeration(net)
    for k, c in zip(range(2, net.n + 1), cuts, strict=True):
        assert eg.components(~c)[0] >= k  # the witness really leaves k components


@pytest.mark.parametrize("mode", ["partition", "trees"])
def test_milp_column0_paths_equal_enumeration(mode, monkeypatch):
    monkeypatch.setattr(levels, "USE_DP", False)
    monkeypatch.setattr(levels, "COLUMN0", mode)
    for net in NETS[:15]:
        st = solve_level(net, 0, new_level_state(0))
        assert st["alpha"] == min_kcuts_from_enumeration(net), net.edges


def test_kcut_lower_bounds_are_valid():
    for net in NETS + [load_graph(s) for s in ("petersen", "grid:3x4", "hypercube:3")]:
        eg = EdgeGraph(net)
        lam = int(enumerate_matrix(net).values[0, 0]) if net.m <= 20 else None
        truth = min_kcuts_from_enumeration(net)
        conn, _ = boundary_profile(eg, lam)
        bound = kcut_lower_bounds(conn, np.bincount(np.ravel(net.edges), minlength=net.n))
        for k, value in zip(range(2, net.n + 1), truth, strict=True):
            assert bound[k] <= value


def test_wide_graph_falls_back():
    assert column0_by_dp(EdgeGraph(load_graph("hypercube:5"))) is None
