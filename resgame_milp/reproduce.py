"""``resgame reproduce``: Section V of the paper, end to end.

Computes the Fig. 1 matrix, runs the four Section V scenarios of ``models/``, and writes a
markdown summary, JSON results and one plot per scenario. Everything is produced in a
temporary directory first and moved into place at the end, so an error leaves no half-done
output. The paper's printed values appear beside ours with their source; the differences
are explained in ``docs/paper-notes.md``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .graphs import load_graph
from .scenarios import load_scenario
from .simulation import bound_text

SCENARIOS = ("paper-fig1-set1", "paper-fig1-set2", "paper-path4", "paper-complete4")

#: What the paper prints for each scenario (Section V text), for the side-by-side summary.
PAPER_REPORTS = {
    "paper-fig1-set1": "T* ≈ 1.54 (attack-free ≈ 1.04); defender never recovers (Figs. 3-4)",
    "paper-fig1-set2": "T* ≈ 4; attacker attacks all edges, defender recovers briefly in game 1 (Figs. 5-6)",
    "paper-path4": "attacker attacks longer than on the complete graph; slower consensus (Figs. 7-8)",
    "paper-complete4": "attacker uses Comb. Str. 2b (attacks for γ^D); faster consensus (Figs. 9-10)",
}

#: Strategy maps of Sections III and V: (file stem, graph, scenario whose players and game 1 are
#: used, x axis, y axis, what it shows). The paper prints no axis ranges; these are ours.
MAPS = (
    (
        "fig2-map",
        "path:2",
        "paper-fig1-set2",
        "beta_a:0.4:1.3:91",
        "beta_d:0.11:3:61",
        "Fig. 2 (n = 2, Proposition 3.7)",
    ),
    ("fig9-map", "paper-fig1", "paper-fig1-set1", "delta_a:5.2:120:81", "delta_d:0.02:6:61", "Fig. 9 (Δ^A(1), Δ^D(1))"),
    ("fig10-map", "paper-fig1", "paper-fig1-set2", "beta_a:0.395:1.2:81", "beta_d:0.11:2.5:61", "Fig. 10 (β^A, β^D)"),
)

#: The matrix printed in Section II of the paper for the Fig. 1 graph.
PAPER_FIG1_MATRIX = [
    [2, 0, 0, 0, 0, 0],
    [1, 2, 0, 0, 0, 0],
    [-1, 1, 2, 0, 0, 0],
    [-1, 1, 1, 2, 0, 0],
    [-2, -1, 1, 1, 2, 0],
    [-3, -2, -1, 1, 1, 2],
]


def _strategy_counts(sim: Any) -> str:
    counts: dict[str, int] = {}
    for g in sim.games:
        counts[g.result.strategy] = counts.get(g.result.strategy, 0) + 1
    return ", ".join(f"{k}: {v}" for k, v in sorted(counts.items()))


def reproduce(out: Path, get_matrix: Callable[[Any], Any], run: Callable[[Any], Any], force: bool = False) -> str:
    """Write the Section V reproduction into ``out``; return the terminal report.

    Everything is built in a staging directory beside ``out`` and moved into place at the end
    (:func:`~resgame_milp.output.staged_results_dir`): a failed or interrupted run leaves ``out``
    as it was, and ``force`` replaces an earlier set of results as a whole.
    """
    from .output import staged_results_dir
    from .plotting import plot_simulation

    with staged_results_dir(out, force, {"command": "resgame reproduce"}) as tmp:
        fig1 = get_matrix(load_graph("paper-fig1"))
        (tmp / "paper-fig1-matrix.json").write_text(fig1.dumps())
        ours = fig1.values.tolist()
        diffs = [
            (a, d, PAPER_FIG1_MATRIX[a][d], ours[a][d])
            for a in range(len(ours))
            for d in range(a + 1)
            if PAPER_FIG1_MATRIX[a][d] != ours[a][d]
        ]
        md = ["# Section V reproduced by resgame_milp", ""]
        md += ["## The matrix λ̂_G for the Fig. 1 graph (Section II)", "", "```", fig1.table(), "```", ""]
        if diffs:
            md.append(
                "Differences from the matrix printed in the paper (entry: paper → ours, ours checked by enumeration):"
            )
            for a, d, p, o in diffs:
                w_a = fig1.network.edge_labels(fig1.attack[a, d])
                w_r = fig1.network.edge_labels(fig1.recovery[a, d])
                md.append(f"- λ̂_G({a},{d}): {p} → {o} (attack {w_a}, best recovery {w_r})")
            md.append("")
        md += [
            "## Scenarios",
            "",
            "| scenario | T* | attack-free T* | Prop. 4.1 bound | games | strategies | paper says |",
            "|---|---|---|---|---|---|---|",
        ]
        report = [
            f"Fig. 1 matrix: {len(diffs)} entr{'y differs' if len(diffs) == 1 else 'ies differ'} from the paper's print (see summary.md)"
        ]
        for name in SCENARIOS:
            scen = load_scenario(name)
            sim = run(scen)
            (tmp / f"{name}.json").write_text(json.dumps(sim.to_json()))
            t_show = max(1.25 * (sim.consensus_time or sim.simulated_until), 1.0)
            plot_simulation(
                sim, tmp / f"{name}.png", title=f"{name}: {scen.description}", t_max=min(t_show, sim.simulated_until)
            )
            t = f"{sim.consensus_time:.3f}" if sim.consensus_time is not None else "not reached"
            md.append(
                f"| {name} | {t} | {sim.consensus_time_attack_free:.3f} | {bound_text(sim.consensus_time_bound, '.1f')} | "
                f"{len(sim.games)} | {_strategy_counts(sim)} | {PAPER_REPORTS[name]} |"
            )
            first = sim.games[0].result
            report.append(
                f"{name:16s} T* = {t:>8s}  attack-free = {sim.consensus_time_attack_free:.3f}  bound = {bound_text(sim.consensus_time_bound, '8.1f'):>8s}  "
                f"game 1: Comb. Str. {first.strategy} (m^A = {first.m_attack}, m^D = {first.m_recover})"
            )
        md += ["", "## Strategy maps (game 1; black lines in the PNGs are exact boundaries)", ""]
        md += ["| map | graph | players | regions (strategy: m^A/m^D) | critical β^A, β^D |", "|---|---|---|---|---|"]
        for stem, graph, scen_name, xs, ys, what in MAPS:
            line, summary = _strategy_map(tmp, stem, graph, scen_name, xs, ys, what, get_matrix)
            md.append(line)
            report.append(summary)
        md += ["", "Plots: one PNG per scenario and per map. Differences are explained in docs/paper-notes.md.", ""]
        (tmp / "summary.md").write_text("\n".join(md))
    report.append(
        f"wrote {out}/summary.md, {len(SCENARIOS) + len(MAPS) + 1} JSON results and {len(SCENARIOS) + len(MAPS)} plots"
    )
    return "\n".join(report)


def _strategy_map(
    tmp: Path, stem: str, graph: str, scen_name: str, xs: str, ys: str, what: str, get_matrix: Callable[[Any], Any]
) -> tuple[str, str]:
    """One map of MAPS into ``tmp``: (summary.md table row, terminal line)."""
    from collections import Counter

    from .plotting import _label_text, plot_sweep
    from .sweeps import Axis, sweep
    from .thresholds import critical_costs

    scen = load_scenario(scen_name)
    mat = get_matrix(load_graph(graph))
    res = sweep(mat, scen.attacker, scen.defender, Axis.parse(xs, "--x"), Axis.parse(ys, "--y"))
    (tmp / f"{stem}.json").write_text(json.dumps(res.to_json(), allow_nan=False))
    plot_sweep(res, tmp / f"{stem}.png", title=f"{what}: {graph}, game 1 of {scen_name}")
    counts = Counter(tuple(int(v) for v in lab) for lab in res.labels().reshape(-1, 3))
    regions = "; ".join(f"{_label_text(lab)} ({k})" for lab, k in sorted(counts.items()))
    rep = critical_costs(mat, scen.attacker, scen.defender)
    crit = (
        f"{rep.attacker.critical:.4g}" if rep.attacker.critical is not None else "none",
        f"{rep.defender.critical:.4g}" if rep.defender.critical is not None else "none",
    )
    row = f"| {what} | {graph} | {scen_name} | {regions} | {crit[0]}, {crit[1]} |"
    line = f"{stem:16s} {len(counts)} regions  critical β^A = {crit[0]}, β^D = {crit[1]}  ({what})"
    return row, line
