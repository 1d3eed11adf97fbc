"""``resgame``: the command-line interface.

Machine-readable output (JSON, CSV) goes to stdout and nothing else does; messages,
warnings and progress go to stderr. Bad input: a one-line message and exit status 2, with
no file written (every file is written to a temporary name and renamed when complete).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import InputError

EXIT_INPUT = 2


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _positive(name: str):  # argparse type factory naming the option in its message
    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0, got {text}")
        return v

    return conv


def _matrix_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--method", choices=["auto", "enumerate", "milp"], default="auto", help="λ̂_G engine (default: auto)")
    p.add_argument(
        "--time-limit", type=_positive("--time-limit"), default=None, help="seconds for the whole matrix (milp)"
    )
    p.add_argument("--cache-dir", default=None, help="cache directory (default: user cache dir)")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the cache")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes (milp)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://127.0.0.1:8786 (milp)")
    p.add_argument(
        "--solver", default="highspy", help="highspy (default) or a Pyomo solver name: highs, gurobi, cplex, scip, cbc"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _get_matrix(args: argparse.Namespace, graph: Any):
    from .matrix import lambda_hat_matrix

    return lambda_hat_matrix(
        graph,
        method=args.method,
        use_cache=not args.no_cache,
        cache_dir=args.cache_dir,
        time_limit=args.time_limit,
        jobs=args.jobs,
        scheduler=args.scheduler,
        solver=args.solver,
        progress=not args.quiet and sys.stderr.isatty(),
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="resgame",
        description="Dynamic resilient network games (Nugraha et al.): λ̂_G, Theorem 3.3, repeated games, consensus.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("matrix", help="compute λ̂_G(m^A, m^D) with witness edge sets (eq. (lam))")
    p.add_argument("graph", help="named graph (e.g. paper-fig1, grid:4x4) or a graph file")
    p.add_argument("--format", choices=["table", "json", "csv"], default="table")
    _matrix_options(p)

    p = sub.add_parser("game", help="solve one game: Theorem 3.3 cross-checked by backward induction")
    p.add_argument("graph", nargs="?", help="named graph or graph file (or use --matrix)")
    p.add_argument(
        "--matrix", dest="matrix_file", default=None, help="a matrix JSON saved by 'resgame matrix --format json'"
    )
    p.add_argument("--beta-a", type=_positive("--beta-a"), default=0.4, help="β^A (default 0.4, Section V)")
    p.add_argument("--beta-d", type=_positive("--beta-d"), default=0.6, help="β^D (default 0.6)")
    p.add_argument("--rho-a", type=_positive("--rho-a"), default=0.3, help="ρ^A (default 0.3)")
    p.add_argument("--rho-d", type=_positive("--rho-d"), default=0.1, help="ρ^D (default 0.1)")
    p.add_argument("--gamma-d", type=_positive("--gamma-d"), default=0.3, help="γ^D (default 0.3)")
    p.add_argument(
        "--energy-a",
        type=_positive("--energy-a"),
        default=0.53,
        help="attacker energy available at τ^A (default κ^A + ρ^A γ^A = 0.53)",
    )
    p.add_argument(
        "--energy-d",
        type=_positive("--energy-d"),
        default=1.04,
        help="defender energy available at τ^A + γ^D (default 1.04)",
    )
    p.add_argument(
        "--durations",
        choices=["paper", "continuous"],
        default="paper",
        help="attacker durations for backward induction",
    )
    p.add_argument("--format", choices=["table", "json"], default="table")
    _matrix_options(p)

    p = sub.add_parser("simulate", help="simulate the repeated game and consensus for a scenario")
    p.add_argument("scenario", help="a scenario .toml file or a name in models/ (e.g. paper-fig1-set1)")
    p.add_argument(
        "--horizon",
        type=_positive("--horizon"),
        default=None,
        help="simulate until this time (default: until consensus)",
    )
    p.add_argument("--format", choices=["table", "json"], default="table")
    p.add_argument("--plot", default=None, help="write a PNG of states, energies, strategies and λ̂")
    p.add_argument("--game-solver", choices=["closed_form", "backward_induction", "continuous"], default="closed_form")
    _matrix_options(p)

    p = sub.add_parser("reproduce", help="the main job: reproduce Section V into a directory")
    p.add_argument("--out", default="results", help="output directory (default: results)")
    _matrix_options(p)
    return parser


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def cmd_matrix(args: argparse.Namespace) -> int:
    res = _get_matrix(args, args.graph)
    if args.format == "json":
        print(res.dumps())
    elif args.format == "csv":
        m = res.size
        buf = io.StringIO()
        buf.write("m_attack," + ",".join(f"m_recover={d}" for d in range(m + 1)) + "\n")
        for a in range(m + 1):
            cells = []
            for d in range(m + 1):
                if d > a:
                    cells.append("0")
                elif res.status[a, d] == "optimal":
                    cells.append(str(int(res.lower[a, d])))
                else:
                    cells.append(f"{int(res.lower[a, d])}..{int(res.upper[a, d])}")
            buf.write(f"{a}," + ",".join(cells) + "\n")
        sys.stdout.write(buf.getvalue())
    else:
        net = res.network
        print(f"graph {net.name}: n = {net.n}, |E| = {net.m}, λ = {int(res.lower[0, 0])}, method = {res.method}")
        print("rows m^A = 0..|E|, columns m^D = 0..|E|" + ("" if res.is_exact else "; [lo,hi] = not proven exact"))
        print(res.table())
        secs = res.stats.get("seconds")
        if secs is not None:
            print(f"({'cached' if res.stats.get('cached') else f'{secs:.3f} s'})")
    return 0


def cmd_game(args: argparse.Namespace) -> int:
    from .energy import PlayerParams
    from .game import GameInstance, solve_game_backward_induction, solve_game_closed_form
    from .matrix import load_matrix_file

    if (args.graph is None) == (args.matrix_file is None):
        raise InputError("game needs exactly one of GRAPH or --matrix FILE")
    res = load_matrix_file(args.matrix_file) if args.matrix_file else _get_matrix(args, args.graph)
    attacker = PlayerParams(beta=args.beta_a, kappa=1.0, rho=args.rho_a, gamma=1.0, role="A")
    defender = PlayerParams(beta=args.beta_d, kappa=1.0, rho=args.rho_d, gamma=args.gamma_d, role="D")
    inst = GameInstance.from_energies(res.values, attacker, defender, args.energy_a, args.energy_d)
    cf = solve_game_closed_form(inst)
    bi = solve_game_backward_induction(inst, durations=args.durations)
    agree = cf.same_outcome(bi)
    if args.format == "json":
        print(json.dumps({"closed_form": cf.to_json(), "backward_induction": bi.to_json(), "agree": agree}))
        return 0
    print(f"Combined Strategy {cf.strategy}   (Theorem 3.3, point {cf.case})")
    print(f"  attacker: m^A = {cf.m_attack}, δ^A = {_fmt(cf.attack_duration)}, U^A = {_fmt(cf.utility_attacker)}")
    print(f"  defender: m^D = {cf.m_recover}, δ^D = {_fmt(cf.recover_duration)}, U^D = {_fmt(cf.utility_defender)}")
    print(f"  λ̂_G(m^A,0) = {int(cf.lambda_attacked)}, λ̂_G(m^A,m^D) = {int(cf.lambda_recovered)}")
    print("  conditions:")
    for k, v in cf.conditions.items():
        print(f"    {k} = {v if isinstance(v, bool | int) else _fmt(v)}")
    verdict = (
        "agrees"
        if agree
        else f"DIFFERS: strategy {bi.strategy}, m^A = {bi.m_attack}, δ^A = {_fmt(bi.attack_duration)}, U^A = {_fmt(bi.utility_attacker)}"
    )
    print(f"backward induction ({args.durations} durations): {verdict}")
    return 0


def _simulate_scenario(args: argparse.Namespace, scen: Any):
    from .graphs import load_graph
    from .simulation import simulate

    net = load_graph(scen.graph)
    res = _get_matrix(args, net)
    horizon = args.horizon if getattr(args, "horizon", None) is not None else scen.horizon
    return simulate(
        res,
        scen.attacker,
        scen.defender,
        scen.x0,
        scen.epsilon,
        horizon=horizon,
        solver=getattr(args, "game_solver", "closed_form"),
        cross_check=True,
    )


def _games_table(sim: Any, limit: int | None = None) -> str:
    net = sim.matrix.network
    head = f"{'k':>4} {'t_k':>8} {'str':>4} {'m^A':>4} {'δ^A':>8} {'m^D':>4} {'δ^D':>8} {'λ̂(G^A)':>8} {'λ̂(G^D)':>8} {'E^A':>8} {'E^D':>8}  attacked / recovered"
    lines = [head]
    games = sim.games if limit is None else sim.games[:limit]
    for g in games:
        r = g.result
        att = " ".join(
            f"{u}{v}" if len(str(u)) == 1 and len(str(v)) == 1 else f"{u}-{v}"
            for u, v in net.edge_labels(g.attacked_edges)
        )
        rec = " ".join(
            f"{u}{v}" if len(str(u)) == 1 and len(str(v)) == 1 else f"{u}-{v}"
            for u, v in net.edge_labels(g.recovered_edges)
        )
        lines.append(
            f"{g.k:>4} {g.start:>8.4f} {r.strategy:>4} {r.m_attack:>4} {r.attack_duration:>8.4f} {r.m_recover:>4} "
            f"{r.recover_duration:>8.4f} {g.lambda_hat_attacked:>8} {g.lambda_hat_recovered:>8} "
            f"{g.energy_attacker:>8.4f} {g.energy_defender:>8.4f}  {att or '-'} / {rec or '-'}"
        )
    if limit is not None and len(sim.games) > limit:
        lines.append(f"  ... {len(sim.games) - limit} more games")
    return "\n".join(lines)


def _consensus_lines(sim: Any) -> list[str]:
    t = sim.consensus_time
    reached = f"{t:.4f}" if t is not None else f"not reached by t = {sim.simulated_until:.4f}"
    return [
        f"consensus time T* (ε = {sim.epsilon:g}): {reached}",
        f"attack-free consensus time:      {sim.consensus_time_attack_free:.4f}",
        f"Proposition 4.1 bound:           {sim.consensus_time_bound:.4f}",
    ]


def cmd_simulate(args: argparse.Namespace) -> int:
    from .scenarios import load_scenario

    scen = load_scenario(args.scenario)
    if args.plot is not None and not Path(args.plot).parent.exists():
        raise InputError(f"--plot: directory {str(Path(args.plot).parent)!r} does not exist")
    sim = _simulate_scenario(args, scen)
    if args.plot is not None:
        from .plotting import plot_simulation

        plot_simulation(sim, args.plot, title=scen.name)
    if args.format == "json":
        print(json.dumps(sim.to_json()))
    else:
        print(f"scenario {scen.name}: graph {sim.matrix.network.name}, {len(sim.games)} games")
        print(_games_table(sim))
        for line in _consensus_lines(sim):
            print(line)
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    from .reproduce import reproduce

    out = Path(args.out)
    report = reproduce(out, lambda net: _get_matrix(args, net), lambda scen: _simulate_scenario(args, scen))
    print(report)
    return 0


COMMANDS = {"matrix": cmd_matrix, "game": cmd_game, "simulate": cmd_simulate, "reproduce": cmd_reproduce}


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "jobs", 1) < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    try:
        return COMMANDS[args.command](args)
    except InputError as exc:
        print(f"resgame: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("resgame: interrupted; finished work is kept in the cache", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
