"""Several topologies under the same players: how λ̂_G moves the game and the consensus time.

For each graph: n, |E|, λ, the column-0 profile of λ̂_G (the fewest attacked edges that force
k components, k = 2..n: the minimum k-way cuts of F2), the critical costs of
:mod:`.thresholds`, the first game's equilibrium, and the consensus time T* under the
equilibrium against the attack-free one and the bound of Proposition 4.1. The paper's
Section V compares the path and the complete graph on 4 nodes this way.

The initial state x0 (documented rule, printed with every result): the scenario's own x0 on
the scenario's own graph; on any other graph a seeded uniform draw on [min x0, max x0] of the
scenario's x0, with its smallest and largest entries set to exactly min x0 and max x0, so that
every graph starts from the same spread V(x0) (eq. (Vdef)) and consensus times are comparable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from .graphs import Network, load_graph
from .matrix.result import LambdaHatMatrix
from .scenarios import Scenario, uniform_state
from .simulation import finite_or_none, simulate
from .sweeps import require_exact_rows
from .thresholds import attack_threshold, critical_costs


@dataclass(frozen=True)
class TopologyResult:
    spec: str
    network: Network
    lam: int
    column0: list[int]
    cuts: list[int]
    x0: list[float]
    x0_rule: str
    beta_a_critical: float | None
    beta_d_critical: float | None
    beta_d_response: float | None
    first_game: dict[str, Any]
    consensus_time: float | None
    consensus_time_attack_free: float
    consensus_time_bound: float
    games: int
    #: K when only rows m^A = 0..K of λ̂_G were computed (column0 and cuts then stop there)
    max_attack: int | None = None
    #: with a truncated matrix whose rows cannot decide β^A* = max_m −λ̂_G(m,0)/m: its proven range
    beta_a_closed_form_range: tuple[float, float] | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "graph": self.spec,
            "max_attack": self.max_attack,
            "n": self.network.n,
            "edges": self.network.m,
            "lambda": self.lam,
            "column0": self.column0,
            "min_cut_for_k_components": {str(k): a for k, a in enumerate(self.cuts, start=2)},
            "x0": self.x0,
            "x0_rule": self.x0_rule,
            "beta_a_critical": self.beta_a_critical,
            "beta_d_critical": self.beta_d_critical,
            "beta_d_response": self.beta_d_response,
            "first_game": self.first_game,
            "consensus_time": self.consensus_time,
            "consensus_time_attack_free": self.consensus_time_attack_free,
            "consensus_time_bound": finite_or_none(self.consensus_time_bound),
            "games": self.games,
            "beta_a_closed_form_range": None
            if self.beta_a_closed_form_range is None
            else list(self.beta_a_closed_form_range),
        }


def initial_state(scen: Scenario, net: Network, own: Network, seed: int) -> tuple[list[float], str]:
    """x0 for ``net`` under the module docstring's rule (own = the scenario's graph)."""
    if net.key == own.key:
        return list(scen.x0), "the scenario's x0"
    lo, hi = min(scen.x0), max(scen.x0)
    return uniform_state(net.n, lo, hi, seed), f"seeded uniform draw on [{lo:g}, {hi:g}] (seed {seed}), extremes pinned"


def min_cuts(column0: Sequence[int], lam: int) -> list[int]:
    """Fewest attacked edges that force k components, k = 2..n, from column 0 (F2)."""
    out = []
    k = 2
    for a, v in enumerate(column0):
        while v < 0 and 1 - v >= k:
            out.append(a)
            k += 1
    return out


def compare(
    specs: Sequence[str],
    scen: Scenario,
    get_matrix: Callable[[Network], LambdaHatMatrix],
    seed: int = 0,
) -> list[TopologyResult]:
    """One :class:`TopologyResult` per graph spec (module docstring).

    A truncated matrix (rows m^A = 0..K, ``--max-attack``) serves where its rows decide the
    scenario's games and critical costs (:mod:`.game.truncated`); column 0 and the minimum
    k-way cuts are then reported as far as row K reaches, and β^A* exactly or as a proven range.
    """
    own = load_graph(scen.graph)
    nets = [load_graph(s) for s in specs]  # every graph validated before any work
    out = []
    for spec, net in zip(specs, nets, strict=True):
        mat = get_matrix(net)
        v = mat.values if mat.is_complete else require_exact_rows(mat, "compare").values_up_to(mat.max_attack)
        lam = int(v[0, 0])
        x0, rule = initial_state(scen, net, own, seed)
        report = critical_costs(mat, scen.attacker, scen.defender)
        sim = simulate(mat, scen.attacker, scen.defender, x0, scen.epsilon)
        g = sim.games[0].result
        # the held rows' best rate; on a truncated matrix it is β^A* only when no larger attack
        # can beat it (thresholds decides, else gives a range)
        beta_star: float | None = attack_threshold(v.astype(float))[0]
        if report.attacker.closed_form_range is not None:
            beta_star = None
        out.append(
            TopologyResult(
                spec=spec,
                network=net,
                lam=lam,
                column0=[int(x) for x in v[:, 0]],
                cuts=min_cuts([int(x) for x in v[:, 0]], lam),
                x0=x0,
                x0_rule=rule,
                beta_a_critical=report.attacker.critical if report.attacker.critical is not None else None,
                beta_d_critical=report.defender.critical,
                beta_d_response=report.defender.closed_form,
                first_game={
                    "strategy": g.strategy,
                    "m_attack": g.m_attack,
                    "m_recover": g.m_recover,
                    "attack_duration": float(g.attack_duration),
                    "recover_duration": float(g.recover_duration),
                    "beta_a_closed_form": beta_star,
                },
                consensus_time=sim.consensus_time,
                consensus_time_attack_free=sim.consensus_time_attack_free,
                consensus_time_bound=sim.consensus_time_bound,
                games=len(sim.games),
                max_attack=None if mat.is_complete else mat.max_attack,
                beta_a_closed_form_range=report.attacker.closed_form_range,
            )
        )
    return out
