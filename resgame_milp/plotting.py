"""Figures like the paper's Figs. 3–10: states with attack/recovery intervals shaded, and the
players' energies, strategies and λ̂ against time. Needs the ``plot`` extra (matplotlib)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError
from .simulation import SimulationResult


def _energy_curves(sim: SimulationResult) -> tuple[list[float], list[float], list[float]]:
    """Remaining energy κ^p + ρ^p t − spent(t) of both players at every breakpoint."""
    a, d = sim.attacker, sim.defender
    ts: list[float] = []
    ea: list[float] = []
    ed: list[float] = []
    spent_a = spent_d = 0.0
    for g in sim.games:
        r = g.result
        pts = sorted({g.start, g.attack_start, g.recover_start, g.recover_end, g.attack_end, g.end})
        for t in pts:
            sa = (
                spent_a + a.beta * r.m_attack * max(0.0, min(t, g.attack_end) - g.attack_start)
                if r.m_attack
                else spent_a
            )
            sd = (
                spent_d + d.beta * r.m_recover * max(0.0, min(t, g.recover_end) - g.recover_start)
                if r.m_recover
                else spent_d
            )
            ts.append(t)
            ea.append(a.kappa + a.rho * t - sa)
            ed.append(d.kappa + d.rho * t - sd)
        spent_a += a.beta * r.m_attack * r.attack_duration
        spent_d += d.beta * r.m_recover * r.recover_duration
    return ts, ea, ed


def plot_simulation(sim: SimulationResult, path: str | Path, title: str = "", t_max: float | None = None) -> Path:
    """Write :func:`simulation_figure` (format by suffix); the file appears only once complete."""
    return save_figure(simulation_figure(sim, title, t_max), path)


def _pyplot():  # noqa: ANN202 - matplotlib.pyplot
    """pyplot, with a non-interactive backend unless one was chosen already (notebooks)."""
    import matplotlib

    if "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


#: Up to this many agents each state gets its own line and legend entry; above, the figure
#: shows the band between the largest and smallest state and SAMPLED_AGENTS of the states.
LEGEND_AGENTS = 12
SAMPLED_AGENTS = 20


def simulation_figure(sim: SimulationResult, title: str = "", t_max: float | None = None):  # noqa: ANN201
    """States with attack (red) and recovery (green) intervals, energies, strategies and λ̂
    against time: the paper's Figs. 3–8."""
    plt = _pyplot()
    t_end = t_max if t_max is not None else sim.simulated_until
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True, height_ratios=[3, 1.4, 1.4, 1.4])
    ax = axes[0]
    keep = sim.times <= t_end + 1e-12
    n = sim.states.shape[1]
    if n <= LEGEND_AGENTS:
        # named by the graph's own node names: x1..x4 on the paper's Fig. 1 graph (nodes 1..n),
        # else in brackets (x[0] of path:4 is node 0, not the initial state x0; x[bus A] in a file)
        labels = sim.matrix.network.labels
        paper_style = [str(x) for x in labels] == [str(i) for i in range(1, n + 1)]
        for i, name in enumerate(labels):
            tag = f"x{name}" if paper_style else f"x[{name}]"
            ax.plot(sim.times[keep], sim.states[keep, i], lw=1.2, label=tag)
    else:  # one line per agent would be an unreadable legend: the envelope, and a sample faintly
        tk, xs = sim.times[keep], sim.states[keep]
        ax.fill_between(tk, xs.min(axis=1), xs.max(axis=1), color="tab:blue", alpha=0.15, lw=0)
        ax.plot(tk, xs.max(axis=1), color="tab:blue", lw=1.2, label=f"max and min over the {n} agents")
        ax.plot(tk, xs.min(axis=1), color="tab:blue", lw=1.2)
        for i in np.linspace(0, n - 1, SAMPLED_AGENTS).round().astype(int):
            ax.plot(tk, xs[:, i], color="gray", lw=0.5, alpha=0.6)
        ax.plot([], [], color="gray", lw=0.5, label=f"{SAMPLED_AGENTS} of the agents")
    for g in sim.games:
        if g.start > t_end:
            break
        if g.result.m_attack:
            ax.axvspan(g.attack_start, g.attack_end, color="red", alpha=0.12, lw=0)
        if g.result.m_recover:
            ax.axvspan(g.recover_start, g.recover_end, color="green", alpha=0.25, lw=0)
    if sim.consensus_time is not None:
        ax.axvline(sim.consensus_time, color="k", ls="--", lw=0.8, label=f"T* = {sim.consensus_time:.3f}")
    ax.set_ylabel("states x_i")
    ax.legend(loc="upper right", fontsize=7, ncol=3)
    key = "states (red: attack intervals, green: recovery intervals)"
    # the legend of the shading on its own line: scenario descriptions can be long
    ax.set_title(f"{title}\n{key}" if title else key[0].upper() + key[1:], fontsize=10)
    ts, ea, ed = _energy_curves(sim)
    axes[1].plot(ts, ea, color="red", label="attacker")
    axes[1].plot(ts, ed, color="green", label="defender")
    axes[1].set_ylabel("remaining energy")
    axes[1].legend(fontsize=7)
    # each game's choice holds until the next game starts; the last one until the end of the
    # run (without that end point a single game would draw nothing)
    starts = [g.start for g in sim.games] + [max(sim.simulated_until, t_end)]
    m_a = [g.result.m_attack for g in sim.games]
    m_d = [g.result.m_recover for g in sim.games]
    if m_a:
        axes[2].step(starts, [*m_a, m_a[-1]], where="post", color="red", label="m^A")
        axes[2].step(starts, [*m_d, m_d[-1]], where="post", color="green", label="m^D")
        axes[2].set_ylim(-0.5, max(max(m_a), max(m_d), 1) + 0.8)
    for g in sim.games:
        if g.start <= t_end:
            axes[2].annotate(
                g.result.strategy, (g.start, g.result.m_attack), fontsize=6, xytext=(1, 2), textcoords="offset points"
            )
    axes[2].set_ylabel("edges (strategy)")
    axes[2].legend(fontsize=7)
    lt: list[float] = []
    lv: list[float] = []
    lam0 = int(sim.matrix.lower[0, 0])
    for g in sim.games:
        segs = [(g.start, lam0)]
        if g.result.m_attack:
            segs += [(g.attack_start, g.lambda_hat_attacked)]
            if g.result.m_recover:
                segs += [(g.recover_start, g.lambda_hat_recovered), (g.recover_end, g.lambda_hat_attacked)]
        for t, v in segs:
            lt.append(t)
            lv.append(v)
    lt.append(sim.simulated_until)
    lv.append(lv[-1] if lv else lam0)
    axes[3].step(lt, lv, where="post", color="purple")
    axes[3].axhline(0, color="gray", lw=0.5)
    axes[3].set_ylabel("λ̂ of current graph")
    axes[3].set_xlabel("time t")
    axes[3].set_xlim(0, t_end)
    fig.tight_layout()
    return fig


#: Figure formats by file suffix (matplotlib writes each natively).
FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}


def figure_format(path: str | Path, option: str = "--plot") -> str:
    """The format a plot path names by its suffix; other suffixes are input errors."""
    fmt = FORMATS.get(Path(path).suffix.lower())
    if fmt is None:
        raise InputError(f"{option} must end in .png, .pdf or .svg, got {str(path)!r}")
    return fmt


def save_figure(fig, path: str | Path) -> Path:  # noqa: ANN001 - a matplotlib Figure
    """Write ``fig`` in the format its suffix names; the file appears only once complete."""
    from .output import write_atomic

    plt = _pyplot()
    fmt = figure_format(path)
    try:
        return write_atomic(Path(path), lambda tmp: fig.savefig(tmp, dpi=110, format=fmt), "--plot")
    finally:
        plt.close(fig)


#: Colours of the four combined strategies (shaded by m^A, m^D within one strategy).
STRATEGY_COLOURS = {"1": "#bdbdbd", "2a": "#e9c46a", "2b": "#f4a261", "3": "#2a9d8f", "other": "#9c6ade"}
_MARKERS = {"1": "x", "2a": "^", "2b": "o", "3": "s", "other": "D"}


def _shade(hex_colour: str, k: int, n: int):  # noqa: ANN202 - an RGB tuple
    """The k-th of n shades of one colour, light to dark."""
    import matplotlib.colors as mcolors

    rgb = mcolors.to_rgb(hex_colour)
    if n <= 1:
        return rgb
    f = 0.6 + 0.6 * k / (n - 1)  # < 1 lighter, > 1 darker
    if f <= 1:
        return tuple(1 - (1 - c) * f for c in rgb)
    return tuple(c * (2 - f) for c in rgb)


def _label_colours(labels: list[tuple[int, int, int]]) -> dict[tuple[int, int, int], Any]:
    from .game.vectorized import STRATEGIES

    out: dict[tuple[int, int, int], Any] = {}
    for code in sorted({lab[0] for lab in labels}):
        same = sorted(lab for lab in labels if lab[0] == code)
        for k, lab in enumerate(same):
            out[lab] = (1.0, 1.0, 1.0) if code < 0 else _shade(STRATEGY_COLOURS[STRATEGIES[code]], k, len(same))
    return out


def _label_text(lab: tuple[int, int, int]) -> str:
    from .game.vectorized import STRATEGIES

    c, ma, md = lab
    if c < 0:
        return "invalid parameters"
    s = STRATEGIES[c]
    if s == "1":
        return "Comb. Str. 1 (no attack)"
    return f"Comb. Str. {s}: m^A = {ma}" + (f", m^D = {md}" if md else "")


def plot_sweep(res: Any, path: str | Path, title: str = "") -> Path:
    """Write :func:`sweep_figure` (format by suffix)."""
    return save_figure(sweep_figure(res, title), path)


def sweep_figure(res: Any, title: str = ""):  # noqa: ANN201 - a matplotlib Figure
    """A strategy map like the paper's Figs. 2, 9 and 10.

    2-D: cells coloured by combined strategy (shades for m^A, m^D), markers on a coarse lattice
    as in Figs. 9–10, the exact boundary polylines in black, Corollaries 3.5/3.6's lines where an
    axis is β^D or β^A, and for n = 2 Proposition 3.7's regions (dashed red). 1-D: the regions
    along the axis with the exact breakpoints, and both players' utilities.
    """
    plt = _pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from .game.vectorized import STRATEGIES

    labels = res.labels()
    flat = [tuple(int(v) for v in lab) for lab in labels.reshape(-1, 3)]
    uniq = sorted(set(flat))
    colours = _label_colours(uniq)
    index = {lab: k for k, lab in enumerate(uniq)}
    img = np.array([index[lab] for lab in flat]).reshape(labels.shape[:2])
    cmap = ListedColormap([colours[lab] for lab in uniq])
    xs = res.x.values
    from .game.params import SYMBOLS

    if res.y is None:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True, height_ratios=[1, 2])
        ax.pcolormesh(
            xs, [0, 1], np.vstack([img[0], img[0]]), cmap=cmap, vmin=-0.5, vmax=len(uniq) - 0.5, shading="nearest"
        )
        for bp in res.breakpoints[1:]:
            ax.axvline(bp.lo, color="k", lw=1)
            ax2.axvline(bp.lo, color="k", lw=0.6, ls=":")
        ax.set_yticks([])
        ok = res.valid.reshape(res.shape)[0]
        ua = np.where(ok, res.result.utility_attacker, np.nan)
        ud = np.where(ok, res.result.utility_defender, np.nan)
        ax2.plot(xs, ua, color="red", label="U^A (attacker)")
        ax2.plot(xs, ud, color="green", label="U^D (defender)")
        ax2.axhline(0, color="gray", lw=0.5)
        ax2.set_xlabel(SYMBOLS[res.x.name])
        ax2.set_ylabel("utility")
        ax2.legend(fontsize=7)
        handles = [Patch(color=colours[lab], label=_label_text(lab)) for lab in uniq]
        ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        ax.set_title(title or "Equilibrium along one parameter (black: exact breakpoints)")
        fig.tight_layout()
        return fig
    ys = res.y.values
    fig, ax = plt.subplots(figsize=(9, 6))
    ax.pcolormesh(xs, ys, img, cmap=cmap, vmin=-0.5, vmax=len(uniq) - 0.5, shading="nearest")
    # markers on a coarse lattice, as in Figs. 9 and 10
    step_x = max(1, xs.size // 16)
    step_y = max(1, ys.size // 16)
    for j in range(0, ys.size, step_y):
        for i in range(0, xs.size, step_x):
            c = int(labels[j, i, 0])
            if c >= 0:
                ax.plot(xs[i], ys[j], _MARKERS[STRATEGIES[c]], ms=4, mfc="none", mec="k", mew=0.5, alpha=0.6)
    for b in res.boundaries:
        px, py = zip(*b.points, strict=True)
        ax.plot(px, py, color="k", lw=1.3)
    extra = []
    for axis, setter in ((res.x, ax.axvline), (res.y, ax.axhline)):
        if axis.name == "beta_a" and axis.values.min() <= 1 <= axis.values.max():
            setter(1.0, color="k", ls=":", lw=1)
            extra.append(plt.Line2D([], [], color="k", ls=":", label="Corollary 3.6: β^A = 1"))
        if axis.name == "beta_d" and axis.values.min() <= 2 <= axis.values.max():
            setter(2.0, color="k", ls="-.", lw=1)
            extra.append(plt.Line2D([], [], color="k", ls="-.", label="Corollary 3.5: β^D = 2"))
    if res.proposition_37_lines is not None:
        drawn = False
        for fn in res.proposition_37_lines.values():
            f = np.asarray(fn, dtype=float).reshape(res.shape)
            if np.isfinite(f).any() and np.nanmin(f) < 0 < np.nanmax(f):
                ax.contour(xs, ys, f, levels=[0.0], colors="red", linestyles="--", linewidths=1.2)
                drawn = True
        if drawn:
            extra.append(plt.Line2D([], [], color="red", ls="--", label="Proposition 3.7 (n = 2)"))
    ax.set_xlabel(SYMBOLS[res.x.name])
    ax.set_ylabel(SYMBOLS[res.y.name])
    handles = [Patch(color=colours[lab], label=_label_text(lab)) for lab in uniq]
    handles.append(plt.Line2D([], [], color="k", lw=1.3, label="exact boundaries"))
    ax.legend(handles=handles + extra, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(title or "Optimal combined strategy (Theorem 3.3)")
    fig.tight_layout()
    return fig


def plot_compare(results: list[Any], path: str | Path, title: str = "") -> Path:
    """Write :func:`compare_figure` (format by suffix)."""
    return save_figure(compare_figure(results, title), path)


def compare_figure(results: list[Any], title: str = ""):  # noqa: ANN201 - a matplotlib Figure
    """Topologies side by side: column-0 profile, consensus times, critical costs."""
    plt = _pyplot()

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    ax = axes[0]
    for r in results:
        m = r.network.m  # a truncated column (rows 0..K) stops at K/|E|
        rows = "" if r.max_attack is None else f", rows ≤ {r.max_attack}"
        ax.step(np.arange(len(r.column0)) / max(m, 1), r.column0, where="post", label=f"{r.spec} (λ = {r.lam}{rows})")
    ax.axhline(0, color="gray", lw=0.5)
    ax.set_xlabel("attacked fraction m^A / |E|")
    ax.set_ylabel("λ̂_G(m^A, 0)")
    ax.set_title("Column 0: how far each attack size goes")
    ax.legend(fontsize=7)
    ax = axes[1]
    k = np.arange(len(results))
    t = [r.consensus_time if r.consensus_time is not None else np.nan for r in results]
    ax.bar(k - 0.2, t, width=0.4, color="#e76f51", label="T* under the equilibrium")
    ax.bar(k + 0.2, [r.consensus_time_attack_free for r in results], width=0.4, color="#2a9d8f", label="attack-free")
    ax.set_xticks(k, [r.spec for r in results], rotation=45, ha="right", fontsize=7)
    ax.set_ylabel("consensus time")
    ax.set_title("Consensus time")
    ax.legend(fontsize=7)
    ax = axes[2]
    ba = [r.beta_a_critical if r.beta_a_critical is not None else np.nan for r in results]
    bd = [r.beta_d_critical if r.beta_d_critical is not None else np.nan for r in results]
    br = [r.beta_d_response if r.beta_d_response is not None else np.nan for r in results]
    ax.plot(k, ba, "o", color="red", label="critical β^A")
    ax.plot(k, bd, "s", color="green", label="critical β^D (equilibrium)")
    ax.plot(k, br, "_", color="green", ms=14, mew=2, label="β^D above which no recovery pays")
    ax.axhline(1, color="red", ls=":", lw=1, label="Corollary 3.6 (1)")
    ax.axhline(2, color="green", ls=":", lw=1, label="Corollary 3.5 (2)")
    ax.set_xticks(k, [r.spec for r in results], rotation=45, ha="right", fontsize=7)
    ax.set_title("Critical unit costs (game 1)")
    ax.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


#: The graph is drawn beside the heatmap up to this many nodes.
DRAW_MAX_NODES = 60


def plot_matrix(mat: Any, path: str | Path, entry: tuple[int, int] | None = None) -> Path:
    """Write :func:`matrix_figure` (format by suffix)."""
    return save_figure(matrix_figure(mat, entry), path)


def matrix_figure(mat: Any, entry: tuple[int, int] | None = None):  # noqa: ANN201 - a matplotlib Figure
    """λ̂_G as a heatmap and, for graphs of at most DRAW_MAX_NODES nodes, the graph with one
    entry's witness attack (red, dashed) and recovery (green).

    The colour map diverges at 0: red entries leave the graph disconnected (λ̂ = −(components −
    1)), blue ones connected (λ̂ = edge connectivity). Entries that are only bounded are hatched
    and coloured by the middle of their bounds; black steps are the level boundaries
    d = D_t(a) + ½ between λ̂ ≤ t and λ̂ > t (docs/theory.md, F6).
    """
    plt = _pyplot()
    from matplotlib.colors import TwoSlopeNorm

    from .matrix.result import OPTIMAL
    from .matrix.summary import staircase_bounds

    net = mat.network
    rows = mat.rows
    draw = net.n <= DRAW_MAX_NODES
    fig, axes = plt.subplots(1, 2 if draw else 1, figsize=(13 if draw else 7, 5.8), squeeze=False)
    ax = axes[0][0]
    tri = np.tril(np.ones((rows, rows), dtype=bool))
    mid = np.where(tri, 0.5 * (mat.lower + mat.upper), np.nan).astype(float)
    lam = int(mat.lower[0, 0])
    norm = TwoSlopeNorm(vmin=min(-1.0, float(np.nanmin(mid))), vcenter=0.0, vmax=max(1.0, float(np.nanmax(mid))))
    im = ax.imshow(mid, cmap="RdBu", norm=norm, origin="upper", interpolation="nearest", aspect="auto")
    bounded = tri & (mat.status != OPTIMAL)
    from matplotlib.patches import Rectangle
    from matplotlib.ticker import MaxNLocator

    for row in range(rows):  # one hatched rectangle per run of bounded cells in a row
        cols = np.flatnonzero(bounded[row])
        if not cols.size:
            continue
        breaks = np.flatnonzero(np.diff(cols) > 1)
        for start, stop in zip(np.r_[0, breaks + 1], np.r_[breaks, cols.size - 1], strict=True):
            x0, x1 = cols[start] - 0.5, cols[stop] + 0.5
            ax.add_patch(Rectangle((x0, row - 0.5), x1 - x0, 1.0, fill=False, hatch="////", lw=0, edgecolor="k"))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    a = np.arange(rows)
    for t in range(lam):
        lo_t, hi_t = staircase_bounds(mat, t)  # D_t(a) + 1, where known
        xs: list[float] = []
        ys: list[float] = []
        for row in a:
            if lo_t[row] != hi_t[row]:  # not known here: break the line
                xs.append(np.nan)
                ys.append(np.nan)
                continue
            x = lo_t[row] - 0.5  # between column D_t(a) and D_t(a) + 1
            xs += [x, x]
            ys += [row - 0.5, row + 0.5]
        ax.plot(xs, ys, color="k", lw=0.9)
    cb = fig.colorbar(im, ax=ax, shrink=0.85)
    # λ̂ is an integer: integer ticks on each side of 0 (the two-slope norm would place 0.5 steps)
    from matplotlib.ticker import MaxNLocator

    sides = [MaxNLocator(nbins=5, integer=True).tick_values(lo, hi) for lo, hi in ((norm.vmin, 0), (0, norm.vmax))]
    cb.set_ticks([t for t in np.unique(np.concatenate(sides)) if norm.vmin <= t <= norm.vmax])
    cb.set_label("λ̂_G(m^A, m^D)  (< 0: disconnected, > 0: connected)")
    ax.set_xlabel("m^D (restored)")
    ax.set_ylabel("m^A (attacked)")
    trunc = "" if mat.is_complete else f", rows ≤ {mat.max_attack}"
    if mat.protected:
        trunc += f", {len(mat.protected)} protected"
    hatch = "; hatched: bounds only" if bounded.any() else ""
    ax.set_title(f"λ̂_G of {net.name} (n = {net.n}, |E| = {net.m}, λ = {lam}{trunc}){hatch}", fontsize=9)
    if draw:
        _draw_witness(axes[0][1], mat, entry if entry is not None else (min(lam, mat.max_attack), 0))
    fig.tight_layout()
    return fig


def _draw_witness(ax: Any, mat: Any, entry: tuple[int, int]) -> None:
    import networkx as nx

    net = mat.network
    a, d = entry
    g = net.to_networkx()
    pos = nx.kamada_kawai_layout(g) if net.n > 1 else {0: (0.0, 0.0)}
    w = mat.witness(a, d)
    attacked, restored = (set(w[0]), set(w[1])) if w is not None else (set(), set())
    kept = [net.edges[e] for e in range(net.m) if e not in attacked]
    gone = [net.edges[e] for e in sorted(attacked - restored)]
    back = [net.edges[e] for e in sorted(restored)]
    nx.draw_networkx_nodes(g, pos, ax=ax, node_size=120 if net.n > 20 else 300, node_color="#dddddd", edgecolors="k")
    if net.n <= 30:
        nx.draw_networkx_labels(g, pos, labels={i: str(net.labels[i]) for i in range(net.n)}, ax=ax, font_size=7)
    nx.draw_networkx_edges(g, pos, edgelist=kept, ax=ax, edge_color="#555555", width=1.0)
    nx.draw_networkx_edges(g, pos, edgelist=gone, ax=ax, edge_color="red", style="dashed", width=1.6)
    nx.draw_networkx_edges(g, pos, edgelist=back, ax=ax, edge_color="green", width=2.6)
    shielded = [net.edges[e] for e in mat.protected]  # never attacked: drawn over the kept edges
    nx.draw_networkx_edges(g, pos, edgelist=shielded, ax=ax, edge_color="#1f4e9c", width=3.2)
    if w is None:
        what = "not exact: no witness"
    else:
        what = f"λ̂ = {int(mat.lower[a, d])}: {len(attacked)} attacked (red dashed), {len(restored)} restored (green)"
    if shielded:
        what += f", {len(shielded)} protected (blue)"
    ax.set_title(f"entry (m^A, m^D) = ({a}, {d}): {what}", fontsize=9)
    ax.axis("off")
