"""The repeated game (Section II): games k = 1, 2, ... played one after another.

Game k starts at t_k with the original graph G. The attacker may start at τ^A_k = t_k + γ^A,
the defender at τ^D_k = min{τ̄^A_k, τ^A_k + γ^D} (eq. (aa)). Each game is solved with the
energy left at its start (eqs. (a), (en.a)), so strategies change from game to game. Game k
ends at τ̄^A_k if the attacker attacks, else at t_k + γ^A + γ^D (eq. (delt)); t_{k+1} = t̄_k.

Edge sets: the attack set is one that attains λ̂_G(m^A, 0) and, among those, leaves the
defender the least (``LambdaHatMatrix.joint_attack``); the recovery set is the defender's best
for it. When that λ̂ differs from λ̂_G(m^A, m^D) the record says so (``edge_level_gap``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from .connectivity import lambda_hat_after
from .energy import PlayerParams, available_energy
from .game import GameInstance, GameResult, solve_game_backward_induction, solve_game_closed_form
from .matrix.result import LambdaHatMatrix


@dataclass(frozen=True)
class GameRecord:
    """One game of the sequence, with its timeline and edge sets.

    Times: ``start`` = t_k, ``attack_start`` = τ^A_k, ``attack_end`` = τ̄^A_k,
    ``recover_start`` = τ^D_k, ``recover_end`` = τ̄^D_k, ``end`` = t̄_k. Energies are the
    remaining energies κ^p + ρ^p t_k − (spent) at t_k; ``energy_*_available`` the numerators
    of eq. (en.a) used by the game; ``spent_*`` the energy spent in games 1..k−1 (exact sums,
    the energy state from which a sweep re-solves game k with other parameters).
    """

    k: int
    start: float
    attack_start: float
    attack_end: float
    recover_start: float
    recover_end: float
    end: float
    energy_attacker: float
    energy_defender: float
    energy_attacker_available: float
    energy_defender_available: float
    result: GameResult
    attacked_edges: tuple[int, ...]
    recovered_edges: tuple[int, ...]
    lambda_hat_attacked: int
    lambda_hat_recovered: int
    edge_level_gap: bool
    spent_attacker: float = 0.0
    spent_defender: float = 0.0

    def to_json(self, matrix: LambdaHatMatrix) -> dict[str, Any]:
        net = matrix.network
        r = self.result
        return {
            "k": self.k,
            "start": self.start,
            "end": self.end,
            "strategy": r.strategy,
            "case": r.case,
            "m_attack": r.m_attack,
            "attack_duration": r.attack_duration,
            "m_recover": r.m_recover,
            "recover_duration": r.recover_duration,
            "attack_start": self.attack_start,
            "recover_start": self.recover_start,
            "recover_end": self.recover_end,
            "attacked_edges": [list(e) for e in net.edge_labels(self.attacked_edges)],
            "recovered_edges": [list(e) for e in net.edge_labels(self.recovered_edges)],
            "lambda_hat_attacked": self.lambda_hat_attacked,
            "lambda_hat_recovered": self.lambda_hat_recovered,
            "edge_level_gap": self.edge_level_gap,
            "energy_attacker": self.energy_attacker,
            "energy_defender": self.energy_defender,
            "utility_attacker": r.utility_attacker,
            "utility_defender": r.utility_defender,
        }


def edge_sets(
    matrix: LambdaHatMatrix, a: int, d: int, memo: dict | None = None
) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """Attack and recovery edge sets for counts (a, d), per the rule in the module docstring.

    Engines without joint witnesses (MILP) give the column-0 witness E^A (it attains
    λ̂_G(a, 0)) and the defender's exact best d restorations for it.
    """
    if a == 0:
        return (), ()
    if (a, d) in matrix.joint_attack:
        return tuple(matrix.joint_attack[a, d]), tuple(matrix.joint_recovery[a, d])
    memo = {} if memo is None else memo
    if (a, d) not in memo:
        attacked = tuple(matrix.attack[a, 0])
        if d == 0:
            memo[a, d] = (attacked, ())
        else:
            from .matrix.milp import best_recovery

            rec, _ = best_recovery(matrix.network, attacked, d)
            memo[a, d] = (attacked, rec)
    return memo[a, d]


def _clean(x: float) -> float:
    """Remove the −0.0 / −1e−17 left when a player spends exactly all its energy."""
    return 0.0 if abs(x) < 1e-12 else x


Solver = Callable[[GameInstance], GameResult]

SOLVERS: dict[str, Solver] = {
    "closed_form": solve_game_closed_form,
    "backward_induction": solve_game_backward_induction,
    "continuous": lambda inst: solve_game_backward_induction(inst, durations="continuous"),
}


def iter_games(
    matrix: LambdaHatMatrix,
    attacker: PlayerParams,
    defender: PlayerParams,
    solver: str = "closed_form",
    cross_check: bool = False,
) -> Iterator[GameRecord]:
    """Yield the games k = 1, 2, ... forever; the caller decides when to stop.

    ``cross_check=True`` also solves every game by backward induction (paper durations) and
    raises ``AssertionError`` if it disagrees with Theorem 3.3.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {sorted(SOLVERS)}, got {solver!r}")
    values = matrix.game_values(attacker.beta)  # all rows, or enough rows of a truncated matrix
    net = matrix.network
    solve = SOLVERS[solver]
    t = 0.0
    spent_a = spent_d = 0.0
    k = 0
    memo: dict = {}
    while True:
        k += 1
        tau_a = t + attacker.gamma
        avail_a = available_energy(attacker, tau_a, spent_a)
        avail_d = available_energy(defender, tau_a + defender.gamma, spent_d)
        inst = GameInstance.from_energies(values, attacker, defender, avail_a, avail_d)
        res = solve(inst)
        matrix.check_game_tail(attacker, avail_a, defender.gamma, res.utility_attacker)
        if cross_check and solver == "closed_form":
            other = solve_game_backward_induction(inst)
            assert res.same_outcome(other), f"game {k}: Theorem 3.3 {res} != backward induction {other}"
        a, d = res.m_attack, res.m_recover
        if a == 0:
            end = tau_a + defender.gamma
            att_end = rec_start = rec_end = tau_a
        else:
            att_end = tau_a + res.attack_duration
            end = att_end
            rec_start = min(att_end, tau_a + defender.gamma)
            rec_end = rec_start + res.recover_duration if d else rec_start
        attacked, recovered = edge_sets(matrix, a, d, memo)
        if ("lambda", a, d) not in memo:  # the edge sets depend on (a, d) only: so does λ̂
            # (one max-flow λ per game dominated long runs: karate, 483 games, 2/3 of 16 s)
            memo["lambda", a, d] = (
                lambda_hat_after(net.n, net.edges, attacked),
                lambda_hat_after(net.n, net.edges, attacked, recovered),
            )
        lam_a, lam_d = memo["lambda", a, d]
        yield GameRecord(
            k=k,
            start=t,
            attack_start=tau_a,
            attack_end=att_end,
            recover_start=rec_start,
            recover_end=rec_end,
            end=end,
            energy_attacker=_clean(available_energy(attacker, t, spent_a)),
            energy_defender=_clean(available_energy(defender, t, spent_d)),
            energy_attacker_available=avail_a,
            energy_defender_available=avail_d,
            result=res,
            attacked_edges=attacked,
            recovered_edges=recovered,
            lambda_hat_attacked=lam_a,
            lambda_hat_recovered=lam_d,
            edge_level_gap=bool(lam_d != values[a, d] or lam_a != values[a, 0]),
            spent_attacker=spent_a,
            spent_defender=spent_d,
        )
        spent_a += attacker.beta * a * res.attack_duration
        spent_d += defender.beta * d * res.recover_duration
        t = end
