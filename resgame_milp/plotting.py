"""Figures like the paper's Figs. 3–10: states with attack/recovery intervals shaded, and the
players' energies, strategies and λ̂ against time. Needs the ``plot`` extra (matplotlib)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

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
    """Write a 4-panel PNG; the file appears only once complete (atomic rename)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    t_end = t_max if t_max is not None else sim.simulated_until
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True, height_ratios=[3, 1.4, 1.4, 1.4])
    ax = axes[0]
    keep = sim.times <= t_end + 1e-12
    for i in range(sim.states.shape[1]):
        ax.plot(sim.times[keep], sim.states[keep, i], lw=1.2, label=f"x{i + 1}")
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
    ax.set_title(title or "States (red: attack intervals, green: recovery intervals)")
    ts, ea, ed = _energy_curves(sim)
    axes[1].plot(ts, ea, color="red", label="attacker")
    axes[1].plot(ts, ed, color="green", label="defender")
    axes[1].set_ylabel("remaining energy")
    axes[1].legend(fontsize=7)
    starts = [g.start for g in sim.games]
    axes[2].step(starts, [g.result.m_attack for g in sim.games], where="post", color="red", label="m^A")
    axes[2].step(starts, [g.result.m_recover for g in sim.games], where="post", color="green", label="m^D")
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
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
