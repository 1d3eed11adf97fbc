"""The repeated game (Section II): timeline, energy constraint (eq. (a)), edge sets."""

from __future__ import annotations

import itertools
import random

import pytest

from resgame_milp.connectivity import lambda_hat_after
from resgame_milp.energy import PlayerParams
from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.repeated import iter_games
from resgame_milp.scenarios import load_scenario
from resgame_milp.simulation import simulate
from tests.conftest import small_networks
from tests.test_consensus import random_players


def test_timeline_and_energy_invariants():
    rng = random.Random(9)
    for net in small_networks(51, 20, max_nodes=6, max_edges=9):
        mat = enumerate_matrix(net)
        att, de = random_players(rng)
        spent_a = spent_d = 0.0
        prev_end = 0.0
        for rec in itertools.islice(iter_games(mat, att, de, cross_check=True), 40):
            r = rec.result
            assert rec.start == pytest.approx(prev_end)
            assert rec.attack_start == pytest.approx(rec.start + att.gamma)
            if r.m_attack == 0:
                assert rec.end == pytest.approx(rec.start + att.gamma + de.gamma)  # eq. (delt)
            else:
                assert rec.end == pytest.approx(rec.attack_end)
                assert rec.start < rec.attack_start <= rec.recover_start <= rec.recover_end <= rec.attack_end
            # eq. (a) at the end of each action: spent ≤ κ + ρ t
            spent_a += att.beta * r.m_attack * r.attack_duration
            spent_d += de.beta * r.m_recover * r.recover_duration
            assert spent_a <= att.kappa + att.rho * rec.attack_end + 1e-9
            assert spent_d <= de.kappa + de.rho * max(rec.recover_end, rec.start) + 1e-9
            # edge sets have the equilibrium's sizes and attain column 0 of the matrix
            assert len(rec.attacked_edges) == r.m_attack and len(rec.recovered_edges) == r.m_recover
            assert set(rec.recovered_edges) <= set(rec.attacked_edges)
            assert rec.lambda_hat_attacked == mat.values[r.m_attack, 0]
            assert rec.lambda_hat_recovered >= mat.values[r.m_attack, r.m_recover]
            # λ̂ is remembered per (m^A, m^D): it must be that of this game's own edge sets
            assert rec.lambda_hat_recovered == lambda_hat_after(
                net.n, net.edges, rec.attacked_edges, rec.recovered_edges
            )
            prev_end = rec.end


def test_paper_scenarios_reproduced():
    """Section V. Paper values (from its text): set 1 T* ≈ 1.54, attack-free ≈ 1.04; set 2 T* ≈ 4.

    Our values are computed exactly; the pinned numbers below are our own results (not the
    paper's), checked for agreement with the paper's to the precision the paper prints where
    they agree, and documented in docs/paper-notes.md where they do not (set 1: 1.51 vs 1.54).
    """
    s1 = load_scenario("paper-fig1-set1")
    mat = enumerate_matrix(load_graph(s1.graph))
    sim1 = simulate(mat, s1.attacker, s1.defender, s1.x0, s1.epsilon, cross_check=True)
    assert round(sim1.consensus_time_attack_free, 2) == 1.04
    assert sim1.consensus_time == pytest.approx(1.5103, abs=1e-3)
    assert all(g.result.m_recover == 0 for g in sim1.games)  # "the defender does not recover any edge"
    assert all(g.result.m_attack in (0, 5) for g in sim1.games)  # "attack all edges"
    s2 = load_scenario("paper-fig1-set2")
    sim2 = simulate(mat, s2.attacker, s2.defender, s2.x0, s2.epsilon, cross_check=True)
    assert round(sim2.consensus_time) == 4
    first = sim2.games[0]
    assert first.result.m_attack == 5 and first.lambda_hat_attacked == -3
    assert first.result.m_recover == 3 and first.lambda_hat_recovered >= 1  # recovers to connect
    assert all(g.result.m_recover == 0 for g in sim2.games[1:])


def test_complete_graph_consensus_faster_than_path():
    # Section V: consensus is reached faster on the complete graph than on the path graph.
    out = {}
    for name in ("paper-path4", "paper-complete4"):
        s = load_scenario(name)
        mat = enumerate_matrix(load_graph(s.graph))
        out[name] = simulate(mat, s.attacker, s.defender, s.x0, s.epsilon, cross_check=True).consensus_time
    assert out["paper-complete4"] < out["paper-path4"]


def test_scenario_validation(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('graph = "paper-fig1"\nepsilon = 0.5\nx0 = [1,2,3,4]\nrhoo = 1\n')
    with pytest.raises(ValueError, match="unknown key"):
        load_scenario(bad)
    bad.write_text(
        'graph = "paper-fig1"\nepsilon = 0.5\nx0 = [1,2,3,4]\n[attacker]\nbeta=0.4\nkappa=1\nrho=1.2\ngamma=0.1\n'
        "[defender]\nbeta=0.6\nkappa=1\nrho=0.1\ngamma=0.3\n"
    )
    with pytest.raises(ValueError, match=r"rho_A must be in \(0, 1\), got 1.2"):
        load_scenario(bad)
    with pytest.raises(ValueError, match="not found"):
        load_scenario("no-such-scenario")


def test_players_params_type():
    a = PlayerParams(0.4, 0.5, 0.3, 0.1, "A")
    with pytest.raises(AttributeError):
        a.beta = 1.0  # type: ignore[misc]  # frozen
