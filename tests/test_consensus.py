"""Section IV: exact propagation against solve_ivp, T* against Proposition 4.1."""

from __future__ import annotations

import math
import random

import networkx as nx
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from resgame_milp.consensus import (
    Propagator,
    attack_free_consensus_time,
    laplacian,
    mixing_lower_bound,
    proposition_41_bound,
    spread,
)
from resgame_milp.energy import PlayerParams
from resgame_milp.graphs import load_graph
from resgame_milp.matrix.enumeration import enumerate_matrix
from resgame_milp.simulation import _segments, simulate
from tests.conftest import small_networks

NETS = small_networks(41, 25, max_nodes=6, max_edges=9)
MATS = [enumerate_matrix(n) for n in NETS]


def random_players(rng: random.Random) -> tuple[PlayerParams, PlayerParams]:
    def one(role: str) -> PlayerParams:
        rho = rng.uniform(0.05, 0.6)
        return PlayerParams(
            beta=rho + rng.uniform(0.05, 1.2),
            kappa=rng.uniform(0.1, 4.0),
            rho=rho,
            gamma=rng.uniform(0.05, 0.6),
            role=role,
        )

    return one("A"), one("D")


def test_propagation_matches_solve_ivp_through_games():
    rng = random.Random(1)
    for _ in range(15):
        i = rng.randrange(len(NETS))
        net, mat = NETS[i], MATS[i]
        att, de = random_players(rng)
        x0 = np.array([rng.uniform(-3, 3) for _ in range(net.n)])
        sim = simulate(mat, att, de, x0, 1e-3, horizon=3.0, samples_per_segment=2)
        x = x0.copy()
        for rec in sim.games:
            gone_a = set(rec.attacked_edges)
            gone_d = gone_a - set(rec.recovered_edges)
            for t0, t1, which in _segments(rec):
                gone = {"G": set(), "A": gone_a, "D": gone_d}[which]
                lap = laplacian(net.n, [e for k, e in enumerate(net.edges) if k not in gone])
                sol = solve_ivp(lambda t, y, lap=lap: -lap @ y, (t0, t1), x, rtol=1e-10, atol=1e-12)
                x = sol.y[:, -1]
        # the simulation's last sample is the state at the end of the last game
        assert sim.times[-1] == pytest.approx(sim.games[-1].end)
        assert np.allclose(sim.states[-1], x, atol=1e-7)


def test_consensus_time_never_exceeds_proposition_4_1_on_200_scenarios():
    rng = random.Random(2)
    reached = 0
    for _ in range(200):
        i = rng.randrange(len(NETS))
        net, mat = NETS[i], MATS[i]
        att, de = random_players(rng)
        x0 = np.array([rng.uniform(-3, 3) for _ in range(net.n)])
        eps = rng.uniform(0.05, 1.0)
        sim = simulate(mat, att, de, x0, eps)
        bound = proposition_41_bound(net.n, net.edges, x0, eps, att, de.gamma)
        assert sim.consensus_time_bound == bound
        if spread(x0) <= eps:
            assert sim.consensus_time == 0.0
            continue
        # Proposition 4.1 guarantees consensus by the bound, and the simulation runs until then
        assert sim.consensus_time is not None
        assert sim.consensus_time <= bound + 1e-9
        # (T* may be below the attack-free time: removing links can shrink max - min faster
        # for a particular x0, so no ordering between the two is asserted.)
        reached += 1
        # at T* the spread is ε (root found inside the crossing interval)
        k = np.searchsorted(sim.times, sim.consensus_time)
        assert spread(sim.states[min(k, len(sim.times) - 1)]) <= eps + 1e-9
    assert reached > 150


def test_attack_free_time_paper_fig1():
    # Section V: "when there is no jamming, it takes t ≈ 1.04" on the Fig. 1 graph, ε = 0.5;
    # x0 = (1, 2, -1, -2) is our inference (the paper does not state x0).
    net = load_graph("paper-fig1")
    t = attack_free_consensus_time(net.n, net.edges, np.array([1.0, 2.0, -1.0, -2.0]), 0.5)
    assert round(t, 2) == 1.04
    prop = Propagator(net.n, net.edges)
    assert spread(prop(np.array([1.0, 2.0, -1.0, -2.0]), t)) == pytest.approx(0.5, abs=1e-9)


def test_not_reached_within_horizon_is_reported():
    net = load_graph("path:6")
    mat = enumerate_matrix(net)
    att = PlayerParams(0.4, 5.0, 0.39, 0.1, "A")
    de = PlayerParams(0.6, 1.0, 0.1, 0.3, "D")
    sim = simulate(mat, att, de, [5, 0, 0, 0, 0, -5], 1e-6, horizon=0.5)
    assert sim.consensus_time is None and not sim.reached
    assert sim.to_json()["consensus_time"] is None


def test_sparse_path_agrees_with_dense(monkeypatch):
    import resgame_milp.consensus as c

    net = load_graph("grid:3x3")
    x = np.arange(net.n, dtype=float)
    dense = Propagator(net.n, net.edges)(x, 0.7)
    monkeypatch.setattr(c, "SPARSE_FROM", 1)
    sparse = c.Propagator(net.n, net.edges)(x, 0.7)
    assert np.allclose(dense, sparse, atol=1e-10)


def test_input_validation():
    net = load_graph("paper-fig1")
    with pytest.raises(ValueError, match="epsilon must be > 0"):
        attack_free_consensus_time(net.n, net.edges, np.zeros(4), 0)
    with pytest.raises(ValueError, match=r"x0 must have one value per agent \(n = 4\), got 3"):
        attack_free_consensus_time(net.n, net.edges, np.zeros(3), 0.5)


def _min_column_entry_by_series(n: int, edges, gamma: float, weights) -> float:
    """p̲ = max_j min_i exp(−γL)_ij from e^{−γc} Σ_k (γB)^k / k! with B = cI − L ≥ 0: every
    term is nonnegative, so small entries keep their relative accuracy (unlike expm's)."""
    lap = laplacian(n, edges, weights)
    c = float(np.max(np.diag(lap)))
    b = gamma * (c * np.eye(n) - lap)
    term = np.eye(n)
    total = np.eye(n)
    for k in range(1, 400):
        term = term @ b / k
        total += term
        if term.max() < 1e-30 * total.min():
            break
    return float(np.exp(-gamma * c) * np.max(np.min(total, axis=0)))


def test_mixing_lower_bound_is_below_the_exact_minimum_entry(monkeypatch):
    """The path bound of Proposition 4.1's p̲ (used on large or long graphs) never exceeds p̲, on
    random graphs with and without weights (zero weights included), and expm's p̲ is the exact one."""
    import resgame_milp.consensus as c

    rng = np.random.default_rng(5)
    checked = 0
    while checked < 150:
        n = int(rng.integers(2, 13))
        g = nx.gnm_random_graph(n, int(rng.integers(n - 1, n * (n - 1) // 2 + 1)), seed=int(rng.integers(1 << 30)))
        if rng.random() < 0.3:
            g = nx.path_graph(n) if rng.random() < 0.5 else nx.cycle_graph(max(n, 3))
            n = g.number_of_nodes()
        if not nx.is_connected(g):
            continue
        edges = list(g.edges)
        gamma = float(10 ** rng.uniform(-2, 0.7))
        weights = None if rng.random() < 0.5 else [float(x) for x in rng.choice([0.0, 0.3, 1.0, 2.5], size=len(edges))]
        if weights is not None:
            positive = nx.Graph([e for e, w in zip(edges, weights, strict=True) if w > 0])
            if positive.number_of_nodes() < n or not nx.is_connected(positive):
                continue
        exact = _min_column_entry_by_series(n, edges, gamma, weights)
        dense = mixing_lower_bound(n, edges, gamma, weights)
        if exact >= c.RELIABLE_P:
            assert math.exp(dense) == pytest.approx(exact, rel=1e-8)
        monkeypatch.setattr(c, "DENSE_BOUND_UP_TO", 0)
        path = mixing_lower_bound(n, edges, gamma, weights)
        monkeypatch.setattr(c, "DENSE_BOUND_UP_TO", 2000)
        assert 0 < math.exp(path) <= exact * (1 + 1e-9)
        checked += 1


def test_proposition_41_bound_on_long_graphs_is_a_number_or_infinite():
    """On long graphs p̲ is far below what a matrix exponential resolves: the bound stays a valid
    (larger) number, or infinity when it exceeds double precision; never an error."""
    att = PlayerParams(0.4, 0.5, 0.3, 0.1, "A")
    for spec, finite in (("grid:20x20", True), ("path:300", False), ("cycle:2500", False)):
        net = load_graph(spec)
        x0 = np.linspace(-1.0, 1.0, net.n)
        bound = proposition_41_bound(net.n, net.edges, x0, 0.5, att, 0.3)
        assert math.isfinite(bound) == finite, spec
        if finite:
            assert bound > attack_free_consensus_time(net.n, net.edges, x0, 0.5)
    # where expm still resolves p̲, the path bound (a smaller p) can only give a larger bound
    import resgame_milp.consensus as c

    net = load_graph("grid:4x4")
    x0 = np.linspace(-1.0, 1.0, net.n)
    dense = proposition_41_bound(net.n, net.edges, x0, 0.5, att, 0.3)
    old = c.DENSE_BOUND_UP_TO
    try:
        c.DENSE_BOUND_UP_TO = 0
        assert proposition_41_bound(net.n, net.edges, x0, 0.5, att, 0.3) >= dense
    finally:
        c.DENSE_BOUND_UP_TO = old
