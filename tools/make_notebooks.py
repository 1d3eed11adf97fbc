"""Write and execute the notebooks (outputs kept so a reader sees the figures).

    python tools/make_notebooks.py notebooks [NAME ...]   (default: all four)

The notebooks are generated from this file so that their text and code stay reviewable as
Python; CI executes the committed notebooks themselves (nbmake).
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

OUT = Path(sys.argv[1] if len(sys.argv) > 1 else "notebooks")


def md(text):
    return nbformat.v4.new_markdown_cell(text.strip())


def code(text):
    return nbformat.v4.new_code_cell(text.strip())


SETUP = """
%matplotlib inline
import numpy as np
import matplotlib.pyplot as plt
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.scenarios import load_scenario
from resgame_milp.energy import PlayerParams
from resgame_milp.sweeps import Axis, sweep
from resgame_milp.thresholds import critical_costs, attack_threshold
from resgame_milp.plotting import simulation_figure, sweep_figure, compare_figure
"""

section5 = [
    md("""
# Section V of the paper, end to end

This notebook reruns every numerical example of Section V of Nugraha et al., *Dynamic Resilient
Network Games with Applications to Multi-Agent Consensus*, from the library, and puts each
result beside the value the paper prints. The parameters are Section V's: β^A = 0.4, β^D = 0.6,
κ^D = 1, ρ^D = 0.1, γ^A = 0.1, γ^D = 0.3, ε = 0.5, with (κ^A, ρ^A) = (0.5, 0.3) and (5, 0.39).
The paper does not state x0; x0 = (1, 2, −1, −2) reproduces its attack-free consensus time 1.04
(`docs/paper-notes.md`). Where our exact computation and the print differ, the notes explain why.
"""),
    code(SETUP),
    md("""
## The matrix λ̂_G of the Fig. 1 graph (Section II)

Exhaustive enumeration of eq. (lam). One entry differs from the paper's print: λ̂_G(5,4) is 2, not 1
(attack all five edges, restore all but e13: G − e13 is the 4-cycle, which is 2-edge-connected).
"""),
    code("""
from resgame_milp.reproduce import PAPER_FIG1_MATRIX  # the matrix printed in Section II
fig1 = lambda_hat_matrix("paper-fig1", method="enumerate", use_cache=False)
print(fig1.table())
diff = [(a, d, PAPER_FIG1_MATRIX[a][d], int(fig1.values[a, d])) for a in range(6) for d in range(a + 1)
        if PAPER_FIG1_MATRIX[a][d] != fig1.values[a, d]]
print("entries that differ from the print (a, d, paper, ours):", diff)
print("witness for (5,4): attack", fig1.network.edge_labels(fig1.attack[5, 4]), "restore", fig1.network.edge_labels(fig1.recovery[5, 4]))
"""),
    md("""
## Figs. 3–6: the two energy settings on the Fig. 1 graph

The first run (κ^A = 0.5) shows what the paper's Figs. 3 and 4 show: the attacker jams all five
edges in every game, the defender never recovers (its energy only accumulates), and consensus comes
later than without attacks. The second run (κ^A = 5) is Figs. 5 and 6: the attacker again jams all
five edges, and in the first game the defender restores three of them, which reconnects the graph
(λ̂ jumps from −3 to 1) for a short green interval; afterwards it cannot afford to recover.
"""),
    code("""
from resgame_milp.simulation import simulate
rows = []
for name, paper in [("paper-fig1-set1", "T* ≈ 1.54, attack-free ≈ 1.04"), ("paper-fig1-set2", "T* ≈ 4")]:
    scen = load_scenario(name)
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    sim = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon)
    rows.append((name, sim.consensus_time, sim.consensus_time_attack_free, sim.consensus_time_bound, paper))
    first = sim.games[0].result
    print(f"{name}: game 1 Comb. Str. {first.strategy}, m^A = {first.m_attack}, m^D = {first.m_recover}")
    fig = simulation_figure(sim, title=f"{name} (paper: {paper})", t_max=1.25 * sim.consensus_time)
for r in rows:
    print(f"{r[0]:18s} T* = {r[1]:.4f}  attack-free = {r[2]:.4f}  Prop. 4.1 bound = {r[3]:.1f}   paper: {r[4]}")
"""),
    md("""
Both consensus times respect the bound of Proposition 4.1 by a wide margin. The first run gives
T* = 1.510 where the paper reads ≈ 1.54 off its plot; the inferred x0 fits the attack-free time
exactly, so the small gap is what a different x0 explains (`docs/paper-notes.md` §2).

## Figs. 7–8: path against complete graph

Same players (set 1), four agents. The complete graph is far more resilient: the attacker needs six
edges to isolate every agent, so each attack is short, and consensus is reached sooner.
"""),
    code("""
for name in ("paper-path4", "paper-complete4"):
    scen = load_scenario(name)
    mat = lambda_hat_matrix(scen.graph, use_cache=False)
    sim = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon)
    kinds = sorted({g.result.strategy for g in sim.games})
    print(f"{name:16s} λ = {int(mat.values[0, 0])}  T* = {sim.consensus_time:.3f}  attack-free = {sim.consensus_time_attack_free:.3f}  strategies used: {kinds}")
    fig = simulation_figure(sim, title=name, t_max=1.25 * sim.consensus_time)
"""),
    md("""
Consensus is faster on the complete graph (0.83 against 6.25), as the paper says. The paper labels
the complete graph's attack Comb. Str. 2b; with κ^A = 0.5 an attack on all six edges can last only
Δ^A(6) = 0.53/2.1 = 0.252 < γ^D = 0.3, so the defender can never answer and the attack runs for
Δ^A(6), which Table III calls 2a (`docs/paper-notes.md`).

## Fig. 9: strategies over the maximum durations Δ^A(1), Δ^D(1)

`sweep` with the axes `delta_a` and `delta_d` sets the durations of one edge directly, as the paper
does "by changing the total consumed energy". With Section V's costs the map shows the paper's two
regions: Comb. Str. 2b (the attacker stops at τ^D) for short attacks and Comb. Str. 3 with all five
edges attacked and three restored (dark green in the paper) for long ones. Black lines are exact
boundaries.
"""),
    code("""
scen = load_scenario("paper-fig1-set1")
mat = lambda_hat_matrix(scen.graph, use_cache=False)
fig9 = sweep(mat, scen.attacker, scen.defender, Axis.parse("delta_a:5.2:120:81"), Axis.parse("delta_d:0.02:6:61", "--y"))
fig = sweep_figure(fig9, "Fig. 9 analogue: Section V costs (β^D = 0.6, ρ^D = 0.1)")
"""),
    md("""
The paper's Fig. 9 also has a light-green region where the defender restores **one** edge. With
β^D = 0.6 and ρ^D = 0.1 that cannot happen against a five-edge attack: by eq. (en.a)
Δ^D(3)/Δ^D(1) = (β^D − ρ^D)/(3β^D − ρ^D) = 0.29, and the gain φ of restoring three edges
(λ̂_G(5,3) − λ̂_G(5,0) − 3β^D = 2.2) times 0.29 beats the gain of one (0.4) whatever the window
(`docs/paper-notes.md` §6). With a defender that recharges fast (ρ^D = 0.5, so Δ^D(3) is only 8 % of
Δ^D(1)) both shades appear:
"""),
    code("""
fast = PlayerParams(beta=0.6, kappa=1.0, rho=0.5, gamma=0.3, role="D")
fig9b = sweep(mat, scen.attacker, fast, Axis.parse("delta_a:5.2:120:81"), Axis.parse("delta_d:0.02:6:61", "--y"))
fig = sweep_figure(fig9b, "Fig. 9 with ρ^D = 0.5: the defender restores 1 or 3 edges")
"""),
    md("""
## Fig. 10: strategies over the unit costs β^A, β^D

The first game with κ^A = 5 (set 2). All four combined strategies appear, with m^A = 5 and m^D = 3
whenever the players act — as the paper's caption says. The critical costs are exactly
β^A* = 3/5 and β^D* = 4/3, both below the corollaries' bounds 1 and 2 (dotted lines), which is the
paper's remark after Fig. 10; `resgame thresholds` derives both from λ̂_G.
"""),
    code("""
scen2 = load_scenario("paper-fig1-set2")
fig10 = sweep(mat, scen2.attacker, scen2.defender, Axis.parse("beta_a:0.395:1.2:81"), Axis.parse("beta_d:0.11:2.5:61", "--y"))
fig = sweep_figure(fig10, "Fig. 10 analogue: game 1 of set 2")
rep = critical_costs(mat, scen2.attacker, scen2.defender)
print("critical β^A =", rep.attacker.critical, " critical β^D =", rep.defender.critical)
"""),
    md("""
## Fig. 2: two agents and Proposition 3.7

With n = 2 the map is Proposition 3.7 (dashed red: its regions computed from its formulas, on top of
ours). The two agree on every cell where the proposition applies (Δ^A > γ^D).
"""),
    code("""
two = lambda_hat_matrix("path:2", use_cache=False)
fig2 = sweep(two, scen2.attacker, scen2.defender, Axis.parse("beta_a:0.4:1.3:61"), Axis.parse("beta_d:0.11:3:41", "--y"))
fig = sweep_figure(fig2, "Fig. 2 analogue: n = 2, set 2 energies")
p37, codes = fig2.proposition_37, fig2.codes().ravel()
inside = p37 >= 0
print(f"Proposition 3.7 agrees on {(p37[inside] == codes[inside]).sum()} of {inside.sum()} cells")
"""),
    md("""
## Summary

| result | paper | here |
|---|---|---|
| λ̂_G of Fig. 1 | printed matrix | equal except λ̂_G(5,4) = 2 (print: 1) |
| T*, κ^A = 0.5 | ≈ 1.54 (attack-free ≈ 1.04) | 1.510 (1.040) |
| T*, κ^A = 5 | ≈ 4, defender recovers in game 1 | 4.009, defender restores 3 edges in game 1 |
| path vs complete | complete faster | 6.25 vs 0.83 |
| Fig. 9 | 2b and 3 (m^D = 1 and 3) | 2b and 3 (m^D = 3); m^D = 1 needs a faster-recharging defender |
| Fig. 10 | thresholds below 1 and 2 | β^A* = 3/5, β^D* = 4/3 exactly |
| Fig. 2 | Proposition 3.7 | equal on every cell |
"""),
]

thresholds_nb = [
    md("""
# Cost thresholds: where the equilibrium changes, exactly

Corollaries 3.5 and 3.6 of the paper bound the costs beyond which the players stop acting: no
recovery for β^D > 2, no attack for β^A > 1. After Fig. 10 the paper remarks that on real graphs the
critical values are lower and "affected by the generalized edge connectivity". This notebook computes
those critical values exactly for many topologies and energies, draws the exact threshold curves, and
says how λ̂_G moves them. The proofs are in `docs/theory.md` ("Exact critical costs").
"""),
    code(
        SETUP
        + """
GRAPHS = ["path:6", "star:6", "ieee14", "cycle:6", "paper-fig1", "grid:3x3", "hypercube:3", "petersen", "complete:4", "complete:6"]
mats = {g: lambda_hat_matrix(g) for g in GRAPHS}
"""
    ),
    md("""
## The attacker: β^A* = max_m −λ̂_G(m,0)/m

By Theorem 3.3 point 1 the attacker attacks iff some attack size has a non-negative rate
−λ̂_G(m,0) − β^A m, so the critical β^A is the best ratio "components gained per attacked edge" of
column 0. It does not depend on β^D nor on the energies. It equals 1 exactly when the graph has a
bridge (one edge, one extra component), and it is below 2/λ otherwise (k components need at least
kλ/2 cut edges); complete graphs give 2/n, cycles (n − 1)/n.
"""),
    code("""
print(f"{'graph':12s} {'n':>3s} {'|E|':>4s} {'λ':>2s} {'β^A*':>8s}  attained at m   bound 2/λ")
for g, mat in mats.items():
    v = mat.values.astype(float)
    b, ms = attack_threshold(v)
    lam = int(v[0, 0])
    print(f"{g:12s} {mat.network.n:3d} {mat.size:4d} {lam:2d} {b:8.4f}  {str(ms[:4]):14s} {min(1.0, 2 / lam):6.3f}")
"""),
    md("""
## The defender: the equilibrium threshold across energies

For the defender two numbers matter. β^D_resp is where recovering stops being a best response to
*any* attack it can answer; it is 2 on every graph here (restore one edge of a two-component attack:
λ̂ goes from −1 to 1), so Corollary 3.5 is tight for the response. The *equilibrium* threshold is
lower and depends on the attacker's energy: with little energy the attack cannot outlast γ^D by much
and the defender never recovers at all ("-" below); with enough energy the attacker jams every edge,
the defender restores a spanning tree (n − 1 edges, gain n), and β^D* = n/(n − 1) — the last column
(the complete graph on 6 nodes needs more than κ^A = 20 for that). Graphs with a bridge keep β^D* = 2.
"""),
    code("""
s1 = load_scenario("paper-fig1-set1")
kappas = [0.5, 2.0, 5.0, 20.0]
print(f"{'graph':12s} " + " ".join(f"κ^A={k:<5g}" for k in kappas) + "   n/(n-1)")
table = {}
for g, mat in mats.items():
    crit = []
    for k in kappas:
        att = PlayerParams(0.4, k, 0.3, 0.1, "A")
        crit.append(critical_costs(mat, att, s1.defender).defender.critical)
    table[g] = crit
    n = mat.network.n
    print(f"{g:12s} " + " ".join(f"{('-' if c is None else f'{c:.4f}'):10s}" for c in crit) + f"  {n / (n - 1):.4f}")
"""),
    code("""
fig, ax = plt.subplots(figsize=(7, 4))
for g, crit in table.items():
    ax.plot(kappas, [np.nan if c is None else c for c in crit], "o-", label=g)
ax.axhline(2, color="k", ls=":", label="Corollary 3.5 (2)")
ax.set_xscale("log"); ax.set_xlabel("κ^A (attacker's initial energy)"); ax.set_ylabel("critical β^D (equilibrium)")
ax.legend(fontsize=7, ncol=2); ax.set_title("The defender's threshold depends on the attacker's energy")
"""),
    md("""
## Threshold curves in the (β^A, β^D) plane

The maps below are game 1 with the set-2 players on three graphs; black curves are exact boundaries.
The vertical boundary is β^A*, the horizontal one where recovery stops; the curved one between
Comb. Str. 3 and 2b is where attacking on after the recovery stops paying (Û^A3* = Û^A2b*). For
n = 2 the dashed red lines are Proposition 3.7's and lie on ours.
"""),
    code("""
s2 = load_scenario("paper-fig1-set2")
for g in ["path:2", "paper-fig1", "petersen"]:
    mat = lambda_hat_matrix(g)
    res = sweep(mat, s2.attacker, s2.defender, Axis.parse("beta_a:0.395:1.1:57"), Axis.parse("beta_d:0.11:2.5:49", "--y"))
    fig = sweep_figure(res, f"{g}: game 1, set-2 players")
"""),
    md("""
## Conclusion

* The attacker's threshold is a property of column 0 alone: β^A* = max_m −λ̂_G(m,0)/m ≤ 1, equal to
  1 exactly on graphs with a bridge and below 2/λ otherwise. More edge connectivity lowers it: the
  complete graph on 6 nodes is not attacked above β^A = 1/3.
* The defender's response threshold is almost always Corollary 3.5's 2, but its equilibrium threshold
  is lower and moves with the attacker's energy: it is absent for weak attackers, and for strong ones
  it is n/(n − 1) on bridgeless graphs (restoring a spanning tree after an all-edge attack), 2 with a
  bridge. Larger networks therefore recover only at lower costs.
* Between the two thresholds, the boundary between Comb. Str. 3 and 2b is curved because the durations
  Δ^A(m) change with β^A; for n = 2 it is exactly Proposition 3.7's line.
"""),
]

large_nb = [
    md("""
# Large graphs: the exact MILP engine where enumeration cannot go

Enumeration of eq. (lam) visits all 2^|E| attack sets and stops near |E| = 22. The MILP engine
(`docs/design.md`) computes the same matrix, with witnesses, for far larger graphs. This notebook
runs it on a 5×5 grid (40 edges), the IEEE 30-bus system (41 branches, shipped as `ieee30`) and the
4-cube (32 edges), checks every witness, draws their threshold maps, and compares with small stand-in
graphs. CI runs it with these small settings; the sizes are the user's to raise.
"""),
    code(
        SETUP
        + """
import time
from resgame_milp.matrix import validate_matrix
big = {}
for g in ["grid:5x5", "ieee30", "hypercube:4"]:
    t = time.perf_counter()
    mat = lambda_hat_matrix(g, method="milp", use_cache=False)
    secs = time.perf_counter() - t
    validate_matrix(mat)  # every entry recomputed from its witness edge sets
    big[g] = mat
    print(f"{g:12s} n = {mat.network.n:3d}  |E| = {mat.size:3d}  λ = {int(mat.values[0, 0])}  exact = {mat.is_exact}  {secs:5.2f} s  (2^|E| = {2.0 ** mat.size:.1e} attack sets)")
"""
    ),
    md("""
## What the matrices look like

Column 0 (no recovery) is the number of components each attack size can force, as −λ̂. The grid and
the bus system have vertices of small degree, so a few edges already split them; the 4-cube needs
four edges before anything breaks and then loses one node per extra handful of edges.
"""),
    code("""
fig, ax = plt.subplots(figsize=(7, 4))
for g, mat in big.items():
    m = mat.size
    ax.step(np.arange(m + 1) / m, mat.values[:, 0], where="post", label=f"{g} (λ = {int(mat.values[0, 0])})")
ax.axhline(0, color="gray", lw=0.5); ax.set_xlabel("m^A / |E|"); ax.set_ylabel("λ̂_G(m^A, 0)"); ax.legend()
fig, axes = plt.subplots(1, 3, figsize=(14, 4))
for ax, (g, mat) in zip(axes, big.items()):
    v = np.where(np.tril(np.ones_like(mat.values, dtype=bool)), mat.values, np.nan)
    lim = np.nanmax(np.abs(v))
    im = ax.imshow(v, cmap="RdBu", vmin=-lim, vmax=lim, origin="upper")
    ax.set_title(f"λ̂_G of {g}"); ax.set_xlabel("m^D"); ax.set_ylabel("m^A")
    fig.colorbar(im, ax=ax, shrink=0.8)
"""),
    md("""
## Threshold maps

Game 1 with the set-2 players (κ^A = 5) on each graph; black curves are exact. The bus system has
bridges (buses 11, 13 and 26 hang on one line each), so the attacker is deterred only at β^A = 1 and
the defender recovers up to β^D = 2: one attacked bridge, answered by restoring it. The grid (λ = 2)
and the 4-cube (λ = 4) have none: β^A* = 3/5 and 15/32, and with these energies the defender never
recovers in the first game — an attack on all 40 or 32 edges is too short to be worth answering, so
below β^D = 2 its threat only makes the attacker stop at τ^D (Comb. Str. 2b).
"""),
    code("""
s2 = load_scenario("paper-fig1-set2")
for g, mat in big.items():
    res = sweep(mat, s2.attacker, s2.defender, Axis.parse("beta_a:0.395:1.1:41"), Axis.parse("beta_d:0.11:2.5:31", "--y"))
    fig = sweep_figure(res, f"{g}: game 1, set-2 players")
    rep = critical_costs(mat, s2.attacker, s2.defender)
    crit_d = "none (never recovers)" if rep.defender.critical is None else f"{rep.defender.critical:.4f}"
    print(f"{g:12s} critical β^A = {rep.attacker.critical:.4f}, critical β^D = {crit_d}")
"""),
    md("""
## Against a small stand-in

A smaller model of the same kind of network — a 3×3 grid for the 5×5 grid, the IEEE 14-bus system
for the 30-bus one, the 3-cube for the 4-cube — gives different equilibria and consensus times under
the same players. The table shows what the exact λ̂_G of the real size changes.
"""),
    code("""
from resgame_milp.compare import compare
scen = load_scenario("paper-fig1-set2")
rows = compare(["grid:3x3", "grid:5x5", "ieee14", "ieee30", "hypercube:3", "hypercube:4"], scen,
               lambda net: lambda_hat_matrix(net))
for r in rows:
    g = r.first_game
    t = "n/a" if r.consensus_time is None else f"{r.consensus_time:.3f}"
    bd = "none" if r.beta_d_critical is None else f"{r.beta_d_critical:.4f}"
    print(f"{r.spec:12s} |E| = {r.network.m:3d}  β^A* = {r.beta_a_critical:.4f}  β^D* = {bd:6s}  "
          f"game 1: {g['strategy']} (m^A = {g['m_attack']}, m^D = {g['m_recover']})  T* = {t}  attack-free = {r.consensus_time_attack_free:.3f}")
fig = compare_figure(rows, "stand-ins against the real sizes (set-2 players)")
"""),
    md("""
The IEEE 14-bus system is a faithful stand-in for the 30-bus one as far as the game goes: both have
bridges, so both have β^A* = 1 and β^D* = 2, and game 1 is the same single-bridge attack answered by
restoring it; but consensus takes more than twice as long on the larger system. The grid and cube
stand-ins mislead: on the 3×3 grid the defender restores 8 of the 12 jammed edges in game 1
(Comb. Str. 3, β^D* = 9/8), while on the 5×5 grid the attack on all 40 edges is too short to answer
(Comb. Str. 2b, no recovery at any β^D); the 3-cube has β^D* = 8/7 and the 4-cube none. The
attacker's threshold moves too (2/3 → 3/5, 7/12 → 15/32). Resilience questions about a real network
need its own exact λ̂_G.
"""),
]

hardening_nb = [
    md("""
# Network hardening: which links to protect, and consensus-optimal weights

The paper says graphs with a larger generalized edge connectivity are more resilient, but not what to
change. `resgame_milp.harden` answers "which K links should be made unjammable (or added) so that the
attacker gains least", exactly: every choice up to the graph's symmetries, each bounded from the
unprotected λ̂_G before it is evaluated (docs/theory.md, "Protected edges" and "Hardening bounds").
The objective is the λ̂ profile, maximised lexicographically with column 0 first (the attacker's best
damage for m^A = 0, 1, ...), or a scenario's consensus time T*. `resgame_milp.weights` then chooses
link weights (total |E|) that maximise the worst algebraic connectivity over the graphs the
equilibrium leaves, a semidefinite programme solved by cvxpy with Clarabel.
"""),
    code("""
%matplotlib inline
import dataclasses
import matplotlib.pyplot as plt
from resgame_milp.graphs import load_graph
from resgame_milp.harden import harden
from resgame_milp.matrix import lambda_hat_matrix
from resgame_milp.scenarios import load_scenario
from resgame_milp.simulation import simulate
from resgame_milp.weights import equilibrium_phases, optimal_weights
from resgame_milp.compare import initial_state
"""),
    md("""
## The Fig. 1 graph

Protecting K = 1 or 2 links, for the λ̂ profile and for T* under both Section V player sets.
"""),
    code("""
fig1 = load_graph("paper-fig1")
rows = []
for scen_name in ("paper-fig1-set1", "paper-fig1-set2"):
    scen = load_scenario(scen_name)
    for k in (1, 2):
        prof = harden(fig1, "protect", k, scenario=scen)
        cons = harden(fig1, "protect", k, objective="consensus", scenario=scen)
        rows.append((scen_name, k, prof, cons))
        print(f"{scen_name} K = {k}: profile-optimal protect {prof.best.links} ({prof.status}), column 0 "
              f"{prof.baseline.column0()} -> {prof.best.column0()}, T* {prof.baseline.consensus_time:.3f} -> "
              f"{prof.best.consensus_time:.3f};  T*-optimal protect {cons.best.links}: T* = {cons.best.consensus_time:.3f}")
"""),
    md("""
Protecting one link of the Fig. 1 graph cannot stop the attacker from disconnecting it with two
jammed links (column 0 keeps λ̂_G(2,0) = −1), but two protected links make every two-link attack
leave the graph connected (λ̂(2,0) = 1). The consensus time is not monotone in the protection: under
the set-1 players the best single protected link for T* is a different one from the profile's, and a
protected link can even make T* longer than no protection, because the attacker re-plans with the
links it has left (the equilibrium changes, not only the graph).

## A bus network: IEEE 14

The 14-bus system has a bridge (bus 8 hangs on bus 7), so λ = 1 and a single jammed link isolates a
bus. Protecting K links, then the set-2 players of Section V on this graph (x0 drawn as
`resgame compare` does).
"""),
    code("""
bus = load_graph("ieee14")
s2 = load_scenario("paper-fig1-set2")
x0, rule = initial_state(s2, bus, load_graph(s2.graph), 0)
bus_scen = dataclasses.replace(s2, name="set-2 players on ieee14", graph="ieee14", x0=tuple(x0))
bus_rows = {}
for k in (1, 2):
    res = harden(bus, "protect", k, scenario=bus_scen)
    bus_rows[k] = res
    print(f"K = {k}: protect {res.best.links} ({res.status}; {res.classes} classes, {res.evaluated} evaluated, "
          f"{res.pruned} excluded by bounds, {res.seconds:.1f} s)")
    print("   column 0 before", res.baseline.column0()[:10], "…")
    print("   column 0 after ", res.best.column0()[:10], "…")
    print(f"   T* {res.baseline.consensus_time:.3f} -> {res.best.consensus_time:.3f}")
"""),
    md("""
Protecting for the λ̂ profile is not protecting for consensus time. Unprotected, the set-2 attacker
jams the bridge 7–8 and the defender restores it 2.08 time units later, so T* is the attack-free
time; with the bridge protected the attacker jams the three links 6–11, 9–10, 10–11 instead (λ̂ = −2,
two buses cut off) and keeps the defender busy for 6.2 time units. The consensus objective searches
for that directly (no symmetry classes here: x0 is not symmetric):
"""),
    code("""
best_t = harden(bus, "protect", 1, objective="consensus", scenario=bus_scen)
print(f"T*-optimal protect {best_t.best.links} ({best_t.status}, {best_t.evaluated} choices): "
      f"T* {best_t.baseline.consensus_time:.3f} -> {best_t.best.consensus_time:.3f}; column 0 {best_t.best.column0()[:8]} …")
"""),
    md("""
No single protected link shortens consensus here: the unprotected equilibrium already ends within
0.001 of the attack-free time, and the best protection for T* (6–11) only keeps it there.

## Consensus-optimal weights

The weights design on the graphs each scenario's equilibrium leaves (unit weights against optimised
weights with the same total).
"""),
    code("""
def weighted(scen, mat):
    before = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon, scen.horizon)
    design = optimal_weights(mat.network, equilibrium_phases(before))
    after = simulate(mat, scen.attacker, scen.defender, scen.x0, scen.epsilon, scen.horizon, weights=design.weights)
    return before, design, after

results = {}
for scen in (load_scenario("paper-fig1-set1"), load_scenario("paper-fig1-set2"), bus_scen):
    before, design, after = weighted(scen, lambda_hat_matrix(scen.graph))
    results[scen.name] = (before, design, after)
    print(f"{scen.name}: λ2 {design.lambda2_unit:.3f} -> {design.lambda2:.3f} over {len(design.phases)} connected phases "
          f"({design.dropped} disconnected); T* {before.consensus_time:.3f} -> {after.consensus_time:.3f}; "
          f"attack-free {before.consensus_time_attack_free:.3f} -> {after.consensus_time_attack_free:.3f}")
"""),
    code("""
fig, ax = plt.subplots(1, 2, figsize=(11, 3.8))
for k, res in bus_rows.items():
    ax[0].step(range(len(res.best.column0())), res.best.column0(), where="post", label=f"protect {k}",
               linestyle="--" if k == 1 else ":", linewidth=2.5 if k == 1 else 2)
ax[0].step(range(len(res.baseline.column0())), res.baseline.column0(), where="post", color="k", label="as built", linewidth=1)
ax[0].set_xlabel("jammed links m^A"); ax[0].set_ylabel("λ̂_G(m^A, 0)"); ax[0].set_title("ieee14: column 0")
ax[0].legend()
names = list(results)
ax[1].bar([i - 0.2 for i in range(len(names))], [results[n][0].consensus_time for n in names], width=0.4, label="unit weights")
ax[1].bar([i + 0.2 for i in range(len(names))], [results[n][2].consensus_time for n in names], width=0.4, label="SDP weights")
ax[1].set_xticks(range(len(names)), [n.replace(" players on ", "\\non ") for n in names], fontsize=8)
ax[1].set_ylabel("T* under the equilibrium"); ax[1].set_title("consensus time"); ax[1].legend()
fig.tight_layout()
"""),
    md("""
On both Section V scenarios the optimised weights shorten T* (1.510 → 1.267 and 4.009 → 3.887 with
the same total weight). On ieee14 they do not: the SDP raises the worst λ₂ from 0.458 to 0.637, but
λ₂ bounds the decay of the whole disagreement vector, while T* is the first time the spread of this
particular x0 falls below ε, which depends on how x0 lies on the other eigenvectors; the attack
phase is disconnected (λ₂ = 0 whatever the weights), so it cannot be helped at all. The weights
maximise a guaranteed rate, not one run's T*; `resgame weights` prints both so that the user sees
which one moved.
"""),
]

chosen = set(sys.argv[2:])
for name, cells in [
    ("paper_section5", section5),
    ("cost_thresholds", thresholds_nb),
    ("large_graphs", large_nb),
    ("hardening", hardening_nb),
]:
    if chosen and name not in chosen:
        continue
    nb = nbformat.v4.new_notebook()
    nb.cells = cells
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(OUT)}})
    client.execute()
    nbformat.write(nb, OUT / f"{name}.ipynb")
    print("wrote", name)
