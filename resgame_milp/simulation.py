"""The whole chain for one scenario: matrix → games (Section II) → consensus (Section IV).

:func:`simulate` plays the repeated game and propagates ẋ = −L(t)x through every interval
of every game, so the approximate consensus time T* is measured on the graph sequence the
equilibrium produces. It also reports the attack-free T* and the bound of Proposition 4.1.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .consensus import (
    Propagator,
    attack_free_consensus_time,
    crossing_time,
    proposition_41_bound,
    spread,
    validate_consensus_inputs,
)
from .energy import PlayerParams
from .errors import InputError
from .matrix.result import LambdaHatMatrix
from .repeated import GameRecord, iter_games

#: Most games one simulation plays (a horizon that would allow more is refused up front; a run
#: without a horizon stops here, with consensus reported as not reached).
MAX_GAMES = 100_000
#: Games whose states are sampled within each interval for plots; later ones keep their ends only.
SAMPLED_GAMES = 2_000
#: Most plot samples in one segment (see :func:`simulate`).
MAX_SEGMENT_SAMPLES = 100


def check_simulation_inputs(
    n: int, attacker: PlayerParams, defender: PlayerParams, x0: Sequence[float], epsilon: float, horizon: float | None
) -> np.ndarray:
    """The one validator for a simulation's inputs, run before any work (x0 and ε by
    consensus.validate_consensus_inputs; the horizon against :data:`MAX_GAMES`: every game lasts
    at least γ^A, so a horizon allows at most horizon/γ^A + 1 games)."""
    if not isinstance(attacker, PlayerParams) or not isinstance(defender, PlayerParams):
        raise TypeError("attacker and defender must be PlayerParams")
    x = validate_consensus_inputs(n, x0, epsilon)
    if horizon is not None:
        from .energy import real_number

        h = real_number("horizon", horizon)
        if not np.isfinite(h) or h <= 0:
            raise InputError(f"horizon must be > 0, got {horizon}")
        most = h / attacker.gamma + 1
        if most > MAX_GAMES:
            raise InputError(
                f"horizon = {h:g} allows up to {most:.3g} games (horizon / γ^A); at most {MAX_GAMES} are simulated: "
                f"choose horizon <= {MAX_GAMES * attacker.gamma:g}"
            )
    return x


def check_weights(net: Any, weights: Sequence[float]) -> list[float]:
    """The one validator for link weights (consensus ẋ_i = Σ_j w_ij (x_j − x_i)): one finite
    number ≥ 0 per edge of ``net`` (canonical edge order), and the edges of positive weight must
    connect G (else consensus is never reached without attacks either)."""
    from .connectivity import components
    from .energy import real_number

    if isinstance(weights, str | bytes) or not hasattr(weights, "__len__"):
        raise TypeError(f"weights must be a sequence of numbers, got {type(weights).__name__}")
    vals = [real_number(f"weights[{i}]", v) for i, v in enumerate(list(weights))]
    if len(vals) != net.m:
        raise InputError(f"weights must have one value per edge (|E| = {net.m}), got {len(vals)}")
    for i, v in enumerate(vals):
        if not (math.isfinite(v) and 0 <= v <= 1e6):
            raise InputError(f"weights[{i}] (edge {net.edge_labels([i])[0]}) must be in [0, 1e6], got {v}")
    c, _ = components(net.n, [e for e, v in zip(net.edges, vals, strict=True) if v > 0])
    if c > 1:
        raise InputError(f"the edges of positive weight leave G in {c} components: consensus needs them to connect it")
    return vals


def finite_or_none(x: float | None) -> float | None:
    """JSON has no infinity: a bound beyond double precision (Proposition 4.1 on a large or long
    graph, consensus.proposition_41_bound) is written as null."""
    return x if x is not None and math.isfinite(x) else None


def bound_text(x: float, spec: str = ".4f", infinite: str = "beyond double precision") -> str:
    """The Proposition 4.1 bound for people: ``spec`` as usual, 4 significant digits in exponent
    form from 1e7 on (a long graph's bound has dozens of digits), and words when it is infinite."""
    if not math.isfinite(x):
        return infinite
    return format(x, spec) if abs(x) < 1e7 else f"{x:.4e}"


@dataclass(frozen=True)
class SimulationResult:
    """Games, consensus time and the trajectory samples for plotting.

    ``consensus_time`` is None when V(x) ≤ ε was not reached within the simulated time
    (``reached`` is then False); it is never replaced by a number it is not.
    """

    matrix: LambdaHatMatrix
    games: list[GameRecord]
    consensus_time: float | None
    consensus_time_attack_free: float
    consensus_time_bound: float
    simulated_until: float
    times: np.ndarray
    states: np.ndarray
    epsilon: float
    attacker: PlayerParams
    defender: PlayerParams
    params: dict[str, Any] = field(default_factory=dict)
    #: True when the run stopped at MAX_GAMES without reaching consensus
    stopped_at_game_limit: bool = False

    @property
    def reached(self) -> bool:
        return self.consensus_time is not None

    def to_json(self) -> dict[str, Any]:
        return {
            "graph": self.matrix.network.to_json(),
            "params": self.params,
            "epsilon": self.epsilon,
            "consensus_reached": self.reached,
            "consensus_time": self.consensus_time,
            "consensus_time_attack_free": self.consensus_time_attack_free,
            "consensus_time_bound": finite_or_none(self.consensus_time_bound),
            "simulated_until": self.simulated_until,
            "stopped_at_game_limit": self.stopped_at_game_limit,
            "games": [g.to_json(self.matrix) for g in self.games],
        }


def _segments(rec: GameRecord) -> list[tuple[float, float, str]]:
    """(start, end, graph) pieces of one game: graph is 'G', 'A' (G^A) or 'D' (G^D)."""
    if rec.result.m_attack == 0:
        return [(rec.start, rec.end, "G")]
    pieces = [
        (rec.start, rec.attack_start, "G"),
        (rec.attack_start, rec.recover_start, "A"),
        (rec.recover_start, rec.recover_end, "D"),
        (rec.recover_end, rec.attack_end, "A"),
    ]
    return [p for p in pieces if p[1] > p[0]]


def simulate(
    matrix: LambdaHatMatrix,
    attacker: PlayerParams,
    defender: PlayerParams,
    x0: Sequence[float],
    epsilon: float,
    horizon: float | None = None,
    solver: str = "closed_form",
    cross_check: bool = False,
    samples_per_segment: int = 6,
    weights: Sequence[float] | None = None,
) -> SimulationResult:
    """Play games until ``horizon`` (or, if None, until consensus and the end of that game).

    Without a horizon the run stops at the Proposition 4.1 bound at the latest, where
    consensus is guaranteed; ``consensus_time`` stays None if it still was not reached.
    """
    if not isinstance(matrix, LambdaHatMatrix):
        raise TypeError(f"matrix must be a LambdaHatMatrix (from lambda_hat_matrix), got {type(matrix).__name__}")
    net = matrix.network
    x = check_simulation_inputs(net.n, attacker, defender, x0, epsilon, horizon).copy()
    w = None if weights is None else check_weights(net, weights)
    bound = proposition_41_bound(net.n, net.edges, x, epsilon, attacker, defender.gamma, w)
    free = attack_free_consensus_time(net.n, net.edges, x, epsilon, w)
    stop_at = horizon if horizon is not None else max(bound, 1e-9)
    props: dict[tuple[int, ...], Propagator] = {}

    def prop_for(edge_idx: tuple[int, ...]) -> Propagator:
        if edge_idx not in props:
            props[edge_idx] = Propagator(
                net.n, [net.edges[e] for e in edge_idx], None if w is None else [w[e] for e in edge_idx]
            )
        return props[edge_idx]

    all_edges = tuple(range(net.m))
    scale = free / 50 if free is not None and math.isfinite(free) else 0.0  # plot sampling step
    t_star: float | None = 0.0 if spread(x) <= epsilon else None
    times = [0.0]
    states = [x.copy()]
    games: list[GameRecord] = []
    capped = False
    for rec in iter_games(matrix, attacker, defender, solver=solver, cross_check=cross_check):
        games.append(rec)
        gone_a = set(rec.attacked_edges)
        gone_d = gone_a - set(rec.recovered_edges)
        graphs = {
            "G": all_edges,
            "A": tuple(e for e in all_edges if e not in gone_a),
            "D": tuple(e for e in all_edges if e not in gone_d),
        }
        for t0, t1, which in _segments(rec):
            prop = prop_for(graphs[which])
            if t_star is None:
                s = crossing_time(prop, x, t1 - t0, epsilon)
                if s is not None:
                    t_star = t0 + s
            # samples for the plots: at least samples_per_segment − 1 per segment and one per
            # 1/50 of the attack-free consensus time (at most 100), so that a long segment is a
            # curve, not a few straight lines; equal steps reuse one matrix exponential
            steps = 1
            if len(games) <= SAMPLED_GAMES:
                fine = math.ceil((t1 - t0) / scale) if scale > 0 else 0
                steps = int(min(MAX_SEGMENT_SAMPLES, max(samples_per_segment - 1, fine, 1)))
            h = (t1 - t0) / steps
            for i in range(steps):
                x = prop(x, h)
                times.append(t0 + (t1 - t0) if i == steps - 1 else t0 + (i + 1) * h)
                states.append(x)
        if horizon is not None:
            if rec.end >= horizon:
                break
        elif t_star is not None or rec.end >= stop_at:
            break
        if len(games) >= MAX_GAMES:
            capped = True
            break
    if t_star is not None and horizon is not None and t_star > horizon:
        t_star = None
    return SimulationResult(
        matrix=matrix,
        games=games,
        consensus_time=t_star,
        consensus_time_attack_free=free,
        consensus_time_bound=bound,
        simulated_until=games[-1].end if games else 0.0,
        times=np.asarray(times),
        states=np.asarray(states),
        epsilon=float(epsilon),
        attacker=attacker,
        defender=defender,
        params={
            "attacker": {k: getattr(attacker, k) for k in ("beta", "kappa", "rho", "gamma")},
            "defender": {k: getattr(defender, k) for k in ("beta", "kappa", "rho", "gamma")},
            "solver": solver,
            "horizon": horizon,
            "weights": w,
        },
        stopped_at_game_limit=capped and t_star is None,
    )
