"""Truncated matrices (rows m^A ≤ K) of large sparse networks, against an earlier engine in the same run.

The families are the sparse shapes of real networks, about 3,000 links each, generated here with
fixed seeds (networkx):

* ``cycle+chords``: a 2,000-node cycle with 1,000 random chords (λ = 2, long degree-2 chains);
* ``watts-strogatz``: connected small world, 1,500 nodes, 4 neighbours, p = 0.1 (λ = 2);
* ``watts-strogatz-6``: 1,000 nodes, 6 neighbours, p = 0.1, seed 3 (λ = 3 with a single node of
  degree 3: the top level's bound α(f + 1) ≥ f + 2 of docs/theory.md settles it at K = 4);
* ``cubic-pair``: two random cubic graphs of 1,000 nodes joined by two edges (λ = 2, one
  nontrivial 2-edge cut; column 0 needs the small-cut floors of docs/theory.md);
* ``quartic-pair``: random 4-regular graphs of 700 and 800 nodes joined by two edges (λ = 2, no
  3-edge cut: the top level's pair rule settles α_1(3) ≥ 5);
* ``barabasi-albert``: preferential attachment, 1,500 nodes, 2 links per node (λ = 2, hubs);
* ``hexagonal``: the 30×30 hexagonal lattice (λ = 2, degree 2 on the rim);
* ``gnm-giant``: the giant component of G(2400, 3200) (λ = 1, leaves and chains);
* ``tree+chords``: a random tree on 2,000 nodes plus 1,000 chords (λ = 1);
* ``delaunay-mst+``: a Euclidean minimum spanning tree of 1,500 random points plus the 700
  shortest other Delaunay edges (a power-grid-like planar graph, λ = 1);
* ``grid:40x40`` and ``random-regular:3:600:1``, named graphs.

Each case runs in a fresh process (time and peak resident memory of that process), once with this
checkout and once with the baseline: ``--baseline REV`` checks that git revision out into a
temporary worktree and runs it from there (default: 4100c3c, the engine before the chain
runs, the bidirectional path search and the removed-edge connectivity check). The ratio is
baseline seconds / current seconds; a run that stops at the time limit counts at the limit and its
bounded entries are reported.

``--deadlines`` runs the largest graphs the size guards accept instead (:data:`DEADLINE_CASES`
and :data:`DEADLINE_PAIRS`, each with its own K), to see how far past ``--time-limit`` a run
goes: the "over" column is the child's wall time (graph building and output included) minus the
limit. Usage::

    python benchmarks/bench_large.py [--k 4] [--time-limit 120] [--baseline REV | --no-baseline]
    python benchmarks/bench_large.py --deadlines --time-limit 10 --baseline f569784
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]

#: Run inside the child: the CLI's JSON document, plus the child's own peak memory.
CHILD = r"""
import contextlib, io, json, resource, sys, time
sys.path.insert(0, sys.argv[1])
from resgame_milp.cli import main
out = io.StringIO()
t = time.perf_counter()
with contextlib.redirect_stdout(out):
    code = main(sys.argv[2:])
wall = time.perf_counter() - t
doc = json.loads(out.getvalue())
status = [s for row in doc["status"] for s in row if s]
print(json.dumps({"code": code, "seconds": wall, "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "open": sum(s != "optimal" for s in status), "m": len(doc["edges"])}))
"""


#: Named graphs near the size guards (graphs.MAX_NODES, MAX_EDGES), with the K each is asked for.
DEADLINE_CASES = {
    "random-regular:4:20000:1": 4,
    "random-regular:3:30000:1": 4,
    "random-regular:4:50000:1": 3,
    "hypercube:13": 3,
    "complete:447": 3,
    "grid:150x150": 4,
    "cycle:40000": 4,
    # the full matrix (K = M): long integer masters, the case of HiGHS's MIP clock (aae4f99)
    "hypercube:5": 80,
}

#: Built graphs near the node guard (two random d-regular graphs of n nodes joined by two edges:
#: λ = 2 with minimum degree d, the case of column 0's first cut, the merged hull partitions and
#: λ by cut labels; 8b7f759), with their K.
DEADLINE_PAIRS = {"cubic-pair-24000": (3, 24000, 4), "quartic-pair-24000": (4, 24000, 4)}


def _write(folder: Path, name: str, g: Any) -> str:
    """The edge list of ``g`` (nodes renumbered 0..n − 1) as ``folder/name.txt``; its path."""
    import networkx as nx

    g = nx.convert_node_labels_to_integers(g)
    path = folder / f"{name}.txt"
    path.write_text("".join(f"{u} {v}\n" for u, v in g.edges()))
    return str(path)


def _regular_pair(d: int, n1: int, n2: int) -> Any:
    """Random d-regular graphs of n1 and n2 nodes (seeds 1 and 2) joined by two disjoint edges."""
    import networkx as nx

    g = nx.disjoint_union(nx.random_regular_graph(d, n1, seed=1), nx.random_regular_graph(d, n2, seed=2))
    g.add_edges_from([(0, n1), (1, n1 + 1)])
    return g


def make_deadline_graphs(folder: Path) -> dict[str, str]:
    return {name: _write(folder, name, _regular_pair(d, n, n)) for name, (d, n, _) in DEADLINE_PAIRS.items()}


def make_graphs(folder: Path) -> dict[str, str]:
    import networkx as nx
    import numpy as np
    from scipy.spatial import Delaunay

    def write(name: str, g: nx.Graph) -> str:
        return _write(folder, name, g)

    rng = np.random.default_rng(7)
    out: dict[str, str] = {}
    g = nx.cycle_graph(2000)
    while g.number_of_edges() < 3000:
        a, b = (int(x) for x in rng.choice(2000, 2, replace=False))
        g.add_edge(a, b)
    out["cycle+chords"] = write("cycle_chords", g)
    out["watts-strogatz"] = write("ws", nx.connected_watts_strogatz_graph(1500, 4, 0.1, seed=5))
    out["watts-strogatz-6"] = write("ws6", nx.connected_watts_strogatz_graph(1000, 6, 0.1, seed=3))
    out["cubic-pair"] = write("cubic-pair", _regular_pair(3, 1000, 1000))
    out["quartic-pair"] = write("quartic-pair", _regular_pair(4, 700, 800))
    out["barabasi-albert"] = write("ba", nx.barabasi_albert_graph(1500, 2, seed=1))
    out["hexagonal"] = write("hex", nx.hexagonal_lattice_graph(30, 30))
    g = nx.gnm_random_graph(2400, 3200, seed=7)
    out["gnm-giant"] = write("gnm", g.subgraph(max(nx.connected_components(g), key=len)).copy())
    t = nx.Graph(nx.random_labeled_tree(2000, seed=3))
    while t.number_of_edges() < 3000:
        a, b = (int(x) for x in rng.choice(2000, 2, replace=False))
        t.add_edge(a, b)
    out["tree+chords"] = write("tree_chords", t)
    pts = np.random.default_rng(1).random((1500, 2))
    d = nx.Graph()
    for simplex in Delaunay(pts).simplices:
        for i in range(3):
            a, b = int(simplex[i]), int(simplex[(i + 1) % 3])
            d.add_edge(a, b, length=float(np.linalg.norm(pts[a] - pts[b])))
    tree = nx.minimum_spanning_tree(d, weight="length")
    extra = sorted((w, a, b) for a, b, w in d.edges(data="length") if not tree.has_edge(a, b))
    tree.add_edges_from((a, b) for _, a, b in extra[:700])
    out["delaunay-mst+"] = write("delaunay", tree)
    out["grid:40x40"] = "grid:40x40"
    out["random-regular:3:600:1"] = "random-regular:3:600:1"
    return out


def run(code_root: Path, graph: str, k: int, limit: float) -> dict:
    args = [graph, "--max-attack", str(k), "--no-cache", "--quiet", "--time-limit", str(limit), "--format", "json"]
    env = dict(os.environ, PYTHONPATH=str(code_root))
    kill_after = limit * 3 + 120
    try:
        proc = subprocess.run(
            [sys.executable, "-c", CHILD, str(code_root), "matrix", *args],
            capture_output=True,
            text=True,
            env=env,
            timeout=kill_after,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"killed after {kill_after:.0f} s"}
    if proc.returncode != 0:
        return {"error": proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "failed"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, default=4)
    ap.add_argument("--time-limit", type=float, default=120.0)
    ap.add_argument("--baseline", default="4100c3c")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--only", nargs="*", help="run these families only")
    ap.add_argument("--deadlines", action="store_true", help="the largest accepted graphs, overrun of the time limit")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if a.deadlines:
            graphs = {g: g for g in DEADLINE_CASES} | make_deadline_graphs(folder)
        else:
            graphs = make_graphs(folder)
        if a.only:
            graphs = {name: g for name, g in graphs.items() if name in a.only}
        base_root = None
        if not a.no_baseline:
            base_root = folder / "baseline"
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base_root), a.baseline],
                check=True,
                capture_output=True,
            )
        try:
            print(f"K = {a.k}, time limit {a.time_limit:g} s, baseline {a.baseline if base_root else '-'}")
            over = " over" if a.deadlines else ""
            print(
                f"{'graph':24} {'K':>2} {'M':>6} {'now s':>8} {'MB':>6} {'open':>5}{over:>7} "
                f"{'base s':>8} {'MB':>6} {'open':>5}{over:>7} {'ratio':>6}"
            )

            def cells(r: dict) -> str:
                text = f" {r['seconds']:>8.2f} {r['peak_mb']:>6.0f} {r['open']:>5}"
                return text + (f" {r['seconds'] - a.time_limit:>+6.1f}" if a.deadlines else "")

            wanted = DEADLINE_CASES | {name: c[2] for name, c in DEADLINE_PAIRS.items()}  # K per deadline case
            for name, graph in graphs.items():
                k = wanted[name] if a.deadlines else a.k
                now = run(ROOT, graph, k, a.time_limit)
                base = run(base_root, graph, k, a.time_limit) if base_root else None
                if "error" in now:
                    print(f"{name:24} error: {now['error']}")
                    continue
                line = f"{name:24} {k:>2} {now['m']:>6}" + cells(now)
                if base and "error" not in base:
                    line += cells(base) + f" {base['seconds'] / now['seconds']:>6.1f}"
                elif base:
                    line += f" error: {base['error']}"
                print(line, flush=True)
        finally:
            if base_root is not None:
                subprocess.run(
                    ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base_root)], capture_output=True
                )


if __name__ == "__main__":
    main()
