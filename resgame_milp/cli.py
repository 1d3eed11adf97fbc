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
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from .errors import InputError, OutputError, ResgameError
from .game.params import AXES, axis_key

EXIT_INPUT = 2
EXIT_INTERNAL = 1
EXIT_INTERRUPT = 130
EXIT_TERM = 143
EXIT_PIPE = 141


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (argparse prints its usage block otherwise)."""

    def error(self, message: str) -> NoReturn:
        where = self.prog.removeprefix("resgame").strip()
        sys.stderr.write(f"resgame: error: {where + ': ' if where else ''}{message}\n")
        raise SystemExit(EXIT_INPUT)


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread so that every ``finally`` cleans up."""


def _unraisable_hook(previous: Callable[[Any], None]) -> Callable[[Any], None]:
    """A hook for exceptions Python cannot raise (a signal landing inside a ``__del__`` or a
    callback): an interruption there would print a traceback and be lost, so it is raised again
    a moment later from an alarm, in ordinary code; everything else goes to the previous hook."""
    import signal

    def hook(args: Any) -> None:
        if args.exc_type not in (_Terminated, KeyboardInterrupt):
            previous(args)
            return
        exc_type = args.exc_type

        def again(signum: int, frame: Any) -> None:
            raise exc_type

        signal.signal(signal.SIGALRM, again)
        signal.setitimer(signal.ITIMER_REAL, 0.05)  # raised in the hook itself, it would be lost again

    return hook


class _GuardedStdout(io.TextIOBase):
    """stdout that reports a failing device (disk full, ...) as an OutputError; a closed pipe
    stays a BrokenPipeError, which main() turns into a quiet exit as command-line tools do."""

    def __init__(self, inner: Any):
        self.inner = inner

    def _guard(self, fn: Any, *a: Any) -> Any:
        try:
            return fn(*a)
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise OutputError(f"cannot write to standard output: {exc.strerror or exc}") from None

    def write(self, text: str) -> int:
        return self._guard(self.inner.write, text)

    def flush(self) -> None:
        self._guard(self.inner.flush)

    def isatty(self) -> bool:
        return bool(self.inner.isatty())

    def fileno(self) -> int:
        return self.inner.fileno()


def _print_json(doc: Any) -> None:
    """Strict JSON on stdout (no NaN or Infinity: non-finite numbers must have become null)."""
    print(json.dumps(doc, allow_nan=False))


def _positive(name: str, hi: float = 1e9):
    """An argparse type for a positive number up to ``hi``. argparse puts "argument NAME:" before
    the message, so the message states the rule only ("argument --beta-a: must be > 0, got -1");
    ``name`` labels the converter in argparse's own "invalid ... value" fallback."""

    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        if v > hi:
            raise argparse.ArgumentTypeError(f"must be at most {hi:g}, got {text}")
        return v

    conv.__name__ = name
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
    p.add_argument(
        "--max-attack",
        type=_int_at_least("--max-attack", 0),
        default=None,
        metavar="K",
        help="compute the rows m^A = 0..K only (a truncated matrix)",
    )


def _int_at_least(name: str, lowest: int):  # argparse type factory naming the option in its message
    def conv(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if v < lowest:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lowest}, got {v}")
        return v

    return conv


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
        max_attack=getattr(args, "max_attack", None),
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="resgame",
        description="Dynamic resilient network games (Nugraha et al.): λ̂_G, Theorem 3.3, repeated games, consensus.",
    )
    from . import __version__

    parser.add_argument("--version", action="version", version=f"resgame {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("matrix", help="compute λ̂_G(m^A, m^D) with witness edge sets (eq. (lam))")
    p.add_argument("graph", help="named graph (e.g. paper-fig1, grid:4x4) or a graph file")
    p.add_argument("--format", choices=["table", "json", "csv"], default="table")
    p.add_argument(
        "--witnesses",
        choices=["compact", "full", "none"],
        default="compact",
        help="JSON witnesses: each distinct set once (default), one object per entry, or none",
    )
    p.add_argument("--full", action="store_true", help="print the whole table even for large graphs")
    p.add_argument("--plot", default=None, help="write a heatmap (.png, .pdf or .svg), with the graph if n <= 60")
    p.add_argument("--show-entry", default=None, metavar="A,D", help="the entry whose witness the drawing shows")
    p.add_argument(
        "--protect",
        default=None,
        metavar="EDGES",
        help='links the attacker cannot jam, as u-v pairs: "1-2,3-4" (see also resgame harden)',
    )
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

    p = sub.add_parser("sweep", help="strategy map: one game over a grid of parameters (Figs. 2, 9, 10)")
    p.add_argument("scenario", help="a scenario .toml file or a name in models/")
    p.add_argument("--x", required=True, help="NAME:START:STOP:NUM, NAME one of " + ", ".join(AXES))
    p.add_argument("--y", default=None, help="second axis, NAME:START:STOP:NUM (omit for a 1-D sweep)")
    p.add_argument("--game", type=int, default=1, help="which game of the scenario (its energy state; default 1)")
    p.add_argument("--format", choices=["table", "json", "csv"], default="table")
    p.add_argument("--plot", default=None, help="write the map (.png, .pdf or .svg)")
    p.add_argument(
        "--game-solver",
        choices=["closed_form", "backward_induction"],
        default="closed_form",
        help="what the map shows (the other is computed and compared unless --no-check)",
    )
    p.add_argument("--no-check", action="store_true", help="skip the cell-by-cell backward-induction check")
    p.add_argument("--no-boundaries", action="store_true", help="skip the exact boundary polylines")
    _matrix_options(p)

    p = sub.add_parser("thresholds", help="exact critical β^A and β^D of one game (Corollaries 3.5, 3.6)")
    p.add_argument("scenario", help="a scenario .toml file or a name in models/")
    p.add_argument("--game", type=int, default=1, help="which game of the scenario (default 1)")
    p.add_argument(
        "--along",
        action="append",
        default=[],
        metavar="NAME:LO:HI",
        help="also give the exact equilibrium pieces along another parameter (repeatable)",
    )
    p.add_argument("--format", choices=["table", "json"], default="table")
    _matrix_options(p)

    p = sub.add_parser("compare", help="several topologies under one scenario's players")
    p.add_argument("graphs", nargs="+", help="named graphs or graph files")
    p.add_argument("--scenario", required=True, help="the players' parameters, x0 and ε (a .toml or a name)")
    p.add_argument("--x0-seed", type=int, default=0, help="seed of the x0 draw for graphs other than the scenario's")
    p.add_argument("--format", choices=["table", "json"], default="table")
    p.add_argument("--plot", default=None, help="write a comparison figure (.png, .pdf or .svg)")
    _matrix_options(p)

    p = sub.add_parser("harden", help="which K links to protect or add so that the attacker gains least (exact search)")
    p.add_argument("graph", help="named graph or graph file")
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--protect", type=_int_at_least("--protect", 1), metavar="K", help="protect K links (unjammable)")
    how.add_argument("--add", type=_int_at_least("--add", 1), metavar="K", help="add K new links")
    p.add_argument(
        "--candidates",
        default=None,
        metavar="FILE",
        help="edge-list file of the links that may be chosen (default: every edge / every non-edge)",
    )
    p.add_argument(
        "--objective",
        choices=["profile", "consensus"],
        default="profile",
        help="λ̂ profile, lexicographic with column 0 first (default), or the scenario's consensus time",
    )
    p.add_argument("--scenario", default=None, help="players, x0 and ε for --objective consensus (and T* reports)")
    p.add_argument("--x0-seed", type=int, default=0, help="seed of the x0 draw when GRAPH is not the scenario's")
    p.add_argument("--format", choices=["table", "json"], default="table")
    _matrix_options(p)

    p = sub.add_parser("weights", help="consensus-optimal link weights for a scenario's equilibrium graphs (SDP)")
    p.add_argument("--scenario", required=True, help="a scenario (.toml or a name)")
    p.add_argument("--budget", type=_positive("--budget", 1e6), default=None, help="total link weight (default |E|)")
    p.add_argument("--format", choices=["table", "json"], default="table")
    _matrix_options(p)

    p = sub.add_parser("reproduce", help="the main job: reproduce Section V into a directory")
    p.add_argument("--out", default="results", help="output directory (default: results)")
    p.add_argument(
        "--force", action="store_true", help="replace the earlier results in --out (a directory resgame wrote)"
    )
    _matrix_options(p)
    return parser


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _show_entry(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    parts = text.split(",")
    try:
        a, d = (int(x) for x in parts)
    except ValueError:
        raise InputError(f"--show-entry must be A,D (two integers), got {text!r}") from None
    if not 0 <= d <= a:
        raise InputError(f"--show-entry needs 0 <= D <= A, got {text!r}")
    return a, d


def cmd_matrix(args: argparse.Namespace) -> int:
    from .graphs import load_graph
    from .matrix.summary import FULL_TABLE_MAX_EDGES, csv_text, summary
    from .plotting import DRAW_MAX_NODES

    entry = _show_entry(args.show_entry)
    _check_plot_path(args.plot)
    net = load_graph(args.graph)
    if entry is not None:
        if args.plot is None:
            raise InputError("--show-entry draws the witness in the --plot figure; give --plot FILE")
        if entry[0] > net.m:
            raise InputError(f"--show-entry: A must be at most |E| = {net.m}, got {entry[0]}")
        if net.n > DRAW_MAX_NODES:
            raise InputError(f"--show-entry draws the graph, which needs at most {DRAW_MAX_NODES} nodes (n = {net.n})")
    if args.protect is not None:
        from .graphs import edge_indices, parse_pairs
        from .matrix import protected_lambda_hat_matrix

        if args.max_attack is not None:
            raise InputError("--protect gives the whole matrix (rows up to |E| - |P|); it does not take --max-attack")
        pairs = parse_pairs(args.protect, "--protect")
        if not pairs:
            raise InputError("--protect needs at least one link u-v (or leave it out)")
        chosen = edge_indices(net, pairs, "--protect")
        res = protected_lambda_hat_matrix(
            net,
            chosen,
            method=args.method,
            time_limit=args.time_limit,
            use_cache=not args.no_cache,
            cache_dir=args.cache_dir,
        )
    else:
        res = _get_matrix(args, net)
    if args.plot is not None:
        from .plotting import plot_matrix

        plot_matrix(res, args.plot, entry)
    if args.format == "json":
        _print_json(res.to_json(args.witnesses))
    elif args.format == "csv":
        sys.stdout.write(csv_text(res))
    else:
        secs = res.stats.get("seconds")
        timing = "" if secs is None else f"  ({'cached' if res.stats.get('cached') else f'{secs:.3f} s'})"
        print(summary(res) + timing)
        if args.full or res.rows <= FULL_TABLE_MAX_EDGES + 1:
            top = ("|E|-|P|" if res.protected else "|E|") if res.is_complete else str(res.max_attack)
            print(
                f"rows m^A = 0..{top}, columns m^D = 0..{top}"
                + ("" if res.rows_exact else "; [lo,hi] = not proven exact")
            )
            print(res.table())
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
    inst = GameInstance.from_energies(res.game_values(attacker.beta), attacker, defender, args.energy_a, args.energy_d)
    cf = solve_game_closed_form(inst)
    bi = solve_game_backward_induction(inst, durations=args.durations)
    for r in (cf, bi):  # a truncated matrix: attacks beyond its rows stay clearly worse
        res.check_game_tail(attacker, args.energy_a, defender.gamma, r.utility_attacker)
    agree = cf.same_outcome(bi)
    if args.format == "json":
        _print_json({"closed_form": cf.to_json(), "backward_induction": bi.to_json(), "agree": agree})
        return 0
    # cf.case is the paper's numbering, then why: "2)b)I) U_A3* < U_A2b* and ..." -> point 2(b)(I)
    number, _, why = cf.case.partition(" ")
    first, *sub = [p for p in number.split(")") if p]
    print(f"Combined Strategy {cf.strategy}   Theorem 3.3, point {first}{''.join(f'({p})' for p in sub)}: {why}")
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


def _simulate_scenario(args: argparse.Namespace, scen: Any, net: Any = None):
    """The scenario's equilibrium run; ``net``, when given, is its graph already loaded."""
    from .graphs import load_graph
    from .simulation import check_simulation_inputs, check_weights, simulate

    if net is None:
        net = load_graph(scen.graph)
    horizon = args.horizon if getattr(args, "horizon", None) is not None else scen.horizon
    # the whole input is checked before the matrix is computed (and cached)
    check_simulation_inputs(net.n, scen.attacker, scen.defender, scen.x0, scen.epsilon, horizon)
    weights = scen.weight_vector(net)
    if weights is not None:
        check_weights(net, weights)
    res = _get_matrix(args, net)
    return simulate(
        res,
        scen.attacker,
        scen.defender,
        scen.x0,
        scen.epsilon,
        horizon=horizon,
        solver=getattr(args, "game_solver", "closed_form"),
        cross_check=True,
        weights=weights,
    )


#: Links listed per game in the simulation table (the rest counted; JSON has them all).
TABLE_LINKS = 12


def _games_table(sim: Any, limit: int | None = None) -> str:
    net = sim.matrix.network
    head = f"{'k':>4} {'t_k':>8} {'str':>4} {'m^A':>4} {'δ^A':>8} {'m^D':>4} {'δ^D':>8} {'λ̂(G^A)':>8} {'λ̂(G^D)':>8} {'E^A':>8} {'E^D':>8}  attacked / recovered"
    lines = [head]
    games = sim.games if limit is None else sim.games[:limit]
    # the paper's e_12 style ("12") only when every node name is one character, so that no
    # graph mixes "78" and "9-14"
    joiner = "" if all(len(str(x)) == 1 for x in net.labels) else "-"

    def links(edges: Sequence[int]) -> str:
        # a row stays one readable line: all links, or the first few and how many more (the
        # JSON output lists every one)
        if len(edges) == net.m and net.m > TABLE_LINKS:
            return f"all {net.m}"
        shown = " ".join(f"{u}{joiner}{v}" for u, v in net.edge_labels(list(edges)[:TABLE_LINKS]))
        return shown + (f" … (+{len(edges) - TABLE_LINKS})" if len(edges) > TABLE_LINKS else "")

    for g in games:
        r = g.result
        att = links(g.attacked_edges)
        rec = links(g.recovered_edges)
        lines.append(
            f"{g.k:>4} {g.start:>8.4f} {r.strategy:>4} {r.m_attack:>4} {r.attack_duration:>8.4f} {r.m_recover:>4} "
            f"{r.recover_duration:>8.4f} {g.lambda_hat_attacked:>8} {g.lambda_hat_recovered:>8} "
            f"{g.energy_attacker:>8.4f} {g.energy_defender:>8.4f}  {att or '-'} / {rec or '-'}"
        )
    if limit is not None and len(sim.games) > limit:
        lines.append(f"  ... {len(sim.games) - limit} more games")
    return "\n".join(lines)


def _consensus_lines(sim: Any) -> list[str]:
    from .simulation import bound_text

    t = sim.consensus_time
    reached = f"{t:.4f}" if t is not None else f"not reached by t = {sim.simulated_until:.4f}"
    return [
        f"consensus time T* (ε = {sim.epsilon:g}): {reached}",
        f"attack-free consensus time:      {sim.consensus_time_attack_free:.4f}",
        f"Proposition 4.1 bound:           {bound_text(sim.consensus_time_bound)}",
    ]


def cmd_simulate(args: argparse.Namespace) -> int:
    from .scenarios import load_scenario

    _check_plot_path(args.plot)
    scen = load_scenario(args.scenario)
    sim = _simulate_scenario(args, scen)
    if sim.stopped_at_game_limit:
        print(f"resgame: warning: stopped after {len(sim.games)} games without consensus (the limit)", file=sys.stderr)
    if args.plot is not None:
        from .plotting import plot_simulation

        plot_simulation(sim, args.plot, title=scen.name)
    if args.format == "json":
        _print_json(sim.to_json())
    else:
        print(f"scenario {scen.name}: graph {sim.matrix.network.name}, {len(sim.games)} games")
        print(_games_table(sim))
        for line in _consensus_lines(sim):
            print(line)
        if scen.weights is not None:  # the same run with every weight 1, for comparison
            from .simulation import simulate

            unit = simulate(sim.matrix, scen.attacker, scen.defender, scen.x0, scen.epsilon, sim.params["horizon"])
            print(f"with the scenario's [weights]; every weight 1 instead: T* = {_fmt_short(unit.consensus_time)}")
    return 0


def _check_plot_path(path: str | None, option: str = "--plot") -> None:
    """Reject a plot path before any work: its suffix names a format, and output.check_output_file
    (a regular file or a new path in a writable directory)."""
    if path is None:
        return
    from .output import check_output_file
    from .plotting import figure_format

    if not path:
        raise InputError(f"{option} must name a file, got ''")
    figure_format(path, option)
    check_output_file(path, option)


def _scenario_matrix(args: argparse.Namespace):
    from .graphs import load_graph
    from .scenarios import load_scenario

    scen = load_scenario(args.scenario)
    return scen, _get_matrix(args, load_graph(scen.graph))


def _map_rows(res: Any, max_rows: int = 40, max_cols: int = 100) -> list[str]:
    """A character map of a sweep: rows from the largest y down."""
    from .game.vectorized import STRATEGIES

    char = {"1": "1", "2a": "a", "2b": "b", "3": "3", "other": "o"}
    codes = res.codes()
    ny, nx = codes.shape
    rows = sorted(set(np.linspace(0, ny - 1, min(ny, max_rows)).round().astype(int).tolist()), reverse=True)
    cols = sorted(set(np.linspace(0, nx - 1, min(nx, max_cols)).round().astype(int).tolist()))
    out = []
    for j in rows:
        line = "".join("." if codes[j, i] < 0 else char[STRATEGIES[int(codes[j, i])]] for i in cols)
        ylab = f"{res.y.values[j]:9.4g}" if res.y is not None else " " * 9
        out.append(f"{ylab} |{line}")
    xs = res.x.values
    out.append(" " * 10 + "+" + "-" * len(cols))
    out.append(" " * 11 + f"{res.x.name} = {xs[cols[0]]:.4g} .. {xs[cols[-1]]:.4g}")
    if len(cols) < nx or len(rows) < ny:
        out.append(" " * 11 + f"(showing {len(rows)} of {ny} rows, {len(cols)} of {nx} columns)")
    return out


def cmd_sweep(args: argparse.Namespace) -> int:
    from .sweeps import Axis, check_axes, sweep

    x = Axis.parse(args.x, "--x")
    y = Axis.parse(args.y, "--y") if args.y is not None else None
    check_axes(x, y)
    _check_plot_path(args.plot)
    scen, mat = _scenario_matrix(args)
    res = sweep(
        mat,
        scen.attacker,
        scen.defender,
        x,
        y,
        game=args.game,
        solver=args.game_solver,
        check=not args.no_check,
        boundaries=not args.no_boundaries,
        progress=not args.quiet and sys.stderr.isatty(),
    )
    bad = int((~res.valid).sum())
    if bad:
        reasons = "; ".join(f"{rule}: {k}" for rule, k in res.broken.items())
        print(
            f"resgame: warning: {bad} of {res.valid.size} cells break the model and are null ({reasons})",
            file=sys.stderr,
        )
    if args.plot is not None:
        from .plotting import plot_sweep

        plot_sweep(res, args.plot, title=f"{scen.name}, game {args.game}: {mat.network.name}")
    if args.format == "json":
        _print_json(res.to_json())
    elif args.format == "csv":
        sys.stdout.write(_sweep_csv(res))
    else:
        _print_sweep(res, scen)
    return 0


def _sweep_csv(res: Any) -> str:
    from .game.vectorized import STRATEGIES

    buf = io.StringIO()
    names = [res.x.name] + ([res.y.name] if res.y is not None else [])
    cols = [
        "strategy",
        "m_attack",
        "m_recover",
        "attack_duration",
        "recover_duration",
        "utility_attack",
        "utility_defend",
    ]
    buf.write(",".join(names + cols) + "\n")
    ok = res.valid.reshape(res.shape)
    r = res.result
    ny, nx = res.shape
    for j in range(ny):
        for i in range(nx):
            k = j * nx + i
            coords = [repr(float(res.x.values[i]))] + ([repr(float(res.y.values[j]))] if res.y is not None else [])
            if not ok[j, i]:
                cells = [""] * len(cols)
            else:
                cells = [
                    STRATEGIES[int(r.strategy[k])],
                    str(int(r.m_attack[k])),
                    str(int(r.m_recover[k])),
                    repr(float(r.attack_duration[k])),
                    repr(float(r.recover_duration[k])),
                    repr(float(r.utility_attacker[k])),
                    repr(float(r.utility_defender[k])),
                ]
            buf.write(",".join(coords + cells) + "\n")
    return buf.getvalue()


def _print_sweep(res: Any, scen: Any) -> None:
    from collections import Counter

    from .game.params import SYMBOLS, available_energies
    from .plotting import _label_text

    st = res.state
    e_a, e_d = available_energies(res.params, st)
    rows = "" if res.matrix.is_complete else f"; λ̂_G rows m^A <= {res.matrix.max_attack}, which decide every cell"
    print(f"sweep of game {st.game} of {scen.name} (graph {res.matrix.network.name}, |E| = {res.matrix.size}{rows})")
    axes = [res.x] + ([res.y] if res.y is not None else [])
    print(
        "axes: "
        + "; ".join(
            f"{SYMBOLS[a.name]} ({a.name}): {a.values.size} values {a.values[0]:g}..{a.values[-1]:g}" for a in axes
        )
    )
    print(
        f"energy state: t_k = {st.start:.6g}, spent before it: attacker {st.spent_attacker:.6g}, defender {st.spent_defender:.6g}"
    )
    print(f"  at the scenario's parameters: E^A = {e_a:.6g} at τ^A, E^D = {e_d:.6g} at τ^A + γ^D")
    if res.agrees is not None:
        n_ok = int(res.valid.sum())
        same = int(res.agrees[res.valid].sum())
        verdict = "agrees on all" if same == n_ok else f"DIFFERS on {n_ok - same} of"
        print(f"backward induction (paper durations) {verdict} {n_ok} valid cells")
    print("map (1 = Comb. Str. 1, a = 2a, b = 2b, 3 = 3, . = invalid):")
    for line in _map_rows(res):
        print(line)
    counts = Counter(tuple(int(v) for v in lab) for lab in res.labels().reshape(-1, 3))
    print("regions:")
    for lab, k in sorted(counts.items()):
        print(f"  {_label_text(lab):40s} {k:8d} cells")
    if res.y is None and res.breakpoints:
        print("exact pieces along " + SYMBOLS[res.x.name] + ":")
        for q in res.breakpoints:
            print(f"  ({q.lo:.10g}, {q.hi:.10g}]  {q.label}")
    elif res.boundaries:
        pairs = Counter(" | ".join(str(b) for b in bd.between) for bd in res.boundaries)
        print(f"boundaries: {len(res.boundaries)} polylines (exact points on grid lines):")
        for pair, k in pairs.items():
            print(f"  {pair}: {k}")
    if res.proposition_37 is not None:
        p37 = np.asarray(res.proposition_37)
        codes = np.asarray(res.codes()).ravel()
        inside = p37 >= 0
        agree = int((p37[inside] == codes[inside]).sum())
        print(f"Proposition 3.7 (n = 2): agrees on {agree} of {int(inside.sum())} cells where it applies (Δ^A > γ^D)")


def _along_spec(text: str) -> tuple[str, float, float]:
    parts = text.split(":")  # never empty
    parts[0] = axis_key(parts[0])
    if len(parts) != 3 or parts[0] not in AXES:
        raise InputError(f"--along must be NAME:LO:HI with NAME one of {', '.join(AXES)}, got {text!r}")
    try:
        lo, hi = float(parts[1]), float(parts[2])
    except ValueError:
        raise InputError(f"--along: LO and HI must be numbers, got {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InputError(f"--along: need finite LO < HI, got {text!r}")
    return parts[0], lo, hi


def cmd_thresholds(args: argparse.Namespace) -> int:
    from .thresholds import critical_costs

    along = [_along_spec(a) for a in args.along]
    scen, mat = _scenario_matrix(args)
    rep = critical_costs(mat, scen.attacker, scen.defender, game=args.game, along=along)
    if args.format == "json":
        _print_json(rep.to_json())
        return 0
    _print_thresholds(rep, scen)
    return 0


def _fmt_opt(x: float | None) -> str:
    return "none" if x is None else f"{x:.10g}"


#: How many attack sizes at the best rate ``thresholds`` names (JSON lists them all).
SHOWN_ENTRIES = 4


def _print_thresholds(rep: Any, scen: Any) -> None:
    from .game.params import SYMBOLS

    print(f"thresholds for game {rep.state.game} of {scen.name} (graph {rep.graph})")
    print(f"energy available: E^A = {rep.energy_attack:.6g} at τ^A, E^D = {rep.energy_defend:.6g} at τ^A + γ^D")
    if rep.max_attack is not None:
        print(
            f"λ̂_G holds rows m^A <= {rep.max_attack}: every line lies where no larger attack can pay "
            '(docs/theory.md, "Truncated matrices over a box of parameters"); the defender\'s response '
            "threshold is over those rows"
        )
    for cc, who, verb in ((rep.attacker, "attacker", "attacks"), (rep.defender, "defender", "recovers")):
        fixed = ", ".join(f"{SYMBOLS[k]} = {v:g}" for k, v in cc.fixed.items())
        sym = SYMBOLS[cc.name]
        print(f"{who}: critical {sym} = {_fmt_opt(cc.critical)}  ({fixed})   corollary bound: {cc.corollary_bound:g}")
        if cc.name == "beta_a":
            shown = cc.closed_form_entries[:SHOWN_ENTRIES]
            ent = ", ".join(f"λ̂_G({e['m_attack']},0) = {e['lambda_hat']}" for e in shown)
            if len(cc.closed_form_entries) > len(shown):
                ent += f", … (+{len(cc.closed_form_entries) - len(shown)} more attack sizes at that rate)"
            if cc.closed_form_range is not None:
                lo, hi = cc.closed_form_range
                print(
                    f"  closed form max_m −λ̂_G(m,0)/m lies in [{lo:.10g}, {hi:.10g}] (held rows: {ent}; larger "
                    "attacks: proven bounds only); the same for every β^D"
                )
            else:
                print(f"  closed form max_m −λ̂_G(m,0)/m = {_fmt_opt(cc.closed_form)} ({ent}); the same for every β^D")
        else:
            ent = ", ".join(
                f"λ̂_G({e['m_attack']},{e['m_recover']}) = {e['lambda_hat']}, λ̂_G({e['m_attack']},0) = {e['lambda_hat_attacked']}"
                for e in cc.closed_form_entries
            )
            print(
                f"  no recovery is a best response above β^D = {_fmt_opt(cc.closed_form)} ({ent or 'no attack it can answer'})"
            )
        print(f"  why: {cc.determined_by}")
        if cc.acting_intervals:
            iv = ", ".join(f"({a:.10g}, {b:.10g}]" for a, b in cc.acting_intervals)
            print(f"  the {who} {verb} in equilibrium for {sym} in {iv}")
        if rep.max_attack is not None and cc.name == "beta_a" and cc.line.lo > rep.params["rho_a"] + 1e-6:
            print(
                f"  the line starts at β^A = {cc.line.lo:.10g}: below it attacks of more than {rep.max_attack} edges "
                "may pay, which the held rows cannot weigh"
            )
        if cc.threat_intervals:
            iv = ", ".join(f"({a:.10g}, {b:.10g}]" for a, b in cc.threat_intervals)
            print(f"  its threat alone cuts the attack short (Comb. Str. 2b) for {sym} in {iv}")
        print(
            f"  exact pieces along {sym} ({'verified' if cc.line.verified else 'NOT VERIFIED'} against the vectorised solver):"
        )
        for q in cc.line.pieces:
            print(f"    ({q.lo:.10g}, {q.hi:.10g}]  {q.label}")
    for line in rep.extra:
        print(f"exact pieces along {SYMBOLS[line.name]} ({'verified' if line.verified else 'NOT VERIFIED'}):")
        for q in line.pieces:
            print(f"    ({q.lo:.10g}, {q.hi:.10g}]  {q.label}")


def cmd_compare(args: argparse.Namespace) -> int:
    from .compare import compare
    from .graphs import load_graph
    from .scenarios import load_scenario

    _check_plot_path(args.plot)
    scen = load_scenario(args.scenario)
    for g in args.graphs:
        load_graph(g)  # every graph checked before any work
    results = compare(args.graphs, scen, lambda net: _get_matrix(args, net), seed=args.x0_seed)
    if args.plot is not None:
        from .plotting import plot_compare

        plot_compare(results, args.plot, title=f"players of {scen.name}")
    if args.format == "json":
        _print_json({"scenario": scen.name, "topologies": [r.to_json() for r in results]})
        return 0
    from .simulation import bound_text

    print(f"players of {scen.name}: " + ", ".join(f"{k} = {v:g}" for k, v in _player_summary(scen).items()))
    print(
        f"{'graph':22s} {'n':>4s} {'|E|':>4s} {'λ':>2s}  {'min cut for k = 2,3,..':24s} {'β^A*':>7s} {'β^D*':>7s} {'β^D_resp':>8s}  {'game 1':18s} {'T*':>8s} {'free':>7s} {'bound':>10s}"
    )
    for r in results:
        cuts = " ".join(str(c) for c in r.cuts[:7]) + (" …" if len(r.cuts) > 7 else "")
        g = r.first_game
        g1 = f"{g['strategy']} ({g['m_attack']}/{g['m_recover']})"
        t = f"{r.consensus_time:8.3f}" if r.consensus_time is not None else "     n/a"
        print(
            f"{r.spec:22s} {r.network.n:4d} {r.network.m:4d} {r.lam:2d}  {cuts:24s} {_fmt_short(r.beta_a_critical):>7s} "
            f"{_fmt_short(r.beta_d_critical):>7s} {_fmt_short(r.beta_d_response):>8s}  {g1:18s} {t} "
            f"{r.consensus_time_attack_free:7.3f} {bound_text(r.consensus_time_bound, '.1f', '> 1e308'):>10s}"
        )
    for r in results:
        if r.max_attack is not None:
            rng = r.beta_a_closed_form_range
            where = "" if rng is None else f"; β^A* lies in [{rng[0]:.4g}, {rng[1]:.4g}], the line starts above it"
            print(f"{r.spec}: λ̂_G rows m^A <= {r.max_attack} only (min cuts as far as they reach{where})")
    by_rule: dict[str, list[str]] = {}
    for r in results:
        by_rule.setdefault(r.x0_rule, []).append(r.spec)
    print("x0: " + "; ".join(f"{rule} for {', '.join(specs)}" for rule, specs in by_rule.items()))
    print("game 1 column: combined strategy (m^A/m^D); T* under the equilibrium, free = attack-free, bound = Prop. 4.1")
    return 0


def _fmt_short(x: float | None) -> str:
    return "-" if x is None else f"{x:.4g}"


def _player_summary(scen: Any) -> dict[str, float]:
    from .game.params import player_parameters

    return player_parameters(scen.attacker, scen.defender)


def _profile_cols(columns: list[list[int]], cols: int = 2, most: int = 12) -> str:
    """The first columns of a λ̂ profile (:func:`~resgame_milp.harden.profile_columns`), each cut
    after ``most`` entries."""

    def col(vals: list[int]) -> str:
        return " ".join(map(str, vals[:most])) + (" …" if len(vals) > most else "")

    return "; ".join(f"m^D={d}: {col(c)}" for d, c in enumerate(columns[:cols]))


def cmd_harden(args: argparse.Namespace) -> int:
    import functools
    import time

    from .graphs import load_graph, pair_text, read_edge_list_file
    from .harden import harden, profile_columns, protected_for_search
    from .matrix import lambda_hat_matrix
    from .scenarios import load_scenario

    net = load_graph(args.graph)
    mode, k = ("protect", args.protect) if args.protect is not None else ("add", args.add)
    scen = load_scenario(args.scenario) if args.scenario is not None else None
    if args.objective == "consensus" and scen is None:
        raise InputError("--objective consensus needs --scenario")
    cands = None
    if args.candidates is not None:
        path = Path(args.candidates)
        if not path.is_file():
            raise InputError(f"--candidates: file {args.candidates!r} does not exist")
        cands = read_edge_list_file(path, "--candidates")
    deadline = None if args.time_limit is None else time.time() + args.time_limit

    def get(g: Any) -> Any:  # every matrix of the search shares the one --time-limit
        rem = None if deadline is None else max(deadline - time.time(), 1e-3)
        return lambda_hat_matrix(
            g,
            method=args.method,
            use_cache=not args.no_cache,
            cache_dir=args.cache_dir,
            time_limit=rem,
            jobs=args.jobs,
            scheduler=args.scheduler,
            solver=args.solver,
        )

    get_protected = functools.partial(
        protected_for_search, method=args.method, use_cache=not args.no_cache, cache_dir=args.cache_dir
    )
    res = harden(
        net,
        mode,
        k,
        objective=args.objective,
        candidates=cands,
        get_matrix=get,
        get_protected=get_protected,
        scenario=scen,
        x0_seed=args.x0_seed,
        time_limit=args.time_limit,
        progress=not args.quiet and sys.stderr.isatty(),
    )
    if args.format == "json":
        _print_json(res.to_json())
        return 0
    what = "λ̂ profile (lexicographic: column 0 from m^A = 0, then column 1, ...)"
    if res.objective == "consensus":
        what = f"consensus time T* of scenario {res.scenario} (ties: the better λ̂ profile)"
    print(f"harden {net.name} (n = {net.n}, |E| = {net.m}): {mode} {k} link{'s' if k > 1 else ''}; objective: {what}")
    classes = (
        f"{res.classes:,} class{'es' if res.classes != 1 else ''} under Aut(G)"
        if res.objective == "profile"
        else "no symmetry classes (x0)"
    )
    print(
        f"search: {res.subsets:,} choice{'s' if res.subsets != 1 else ''}, {classes}, {res.evaluated:,} evaluated, {res.pruned:,} excluded by "
        f"proven bounds; {res.seconds:.2f} s; status {res.status}"
    )
    if res.best is None:
        print("no choice was evaluated before the time limit")
    else:
        links = ", ".join(pair_text(u, v) for u, v in res.best.links)
        proven = "optimal" if res.optimal else "best found, not proven optimal"
        unit = "class" if res.objective == "profile" else "choice"
        print(
            f"{mode}: {links}   ({proven}; {res.ties} {unit}{'es' if unit == 'class' and res.ties != 1 else 's' if res.ties != 1 else ''} this good)"
        )
    rows = [("before", res.baseline)] + ([("after", res.best)] if res.best is not None else [])
    for name, ch in rows:
        line = f"  {name:6s} λ = {int(ch.matrix.values[0, 0])}   {_profile_cols(profile_columns(ch.profile))}"
        if ch.consensus_time is not None or scen is not None:
            line += f"   T* = {_fmt_short(ch.consensus_time)}"
        print(line)
    if res.upper is not None:
        bound = profile_columns(res.upper)
        print(f"  bound  (no choice is lexicographically above it)   {_profile_cols(bound)}")
        if res.best is not None:
            cols = zip(profile_columns(res.best.profile), bound, strict=True)
            first = next(
                (
                    (d + i, d)
                    for d, (mine, top) in enumerate(cols)
                    for i, (x, y) in enumerate(zip(mine, top, strict=True))
                    if x != y
                ),
                None,
            )
            if first is not None:
                print(f"  the best found meets the bound up to entry (m^A, m^D) = {first}, where it is lower")
    if res.objective == "consensus" and not res.optimal:
        print("the consensus objective has no proven bound (T* is not monotone in the graph)")
    if res.x0_rule is not None:
        print(f"x0: {res.x0_rule}")
    if res.best is not None and res.best.matrix.rows <= 17:
        print("λ̂ after (rows m^A, columns m^D):")
        print(res.best.matrix.table())
    return 0


def cmd_weights(args: argparse.Namespace) -> int:
    from .graphs import load_graph
    from .scenarios import load_scenario
    from .weights import check_sdp_size, equilibrium_phases, optimal_weights

    scen = load_scenario(args.scenario)
    graph = load_graph(scen.graph)
    check_sdp_size(graph.n, 1)  # G itself is always a phase: refuse before the simulation
    sim = _simulate_scenario(args, scen, graph)
    net = sim.matrix.network
    design = optimal_weights(net, equilibrium_phases(sim), args.budget)
    if design.status.startswith("solver_failed"):
        print(f"resgame: warning: the weights SDP failed, uniform weights reported: {design.status}", file=sys.stderr)
    from .simulation import simulate

    after = simulate(
        sim.matrix, scen.attacker, scen.defender, scen.x0, scen.epsilon, scen.horizon, weights=design.weights
    )
    if args.budget is not None and args.budget != net.m:  # compare with uniform weights of the same total
        sim = simulate(
            sim.matrix,
            scen.attacker,
            scen.defender,
            scen.x0,
            scen.epsilon,
            scen.horizon,
            weights=[design.budget / net.m] * net.m,
        )
    if args.format == "json":
        _print_json(
            design.to_json()
            | {
                "consensus_time_uniform_weights": sim.consensus_time,
                "consensus_time_weighted": after.consensus_time,
                "consensus_time_attack_free_uniform_weights": sim.consensus_time_attack_free,
                "consensus_time_attack_free_weighted": after.consensus_time_attack_free,
            }
        )
        return 0
    print(
        f"scenario {scen.name}: graph {net.name}, {len(sim.games)} games, {len(design.phases)} connected phase graphs"
        + (
            f" ({design.dropped} disconnected phase{'s' if design.dropped > 1 else ''} left out: λ₂ = 0 whatever the weights)"
            if design.dropped
            else ""
        )
    )
    print(
        f"budget Σw = {design.budget:g}; smallest λ₂ over the phases: {design.lambda2_unit:.4f} (uniform weights "
        f"{design.budget / net.m:.4g}) -> {design.lambda2:.4f} (SDP status {design.status})"
    )
    print(f"{'':28s} {'uniform':>13s} {'optimised':>10s}")
    print(
        f"{'T* under the equilibrium':28s} {_fmt_short(sim.consensus_time):>13s} {_fmt_short(after.consensus_time):>10s}"
    )
    print(
        f"{'attack-free T*':28s} {_fmt_short(sim.consensus_time_attack_free):>13s} {_fmt_short(after.consensus_time_attack_free):>10s}"
    )
    print(
        f"{'Proposition 4.1 bound':28s} {_fmt_short(sim.consensus_time_bound):>13s} {_fmt_short(after.consensus_time_bound):>10s}"
    )
    print("[weights]  # for the scenario file")
    from .graphs import pair_text

    for (u, v), w in zip(net.edge_labels(), design.weights, strict=True):
        print(f"{json.dumps(pair_text(u, v))} = {w:.6g}")  # a TOML key; 6 digits: the SDP is accurate to about 1e-8
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    from .output import check_results_dir
    from .reproduce import reproduce

    check_results_dir(args.out, args.force)  # before any work
    report = reproduce(
        Path(args.out),
        lambda net: _get_matrix(args, net),
        lambda scen: _simulate_scenario(args, scen),
        force=args.force,
    )
    print(report)
    return 0


COMMANDS = {
    "matrix": cmd_matrix,
    "game": cmd_game,
    "simulate": cmd_simulate,
    "sweep": cmd_sweep,
    "thresholds": cmd_thresholds,
    "compare": cmd_compare,
    "harden": cmd_harden,
    "weights": cmd_weights,
    "reproduce": cmd_reproduce,
}


def _check_common(args: argparse.Namespace) -> None:
    """Options shared by several commands, checked before any work."""
    jobs = getattr(args, "jobs", 1)
    if jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {jobs}")
    cpus = os.cpu_count() or 1
    if jobs > cpus:
        print(f"resgame: warning: --jobs {jobs} is more than the {cpus} CPUs here; using {cpus}", file=sys.stderr)
        args.jobs = cpus
    if getattr(args, "scheduler", None) is not None:
        from .matrix.milp.parallel import check_scheduler_address

        args.scheduler = check_scheduler_address(args.scheduler)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; every anticipated failure is one line on stderr (module docstring)."""
    import signal

    def on_term(signum: int, frame: Any) -> None:
        raise _Terminated

    previous = signal.signal(signal.SIGTERM, on_term) if _main_thread() else None
    previous_alarm = signal.getsignal(signal.SIGALRM)
    previous_hook = sys.unraisablehook
    if previous is not None:  # signals (and so the alarm the hook uses) belong to the main thread
        sys.unraisablehook = _unraisable_hook(previous_hook)
    stdout = sys.stdout
    sys.stdout = _GuardedStdout(stdout)
    try:
        parser = build_parser()
        args, extra = parser.parse_known_args(argv)
        if extra:  # name the command whose options these are not
            parser.error(f"{args.command}: unrecognized arguments: {' '.join(extra)}")
        _check_common(args)
        code = COMMANDS[args.command](args)
        sys.stdout.flush()
        return code
    except ResgameError as exc:
        print(f"resgame: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("resgame: interrupted; finished work is kept in the cache", file=sys.stderr)
        return EXIT_INTERRUPT
    except _Terminated:
        print("resgame: terminated; finished work is kept in the cache", file=sys.stderr)
        return EXIT_TERM
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_PIPE
    except Exception as exc:  # a bug: say so in one line, the traceback on request
        if os.environ.get("RESGAME_DEBUG"):
            raise
        print(
            f"resgame: internal error: {type(exc).__name__}: {_one_line(exc)} (set RESGAME_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
    finally:
        sys.stdout = stdout
        sys.unraisablehook = previous_hook
        if previous is not None:
            signal.setitimer(signal.ITIMER_REAL, 0)  # a re-sent interruption not yet raised
            signal.signal(signal.SIGALRM, previous_alarm)
            signal.signal(signal.SIGTERM, previous)


def console() -> NoReturn:
    """The ``resgame`` program: :func:`main`, where an interrupted native solve may be left behind.

    HiGHS can go many seconds between interrupt checks and Clarabel cannot be stopped, so here a
    Ctrl-C or SIGTERM does not wait for them (``resgame_milp/background.py``): the command unwinds
    as usual, saving finished work and writing nothing half-done, and if a solve was left running
    the process ends with ``os._exit`` after flushing its output, since a normal interpreter
    exit with native code running in another thread aborts."""
    from . import background

    background.allow()
    code = main()
    if background.left():
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(code)
    raise SystemExit(code)


def _one_line(exc: BaseException) -> str:
    """A message on one line (a parser's error text may span several)."""
    return " ".join(str(exc).split())


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _silence_stdout() -> None:
    """After a closed pipe: point stdout at /dev/null so the interpreter's final flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.__stdout__.fileno())
        os.close(devnull)
    except (OSError, AttributeError, ValueError):
        pass


if __name__ == "__main__":  # pragma: no cover
    console()
