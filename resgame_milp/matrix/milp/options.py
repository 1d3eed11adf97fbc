"""The MILP engine's knobs as one value.

:class:`EngineOptions` is a frozen dataclass passed explicitly from :func:`~.milp_matrix` down to
every level, so variants can run side by side and reach worker processes and Dask workers (a
patched module constant would not travel to a worker). The defaults are the measured best; the
measurements behind them are in the field comments and in docs/design.md.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from ...errors import InputError


@dataclass(frozen=True)
class EngineOptions:
    #: How column 0 (level 0) is solved when the frontier DP does not apply: "partition" MILP
    #: per k (default), or "trees" (spanning-tree row generation, kept for comparison).
    column0: str = "partition"
    #: Try the frontier DP (column0_dp.py) for column 0 first.
    use_dp: bool = True
    #: Column 0's lower convex hull by max-flows (attack_hull.py) before the first partition MILP:
    #: exact λ_k at the hull's points and λ_k ≥ ⌈hull⌉ elsewhere (docs/theory.md, "Column 0's
    #: convex hull").
    hull: bool = True
    #: Before a partition MILP, a local search over partitions of the chain kernel's nodes, each
    #: priced exactly (kernel_search.py; docs/theory.md, "Column 0: searching the kernel's
    #: partitions"): up to ``kernel_search_rounds`` perturbations, at most
    #: ``kernel_search_seconds``, stopping once it meets the proven lower bound (then no MILP).
    #: Measured (2026-12-24, the 2-core blocks of leafy:100 and leafy:200): every target the search
    #: settled took at most 50 descents (0.27 s); where it did not, the hull's bound was below
    #: λ_k and all rounds were spent for nothing, so the rounds stay few.
    kernel_search: bool = True
    kernel_search_rounds: int = 60
    kernel_search_seconds: float = 1.0
    #: Extra randomised certificates added per integer master round (levels t >= 1).
    extra_certs: int = 8
    #: Graphs with at most this many edges solve each target's integer master by the bitmask
    #: branch-and-bound of cover_bb (no HiGHS call), for at most this many nodes per solve.
    small_master_edges: int = 24
    small_master_nodes: int = 500
    #: Also pool other minimal certificates inside the one an exactly checked attack misses.
    more_minimal: bool = True
    #: Use graph automorphisms to add the images of pooled certificates (symmetry.py).
    symmetry: bool = True
    #: No automorphisms above this many nodes: pynauty hands nauty a dense adjacency, so the
    #: call grows as n² (cycle:5000 1.5 s, cycle:10000 9.7 s, cycle:40000 over 45 s, and it
    #: cannot be interrupted at a deadline), and closing the group costs |group| · M more.
    symmetry_max_nodes: int = 3000
    #: How automorphisms are found: "auto" (nauty through pynauty when it is installed, else our
    #: search), "nauty" or "search" (symmetry.py; a 0.3 s budget).
    automorphisms: str = "auto"
    #: Most certificate images added per master solve.
    orbit_rows: int = 40
    #: In a level t >= 1 whose group has at least seed_orbit_min_group elements, once a target has
    #: taken more than seed_orbit_after seconds: collect whole orbits of the smallest certificates
    #: fixed by cyclic subgroups (symmetry.invariant_certificates) from seed_orbit_tries random
    #: group elements, and try each lower bound first on a union of them (the seed model: the
    #: smallest orbits up to seed_orbit_start rows, grown by orbit separation up to seed_orbit_rows
    #: rows; 0 = off). Measured in docs/design.md, item 10.
    seed_orbit_rows: int = 3000
    seed_orbit_start: int = 2000
    seed_orbit_tries: int = 2000
    seed_orbit_min_group: int = 48
    seed_orbit_after: float = 5.0
    #: Before the seed model, try single candidate orbits alone (levels._seed_solo), each for
    #: seed_solo_growth times its last proof's seconds (an untried one: the slowest target's) and
    #: at least seed_solo_seconds, until seed_solo_tries budgets ran out on one lower bound
    #: (0 = off); first an untried one for seed_solo_challenge times the fastest one's last
    #: seconds (0 = no challenge). After seed_solo_losses lower bounds on which a budget ran out,
    #: the level tries the union only. With seed_union_share > 0 (a variant, off by default) a
    #: lost call instead hands the union a turn of seed_union_share times the seconds the call
    #: spent (at least seed_solo_seconds and twice its last turn); if that runs out too, the single
    #: orbits go again, each try capped at twice that turn, and so on: a time-sliced portfolio,
    #: since each arm is many times faster than the other on some targets (hypercube:5, level 1: a
    #: single orbit 6 s where the union took 16 minutes, the union 74 s where that orbit took
    #: 148 s). Measured, it lost: τ = 7 took 414 s against 86 s, since the union restarts at each
    #: turn and a champion's tries are 4 times its last proof (docs/design.md, item 10).
    seed_solo_tries: int = 1
    seed_solo_losses: int = 1
    seed_solo_seconds: float = 10.0
    seed_solo_growth: float = 4.0
    seed_solo_challenge: float = 0.5
    seed_union_share: float = 0.0
    #: Exact separation of the LP relaxation (min-weight certificate MILP) once a target's first
    #: integer candidate fails, and the most LP rounds it may take.
    exact_lp: bool = True
    exact_lp_rounds: int = 1000
    #: Orbital branch-and-bound (our own, on the master LP; see node_exact for its separation)
    #: when HiGHS's branch-and-bound does not finish a target quickly and the automorphism group
    #: has at least this many elements; the most nodes it may use per size before handing back.
    orbital_min_group: int = 48
    orbital_nodes: int = 5000
    #: Separate the LP of every orbital node exactly (else images and reverse-delete only: any
    #: subset of rows still gives a valid bound, and an integer node is checked exactly anyway).
    #: Measured on the icosahedron, level 1: 13.8 s exact, 4.5 s heuristic.
    node_exact: bool = False
    #: Solve the orbital nodes' LPs over a working subset of the pooled rows (levels._NodeLP)
    #: instead of on the master with every row: same bounds, and a HiGHS re-solve costs time in
    #: proportion to its rows (icosahedron 60.0 → 28.7 s; docs/design.md, item 5).
    node_rows: bool = True
    #: Seconds HiGHS's own branch-and-bound gets on one lower bound of a target, summed over its
    #: re-solves, before the orbital one takes over (K7 level 2: 11 s before, 2.2 s with it).
    mip_first_seconds: float = 0.3
    #: Before an integer master solve, look for an attack of lb edges that meets every pooled
    #: row by a swap local search of at most this many moves (levels.local_candidate; 0 = off).
    #: It is checked exactly like a master solution; after two misses on one lb the master decides.
    local_steps: int = 200
    #: Run that exact LP phase before the first integer master when the primal heuristic fails.
    exact_before_mip: bool = True
    #: Lex-leader symmetry-breaking rows in the master when the group has at least this many
    #: elements (0 = never). Measured: K7 14.0 → 12.0 s, icosahedron 36 → 26 s, K5,5 6.4 → 4.9 s,
    #: dodecahedron 1.44 → 1.01 s; hypercube:4 1.45 → 3.4 s; grid:6x6 1.7× slower, hence 48.
    lex_min_group: int = 48
    #: Unit-cost augmentation problems with at most this many columns go to the bitmask
    #: branch-and-bound first (HiGHS when it gives up; 0 = always HiGHS), for at most this many
    #: nodes. grid:6x6: with up to 64 columns it gave up on 21 problems and lost 1.2 s; below 30
    #: it never gave up. hypercube:4: 4,000 nodes cost 0.42 s in give-ups, 300 nodes 0.06 s.
    small_cover_columns: int = 30
    small_cover_nodes: int = 500
    #: Peel pendant trees off exactly before the MILP (reductions.py, docs/theory.md
    #: "Reductions").
    reduce: bool = True
    #: Solve a graph with a cut vertex block by block, every level, and convolve the blocks'
    #: staircases (reductions.blocks, docs/theory.md "Reductions: blocks"; needs ``reduce``).
    #: Measured (benchmarks/bench_blocks.py): pieces of 6-12 nodes glued at nodes or by bridges.
    blocks: bool = True
    #: Solve column 0's partition MILP on the chain kernel when the graph has degree-2 nodes
    #: (reductions.chain_kernel, docs/theory.md "Degree-2 chains: the kernel model of column 0").
    #: Measured on a cubic graph with 23 of its 90 edges subdivided (n = 83, |E| = 113), λ_3..λ_9
    #: one MILP each: 0.4–31 s on the kernel, against 10–60 s and five stopped at 60 s on G.
    chain_kernel: bool = True
    #: Largest partition MILP for column 0 (highs.solve_kcut), counted in node-pair variables
    #: n(n+1)/2. Above it the entry is left as a proven interval: grid:40x40 (1.28 M variables)
    #: spent 600 s building and solving one such MILP and overran its time limit; grid:20x20
    #: (80,200) used 900 MB and 300 s without proving λ_3 = 4.
    kcut_max_pairs: int = 50_000
    #: When column 0 stops inside a target (time limit, size limit), record greedy attacks and
    #: the k-cut lower bounds for the later targets (levels._column0_ahead), so that their
    #: entries get intervals near their values instead of the last exact target's flat bound.
    ahead: bool = True
    #: Under a time limit, give each level a first turn with a share of the time left (slots /
    #: levels still waiting, itself included; one slot serially, one per worker), then hand what is
    #: left to the unfinished levels in a second turn. Past its share a level stops before a target
    #: once one took over half the share, and a target stops at the later of the share's end and
    #: half a share after it began (solve_level). Without it one stuck target starves every level behind it
    #: (random-regular:4:600:1, K = 10, 60 s: level 2 spent 57.5 s on one target that its LP cannot
    #: move, level 1 got none).
    level_shares: bool = True
    #: Under a time limit, give each block of a graph with cut vertices (levels._by_blocks) a
    #: first turn with an equal share of the time left (smallest block first; one that finishes
    #: early hands its rest to the next, the last gets all that is left), then a second turn to
    #: the blocks still unfinished. Without it the blocks run to the end one after the other, and
    #: behind one hard block a second hard block never starts, so G's targets stay open from the
    #: first one that needs it.
    block_shares: bool = True

    def __post_init__(self) -> None:
        if self.column0 not in ("partition", "trees"):
            raise InputError(f"column0 must be 'partition' or 'trees', got {self.column0!r}")
        if self.automorphisms not in ("auto", "nauty", "search"):
            raise InputError(f"automorphisms must be 'auto', 'nauty' or 'search', got {self.automorphisms!r}")
        if not (isinstance(self.kernel_search_rounds, int) and self.kernel_search_rounds >= 0):
            raise InputError(f"kernel_search_rounds must be an integer >= 0, got {self.kernel_search_rounds!r}")
        if not (isinstance(self.kernel_search_seconds, int | float) and self.kernel_search_seconds >= 0):
            raise InputError(f"kernel_search_seconds must be a number >= 0, got {self.kernel_search_seconds!r}")

    @classmethod
    def with_changes(cls, **changes: Any) -> EngineOptions:
        names = {f.name for f in fields(cls)}
        unknown = set(changes) - names
        if unknown:
            raise InputError(f"unknown engine options {sorted(unknown)}; known: {sorted(names)}")
        return cls(**changes)


DEFAULT = EngineOptions()
