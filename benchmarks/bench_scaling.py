"""Scaling of the MILP engine: time and peak memory against |E| per graph family, log-log.

Each run is a fresh process (so its peak resident memory is its own) computing the matrix
with witnesses from a cold cache under ``--time-limit``. Families:

* ``grid``: grid:k×k, full matrix;
* ``3-regular``: random 3-regular graphs (seed 1), full matrix;
* ``leafy``: random connected sparse graphs with many leaves (``families.leafy``: a random tree
  on n nodes plus 0.3 n chords, seed n; M ≈ 1.3 n), full matrix; the same graphs are also run with the
  pendant reduction switched off (``EngineOptions(reduce=False)``), the engine as it was
  before the reduction, and the ratio is printed;
* ``hypercube``: hypercube:3..5, full matrix;
* ``K=3 ...``: the rows m^A ≤ 3 (``max_attack=3``) of grids, leafy graphs and random 3-regular
  graphs up to M ≈ 3,000.

Growth exponents are least-squares slopes of log(seconds) and log(peak MB) on log(M) over the
exact runs of a family (runs that end with bounds, by the time limit or because a partition MILP
would be too large, are shown hollow and not fitted).
Usage::

    python benchmarks/bench_scaling.py [--time-limit 120] [--plot scaling.png] [--quick]
    python benchmarks/bench_scaling.py --time-limit 60 --families leafy "K=3 leafy"  # rerun two families
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
from pathlib import Path

import numpy as np

CHILD = r"""
import json, resource, sys, time
from resgame_milp.graphs import as_network, load_graph
from resgame_milp.matrix.milp import EngineOptions, milp_matrix

spec, limit, k, reduce = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4] == "1"
sys.path.insert(0, sys.argv[5])  # benchmarks/, for families.py
if spec.startswith("leafy:"):
    from families import leafy
    net = as_network(leafy(int(spec.split(":")[1])), name=spec)
else:
    net = load_graph(spec)
t0 = time.perf_counter()
res = milp_matrix(net, time_limit=limit, options=EngineOptions(reduce=reduce),
                  max_attack=None if k == "full" else int(k))
secs = time.perf_counter() - t0
exact = bool(res.rows_exact) if k != "full" else bool(res.is_exact)
mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"m": net.m, "n": net.n, "seconds": secs, "mb": mb, "exact": exact}))
"""

FAMILIES: dict[str, list[tuple[str, str]]] = {
    "grid": [(f"grid:{k}x{k}", "full") for k in range(4, 13)],
    "3-regular": [(f"random-regular:3:{n}:1", "full") for n in (20, 40, 60, 80, 120, 160, 200)],
    "leafy": [(f"leafy:{n}", "full") for n in (50, 100, 150, 200, 300, 400)],
    "hypercube": [(f"hypercube:{d}", "full") for d in (3, 4, 5)],
    "K=3 grid": [(s, "3") for s in ("grid:10x10", "grid:20x20", "grid:30x30", "grid:40x40")],
    "K=3 leafy": [(f"leafy:{n}", "3") for n in (500, 1000, 2300)],
    "K=3 3-regular": [(f"random-regular:3:{n}:1", "3") for n in (200, 600, 2000)],
}
QUICK: dict[str, list[tuple[str, str]]] = {
    "grid": [(f"grid:{k}x{k}", "full") for k in (4, 5, 6)],
    "leafy": [(f"leafy:{n}", "full") for n in (50, 100)],
    "K=3 grid": [("grid:10x10", "3"), ("grid:20x20", "3")],
}


def run(spec: str, limit: float, k: str, reduce: bool = True) -> dict:
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            CHILD,
            spec,
            str(limit),
            k,
            "1" if reduce else "0",
            str(Path(__file__).resolve().parent),
        ],
        capture_output=True,
        text=True,
        timeout=limit * 3 + 300,
    )
    if out.returncode != 0:
        return {"error": out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"}
    return json.loads(out.stdout.strip().splitlines()[-1])


def slope(xs: list[float], ys: list[float]) -> float | None:
    if len(xs) < 2:
        return None
    return float(np.polyfit(np.log(xs), np.log(ys), 1)[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time-limit", type=float, default=120.0)
    ap.add_argument("--plot", default="docs/images/scaling.png")
    ap.add_argument("--json", default="benchmarks/scaling.json")
    ap.add_argument("--quick", action="store_true", help="a few small sizes only")
    ap.add_argument("--from-json", help="redo the fits and the plot from a saved --json file, without running")
    ap.add_argument(
        "--families",
        nargs="+",
        choices=list(FAMILIES),
        help="run these families only and replace their rows in the --json file (the others are kept)",
    )
    args = ap.parse_args()
    families = QUICK if args.quick else FAMILIES
    if args.families:
        families = {f: FAMILIES[f] for f in args.families}
    print(f"# {platform.machine()}, Python {platform.python_version()}, time limit {args.time_limit:g} s per run")
    print(
        f"{'family':<14} {'graph':<24} {'rows':>5} {'n':>5} {'M':>5} {'seconds':>9} {'peak MB':>8} {'exact':>6}  note"
    )
    rows: list[dict] = []
    if args.from_json:  # refit and replot saved runs
        rows = json.loads(Path(args.from_json).read_text())
        families = {r["family"]: [] for r in rows}
        for r in rows:
            print(
                f"{r['family']:<14} {r['spec']:<24} {r['rows']:>5} {r['n']:>5} {r['m']:>5} {r['seconds']:>9.2f} "
                f"{r['mb']:>8.0f} {'yes' if r['exact'] else 'no':>6}"
            )
    for fam, runs in families.items():
        for spec, k in runs:
            r = run(spec, args.time_limit, k)
            note = ""
            if "error" in r:
                print(f"{fam:<14} {spec:<24} {k:>5} {'':>5} {'':>5} {'':>9} {'':>8} {'':>6}  {r['error']}")
                continue
            if fam == "leafy":  # same run, the engine without the pendant reduction
                base = run(spec, args.time_limit, k, reduce=False)
                if "error" not in base:
                    r["seconds_no_reduce"] = base["seconds"]
                    r["exact_no_reduce"] = base["exact"]
                    if base["exact"] and r["exact"]:
                        note = f"without reduction {base['seconds']:.1f} s, ratio {base['seconds'] / r['seconds']:.1f}"
                    else:  # a ratio of two stopped runs says nothing
                        note = f"without reduction {base['seconds']:.1f} s, {'exact' if base['exact'] else 'not exact'}"
            r.update(family=fam, spec=spec, rows=k)
            rows.append(r)
            print(
                f"{fam:<14} {spec:<24} {k:>5} {r['n']:>5} {r['m']:>5} {r['seconds']:>9.2f} {r['mb']:>8.0f} "
                f"{'yes' if r['exact'] else 'no':>6}  {note}",
                flush=True,
            )
    print("\nfitted growth exponents over exact runs (seconds ~ M^a, peak MB ~ M^b):")
    for fam in families:
        ex = [r for r in rows if r["family"] == fam and r["exact"]]
        a = slope([r["m"] for r in ex], [r["seconds"] for r in ex])
        b = slope([r["m"] for r in ex], [r["mb"] for r in ex])
        fa = "n/a" if a is None else f"{a:.2f}"
        fb = "n/a" if b is None else f"{b:.2f}"
        print(f"  {fam:<14} a = {fa:>5}  b = {fb:>5}  ({len(ex)} exact runs)")
    if args.families and Path(args.json).exists():  # keep the other families' saved rows
        kept = [r for r in json.loads(Path(args.json).read_text()) if r["family"] not in families]
        rows = kept + rows
        families = {f: [] for f in FAMILIES if any(r["family"] == f for r in rows)}  # the usual order
    if not args.from_json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.ticker import NullFormatter
    except ImportError:
        print("matplotlib not installed: no plot (pip install -e '.[plot]')")
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    markers = dict(zip(families, "osD^v<>p", strict=False))
    for fam in families:
        fr = [r for r in rows if r["family"] == fam]
        for ax, key in zip(axes, ("seconds", "mb"), strict=True):
            ex = [r for r in fr if r["exact"]]
            cut = [r for r in fr if not r["exact"]]
            (line,) = ax.plot([r["m"] for r in ex], [r[key] for r in ex], marker=markers[fam], label=fam)
            if cut:
                ax.plot(
                    [r["m"] for r in cut],
                    [r[key] for r in cut],
                    marker=markers[fam],
                    linestyle="none",
                    markerfacecolor="none",
                    color=line.get_color(),
                )
    for ax, label in zip(axes, ("seconds", "peak resident memory (MB)"), strict=True):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("|E| = M")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.xaxis.set_minor_formatter(NullFormatter())  # the minor labels overlap on a log axis
        ax.yaxis.set_minor_formatter(NullFormatter())
    axes[0].axhline(args.time_limit, color="grey", linestyle=":", linewidth=1)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="lower center",
        ncol=4,
        fontsize=8,
        title="family (filled: exact; hollow: not exact, by the time limit or bounds only)",
        title_fontsize=8,
    )
    fig.suptitle("λ̂_G by the MILP engine: full matrices, and rows m^A ≤ 3 (K=3) for large graphs")
    fig.tight_layout(rect=(0, 0.14, 1, 1))
    fig.savefig(args.plot, dpi=110)
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
