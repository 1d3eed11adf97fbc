"""Theorem 3.3 (closed form) against exact backward induction, and the paper's corollaries."""

from __future__ import annotations

import random

import numpy as np
import pytest

from resgame_milp.energy import PlayerParams
from resgame_milp.game import (
    GameInstance,
    defender_best_response,
    solve_game_backward_induction,
    solve_game_closed_form,
)
from resgame_milp.matrix.enumeration import enumerate_matrix
from tests.conftest import small_networks

MATRICES = [enumerate_matrix(net).values.astype(float) for net in small_networks(21, 60, max_nodes=6, max_edges=8)]


def random_instance(rng: random.Random) -> GameInstance:
    v = rng.choice(MATRICES)
    m = v.shape[0] - 1
    kind = rng.random()
    if kind < 0.15:
        # exact ties: s0(m) = 0 or phi = 0 for some entry, with dyadic numbers
        a = rng.randint(1, m)
        beta_a = -v[a, 0] / a if v[a, 0] < 0 else rng.choice([0.25, 0.5, 1.0])
        d = rng.randint(1, a)
        gap = v[a, d] - v[a, 0]
        beta_d = gap / d if gap > 0 else rng.choice([0.5, 1.0, 2.0])
    else:
        beta_a = rng.choice([rng.uniform(0.02, 1.3), 0.25, 0.5, 1.0])
        beta_d = rng.choice([rng.uniform(0.02, 2.6), 0.5, 1.0, 2.0])
    rho_a = rng.uniform(0.0, 0.95) * min(beta_a, 0.99)
    rho_d = rng.uniform(0.0, 0.95) * min(beta_d, 0.99)
    gamma_d = rng.choice([rng.uniform(0.05, 1.5), 0.3, 0.5])
    energy_a = rng.choice([rng.uniform(0.01, 6.0), 1.0, 0.5])
    if rng.random() < 0.15:
        energy_a = rng.uniform(0.001, 0.9) * gamma_d * (beta_a - rho_a)  # Δ^A(m) ≤ γ^D for every m
    energy_d = rng.choice([rng.uniform(0.01, 6.0), 1.0])
    da = np.zeros(m + 1)
    dd = np.zeros(m + 1)
    da[1:] = energy_a / (beta_a * np.arange(1, m + 1) - rho_a)
    dd[1:] = energy_d / (beta_d * np.arange(1, m + 1) - rho_d)
    return GameInstance(v, da, dd, beta_a, beta_d, gamma_d)


def test_closed_form_equals_backward_induction_on_3000_instances():
    rng = random.Random(33)
    kinds = {"1": 0, "2a": 0, "2b": 0, "3": 0}
    short = 0
    for i in range(3000):
        inst = random_instance(rng)
        cf = solve_game_closed_form(inst)
        bi = solve_game_backward_induction(inst)
        assert cf.same_outcome(bi), (i, cf, bi)
        kinds[cf.strategy] += 1
        short += bool(np.all(inst.delta_attack[1:] <= inst.gamma_defend))
    # the sample must exercise every combined strategy and the Δ^A ≤ γ^D regime
    assert min(kinds.values()) >= 50, kinds
    assert short >= 100


def test_ties_follow_the_rule():
    # n = 2, |E| = 1: λ̂_G = [[1, 0], [-1, 1]]. With β^A = 1 the attacker's rate −λ̂ − β^A m is
    # exactly 0, and with β^D = 2 the defender's gain φ = 1 − (−1) − 2 is exactly 0.
    v = np.array([[1.0, 0.0], [-1.0, 1.0]])
    inst = GameInstance(v, np.array([0, 4.0]), np.array([0, 1.0]), 1.0, 2.0, 0.5)
    cf, bi = solve_game_closed_form(inst), solve_game_backward_induction(inst)
    assert cf.same_outcome(bi)
    assert cf.m_attack == 1  # zero utility: the attacker still attacks ("more edges")
    inst2 = GameInstance(v, np.array([0, 4.0]), np.array([0, 1.0]), 0.5, 2.0, 0.5)
    r = solve_game_closed_form(inst2)
    # φ = 0: the defender would recover against m^A = 1 (tie -> more edges), which makes the
    # attacker stop at τ^D: Û^A2b = (1 - 0.5)·0.5 = 0.25 > Û^A3 = (1 - 0.5)·4 - 2·1 = 0.
    assert r.conditions["defender_recovers_at_m_A2a*"] is True
    assert r.strategy == "2b" and r.utility_attacker == pytest.approx(0.25)


def test_utilities_match_equations():
    rng = random.Random(5)
    for _ in range(300):
        inst = random_instance(rng)
        r = solve_game_closed_form(inst)
        v = inst.values
        a, d = r.m_attack, r.m_recover
        ua = (
            -v[a, 0] * (r.attack_duration - r.recover_duration)
            - v[a, d] * r.recover_duration
            - inst.beta_attack * a * r.attack_duration
        )
        ud = (
            v[a, 0] * (r.attack_duration - r.recover_duration)
            + v[a, d] * r.recover_duration
            - inst.beta_defend * d * r.recover_duration
        )
        assert ua == pytest.approx(r.utility_attacker) and ud == pytest.approx(r.utility_defender)
        assert r.attack_duration <= inst.delta_attack[a] + 1e-12 if a else r.attack_duration == 0
        if d:
            assert r.recover_duration <= min(inst.delta_defend[d], r.attack_duration - inst.gamma_defend) + 1e-12


def test_corollary_3_5_no_recovery_when_beta_d_above_2():
    rng = random.Random(35)
    for _ in range(500):
        inst = random_instance(rng)
        inst = GameInstance(
            inst.values,
            inst.delta_attack,
            inst.delta_defend,
            inst.beta_attack,
            rng.uniform(2.0001, 5),
            inst.gamma_defend,
        )
        assert solve_game_closed_form(inst).m_recover == 0
        assert solve_game_backward_induction(inst, "continuous").m_recover == 0


def test_corollary_3_6_no_attack_when_beta_a_above_1_and_attacks_disconnect():
    rng = random.Random(36)
    for _ in range(500):
        inst = random_instance(rng)
        hi = GameInstance(
            inst.values,
            inst.delta_attack,
            inst.delta_defend,
            rng.uniform(1.0001, 4),
            inst.beta_defend,
            inst.gamma_defend,
        )
        assert solve_game_closed_form(hi).m_attack == 0
        r = solve_game_closed_form(inst)
        if r.m_attack > 0:
            assert r.lambda_attacked < 0  # G^A is disconnected


def test_proposition_3_7_two_agents():
    rng = random.Random(37)
    v = np.array([[1.0, 0.0], [-1.0, 1.0]])
    seen = set()
    for _ in range(2000):
        ba, bd = rng.uniform(0.01, 1.5), rng.uniform(0.01, 3.0)
        gd = rng.uniform(0.05, 1.0)
        da, dd = rng.uniform(gd * 1.01, 6.0), rng.uniform(0.01, 4.0)
        inst = GameInstance(v, np.array([0, da]), np.array([0, dd]), ba, bd, gd)
        xi = min(dd, da - gd)
        threshold = 1 - 2 * xi / (da - gd)
        if ba > 1:
            expect = "1"
        elif bd > 2:
            expect = "2a"
        elif ba > threshold:
            expect = "2b"
        else:
            expect = "3"
        got = solve_game_closed_form(inst).strategy
        assert got == expect, (ba, bd, gd, da, dd)
        seen.add(got)
    assert seen == {"1", "2a", "2b", "3"}


def _grid_best(inst: GameInstance, points: int = 400) -> float:
    best = 0.0
    for m in range(1, inst.size + 1):
        for dur in np.linspace(0, inst.delta_attack[m], points)[1:]:
            d, dd, _ = defender_best_response(inst, m, float(dur))
            best = max(best, inst.utilities(m, float(dur), d, dd)[0])
    return best


def test_continuous_durations_are_exact_and_dominate_the_paper():
    rng = random.Random(38)
    beaten = 0
    for _ in range(150):
        inst = random_instance(rng)
        paper = solve_game_backward_induction(inst)
        cont = solve_game_backward_induction(inst, "continuous")
        assert cont.utility_attacker >= paper.utility_attacker - 1e-9
        # no duration on a fine grid does better than the breakpoint search
        assert _grid_best(inst) <= cont.conditions["supremum_attacker"] + 1e-9
        beaten += cont.utility_attacker > paper.utility_attacker + 1e-9
    assert beaten <= 150


def test_continuous_durations_can_beat_theorem_3_3():
    """A pinned instance where stopping the attack strictly inside the defender's window pays.

    Found by random search (see docs/paper-notes.md, "Theorem 3.3 and continuous durations").
    """
    rng = random.Random(1)
    found = None
    for _ in range(20000):
        inst = random_instance(rng)
        paper = solve_game_closed_form(inst)
        cont = solve_game_backward_induction(inst, "continuous")
        if cont.utility_attacker > paper.utility_attacker + 1e-6:
            found = (inst, paper, cont)
            break
    assert found is not None
    inst, paper, cont = found
    d, dd, _ = defender_best_response(inst, cont.m_attack, cont.attack_duration)
    assert inst.utilities(cont.m_attack, cont.attack_duration, d, dd)[0] == pytest.approx(cont.utility_attacker)


def test_from_energies_validation():
    att = PlayerParams(0.4, 0.5, 0.3, 0.1, "A")
    de = PlayerParams(0.6, 1.0, 0.1, 0.3, "D")
    v = np.array([[1.0, 0.0], [-1.0, 1.0]])
    with pytest.raises(ValueError, match=r"energy_attack must be in \(0, 1e12\]"):
        GameInstance.from_energies(v, att, de, 0.0, 1.0)
    with pytest.raises(ValueError, match="values must be a square"):
        GameInstance(np.zeros((2, 3)), np.zeros(2), np.zeros(2), 1, 1, 1)
