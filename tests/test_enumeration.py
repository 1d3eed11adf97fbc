"""The enumeration engine against eq. (lam) computed straight from its definition."""

import numpy as np
import pytest

from resgame_milp.graphs import load_graph
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.matrix.result import validate_matrix
from tests.conftest import brute_force_matrix, small_networks


@pytest.mark.parametrize("net", small_networks(11, 30, max_nodes=6, max_edges=7), ids=lambda n: n.name)
def test_enumeration_equals_definition(net):
    res = enumerate_matrix(net)
    validate_matrix(res)
    assert res.values.tolist() == brute_force_matrix(net)


@pytest.mark.parametrize("net", small_networks(12, 40, max_nodes=8, max_edges=13), ids=lambda n: n.name)
def test_structure_facts(net):
    """docs/theory.md F1-F3 (and F4 through validate_matrix) on enumeration results."""
    res = enumerate_matrix(net)
    validate_matrix(res)
    v = res.values
    lam = int(v[0, 0])
    m = net.m
    for a in range(m + 1):
        if a < lam:
            assert v[a, 0] == lam - a  # F1
        for d in range(a + 1):
            if v[a, 0] + d <= -1:
                assert v[a, d] == v[a, 0] + d  # F3
            else:
                assert v[a, d] >= 1
    assert v[m, 0] == -(net.n - 1)
    # joint witnesses attain column 0 and are never better for the attacker than the matrix
    for a, d in res.joint_attack:
        assert res.joint_value[a, d] >= v[a, d]


def test_paper_fig1_matrix_differs_from_print_at_5_4():
    # The paper (Section II) prints row m^A = 5 as [-3, -2, -1, 1, 1, 2]. With all five edges
    # attacked and four restored, the defender keeps only e13 removed, which leaves the
    # 4-cycle 1-2-3-4-1 with λ = 2, so λ̂_G(5, 4) = 2 (see docs/paper-notes.md).
    res = enumerate_matrix(load_graph("paper-fig1"))
    paper = np.array(
        [
            [2, 0, 0, 0, 0, 0],
            [1, 2, 0, 0, 0, 0],
            [-1, 1, 2, 0, 0, 0],
            [-1, 1, 1, 2, 0, 0],
            [-2, -1, 1, 1, 2, 0],
            [-3, -2, -1, 1, 1, 2],
        ]
    )
    ours = res.values
    diff = np.argwhere(ours != paper)
    assert diff.tolist() == [[5, 4]]
    assert ours[5, 4] == 2
    assert res.network.edge_labels(set(res.attack[5, 4]) - set(res.recovery[5, 4])) == [(1, 3)]


def test_too_large_for_enumeration():
    with pytest.raises(ValueError, match="at most 22 edges"):
        enumerate_matrix(load_graph("grid:5x5"))


def test_cache_round_trip_and_damage(tmp_path, capsys):
    a = lambda_hat_matrix("petersen", method="enumerate", cache_dir=tmp_path)
    b = lambda_hat_matrix("petersen", method="enumerate", cache_dir=tmp_path)
    assert b.stats.get("cached") and (a.values == b.values).all()
    validate_matrix(b)
    files = list(tmp_path.glob("*.json"))
    assert len(files) == 1
    files[0].write_text(files[0].read_text().replace('"lower": [[3', '"lower": [[4', 1))
    c = lambda_hat_matrix("petersen", method="enumerate", cache_dir=tmp_path)
    assert "damaged or unusable cache entry" in capsys.readouterr().err
    assert not c.stats.get("cached") and (c.values == a.values).all()
