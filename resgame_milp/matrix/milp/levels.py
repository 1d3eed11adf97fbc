"""One connectivity level of the exact scheme (``docs/theory.md`` F5–F6, organised by target).

For a level t ≥ 0 let ρ_t(A) be the fewest attacked edges the defender must restore so that
(E \\ A) ∪ R is (t+1)-edge-connected (for t = 0: connected, ρ_0(A) = c(G − A) − 1). ρ_t is
monotone in A, so the staircase D_t(a) = max_{|A|=a} ρ_t(A) − 1 of F6 is fully described by

    α_t(τ) = min{|A| : ρ_t(A) ≥ τ},   τ = 1, 2, ...,   D_t(a) = max{τ : α_t(τ) ≤ a} − 1,

which is strictly increasing in τ. α_0(τ) is the minimum (τ+1)-way cut, which gives column 0
(F2). Each α_t(τ) is a covering MILP with exponentially many rows (F5):

    α_t(τ) = min Σ y_e  s.t.  Σ_{e∈S} y_e ≥ τ for every (t+1)-certificate S,

solved by row generation. The separation asks for a certificate S with |A ∩ S| < τ: for
t = 0 a minimum spanning tree with the attacked edges weighted 1 (exact); for t ≥ 1 a
reverse-delete heuristic that drops attacked edges first, and, when that fails, the exact
augmentation MILP with cut rows found by max-flow (re-solve loop; HiGHS has no lazy
constraints). All certificates are kept in one pool per level, minimalised before pooling.

The state of a level (α values found, witnesses, pools) is a plain dict so that it can be
written to the cache after every τ and resumed after an interruption.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...graphs import Network
from .cover_bb import min_cover
from .graphops import MIN_CUT_SCAN_EDGES, EdgeGraph
from .highs import INFEASIBLE, OPTIMAL, TIME_LIMIT, CoverMaster, solve_augmentation, solve_kcut
from .options import DEFAULT, EngineOptions
from .symmetry import (
    OrbitPool,
    edge_automorphisms,
    edge_orbits,
    invariant_certificates,
    lex_leader_pairs,
    orbit_of,
    stabiliser,
)

EPS = 1e-6


def new_level_state(t: int) -> dict[str, Any]:
    return {
        "t": t,
        "alpha": [],  # alpha[τ-1] = α_t(τ), exact
        "attack": [],  # witness attack set for each τ (edge indices)
        "restore": [],  # the defender's fewest restorations for that attack
        "pool": [],  # certificates (edge index lists)
        "cuts": [],  # node sets (as index lists) for the augmentation rows (t ≥ 1)
        "done": False,  # every τ with α_t(τ) ≤ M is known
        "pending": None,  # {"tau": τ, "lower": lb} when stopped inside τ
        # (optional, column 0 stopped inside τ: "ahead", bounds on the later targets; _column0_ahead)
        "stats": {"master": 0, "lp": 0, "separations": 0, "augment": 0, "seconds": 0.0},
    }


def _int_lists(x: Any, limit: int, what: str) -> None:
    if not isinstance(x, list) or not all(
        isinstance(r, list) and all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v < limit for v in r)
        for r in x
    ):
        raise ValueError(f"level state: {what} must be lists of indices below {limit}")


def _solo_entry(v: Any) -> bool:
    return (
        isinstance(v, list)
        and len(v) == 2
        and isinstance(v[0], int | float)
        and not isinstance(v[0], bool)
        and 0 <= v[0] < 1e9
        and isinstance(v[1], bool)
    )


def check_level_state(state: Any, t: int, n: int, m: int) -> None:
    """Structure of a cached level state (ValueError when it does not fit level t of this graph)."""
    if not isinstance(state, dict) or state.get("t") != t:
        raise ValueError(f"level state is not one of level {t}")
    alpha = state.get("alpha")
    if not isinstance(alpha, list) or not all(
        isinstance(a, int) and not isinstance(a, bool) and 1 <= a <= m for a in alpha
    ):
        raise ValueError("level state: alpha must be attack sizes in 1..|E|")
    if any(x >= y for x, y in zip(alpha, alpha[1:], strict=False)):
        raise ValueError("level state: alpha must be strictly increasing")
    for key in ("attack", "restore", "pool"):
        _int_lists(state.get(key), m, key)
    _int_lists(state.get("cuts"), n, "cuts")
    if "seed_reps" in state:  # the candidate orbits of _seed_orbits, by one member each
        _int_lists(state["seed_reps"], m, "seed_reps")
        _int_lists([state.get("seed_used")], len(state["seed_reps"]), "seed_used")
        solo = state.get("seed_solo")  # per candidate: None untried, -1 weak, [seconds, proved]
        if solo is not None and not (
            isinstance(solo, list)
            and len(solo) == len(state["seed_reps"])
            and all(v is None or (v == -1 and isinstance(v, int)) or _solo_entry(v) for v in solo)
        ):
            raise ValueError("level state: seed_solo must hold, per candidate orbit, null, -1 or [seconds, proved]")
    if len(state["attack"]) != len(alpha) or len(state["restore"]) != len(alpha):
        raise ValueError("level state: one attack and one restoration per alpha")
    if any(len(a) != k for a, k in zip(state["attack"], alpha, strict=True)):
        raise ValueError("level state: attack sizes differ from alpha")
    if not isinstance(state.get("done"), bool) or not isinstance(state.get("stats"), dict):
        raise ValueError("level state: 'done' and 'stats' are missing")
    if state.get("core") is not None:  # pendant peeling keeps the 2-core's level 0 inside
        if t != 0:
            raise ValueError("level state: only level 0 holds a core level")
        check_level_state(state["core"], 0, n, m)
    if state.get("blocks") is not None:  # a graph with a cut vertex keeps its blocks' levels t
        if not isinstance(state["blocks"], list):
            raise ValueError("level state: 'blocks' must be a list of level states")
        for sub in state["blocks"]:
            check_level_state(sub, t, n, m)
    ahead = state.get("ahead")
    if ahead is not None:
        _check_ahead(ahead, m)
    pending = state.get("pending")
    if pending is not None and not (
        isinstance(pending, dict)
        and isinstance(pending.get("tau"), int)
        and isinstance(pending.get("lower"), int | float)
    ):
        raise ValueError("level state: bad 'pending'")


def _check_ahead(ahead: Any, m: int) -> None:
    """Structure of a level state's "ahead" record (:func:`_column0_ahead`)."""
    if not isinstance(ahead, dict) or set(ahead) != {"attack", "lower_from", "lower"}:
        raise ValueError("level state: 'ahead' must have the keys attack, lower_from and lower")
    att = ahead["attack"]
    if not isinstance(att, list) or not all(
        isinstance(r, list) and len(r) == 2 and isinstance(r[0], int) and not isinstance(r[0], bool) for r in att
    ):
        raise ValueError("level state: ahead attacks must be [τ, edges] pairs")
    _int_lists([r[1] for r in att], m, "ahead attacks")
    taus = [r[0] for r in att]
    sizes = [len(r[1]) for r in att]
    if any(x >= y for x, y in zip(taus, taus[1:], strict=False)) or any(
        x > y for x, y in zip(sizes, sizes[1:], strict=False)
    ):
        raise ValueError("level state: ahead attacks must force more restorations each, with no fewer edges")
    lows, start = ahead["lower"], ahead["lower_from"]
    if not (isinstance(start, int) and start >= 1 and isinstance(lows, list)) or not all(
        isinstance(x, int) and not isinstance(x, bool) and 0 <= x for x in lows
    ):
        raise ValueError("level state: ahead lower bounds must be counts from a target τ >= 1")


def level_attack(state: dict[str, Any], tau: int) -> list[int]:
    """The fewest-edge attack the level state knows that forces at least τ restorations: the
    exact α_t(τ) attack, or else the first attack of its "ahead" record forcing τ or more (the
    records grow in both τ and size, so that is the smallest one)."""
    if tau <= len(state["alpha"]):
        return state["attack"][tau - 1]
    for tt, att in (state.get("ahead") or {}).get("attack", []):
        if tt >= tau:
            return att
    raise ValueError(f"level state: no attack known that forces {tau} restorations")


def consistent_prefix(state: dict[str, Any]) -> dict[str, Any]:
    """The state cut back to the targets whose α, attack and restoration are all recorded.

    A signal (Ctrl-C, SIGTERM) may land between the appends that record one target; the
    state saved on the way out must still pass :func:`check_level_state`, so the half-recorded
    target is dropped (it is solved again on resume) and the level is marked unfinished."""
    out = dict(state)
    if isinstance(state.get("core"), dict):  # the 2-core's own level (pendant peeling)
        out["core"] = consistent_prefix(state["core"])
    if isinstance(state.get("blocks"), list):  # the blocks' own levels
        out["blocks"] = [consistent_prefix(sub) for sub in state["blocks"]]
    k = min(len(state["alpha"]), len(state["attack"]), len(state["restore"]))
    if not k == len(state["alpha"]) == len(state["attack"]) == len(state["restore"]):
        out.update(alpha=state["alpha"][:k], attack=state["attack"][:k], restore=state["restore"][:k])
        out["done"], out["pending"] = False, None
    return out


def seed_level(eg: EdgeGraph, lam: int, state: dict[str, Any], limit: int | None = None) -> None:
    """α_t(τ) = λ − t + τ − 1 for τ = 1..t + 1 without solving (docs/theory.md, "The first t + 1
    targets of level t"): attacking that many edges of a minimum cut leaves t + 1 − τ of its
    edges, so τ restorations are needed, and fewer attacked edges cannot force τ (α_t(1) = λ − t
    by F1, and α_t is strictly increasing). Any τ of the attacked edges restore (t + 1)-connectivity:
    λ − t − 1 edges are then missing. Only the targets up to ``limit`` (and always τ = 1) are
    seeded: a truncated run of a graph with a large λ needs no more."""
    t = state["t"]
    if state["alpha"] or t == 0:
        return
    if t == lam - 1 and _seed_forced_edges(eg, lam, state, limit):
        return
    cut = np.flatnonzero(eg.crossing(eg.min_cut_side(lam))).tolist()
    top = t + 1 if limit is None else max(1, min(t + 1, limit - lam + t + 1))
    for tau in range(1, top + 1):
        attack = sorted(cut[: lam - t + tau - 1])
        state["alpha"].append(len(attack))
        state["attack"].append(attack)
        state["restore"].append(attack[:tau])
        if len(attack) >= eg.m:
            state["done"] = True
            return
    if t > lam - 2 or (limit is not None and limit < lam + 1):
        return  # target t + 2 is not needed (nor seeded up to t + 1), or the rules below do not apply
    if lam == 3:
        _seed_third_target(eg, state, limit)
    elif only_trivial_min_cuts(eg, lam):
        # docs/theory.md, "The target after them": with stars as the only minimum cuts, no λ + 1
        # edges have every (λ − t)-subset inside one, so α_t(t + 2) ≥ λ + 2
        state["pending"] = {"tau": t + 2, "lower": lam + 2}


def _seed_forced_edges(eg: EdgeGraph, lam: int, state: dict[str, Any], limit: int | None) -> bool:
    """The top level t = λ − 1 (docs/theory.md, "The top level: edges in minimum cuts"): an edge
    that lies in some minimum cut is in every λ-certificate (without it that cut has λ − 1 edges),
    so any τ of the f such edges force τ restorations and α_{λ−1}(τ) = τ for τ ≤ f (α_{λ−1}(1) = 1
    and α strictly increasing); restoring all τ gives G back. Conversely τ = |A| restorations are
    forced only when every edge of A is such an edge, so α_{λ−1}(f + 1) ≥ f + 2.

    Seeds those targets (up to ``limit``) and returns True when they settle the level: the
    truncation limit (M without one) is at most f, or it is f + 1 and the scan of
    :meth:`EdgeGraph.min_cut_edges` was complete; then α(f + 1) ≥ f + 2 is kept as the pending
    bound, and :func:`settle_from_bounds` pauses the level before it (or ends it, when f + 2 > M:
    every edge but one lies in a minimum cut). Otherwise False, and the minimum-cut
    seeds are used: the targets solved after f free seeds start with none of the certificates
    that solving them would have pooled, which made grid:6x6's level 1 slower (5.8 s against
    4.0 s)."""
    want = eg.m if limit is None else max(1, min(limit, eg.m))
    forced, complete = eg.min_cut_edges(lam, want - 3, want)  # want − 3: see the last case
    f = len(forced)
    pair: tuple[int, int] | bool | None = None
    triple: list[int] | bool | None = None
    if f >= want:
        top = want
    elif complete and f == want - 1:
        top = f
        state["pending"] = {"tau": f + 1, "lower": f + 2}
    elif complete and f == want - 2 and (pair := _pair_in_a_cut_above(eg, lam, forced)) is not None:
        top = f  # α(f + 1) = f + 2 with the pair, or α(f + 1) ≥ f + 3 without one
        if pair is False:
            state["pending"] = {"tau": f + 1, "lower": f + 3}
    elif complete and f == want - 3:
        two, triple = _edges_in_cuts_above(eg, lam, forced, 3)
        if not isinstance(two, list) or triple is None:
            return False  # without the pair α(f + 1) ≥ f + 3 = K is left to the solver
        pair = (two[0], two[1])
        top = f  # and α(f + 2) = f + 3 with the triple, or α(f + 2) ≥ f + 4 without one
        if triple is False:
            state["pending"] = {"tau": f + 2, "lower": f + 4}
    else:
        return False
    for tau in range(1, top + 1):
        attack = forced[:tau]  # increasing already
        state["alpha"].append(tau)
        state["attack"].append(attack)
        state["restore"].append(attack)
    if isinstance(pair, tuple):  # F and the pair: every two of its edges are needed together
        attack = sorted([*forced, *pair])
        state["alpha"].append(f + 2)
        state["attack"].append(attack)
        state["restore"].append([x for x in attack if x != pair[0]])
    if isinstance(triple, list):  # F and the triple: likewise
        attack = sorted([*forced, *triple])
        state["alpha"].append(f + 3)
        state["attack"].append(attack)
        state["restore"].append([x for x in attack if x != triple[0]])
    state["done"] = len(state["alpha"]) >= eg.m  # every edge in a minimum cut: nothing above
    return True


#: Most edge pairs :func:`_pair_in_a_cut_above` checks one by one before it gives up (undecided).
MAX_NEAR_PAIRS = 200_000


def _pair_in_a_cut_above(eg: EdgeGraph, lam: int, forced: list[int]) -> tuple[int, int] | bool | None:
    """Two edges e, g outside ``forced`` (the complete list of edges in minimum cuts) that lie in
    a common (λ + 1)-edge cut, so that G − e − g is not λ-edge-connected; False when there are
    none; None when that is not decided (too many pairs, or past ``eg.stop_at``).
    docs/theory.md, "The top level: edges in minimum cuts": α_{λ−1}(f + 1) = f + 2 iff such a
    pair exists. Only edges uv with λ(u, v) = λ + 1 can be in one (a (λ + 1)-cut through uv
    separates u from v); the two non-forced edges of a node of degree λ + 1 are such a pair (its
    star is the cut); otherwise the pairs of candidates are checked by a path search."""
    found = _edges_in_cuts_above(eg, lam, forced, 2)[0]
    return found if not isinstance(found, list) else (found[0], found[1])


def _edges_in_cuts_above(eg: EdgeGraph, lam: int, forced: list[int], size: int) -> list[list[int] | bool | None]:
    """For k = 2..``size`` (``size`` is 2 or 3), k edges outside ``forced`` (the complete list of
    edges in minimum cuts) every two of which lie in a common (λ + 1)-edge cut, increasing; False
    when there are none; None when undecided (more than MAX_NEAR_PAIRS candidate pairs, or past
    ``eg.stop_at``). One scan answers both sizes. docs/theory.md, "The top level: edges in
    minimum cuts": two such edges make α_{λ−1}(f + 1) = f + 2, three make α_{λ−1}(f + 2) = f + 3.
    A node of degree λ + 1 with k edges outside ``forced`` gives them at once; otherwise every
    pair of candidate edges (λ(u, v) = λ + 1) is checked by a path search in G − e − g, and the
    first pair in scan order, or the first triangle of such pairs, is the answer."""
    found: dict[int, list[int] | bool | None] = {}

    def answer(missing: bool | None) -> list[list[int] | bool | None]:
        return [found.get(k, missing) for k in range(2, size + 1)]

    in_f = np.zeros(eg.m, dtype=bool)
    in_f[forced] = True
    deg = eg.degree
    star: dict[int, list[int]] = {}
    for e in np.flatnonzero(~in_f).tolist():  # first the stars, which need no search
        for x in eg._ends[e]:
            if deg[x] == lam + 1:
                star.setdefault(x, []).append(e)
                found.setdefault(len(star[x]), list(star[x]))
                if size in found:
                    return answer(None)
    rest = np.flatnonzero(~in_f)
    if rest.size > MIN_CUT_SCAN_EDGES:
        return answer(None)
    alive = [True] * eg.m
    near: list[int] = []
    for i, e in enumerate(rest.tolist()):
        if i % 64 == 0 and eg.past_stop():
            return answer(None)
        a, b = eg._ends[e]
        if eg._paths(alive, a, b, lam + 2)[0] <= lam + 1:
            near.append(e)
    if len(near) < 2:
        return answer(False)
    if len(near) * (len(near) - 1) // 2 > MAX_NEAR_PAIRS:
        return answer(None)
    joined: dict[int, set[int]] = {}  # e -> the later candidates sharing a (λ + 1)-cut with e
    for i, e in enumerate(near):
        if eg.past_stop():
            return answer(None)
        alive[e] = False
        for g in near[i + 1 :]:
            alive[g] = False
            a, b = eg._ends[g]
            short = eg._paths(alive, a, b, lam)[0] < lam
            alive[g] = True
            if short:
                found.setdefault(2, [e, g])
                if size == 2:
                    return answer(False)
                joined.setdefault(e, set()).add(g)
        alive[e] = True
    for e in sorted(joined):  # a triangle e < g < h
        for g in sorted(joined[e]):
            both = joined[e] & joined.get(g, set())
            if both:
                found.setdefault(3, [e, g, min(both)])
                return answer(False)
    return answer(False)


def only_trivial_min_cuts(eg: EdgeGraph, lam: int) -> bool:
    """True when it is proven that every λ-edge cut is the star of one node: no nontrivial
    minimum cut (kcut_bounds.nontrivial_min_cut), or a lower bound of at least λ + 1 on
    the boundary of every set of 2..n − 2 nodes (kcut_bounds.boundary_profile). Cached per graph."""
    cached = getattr(eg, "_only_trivial", None)
    if cached is None:
        from .kcut_bounds import boundary_profile, nontrivial_min_cut

        cached = nontrivial_min_cut(eg, lam) is False
        if not cached and lam > 3 and eg.n >= 4 and not eg.past_stop():
            _, anyset = boundary_profile(eg, lam)
            cached = bool(np.min(anyset[2 : eg.n - 1]) >= lam + 1)
        eg._only_trivial = cached
    return cached


def _seed_third_target(eg: EdgeGraph, state: dict[str, Any], limit: int | None = None) -> None:
    """λ = 3, level 1: α_1(3) = 4 iff four edges lie pairwise in common 3-edge cuts, else
    α_1(3) ≥ 5 (docs/theory.md, "The target after them"). Found from all the 3-edge cuts
    (kcut_bounds.three_cuts) when the graph is small enough for that search; the witness restores
    any three of the four edges (G minus one edge is 2-edge-connected). When rows up to
    ``limit`` ≥ 5 (or all) are wanted, α_1(3) = 5 or ≥ 6 is decided from the 3- and 4-edge cuts
    too (docs/theory.md, "Level one at five edges (λ = 3)"; kcut_bounds.five_edge_attack)."""
    from .kcut_bounds import cocut_clique, disjoint_cut_attack, five_edge_attack, four_cuts, three_cuts

    cuts = three_cuts(eg)
    if cuts is None:
        return
    three = cuts[0] + cuts[1]
    clique = cocut_clique(three)
    if clique is None:
        state["pending"] = {"tau": 3, "lower": 5}
        if (limit is None or limit >= 5) and eg.m > 5:
            found = disjoint_cut_attack(three)
            if found is None and (four := four_cuts(eg)) is not None:
                found = five_edge_attack(three, four)
            if found is False:
                state["pending"] = {"tau": 3, "lower": 6}
            elif found is not None:
                attack, (e, g) = found
                state["alpha"].append(5)  # < M, checked above
                state["attack"].append(attack)  # increasing already
                state["restore"].append([x for x in attack if x not in (e, g)])
                state["pending"] = None
        return
    state["alpha"].append(4)  # < M: a graph with λ = 3 has at least 6 edges, so not done
    state["attack"].append(clique)  # increasing already
    state["restore"].append(clique[:3])


def next_target_bound(state: dict[str, Any], lam: int) -> tuple[int, int]:
    """Level t's next target τ and its proven lower bound max(α_t(τ − 1) + 1, τ − 1 + λ − t)
    (F1, F6), raised to the pending bound kept for τ (docs/theory.md, "Bounds under a time limit")."""
    alpha = state["alpha"]
    tau = len(alpha) + 1
    lb = max(alpha[-1] + 1 if alpha else 0, tau - 1 + lam - state["t"])
    if state.get("pending") and state["pending"]["tau"] == tau:
        lb = max(lb, int(state["pending"]["lower"]))
    return tau, lb


def settle_from_bounds(state: dict[str, Any], lam: int, m: int, limit: int) -> bool:
    """Record what the bounds already settle, and say whether level t needs no solving for rows
    ≤ ``limit``: True when it is done, or when the proven lower bound of its next target
    (:func:`next_target_bound`) exceeds M (then marked done) or ``limit`` (then paused there, as
    solve_level would pause it). An action, not a pure test: it writes ``done`` or ``pending``."""
    if state["done"]:
        return True
    tau, lb = next_target_bound(state, lam)
    if lb > m:
        state["done"] = True
        return True
    if lb > limit:
        _pause(state, tau, lb)
        return True
    return False


def _remaining(deadline: float | None) -> float | None:
    return None if deadline is None else deadline - time.time()


def certificate_heuristic(eg: EdgeGraph, attacked: np.ndarray, k: int, weight: np.ndarray | None = None) -> np.ndarray:
    """A minimal k-certificate S that avoids attacked edges where it can (upper bound on ρ)."""
    if weight is None:
        weight = attacked.astype(float)
    if k == 1:
        return eg.min_spanning_tree(weight)
    order = np.argsort(-weight, kind="stable")
    return eg.reverse_delete(np.ones(eg.m, dtype=bool), k, order)


def restoration_heuristic(eg: EdgeGraph, attacked: np.ndarray, k: int) -> np.ndarray:
    """The attacked edges that :func:`certificate_heuristic` (unit weights on the attack) keeps:
    an upper bound on ρ_{k−1}(attacked) as a restoration mask.

    That heuristic reverse-deletes the attacked edges first, so which of them it keeps is decided
    before any unattacked edge is tried: running reverse-delete over the attacked edges alone
    gives the same mask with |A| path searches instead of |E| (tests/test_column0.py checks the
    identity)."""
    if k == 1:
        return eg.reconnecting(attacked)
    return eg.reverse_delete(np.ones(eg.m, dtype=bool), k, np.flatnonzero(attacked)) & attacked


def minimalise(eg: EdgeGraph, s: np.ndarray, k: int, attacked: np.ndarray) -> np.ndarray:
    """Drop edges from certificate S (attacked ones first) while it stays k-edge-connected."""
    if k == 1:
        return eg.min_spanning_tree(np.where(s, attacked.astype(float), 2.0))
    order = np.argsort(-(attacked.astype(float) + s), kind="stable")
    return eg.reverse_delete(s, k, order)


def _cut_rows(
    eg: EdgeGraph, cuts: list[list[int]], k: int, columns: np.ndarray, pos: np.ndarray
) -> tuple[list[np.ndarray], list[int]]:
    """Rows Σ_{e ∈ δ(U) ∩ C} x_e ≥ k − |δ(U) \\ C| of the augmentation MILP for every node set U
    in ``cuts`` still short of k (C = ``columns``, the edges it may choose; ``pos`` numbers them).

    A small U's boundary comes from the adjacency lists, at the cost of the degrees in U; only a
    large U pays for an edge mask over all of G (every level starts with the n single-node cuts,
    and a 30,000-node graph spent 10 s on their masks)."""
    rows, rhs = [], []
    outside = ~columns
    free = columns.tolist()
    adj = eg.adj
    for nodes in cuts:
        if 8 * len(nodes) < eg.n:
            inside = set(nodes)
            cross = [e for x in nodes for y, e, _ in adj[x] if y not in inside]
            need = k - sum(not free[e] for e in cross)
            if need > 0:
                rows.append(pos[sorted(e for e in cross if free[e])])
                rhs.append(need)
        else:
            side = np.zeros(eg.n, dtype=bool)
            side[nodes] = True
            cross_mask = eg.crossing(side)
            need = k - int(np.sum(cross_mask & outside))
            if need > 0:
                rows.append(pos[np.flatnonzero(cross_mask & columns)])
                rhs.append(need)
    return rows, rhs


def exact_restore(
    eg: EdgeGraph,
    attacked: np.ndarray,
    k: int,
    cuts: list[list[int]],
    deadline: float | None,
    stats: dict,
    augment: Callable[..., Any] = solve_augmentation,
) -> tuple[str, int, np.ndarray, float]:
    """ρ_{k-1}(A) exactly: (status, value, restore mask, lower bound). Grows ``cuts`` in place."""
    if k == 1:
        rest = eg.reconnecting(attacked)
        return OPTIMAL, int(rest.sum()), rest, float(rest.sum())
    idx = np.flatnonzero(attacked)
    pos = -np.ones(eg.m, dtype=np.int64)
    pos[idx] = np.arange(idx.size)
    kept = ~attacked
    while True:
        rows, rhs = _cut_rows(eg, cuts, k, attacked, pos)
        stats["augment"] = stats.get("augment", 0) + 1
        rem = _remaining(deadline)
        if rem is not None and rem <= 0:
            return TIME_LIMIT, -1, attacked.copy(), 0.0
        sol = augment(idx.size, rows, np.asarray(rhs, dtype=float), rem)
        if sol.status != OPTIMAL:
            return TIME_LIMIT, -1, attacked.copy(), max(0.0, sol.bound if math.isfinite(sol.bound) else 0.0)
        restore = np.zeros(eg.m, dtype=bool)
        restore[idx[sol.x > 0.5]] = True
        new = eg.deficient_cuts(kept | restore, k)
        if not new:
            return OPTIMAL, int(restore.sum()), restore, float(restore.sum())
        for side in new:
            cuts.append(np.flatnonzero(side).tolist())


def weighted_certificate(
    eg: EdgeGraph,
    y: np.ndarray,
    k: int,
    cutoff: float,
    cuts: list[list[int]],
    deadline: float | None,
    stats: dict,
    augment: Callable[..., Any] = solve_augmentation,
) -> tuple[str, np.ndarray]:
    """A minimal k-certificate S with y(S) < ``cutoff``, if one exists (exact separation).

    Edges with y = 0 are free; the others are the columns of the augmentation MILP with
    costs y, cut rows from max-flow as in :func:`exact_restore`. Returns ("optimal", S) when
    found, ("infeasible", empty) when proven that none exists, or ("time_limit", empty).
    """
    heavy = y > 1e-9
    idx = np.flatnonzero(heavy)
    pos = -np.ones(eg.m, dtype=np.int64)
    pos[idx] = np.arange(idx.size)
    free = ~heavy
    cost = y[idx]
    empty = np.zeros(eg.m, dtype=bool)
    while True:
        rows, rhs = _cut_rows(eg, cuts, k, heavy, pos)
        stats["augment"] = stats.get("augment", 0) + 1
        rem = _remaining(deadline)
        if rem is not None and rem <= 0:
            return TIME_LIMIT, empty
        sol = augment(idx.size, rows, np.asarray(rhs, dtype=float), rem, cost=cost, cutoff=cutoff)
        if sol.status != OPTIMAL:
            return sol.status, empty
        chosen = free.copy()
        chosen[idx[sol.x > 0.5]] = True
        new = eg.deficient_cuts(chosen, k)
        if not new:
            return OPTIMAL, eg.reverse_delete(chosen, k, np.argsort(-y, kind="stable"))
        for side in new:
            cuts.append(np.flatnonzero(side).tolist())


def solve_level(
    net: Network,
    t: int,
    state: dict[str, Any],
    deadline: float | None = None,
    on_progress: Callable[[dict[str, Any]], None] | None = None,
    master_factory: Callable[[int], Any] = CoverMaster,
    kcut_factory: Callable[..., Any] = solve_kcut,
    augment: Callable[..., Any] = solve_augmentation,
    options: EngineOptions = DEFAULT,
    limit: int | None = None,
    share_until: float | None = None,
) -> dict[str, Any]:
    """Advance level t until every α_t(τ) ≤ ``limit`` (default |E|) is known or the deadline
    passes (mutates ``state``). A level stopped by ``limit`` keeps the proven lower bound > limit
    of its next target as "pending", which makes every row m^A ≤ limit exact (docs/theory.md,
    "Bounds under a time limit") and lets a later run with a larger limit resume from it.

    ``share_until`` (a time.time() value, options.level_shares) is this level's share of a time
    limit shared with other levels. Past it the level stops before its next target once a target
    has taken more than half the share (a level still solving targets quickly goes on: it turns
    time into entries at the best rate), and a target stops at the later of the share's end and
    half the share after its start (a target stuck in its branch-and-bound must not hold up the
    levels waiting behind it). Column 0's partition steps stop at the share's end. Measured with a
    tenth instead of a half: hypercube:5 with 10 s paused level 3 (targets of up to about 1 s,
    3.3 s share) and ended with 1,658 open entries instead of 1,519."""
    rem = _remaining(deadline)
    if rem is not None and rem <= 0:  # out of time before the setup (automorphisms, rows) even starts
        return state
    eg = EdgeGraph(net)
    # the reverse-deletes inside the level stop at the deadline with a k-connected superset of a
    # minimal certificate (still a valid row or restoration, only weaker); the loop then pauses
    eg.stop_at = deadline
    m = net.m
    limit = m if limit is None else min(limit, m)
    k = t + 1
    stats = state["stats"]
    t0 = time.perf_counter()
    lam = None
    if not state["cuts"] and k > 1:
        state["cuts"] = [[v] for v in range(net.n)]
    if t == 0 and options.column0 == "partition":
        if share_until is not None:
            deadline = share_until if deadline is None else min(deadline, share_until)
            eg.stop_at = deadline
        try:
            _solve_column0(net, eg, state, deadline, on_progress, kcut_factory, options, limit)
        finally:
            stats["seconds"] = stats.get("seconds", 0.0) + time.perf_counter() - t0
        return state
    if options.reduce and options.blocks and t >= 1:
        from .reductions import blocks

        parts = blocks(net)
        if len(parts) > 1:  # a cut vertex: each block's level t on its own, then convolved

            def level(part: Any, sub: dict[str, Any], progress: Any, until: float | None) -> None:
                solve_level(  # which builds the block's EdgeGraph, stopping at the deadline
                    part.net,
                    t,
                    sub,
                    until,
                    progress,
                    master_factory,
                    kcut_factory,
                    augment,
                    options,
                    limit,
                    share_until,
                )

            try:
                _by_blocks(net, eg, t, state, parts, deadline, on_progress, level, limit, options.block_shares)
            finally:
                stats["seconds"] = stats.get("seconds", 0.0) + time.perf_counter() - t0
            return state
    master = master_factory(m)
    master.add([np.asarray(s, dtype=np.int32) for s in state["pool"]])
    perms = (
        edge_automorphisms(net, method=options.automorphisms)
        if options.symmetry and net.n <= options.symmetry_max_nodes
        else np.arange(m, dtype=np.int32)[None, :]
    )
    stats["automorphisms"] = len(perms)
    orbit = OrbitPool(perms, m)
    if options.lex_min_group and len(perms) >= options.lex_min_group and hasattr(master, "add_order"):
        master.add_order(lex_leader_pairs(perms, deadline))
        master.use_order(True)
    for s in state["pool"]:
        orbit.add(np.asarray(s, dtype=np.int32))
    seeding = bool(options.seed_orbit_rows) and k > 1 and len(perms) >= options.seed_orbit_min_group
    piece = 0.0 if share_until is None else 0.5 * max(0.0, share_until - time.time())
    last = 0.0  # seconds of the previous target in this call
    try:
        while not state["done"]:
            if lam is None:
                lam = eg.edge_connectivity()
            if settle_from_bounds(state, lam, m, limit):  # done, or every α_t ≤ limit is known
                break
            tau, lb = next_target_bound(state, lam)
            until = deadline
            if share_until is not None:
                now = time.time()
                if now >= share_until and last > piece:
                    break  # at a target boundary: nothing is lost, the next turn starts here
                until = max(share_until, now + piece)
                until = until if deadline is None else min(deadline, until)
                eg.stop_at = until
            if seeding and last > options.seed_orbit_after and "seed_reps" not in state:
                _seed_orbits(eg, k, perms, state, master, orbit, options, until)
            master.set_targets(tau, lb)
            started = time.time()
            status = _solve_tau(eg, k, tau, lb, state, master, orbit, until, stats, augment, options, limit)
            last = time.time() - started
            # the slowest target so far budgets the first try of a candidate orbit (_seed_solo)
            stats["slowest_target"] = round(max(stats.get("slowest_target", 0.0), last), 3)
            if status == TIME_LIMIT:
                break
            if on_progress is not None:
                on_progress(state)
    finally:
        stats["seconds"] = stats.get("seconds", 0.0) + time.perf_counter() - t0
    return state


def _seed_orbits(
    eg: EdgeGraph,
    k: int,
    perms: np.ndarray,
    state: dict[str, Any],
    master: Any,
    orbit: OrbitPool,
    options: EngineOptions,
    deadline: float | None,
) -> None:
    """Collect the candidate orbits of the smallest certificates that cyclic subgroups fix
    (docs/theory.md, "Symmetry: seeding a level with whole orbits"): one member of each in
    ``state["seed_reps"]``, smaller orbits first. The first ones, up to options.seed_orbit_start
    rows, start the seed model (``state["seed_used"]``), which :func:`_seed_proof` grows by orbit
    separation."""
    found = invariant_certificates(
        lambda mask: eg.is_k_connected(mask, k), perms, options.seed_orbit_tries, seed=k, deadline=deadline
    )
    reps = [rows for _, rows in found if len(rows) <= options.seed_orbit_rows]
    state["seed_reps"] = [rows[0].tolist() for rows in reps]
    state["seed_used"] = []
    state["seed_solo"] = [None] * len(reps)
    total = 0
    for i, rows in enumerate(reps):  # the smallest orbits first, at least one
        if total and total + len(rows) > options.seed_orbit_start:
            break
        _use_orbit(state, master, orbit, i, rows)
        total += len(rows)
    state["stats"]["seed_orbit_candidates"] = len(reps)
    state["stats"]["seed_orbit_rows"] = total


def _use_orbit(state: dict[str, Any], master: Any, orbit: OrbitPool, i: int, rows: np.ndarray) -> None:
    """Put candidate orbit i into the seed model, and its rows (valid ones) into the master."""
    state["seed_used"].append(i)
    new = [r for r in rows if orbit.add(r)]
    state["pool"].extend(r.tolist() for r in new)
    master.add(new)


def _seed_proof(ctx: _Target, lb: int) -> bool:
    """True when the seed model proves that no attack of lb edges meets each of its rows τ times,
    so α_t(τ) > lb: a valid bound from any subset of certificate rows (docs/theory.md, "Symmetry:
    seeding a level with whole orbits", fact (b)). The seed model is a union of whole orbits of
    invariant certificates, much smaller than the master and closed under the group, which is
    often a far easier MILP for HiGHS. When it has a solution y (Σ y ≤ lb), the candidate orbit
    with the member that y meets fewest times (below τ) joins it and it is solved again: row
    generation over orbits, ending in a proof, in a y that every candidate orbit admits, at
    options.seed_orbit_rows rows, or at the deadline. Solved as min Σ y with the cutoff lb + 1.
    Single candidate orbits are tried alone first (:func:`_seed_solo`), then the union
    (:func:`_seed_union`). With options.seed_union_share > 0 (a variant, off by default: measured,
    it lost; docs/design.md, item 10) a lost call of the single orbits hands the union a turn of
    that share of its seconds, then the single orbits go again with each try capped at twice that
    turn, and so on, both arms' turns doubling. Which arm proves a bound never matters: every
    proof is valid (facts (b) and (c))."""
    reps, used = ctx.state.get("seed_reps"), ctx.state.get("seed_used")
    if not reps or used is None:
        return False
    perms = ctx.orbit.perms
    known: dict[int, np.ndarray] = {}

    def orbit(i: int) -> np.ndarray:
        # on demand: a proof usually needs only the model's own orbits (hypercube:5, level 2: 120
        # candidates, 1.2 s for all their orbits on each call)
        if i not in known:
            known[i] = orbit_of(perms, np.asarray(reps[i], dtype=np.int64))
        return known[i]

    # lex-leader rows, as in the master: an attack of lb edges that meets every certificate τ
    # times has an image under the group that does too and satisfies the rows, and that image
    # meets the seed rows (a subset of all certificates); so infeasible with them is still a proof
    lex = ctx.options.lex_min_group and len(perms) >= ctx.options.lex_min_group
    order = lex_leader_pairs(perms, ctx.deadline) if lex else None
    ctx.stats["seed_proofs"] = ctx.stats.get("seed_proofs", 0) + 1
    opts = ctx.options
    share = opts.seed_union_share
    solo = bool(opts.seed_solo_tries) and (share > 0 or ctx.stats.get("seed_solo_lost", 0) < opts.seed_solo_losses)
    until: float | None = None  # the union's budget ends (perf_counter); None: no budget
    turn = 0.0  # the union's last budget: each one at least doubles it, so the loop ends
    while True:
        if solo:
            lost, began = ctx.stats.get("seed_solo_lost", 0), time.perf_counter()
            # later turns: at most twice the union's last turn per try, so both arms double
            if _seed_solo(ctx, lb, orbit, order, 2 * turn if turn else None):
                break
            spent = time.perf_counter() - began
            # a lost call (a budget ran out) hands the union as many seconds, times the share;
            # a weak or attack-like y, or nothing to try, hands it the rest (the rule before)
            if share > 0 and ctx.stats.get("seed_solo_lost", 0) > lost:
                turn = max(opts.seed_solo_seconds, share * spent, 2 * turn, 1e-3)
                until = time.perf_counter() + turn
            else:
                solo, until = False, None
        verdict = _seed_union(ctx, lb, orbit, order, until)
        if verdict == "proved":
            break
        if verdict == "failed":
            return False
        ctx.stats["seed_union_out"] = ctx.stats.get("seed_union_out", 0) + 1
    ctx.stats["seed_proved"] = ctx.stats.get("seed_proved", 0) + 1
    return True


def _seed_union(
    ctx: _Target, lb: int, orbit: Callable[[int], np.ndarray], order: np.ndarray | None, until: float | None
) -> str:
    """The union seed model of :func:`_seed_proof`, grown by orbit separation: "proved", "failed"
    (a y that every candidate orbit admits, the rows cap, or the deadline) or "out" (its budget,
    ending at ``until`` on the perf_counter clock, ran out first)."""
    reps, used = ctx.state["seed_reps"], ctx.state["seed_used"]
    tau, m = ctx.tau, ctx.eg.m
    while used:
        rem = _remaining(ctx.deadline)
        if rem is not None and rem <= 0:
            return "failed"
        budget = rem
        if until is not None:
            left = until - time.perf_counter()
            if left <= 0:
                return "out"
            budget = left if rem is None else min(rem, left)
        rows = [r.astype(np.int64) for i in used for r in orbit(i)]
        sol = ctx.augment(
            m, rows, np.full(len(rows), float(tau)), budget, cutoff=lb + 1, order=order, interruptible=True
        )
        if sol.status == INFEASIBLE:
            return "proved"
        if sol.status != OPTIMAL:  # out of time: "out" only if the budget's clock has run out
            ran_out = until is not None and (rem is None or budget < rem)
            return "out" if ran_out and time.perf_counter() >= until - 0.01 else "failed"
        y = sol.x > 0.5
        best, fewest = -1, tau
        for i in range(len(reps)):
            if i not in used:
                hits = int(y[orbit(i)].sum(axis=1).min())
                if hits < fewest:
                    best, fewest = i, hits
        if best < 0 or len(rows) + len(orbit(best)) > ctx.options.seed_orbit_rows:
            return "failed"
        _use_orbit(ctx.state, ctx.master, ctx.orbit, best, orbit(best))
        ctx.stats["seed_orbit_rows"] = len(rows) + len(orbit(best))
        ctx.stats["seed_separations"] = ctx.stats.get("seed_separations", 0) + 1
    return "failed"


def _seed_solo(
    ctx: _Target, lb: int, orbit: Callable[[int], np.ndarray], order: np.ndarray | None, cap: float | None = None
) -> bool:
    """True when one candidate orbit alone proves α_t(τ) > lb (fact (b) of docs/theory.md,
    "Symmetry: seeding a level with whole orbits", holds for any set of certificates, and fact (c)
    lets the lex-leader rows stay). A single orbit is a far smaller MILP than the union, and on
    hypercube:5 the strong ones prove what the union cannot in the same time (docs/design.md,
    item 10).

    Per candidate, ``state["seed_solo"]`` keeps None (untried), -1 (weak: it admitted a y of lb
    edges that is no attack, shown by a restoration of fewer than τ edges; not tried again in
    this level) or [seconds, proved]: its last proof's seconds, or the budget that ran out.
    The order: the *champion* (the fastest last proof) and the other proven ones by their
    seconds, then the untried ones, then those whose budget ran out, until
    options.seed_solo_tries budgets have run out in this call (finding a weak one does not
    count: each is found once per level). A budget is options.seed_solo_growth times the
    orbit's last seconds (an untried one's: the level's slowest target so far), at least
    options.seed_solo_seconds, since proofs grow with τ and a budget too small for them is spent
    for nothing. Before the champion, untried orbits are *challenged*, one after another until one
    is not weak, to beat options.seed_solo_challenge times the champion's last seconds (strong
    orbits differ several times over at some targets and it shows only in their times), so each
    call costs at most that much more. A call that ends with a budget run out is *lost*; after
    options.seed_solo_losses lost calls the level uses the union only (:func:`_seed_proof`), since
    on some levels no single orbit keeps up with it (unless the portfolio of :func:`_seed_proof`
    is on; its later turns pass ``cap``, the most seconds any try of the call may get). A y that
    may be an attack ends the call: then perhaps α_t(τ) = lb, every orbit admits one, and the
    exact search decides. This only orders and budgets the work: a failed or skipped try decides
    nothing."""
    reps, opts, tau, m = ctx.state["seed_reps"], ctx.options, ctx.tau, ctx.eg.m
    times = ctx.state.get("seed_solo")
    if not isinstance(times, list) or len(times) != len(reps):  # a state from before solos
        times = ctx.state["seed_solo"] = [None] * len(reps)

    def attempt(i: int, budget: float) -> str:
        """Orbit i alone for at most ``budget`` seconds: "proved", "weak", "attack" or "out"."""
        rows = [r.astype(np.int64) for r in orbit(i)]
        started = time.perf_counter()
        sol = ctx.augment(
            m, rows, np.full(len(rows), float(tau)), budget, cutoff=lb + 1, order=order, interruptible=True
        )
        spent = time.perf_counter() - started
        ctx.stats["seed_solo_tries"] = ctx.stats.get("seed_solo_tries", 0) + 1
        if sol.status == INFEASIBLE:
            times[i] = [round(spent, 3), True]
            ctx.stats["seed_solo_proved"] = ctx.stats.get("seed_solo_proved", 0) + 1
            return "proved"
        if sol.status == OPTIMAL:
            if int(restoration_heuristic(ctx.eg, sol.x > 0.5, ctx.k).sum()) >= ctx.tau:
                return "attack"  # perhaps a true attack: it says nothing about the orbit
            times[i] = -1
            return "weak"
        times[i] = [round(max(budget, spent), 3), False]  # a larger budget next time
        return "out"

    def budget_left(budget: float) -> float | None:
        rem = _remaining(ctx.deadline)
        return None if rem is not None and rem <= 0 else budget if rem is None else min(budget, rem)

    proved = sorted((t[0], i) for i, t in enumerate(times) if isinstance(t, list) and t[1])
    ran_out = sorted((t[0], i) for i, t in enumerate(times) if isinstance(t, list) and not t[1])
    untried = [i for i, t in enumerate(times) if t is None]
    if proved and opts.seed_solo_challenge > 0:  # untried orbits against the champion's time
        while untried:
            challenge = opts.seed_solo_challenge * proved[0][0]
            budget = budget_left(challenge if cap is None else min(challenge, cap))
            if budget is None:
                return False
            verdict = attempt(untried.pop(0), budget)
            if verdict in ("proved", "attack"):
                return verdict == "proved"
            if verdict == "out":  # the challenge is lost (it does not count as a budget run out)
                break
    slowest = float(ctx.stats.get("slowest_target", 0.0))
    queue = [(opts.seed_solo_growth * t, i) for t, i in proved]
    queue += [(opts.seed_solo_growth * slowest, i) for i in untried]
    queue += [(opts.seed_solo_growth * t, i) for t, i in ran_out]
    timeouts = 0
    for budget, i in queue:
        budget = max(opts.seed_solo_seconds, budget)
        if cap is not None:  # a later turn of the portfolio (_seed_proof)
            budget = min(budget, cap)
        left = budget_left(budget)
        if left is None:
            return False
        if timeouts >= opts.seed_solo_tries:
            break
        verdict = attempt(i, left)
        if verdict in ("proved", "attack"):
            return verdict == "proved"
        if verdict == "out" and left < budget:  # the deadline, not the budget: nothing is lost
            return False
        timeouts += verdict == "out"
    if timeouts:  # a lost lower bound: after options.seed_solo_losses of them, the union only
        ctx.stats["seed_solo_lost"] = ctx.stats.get("seed_solo_lost", 0) + 1
    return False


#: Column 0 paused with a prefix from the frontier DP and the exact next λ_k as its bound: cut at
#: the truncation limit, or its backtracking stopped by the deadline.
PAUSED_DP = ("dp (truncated)", "dp (stopped)")


def column0_dp_into(
    eg: EdgeGraph, state: dict[str, Any], options: EngineOptions = DEFAULT, limit: int | None = None
) -> bool:
    """Fill level 0 from the frontier DP when it applies (and was not tried before). With
    ``limit`` only the cuts of at most ``limit`` edges get witnesses; the level then pauses with
    the DP's exact next value as its pending lower bound (returns False: not done).

    ``stats["column0"]`` says what happened: "dp" (done), "dp (truncated)" or "dp (stopped)"
    (a prefix, cut by the limit or by the deadline during the backtracking: run again when a
    later call needs more rows and has time), "dp-stopped" (the deadline passed in the forward
    pass: run again once there is time), "dp-capped" (over the visit cap of a small K: run again
    for a larger K) and "dp-too-wide" (never again)."""
    from .column0_dp import SMALL_K, DPCapped, DPStopped, column0_by_dp

    tried = state["stats"].get("column0")
    if not state["done"] and (tried in PAUSED_DP or tried == "dp-capped"):
        if tried in PAUSED_DP:  # is the prefix short of this limit's rows?
            wanted = limit is None or int((state.get("pending") or {}).get("lower", 0)) <= limit
        else:  # capped for a small K (column0_dp.MAX_VISITS): for a larger one the DP is worth it
            wanted = limit is None or limit > SMALL_K
        if not wanted or eg.past_stop():
            return False  # what this limit needs is there, or past the deadline: keep what there is
        # a larger limit, a later run, or a K without the visit cap: run the DP again
        state["alpha"], state["attack"], state["restore"] = [], [], []
        state["stats"]["column0"] = tried = None
    if (
        state["alpha"]
        or not options.use_dp
        or tried in ("dp-too-wide", "dp-capped")
        or (tried == "dp-stopped" and eg.past_stop())
    ):
        return state["done"]
    if options.reduce and eg.m and eg.degree.min() == 1:
        return False  # pendant vertices: the level solves the 2-core instead (reductions.py)
    if state.get("blocks") is not None:
        return state["done"]  # an earlier run found G too wide and went block by block: resume that
    try:
        found = column0_by_dp(eg, limit)
    except DPCapped:
        state["stats"]["column0"] = "dp-capped"
        return False
    except DPStopped:
        # not "too wide": a later run (a resume, with its own deadline) tries the DP again
        state["stats"]["column0"] = "dp-stopped"
        return False
    if found is None:
        state["stats"]["column0"] = "dp-too-wide"
        return False
    kmax, cuts = found
    fill_column0(eg, state, cuts, "dp")  # (no deadline: a spanning tree per cut, a quarter of its backtrack)
    if len(cuts) < eg.n - 1:  # truncated (λ_k for the next k exact but above the limit) or stopped
        k = len(cuts) + 2
        reach = np.flatnonzero(kmax >= k)  # kmax covers budgets ≤ limit + 1
        lower = int(reach[0]) if reach.size else len(kmax)
        state["done"] = False
        state["pending"] = {"tau": k - 1, "lower": lower}
        # the next λ_k is above the limit (truncated), or the deadline stopped the backtracking
        stopped = limit is None or lower <= limit
        state["stats"]["column0"] = "dp (stopped)" if stopped else "dp (truncated)"
        return False
    return True


def fill_column0(eg: EdgeGraph, state: dict[str, Any], cuts: list[np.ndarray], how: str) -> None:
    """Level 0 from the minimum k-way cuts (edge masks) for k = 2, 3, ...: α_0(k − 1) = |cut|, the
    cut as the attack and a spanning forest's attacked edges as the restorations."""
    alpha, attack, restore = [], [], []
    for cut in cuts:
        alpha.append(int(cut.sum()))
        attack.append(np.flatnonzero(cut).tolist())
        restore.append(np.flatnonzero(eg.reconnecting(cut)).tolist())
    # all at once: an interruption above leaves the state empty, so a resume runs the DP again
    # (a partly filled level would send the resume down the MILP path without its partition)
    state["alpha"], state["attack"], state["restore"] = alpha, attack, restore
    state["done"] = True
    state["stats"]["column0"] = how


#: A paused column 0 records greedy attacks for at most this many later targets (thinned evenly
#: beyond it) and spends at most AHEAD_SECONDS on them (:func:`_column0_ahead`).
AHEAD_MAX = 256
AHEAD_SECONDS = 1.0


def _thin(records: list[list[Any]]) -> list[list[Any]]:
    """At most AHEAD_MAX of an "ahead" record's attacks: the last one and an even spread of the
    others (any subset is still a valid record: each attack bounds its own target)."""
    if len(records) <= AHEAD_MAX:
        return records
    keep = np.unique(np.linspace(0, len(records) - 1, AHEAD_MAX).round().astype(int))
    return [records[i] for i in keep]


def _column0_ahead(
    eg: EdgeGraph,
    labels: np.ndarray,
    tau: int,
    kbound: np.ndarray,
    top: int,
    hull: dict[int, np.ndarray] | None = None,
) -> dict[str, Any]:
    """Proven bounds on the column-0 targets after τ, recorded when column 0 stops inside τ
    (docs/theory.md, "Bounds under a time limit"), so that the later entries get intervals
    near their values instead of the flat bound of the last exact target.

    * attacks (upper bounds on α_0): from the best partition found for τ + 1 parts, split
      off the node whose split cuts the fewest edges, again and again (each partition's cut
      is an attack that leaves its parts as components, so it forces parts − 1
      restorations); attacks above ``top`` edges are not needed;
    * more attacks from column 0's convex hull when it was computed (``hull``, {k: partition},
      attack_hull.py): each hull partition, and the partitions merged down from it toward the
      previous hull point (attack_hull.merges); of all attacks, those that no other attack forcing
      at least as many restorations with no more edges beats are kept;
    * lower bounds: ``kbound[k] ≤ λ_k = α_0(k − 1)`` (kcut_bounds.kcut_lower_bounds and the
      hull) for every later target.
    """
    from .attack_hull import merges
    from .kcut_bounds import cheapest_node_split

    t_end = time.perf_counter() + AHEAD_SECONDS
    found: list[tuple[int, int, list[int]]] = []  # (restorations forced, edges, attack)
    points = sorted(hull or {})
    for prev, k in zip([1, *points], points, strict=False):  # the hull first, half the time
        if k - 1 < tau:
            continue
        for lab in itertools.chain([hull[k]], merges(eg.u, eg.v, hull[k], max(prev + 1, tau + 1))):
            cut = lab[eg.u] != lab[eg.v]
            size = int(cut.sum())
            if size <= top:
                found.append((int(lab.max()), size, np.flatnonzero(cut).tolist()))
            if time.perf_counter() > t_end - AHEAD_SECONDS / 2:
                break
    comps, lab = eg.components(~(labels[eg.u] != labels[eg.v]))
    while True:
        cut = lab[eg.u] != lab[eg.v]
        size = int(cut.sum())
        if size > top:
            break
        if comps - 1 >= tau:
            found.append((comps - 1, size, np.flatnonzero(cut).tolist()))
        step = cheapest_node_split(eg, lab) if time.perf_counter() < t_end else None
        if step is None:
            break
        lab = lab.copy()
        lab[step[0]] = eg.n  # a label no part has
        comps, lab = eg.components(~(lab[eg.u] != lab[eg.v]))
    # keep the attacks that no other beats (one forcing as many restorations with fewer edges):
    # the record's τ increase and its sizes increase
    records: list[list[Any]] = []
    for forced, size, att in sorted(found, key=lambda r: (-r[0], r[1])):
        if forced >= tau and (not records or size < len(records[-1][1])):
            records.append([forced, att])
    records.reverse()
    k_hi = len(kbound) - 1  # kbound[k] for k = 0..n
    lower = [int(kbound[k]) for k in range(tau + 2, k_hi + 1)]
    return {"attack": _thin(records), "lower_from": tau + 1, "lower": lower}


def _pause_column0(
    state: dict,
    eg: EdgeGraph,
    labels: np.ndarray,
    tau: int,
    lower: int,
    kbound: np.ndarray,
    top: int,
    ahead: bool,
    hull: dict[int, np.ndarray] | None = None,
) -> None:
    """:func:`_pause` for column 0, with the bounds on the later targets (options.ahead)."""
    if ahead:
        state["ahead"] = _column0_ahead(eg, labels, tau, kbound, top, hull)
    _pause(state, tau, lower)


def _solve_column0(
    net: Network,
    eg: EdgeGraph,
    state: dict[str, Any],
    deadline: float | None,
    on_progress: Callable[[dict[str, Any]], None] | None,
    kcut_factory: Callable[..., Any],
    options: EngineOptions = DEFAULT,
    limit: int | None = None,
) -> None:
    """Level 0: α_0(τ) = λ_{τ+1}, the minimum (τ+1)-way cut, for τ = 1..n−1 (F2).

    The frontier DP of :mod:`.column0_dp` gives all of it at once on graphs of small
    pathwidth. Otherwise each step first tries the cheap upper bound "split one more node off the previous optimal
    partition"; when it meets the lower bound λ_k ≥ λ_{k−1} + 1 no MILP is needed. Otherwise
    the partition MILP (:func:`~.highs.solve_kcut`) decides, started from that partition.
    """
    from .attack_hull import attack_hull, merge_to
    from .kcut_bounds import (
        BoundaryDP,
        best_split,
        boundary_profile,
        cheapest_node_split,
        kcut_lower_bounds,
        multistart_splits,
        shattered_sets,
    )
    from .kernel_search import KernelSearch
    from .reductions import blocks, chain_kernel, peel_leaves

    stats = state["stats"]
    if options.reduce:
        peel = peel_leaves(net)
        if peel.peeled:
            _column0_by_peeling(net, eg, state, peel, deadline, on_progress, kcut_factory, options, limit)
            return
        parts = blocks(net) if options.blocks else []
        if len(parts) > 1:

            def column0(part: Any, sub: dict[str, Any], progress: Any, until: float | None) -> None:
                sub_eg = EdgeGraph(part.net)
                sub_eg.stop_at = until  # the block's DP and searches stop where its turn does
                _solve_column0(part.net, sub_eg, sub, until, progress, kcut_factory, options, limit)

            _by_blocks(net, eg, 0, state, parts, deadline, on_progress, column0, limit, options.block_shares)
            return
    if column0_dp_into(eg, state, options, limit) or state["stats"].get("column0") in PAUSED_DP:
        if on_progress is not None:
            on_progress(state)
        return
    edges = np.stack([eg.u, eg.v], axis=1)
    conn, _ = boundary_profile(eg, eg.edge_connectivity())
    exact_beta = BoundaryDP(net.n, list(net.edges)).beta
    if exact_beta is not None:  # the exact profile over all sets bounds connected sets too
        conn = np.maximum(conn, exact_beta)
    # a truncated matrix needs λ_k only while λ_k ≤ limit, and λ_k ≥ k − 1, so k ≤ limit + 2
    kbound = kcut_lower_bounds(conn, eg.degree, None if limit is None else limit + 2)
    split_cache: dict[bytes, Any] = {}
    candidates: dict[str, dict[int, np.ndarray]] = {}  # "starts", "clusters": {k: labels}
    # the partition MILP runs on the chain kernel when there are degree-2 nodes (exact; fewer
    # node-pair variables, and far quicker: options.chain_kernel)
    # (built on first need: most large graphs never reach the MILP)
    graph_kernel = functools.cache(lambda: chain_kernel(net.n, net.edges))  # None: no degree-2 chains
    kernel_of = (lambda: graph_kernel()) if options.chain_kernel else (lambda: None)
    # the search over the kernel's partitions (kernel_search.py), built on first need
    searcher = functools.cache(lambda: KernelSearch(net.n, net.edges, graph_kernel()))
    # column 0's convex hull (attack_hull.py; n max-flows per slope, leafy:400's core 1.6 s), on
    # first need of a partition MILP: its lines raise kbound, its partitions are exact λ_k
    hull_points: dict[int, np.ndarray] = {}

    @functools.cache
    def use_small_cuts() -> None:
        # λ = 2: the side sizes of the 2- and 3-edge cuts raise the profile (docs/theory.md,
        # "Small cuts by size"); about 1 s on 3,000 edges, so only once a target is left open
        if eg.edge_connectivity() != 2 or eg.past_stop():
            return
        fine, _ = boundary_profile(eg, 2, small_cuts=True)
        if exact_beta is not None:
            fine = np.maximum(fine, exact_beta)
        raised = kcut_lower_bounds(fine, eg.degree, None if limit is None else limit + 2)
        np.maximum(kbound, raised[: kbound.size], out=kbound)

    @functools.cache
    def use_hull() -> None:
        hull = attack_hull(net.n, eg.u, eg.v, deadline, None if limit is None else limit + 2)
        np.maximum(kbound, hull.lower()[: kbound.size], out=kbound)
        hull_points.update({k: lab for k, (_, lab) in hull.points.items()})
        stats["hull"] = {"calls": hull.oracle_calls, "points": len(hull.points), "complete": hull.complete}

    most = net.m if limit is None else limit  # the largest attack a row needs

    def offer(other: np.ndarray, value: int | None = None) -> None:
        """Take the partition ``other`` as the target's upper bound and start if it cuts fewer
        edges than the best so far (``value``: its cut, when the caller knows it)."""
        nonlocal ub, split
        if value is None:
            value = int(np.sum(other[eg.u] != other[eg.v]))
        if value < ub:
            ub, split = value, other

    while not state["done"]:
        tau = len(state["alpha"]) + 1
        k = tau + 1
        if k > net.n:
            state["done"] = True
            break
        if not state["alpha"]:
            lam = eg.edge_connectivity()
            side = eg.min_cut_side(lam)
            side = side if side[0] else ~side
            labels = np.where(side, 0, int(np.flatnonzero(~side)[0]))
            cut_value, lb = lam, lam
        else:
            # the previous optimal partition: the components left by its attack (derived, not
            # stored, so it always matches the recorded attack, also after an interruption)
            last = np.zeros(eg.m, dtype=bool)
            last[state["attack"][-1]] = True
            prev = eg.components(~last)[1]
            lb = max(state["alpha"][-1] + 1, int(kbound[k]))
            if state.get("pending") and state["pending"]["tau"] == tau:
                lb = max(lb, int(state["pending"]["lower"]))
            if limit is not None and lb > limit:  # every α_0 ≤ limit is known
                _pause(state, tau, lb)
                return
            step = cheapest_node_split(eg, prev)
            assert step is not None, "k ≤ n, so some part of the (k − 1)-way cut has two nodes"
            v, extra = step
            split = prev.copy()
            split[v] = -1
            ub = state["alpha"][-1] + extra
            if ub > lb:  # the exact cheapest split of one part (boundary DP per part)
                better = best_split(eg, prev, split_cache, deadline)
                if better is not None:
                    offer(better[1], state["alpha"][-1] + better[0])
            # candidate cuts from elsewhere, each computed once on first need: greedy runs from
            # other starting cuts (chains of degree-λ nodes), then every node of a small dense
            # cluster alone (a triangle of a cubic graph; up to 60,000 sets in Python, about 1 s,
            # so not past the deadline)
            for source in ("starts", "clusters"):
                if ub <= lb:
                    break
                if source == "starts" and source not in candidates:
                    top = net.n if limit is None else limit + 1
                    candidates[source] = multistart_splits(eg, eg.edge_connectivity(), top, deadline=deadline)
                elif source not in candidates:
                    rem = _remaining(deadline)
                    candidates[source] = shattered_sets(eg) if rem is None or rem > 0 else {}
                if k in candidates[source]:
                    offer(candidates[source][k])
            # an attack recorded ahead at an earlier pause (a resumed run)
            for tt, att in (state.get("ahead") or {}).get("attack", []):
                if ub <= lb or tt < tau or len(att) >= ub:
                    continue
                cut = np.zeros(eg.m, dtype=bool)
                cut[att] = True
                comps, lab = eg.components(~cut)
                if comps >= k:
                    offer(lab)
                break

            if ub > lb:
                use_small_cuts()
                lb = max(lb, int(kbound[k]))
                if limit is not None and lb > limit:
                    _pause(state, tau, lb)
                    return
            if ub > lb and options.hull:  # the convex hull: a stronger lb, maybe an exact partition
                use_hull()
                lb = max(lb, int(kbound[k]))
                if limit is not None and lb > limit:
                    _pause(state, tau, lb)
                    return
                other = hull_points.get(k)
                above = [j for j in hull_points if j > k]
                if other is None and above:  # merged down from the next hull point: often λ_k
                    other = merge_to(eg.u, eg.v, hull_points[min(above)], k)
                if other is not None:
                    offer(other)
            if ub > lb and options.kernel_search:  # a local search over the kernel's partitions
                rem = _remaining(deadline)
                if rem is None or rem > 0:
                    cap = time.time() + options.kernel_search_seconds
                    starts = [split, prev, *(hull_points[j] for j in sorted(hull_points))]
                    found = searcher().search(
                        starts, k, lb, options.kernel_search_rounds, seed=k, deadline=min(cap, deadline or cap)
                    )
                    searched = stats.setdefault("kernel_search", {"calls": 0, "better": 0, "settled": 0})
                    searched["calls"] += 1
                    before = ub
                    if found is not None:
                        offer(found)
                    searched["better"] += ub < before
                    searched["settled"] += ub <= lb
            labels, cut_value = split, ub  # the best candidate; the MILP below may replace it
            if ub > lb:
                rem = _remaining(deadline)
                if rem is not None and rem <= 0:
                    _pause_column0(state, eg, split, tau, lb, kbound, most, options.ahead, hull_points)
                    return
                kernel = kernel_of()
                kcut_nodes = net.n if kernel is None else len(kernel.nodes)
                if kcut_nodes * (kcut_nodes + 1) // 2 > options.kcut_max_pairs:
                    # the partition MILP has one variable per node pair (r ≤ v): too large to
                    # build; the entry stays a proven interval [lb, ub] instead
                    stats["kcut_too_large"] = stats.get("kcut_too_large", 0) + 1
                    _pause_column0(state, eg, split, tau, lb, kbound, most, options.ahead, hull_points)
                    return
                c_split, lab_split = eg.components(~(split[eg.u] != split[eg.v]))
                start = np.array([np.flatnonzero(lab_split == lab_split[x])[0] for x in range(net.n)])
                sol, lab = kcut_factory(net.n, edges, k, lb, start, rem, kernel)
                stats["master"] += 1
                if sol.status != OPTIMAL:
                    bound = sol.bound if math.isfinite(sol.bound) else lb
                    _pause_column0(
                        state, eg, split, tau, max(lb, math.ceil(bound - EPS)), kbound, most, options.ahead, hull_points
                    )
                    return
                labels, cut_value = lab, int(round(sol.objective))
        attacked = labels[eg.u] != labels[eg.v]
        assert int(attacked.sum()) == cut_value, "partition and cut value disagree"
        comps, _ = eg.components(~attacked)
        assert comps >= k
        state["alpha"].append(int(attacked.sum()))
        state["attack"].append(np.flatnonzero(attacked).tolist())
        state["restore"].append(np.flatnonzero(eg.reconnecting(attacked)).tolist())
        state["pending"] = None
        if on_progress is not None:
            on_progress(state)
    state.pop("ahead", None)  # done: every target is known


def _column0_by_peeling(
    net: Network,
    eg: EdgeGraph,
    state: dict[str, Any],
    peel: Any,
    deadline: float | None,
    on_progress: Callable[[dict[str, Any]], None] | None,
    kcut_factory: Callable[..., Any],
    options: EngineOptions,
    limit: int | None,
) -> None:
    """Column 0 of a graph with pendant vertices from its 2-core (reductions.py): α_0(τ) = τ for
    the first p targets, then p + α_0^{core}(τ − p). The core's level state lives inside this
    one (key "core"), so an interrupted run resumes it."""
    p = len(peel.peeled)
    limit = net.m if limit is None else limit
    state["stats"]["column0"] = f"peeled {p} pendant edges"

    def fill(alpha: list[int], attack: list[list[int]]) -> None:
        # the restorations first, then all three lists in one statement: an interruption while
        # they are computed leaves the previous, consistent state to be saved
        restore = []
        for att in attack:
            cut = np.zeros(net.m, dtype=bool)
            cut[att] = True
            restore.append(np.flatnonzero(eg.reconnecting(cut)).tolist())
        state["alpha"], state["attack"], state["restore"] = alpha, attack, restore

    top = min(p, limit)
    alpha = list(range(1, top + 1))
    attack = [sorted(peel.peeled[:tau]) for tau in alpha]
    if peel.core is None or peel.core.m == 0:  # a tree: every edge is a bridge
        fill(alpha, attack)
        state["done"] = top == p
        state["pending"] = None if state["done"] else {"tau": top + 1, "lower": top + 1}
        return
    if limit <= p:
        fill(alpha, attack)
        state["pending"] = {"tau": top + 1, "lower": top + 1}
        return
    core_state = state.get("core") or new_level_state(0)
    state["core"] = core_state

    def progress(_: dict[str, Any]) -> None:
        merge()
        if on_progress is not None:
            on_progress(state)

    def merge() -> None:
        alpha2 = alpha + [p + a for a in core_state["alpha"]]
        attack2 = attack + [sorted([*peel.peeled, *(peel.core_edges[e] for e in att)]) for att in core_state["attack"]]
        fill(alpha2, attack2)
        state["done"] = bool(core_state["done"])
        pend = core_state.get("pending")
        state["pending"] = None if not pend else {"tau": p + int(pend["tau"]), "lower": p + int(pend["lower"])}
        ahead = core_state.get("ahead")  # the same shift: α_0(τ) = p + α_0^{core}(τ − p)
        state.pop("ahead", None)
        if ahead:
            state["ahead"] = {
                "attack": [
                    [p + tt, sorted([*peel.peeled, *(peel.core_edges[e] for e in att)])] for tt, att in ahead["attack"]
                ],
                "lower_from": p + ahead["lower_from"],
                "lower": [p + x for x in ahead["lower"]],
            }

    core_eg = EdgeGraph(peel.core)
    core_eg.stop_at = eg.stop_at  # the core's DP and searches stop where the level's do
    try:
        _solve_column0(peel.core, core_eg, core_state, deadline, progress, kcut_factory, options, limit - p)
    finally:
        merge()


def _by_blocks(
    net: Network,
    eg: EdgeGraph,
    t: int,
    state: dict[str, Any],
    parts: list[Any],
    deadline: float | None,
    on_progress: Callable[[dict[str, Any]], None] | None,
    solve_part: Callable[..., None],
    limit: int | None = None,
    shares: bool = True,
) -> None:
    """Level t of a graph with a cut vertex from its blocks (docs/theory.md, "Reductions:
    blocks"). A spanning subgraph is (t + 1)-edge-connected iff its part in every block is, and
    c(G − A) − 1 is the sum over the blocks of c(B − A) − 1; so the restorations an attack forces
    add up over the blocks, α_t of G is the min-plus convolution of the blocks' α_t, and an
    optimal attack is the union of the blocks' attacks in the best split of τ. Each block's level
    state lives inside this one (key "blocks"), so an interrupted run resumes it. A block left
    unfinished (deadline, size limit, truncation) contributes its proven lower bounds; the targets
    of G that they cannot decide stay open, with the convolution of the bounds as their proven
    lower bound. ``solve_part(block, its state, progress, deadline)`` advances one block until
    ``deadline``; ``shares``: see options.block_shares."""
    if state["done"]:
        return
    if t == 0:
        state["stats"]["column0"] = f"{len(parts)} blocks"
    subs = state.get("blocks")
    if not isinstance(subs, list) or len(subs) != len(parts):
        subs = state["blocks"] = [new_level_state(t) for _ in parts]
        if t >= 1:  # each block's first t + 1 targets from its own λ, as G's are from λ(G)
            for part, sub in zip(parts, subs, strict=True):
                block_eg = EdgeGraph(part.net)
                seed_level(block_eg, block_eg.edge_connectivity(), sub, limit)
    before = (state["alpha"], state["attack"], state["restore"])  # G's own exact prefix (seeds)
    before_pending = state.get("pending")  # and its proven bound on the next target, if any

    def merge() -> None:
        big = net.m + 1  # above every attack size: "not possible / not known"
        exact = np.zeros(1, dtype=np.int64)  # exact[τ]: cheapest split from exact block values
        low = np.zeros(1, dtype=np.int64)  # low[τ]: cheapest split from proven lower bounds
        choices = []
        for part, sub in zip(parts, subs, strict=True):
            known = np.array([0, *sub["alpha"]], dtype=np.int64)
            # the most restorations a block can force: c(B − A) − 1 ≤ n_B − 1 at level 0, and never
            # more than the attacked edges, ρ_t(A) ≤ |A| ≤ |E_B|; a finished block has all its targets
            top = known.size - 1 if sub["done"] else (part.net.n - 1 if t == 0 else part.net.m)
            bound = np.full(top + 1, big, dtype=np.int64)
            bound[: known.size] = known
            if known.size <= top:  # α_B strictly increases: α_B(τ) ≥ L + (τ − τ_0) from the next τ_0 on
                first = known[-1] + 1
                pend = sub.get("pending")
                if pend and int(pend["tau"]) == known.size:
                    first = max(first, math.ceil(float(pend["lower"]) - EPS))
                bound[known.size :] = np.minimum(big, first + np.arange(top + 1 - known.size))
                raise_by_ahead(bound, sub.get("ahead"), known.size, big)
            exact, pick = _minplus(exact, known, exact.size + top, big)
            low, _ = _minplus(low, bound, low.size + top, big)
            choices.append(pick)
        settled = 1
        while settled < exact.size and exact[settled] < big and exact[settled] == low[settled]:
            settled += 1
        alpha, attack, restore = [], [], []
        for tau in range(1, settled):
            att: list[int] = []
            rest: list[int] = []
            for part, sub, j in zip(parts, subs, _split(choices, tau), strict=True):
                if j:
                    att.extend(part.edges[e] for e in sub["attack"][j - 1])
                    rest.extend(part.edges[e] for e in sub["restore"][j - 1])
            if t == 0:  # the attacked edges of a spanning forest reconnect G
                cut = np.zeros(net.m, dtype=bool)
                cut[att] = True
                rest = np.flatnonzero(eg.reconnecting(cut)).tolist()
            alpha.append(len(att))
            attack.append(sorted(att))
            restore.append(sorted(rest))
        if len(before[0]) > len(alpha):  # G's seeds reach further than the blocks settled so far
            assert before[0][: len(alpha)] == alpha, "the blocks and G's seeds agree"
            alpha, attack, restore = (list(x) for x in before)
            settled = len(alpha) + 1
        # all at once (an interruption above leaves the previous, consistent state)
        state["alpha"], state["attack"], state["restore"] = alpha, attack, restore
        # finished when every target is settled, or (level t ≥ 1) when the rest are impossible
        state["done"] = settled >= exact.size or bool(low[settled:].min() >= big)
        state.pop("ahead", None)
        if t == 0 and not state["done"] and any(sub.get("ahead") for sub in subs):
            state["ahead"] = _blocks_ahead(parts, subs, settled, low, big)
        if state["done"]:
            state["pending"] = None
        else:
            lower = max(int(low[settled]), (alpha[-1] if alpha else 0) + 1)
            if before_pending and int(before_pending["tau"]) == settled:
                lower = max(lower, math.ceil(float(before_pending["lower"]) - EPS))
            state["pending"] = {"tau": settled, "lower": lower}

    def progress(_: dict[str, Any]) -> None:
        if on_progress is not None:  # saves the nested states; G's prefix is merged per block
            on_progress(state)

    merged = time.perf_counter()
    # smallest blocks first: they finish quickly, and once every other block is finished each
    # target the largest block settles settles one of G's (merge() needs exact values of every
    # block up to the split; a block not started leaves G's targets open from the first one)
    order = sorted(range(len(parts)), key=lambda i: (parts[i].net.m, i))
    # under a time limit each block first gets an equal share of the time left (options.block_shares):
    # a block that finishes early hands its rest on, the last one gets all that is left, and a
    # second turn gives what remains to the blocks still unfinished (two hard blocks both start,
    # instead of the second never starting)
    turns = ("share", "rest") if deadline is not None and shares else ("rest",)
    try:
        for turn in turns:
            # the unfinished blocks from here on, this one included (a block's turn changes no
            # other block's state, so passing one takes one off)
            waiting = sum(not sub["done"] for sub in subs)
            for i in order:
                if subs[i]["done"]:
                    continue
                rem = _remaining(deadline)
                if rem is not None and rem <= 0:
                    break
                until = deadline
                if turn == "share" and rem is not None and waiting > 1:
                    until = time.time() + rem / waiting
                solve_part(parts[i], subs[i], progress, until)
                waiting -= 1
                # G's prefix (a convolution over all blocks, O(n²)) at most once a second:
                # hundreds of small blocks would otherwise spend their time merging
                if time.perf_counter() - merged > 1.0:
                    merge()
                    merged = time.perf_counter()
                    if on_progress is not None:
                        on_progress(state)
    finally:
        merge()


def _minplus(acc: np.ndarray, prof: np.ndarray, size: int, big: int) -> tuple[np.ndarray, np.ndarray]:
    """One block's step of the convolution in :func:`_by_blocks`: ``new[τ] = min_j acc[τ − j] +
    prof[j]`` over j < prof.size (capped at ``big``, "not possible / not known"), as an array of
    ``size``, and the first j that attains it (0 where nothing is below ``big``)."""
    new = np.full(size, big, dtype=np.int64)
    pick = np.zeros(size, dtype=np.int64)
    for j in range(prof.size):
        cand = np.minimum(big, acc + prof[j])
        better = cand < new[j : j + acc.size]
        new[j : j + acc.size][better] = cand[better]
        pick[j : j + acc.size][better] = j
    return new, pick


def _split(choices: list[np.ndarray], tau: int) -> list[int]:
    """The best split of τ over the blocks, in block order: each block's share, traced back through
    the picks of :func:`_minplus` from the last block (for a τ whose convolved value is below big)."""
    shares = []
    for pick in reversed(choices):
        j = int(pick[tau])
        shares.append(j)
        tau -= j
    assert tau == 0, "the split of τ over the blocks is complete"
    return shares[::-1]


def raise_by_ahead(bound: np.ndarray, ahead: dict[str, Any] | None, first: int, big: int) -> None:
    """Raise the lower bounds ``bound[τ]`` on α_t(τ) (τ ≥ ``first``, the first unknown target) by
    the k-cut bounds of the level's "ahead" record, then carry each forward with α strictly
    increasing, α(τ) ≥ α(τ') + τ − τ' (docs/theory.md, "Bounds on the later targets of column 0"),
    capped at ``big``. In place; used for a block's bounds (:func:`_by_blocks`) and for G's
    staircases."""
    if not ahead:
        return
    start = int(ahead["lower_from"])
    for i, x in enumerate(ahead["lower"]):
        if first <= start + i < bound.size:
            bound[start + i] = max(int(bound[start + i]), int(x))
    step = np.arange(bound.size - first)
    tail = np.maximum.accumulate(bound[first:] - step) + step
    bound[first:] = np.minimum(big, tail)


def _blocks_ahead(parts: list[Any], subs: list[dict[str, Any]], settled: int, low: np.ndarray, big: int) -> dict:
    """G's "ahead" record (column 0, docs/theory.md "Bounds on the later targets of column 0")
    from its blocks': the restorations an attack forces add up over the blocks (F6 with
    "Reductions: blocks"), so the union of block attacks forcing τ_B each forces Σ τ_B; the
    cheapest such union for each τ is a min-plus convolution of the blocks' upper profiles
    (exact attacks, then their ahead attacks). The lower bounds are the convolution ``low``
    of the blocks' proven bounds that G's pending bound comes from."""
    upper = np.zeros(1, dtype=np.int64)  # upper[τ]: fewest edges of a known union forcing ≥ τ
    choices: list[np.ndarray] = []
    sources: list[list[Any]] = []
    for sub in subs:
        known = [0, *sub["alpha"]]
        recs = (sub.get("ahead") or {}).get("attack", [])
        top = max(len(known) - 1, *(int(tt) for tt, _ in recs)) if recs else len(known) - 1
        prof = np.full(top + 1, big, dtype=np.int64)
        src: list[Any] = [None] * (top + 1)  # ("a", i): exact attack i; ("r", i): ahead record i
        prof[: len(known)] = known
        for j in range(1, len(known)):
            src[j] = ("a", j - 1)
        for i in range(len(recs) - 1, -1, -1):  # the records grow in τ and size: the first with
            tt, att = recs[i]  # τ' ≥ τ is the smallest attack forcing τ
            prof[len(known) : int(tt) + 1] = len(att)
            src[len(known) : int(tt) + 1] = [("r", i)] * max(0, int(tt) + 1 - len(known))
        upper, pick = _minplus(upper, prof, upper.size + top, big)
        choices.append(pick)
        sources.append(src)
    records: list[list[Any]] = []
    for tau in range(upper.size - 1, settled - 1, -1):  # from the top: keep the largest τ per size
        if upper[tau] >= big or (records and upper[tau] >= len(records[-1][1])):
            continue
        att: list[int] = []
        for part, sub, src, j in zip(parts, subs, sources, _split(choices, tau), strict=True):
            if j:
                kind, i = src[j]
                edges = sub["attack"][i] if kind == "a" else sub["ahead"]["attack"][i][1]
                att.extend(part.edges[e] for e in edges)
        records.append([tau, sorted(att)])
    records.reverse()
    lower = [int(x) for x in low[settled + 1 :]]
    return {"attack": _thin(records), "lower_from": settled + 1, "lower": lower}


def _master_step(
    master: Any,
    integer: bool,
    deadline: float | None,
    state: dict,
    tau: int,
    lb: int,
    stats: dict,
    budget: float | None = None,
) -> tuple[str | None, Any]:
    """One master solve, in at most ``budget`` seconds when given; (status to return now, or
    None to go on; the solve). Only the deadline stops the target; a spent budget shows as the
    solve's status "time_limit"."""
    rem = _remaining(deadline)
    if rem is not None and rem <= 0:
        return _pause(state, tau, lb), None
    limit = budget if rem is None else rem if budget is None else min(rem, budget)
    sol = master.solve(integer=integer, time_limit=limit)
    stats["master" if integer else "lp"] += 1
    if sol.status == INFEASIBLE:  # no attack can force τ restorations: the level is complete
        state["done"] = True
        return OPTIMAL, sol
    return None, sol


def _pause(state: dict, tau: int, lower: int) -> str:
    """Stop inside target τ with the proven lower bound ``lower`` kept for the resume."""
    state["pending"] = {"tau": tau, "lower": lower}
    return TIME_LIMIT


def _accept(state: dict, attack: list[int], restore: list[int], m: int) -> str:
    state["alpha"].append(len(attack))
    state["attack"].append(sorted(attack))
    state["restore"].append(sorted(restore))
    state["pending"] = None
    if len(attack) >= m:
        state["done"] = True
    return OPTIMAL


@dataclass
class _Target:
    """Everything one target τ of one level works with (passed to its helpers as one value)."""

    eg: EdgeGraph
    k: int
    tau: int
    state: dict
    master: Any
    orbit: OrbitPool
    deadline: float | None
    stats: dict
    augment: Any
    hint_ub: int
    hint_attack: list[list[int]]  # column 0's witnesses: α_t(τ) ≤ α_0(τ) with the same attack
    options: EngineOptions = DEFAULT
    limit: int = 1 << 62  # targets whose α exceeds this are not needed (a truncated matrix)

    def accept_hint(self) -> str:
        """Settle τ with column 0's witness (once the lower bound has reached α_0(τ))."""
        return _accept(self.state, self.hint_attack[self.tau - 1], [], self.eg.m)

    def add_cert(self, s: np.ndarray) -> None:
        """Pool certificate S (an edge mask) in the level state, the orbit pool and the master."""
        idx = np.flatnonzero(s).astype(np.int32)
        if self.orbit.add(idx):
            self.state["pool"].append(idx.tolist())
            self.master.add([idx])

    def add_images(self, y: np.ndarray) -> bool:
        """Pool the images of pooled certificates that ``y`` violates; True if there were any."""
        rows = self.orbit.violated(y, self.tau, self.options.orbit_rows)
        if rows:
            self.state["pool"].extend(r.tolist() for r in rows)
            self.master.add(rows)
        return bool(rows)


def _separate_point(ctx: _Target, y: np.ndarray, exact: bool) -> bool | None:
    """Pool a certificate row violated by the fractional point y: images of pooled rows first,
    then reverse-delete on y, then (``exact``) the minimum-weight certificate MILP. True when a
    row was added; False when none exists (exact) or none was found (heuristic only); None
    when the exact separation ran out of time."""
    if ctx.add_images(y):
        return True
    s = certificate_heuristic(ctx.eg, y > 0.5, ctx.k, weight=y + 1e-9 * np.arange(ctx.eg.m)[::-1])
    if float(y[s].sum()) < ctx.tau - EPS:
        ctx.add_cert(s)  # reverse-delete over every edge: already a minimal certificate
        return True
    if not exact:
        return False
    ctx.stats["exact_lp"] = ctx.stats.get("exact_lp", 0) + 1
    status, cert = weighted_certificate(
        ctx.eg, y, ctx.k, ctx.tau - EPS, ctx.state["cuts"], ctx.deadline, ctx.stats, ctx.augment
    )
    if status == TIME_LIMIT:
        return None
    if status == OPTIMAL and float(y[cert].sum()) < ctx.tau - EPS:
        ctx.add_cert(cert)
        return True
    return False


def _lp_phase(ctx: _Target, lb: int, exact: bool) -> tuple[str | None, int]:
    """Raise the lower bound ``lb`` on α_t(τ) by the LP relaxation of the master.

    Any subset of certificate rows gives a relaxation, so ⌈LP⌉ is a valid lower bound at
    every round. Rows come from the images of pooled certificates, the reverse-delete
    heuristic on the fractional point, and (``exact``) the minimum-weight certificate under
    the weights y, an exact separation MILP: when it finds nothing the LP bound is the one of
    the full certificate family (measured on grid:6x6, that bound equals α_1(τ) for every τ
    tried, where the heuristic rows alone stall at the trivial α_1(τ−1) + 1).
    Returns (a status to return from the target now, or None; the new lb).
    """
    if not exact and not ctx.orbit.rows:  # no rows: the LP optimum is lb itself
        return None, lb
    for _ in range(ctx.options.exact_lp_rounds if exact else 40):
        stop, sol = _master_step(ctx.master, False, ctx.deadline, ctx.state, ctx.tau, lb, ctx.stats)
        if stop is not None:
            return stop, lb
        if sol.status != OPTIMAL:
            break
        lb = max(lb, math.ceil(sol.objective - EPS))
        if lb >= ctx.hint_ub:
            return ctx.accept_hint(), lb
        if lb > ctx.limit:  # a truncated matrix needs no more: α_t(τ) > limit is proven
            return _pause(ctx.state, ctx.tau, lb), lb
        if _separate_point(ctx, np.clip(sol.x, 0.0, 1.0), exact):
            continue
        break
    return None, lb


class _OutOfTime(Exception):
    pass


def _check_attack(ctx: _Target, attacked: np.ndarray, extra: bool = False) -> np.ndarray | None:
    """The restoration if ρ_t(attacked) ≥ τ (exact), else None after pooling violated rows:
    images of pooled rows, the reverse-delete certificate (with ``extra``, also up to
    options.extra_certs randomised orders of it: more rows per expensive master solve), or the
    certificate left by the exact restoration. Raises _OutOfTime at the deadline."""
    if ctx.add_images(attacked.astype(float)):
        return None
    ctx.stats["separations"] += 1
    keep = restoration_heuristic(ctx.eg, attacked, ctx.k)
    if int(keep.sum()) < ctx.tau:
        # the row: the rest of certificate_heuristic's reverse-delete (unattacked edges), which
        # leaves a minimal certificate, so no second minimalising pass is needed
        if ctx.k == 1:
            s = certificate_heuristic(ctx.eg, attacked, 1)
        else:
            s = ctx.eg.reverse_delete(~attacked | keep, ctx.k, np.flatnonzero(~attacked))
        ctx.add_cert(s)
        if extra:  # (add_cert skips certificates already pooled)
            rng = np.random.default_rng(len(ctx.state["pool"]))
            for _ in range(ctx.options.extra_certs):
                weight = attacked + 0.5 * rng.random(ctx.eg.m)
                more = certificate_heuristic(ctx.eg, attacked, ctx.k, weight=weight)  # minimal already
                if int(np.sum(more & attacked)) < ctx.tau:
                    ctx.add_cert(more)
        return None
    status, rho, restore, _ = exact_restore(
        ctx.eg, attacked, ctx.k, ctx.state["cuts"], ctx.deadline, ctx.stats, ctx.augment
    )
    if status != OPTIMAL:
        raise _OutOfTime
    if rho >= ctx.tau:
        return restore
    missed = ~attacked | restore  # a certificate the attack meets fewer than τ times
    ctx.add_cert(minimalise(ctx.eg, missed, ctx.k, attacked))
    if extra and ctx.options.more_minimal:
        _more_minimal(ctx, missed, attacked)
    return None


def _settle(ctx: _Target, attacked: np.ndarray, lb: int) -> str | None:
    """Check a candidate of lb edges (lb proven) exactly: "optimal" when it forces τ
    restorations (then α_t(τ) = lb, recorded), "time_limit" at the deadline (lb kept), None
    when it fails (its violated rows are pooled)."""
    try:
        restore = _check_attack(ctx, attacked, extra=True)
    except _OutOfTime:
        return _pause(ctx.state, ctx.tau, lb)
    if restore is None:
        return None
    return _accept(ctx.state, np.flatnonzero(attacked).tolist(), np.flatnonzero(restore).tolist(), ctx.eg.m)


def _more_minimal(ctx: _Target, superset: np.ndarray, attacked: np.ndarray) -> None:
    """Pool up to options.extra_certs more minimal certificates inside ``superset``, a certificate that
    the attack meets fewer than τ times: every subset of it is violated by the attack too,
    and different deletion orders of its unattacked edges give different rows (measured in
    one run on grid:6x6: 6.1 s without them, 2.2 s with them)."""
    rng = np.random.default_rng(len(ctx.state["pool"]))
    kept = np.flatnonzero(superset & ~attacked)
    hit = np.flatnonzero(superset & attacked)
    for _ in range(ctx.options.extra_certs):
        order = np.concatenate([hit, rng.permutation(kept)])
        ctx.add_cert(ctx.eg.reverse_delete(superset, ctx.k, order))


def _small_master(ctx: _Target, lb: int) -> tuple[str | None, int]:
    """Row generation with the integer master solved by :func:`~.cover_bb.min_cover` (small
    graphs: a HiGHS call costs more than the search). Each optimum of the pooled rows is a
    proven lower bound; a candidate that passes the exact check is α_t(τ). Returns (a status
    to return now, or None when the search gave up and the HiGHS path takes over; the lb)."""
    m = ctx.eg.m
    while True:
        rem = _remaining(ctx.deadline)
        if rem is not None and rem <= 0 or lb > ctx.limit:
            return _pause(ctx.state, ctx.tau, lb), lb
        rows = [*ctx.orbit.rows, np.arange(m)]
        need = np.array([float(ctx.tau)] * len(ctx.orbit.rows) + [float(lb)])
        try:
            got = min_cover(m, rows, need, node_limit=ctx.options.small_master_nodes)
        except ValueError:  # no attack at all meets the rows: τ restorations cannot be forced
            ctx.state["done"] = True
            return OPTIMAL, lb
        ctx.stats["small_master"] = ctx.stats.get("small_master", 0) + 1
        if got is None:  # too big for the search: HiGHS for the rest of this level
            ctx.stats["small_master_gave_up"] = 1
            return None, lb
        lb = max(lb, int(got.sum()))
        if lb >= ctx.hint_ub:
            return ctx.accept_hint(), lb
        stop = _settle(ctx, got, lb)
        if stop is not None:
            return stop, lb


def _extension_pairs(inc: np.ndarray, base: np.ndarray, tau: int, j: int) -> list[tuple[int, ...]]:
    """Sets of j ∈ {1, 2} edges outside ``base`` that lift every pooled row to at least τ."""
    need = tau - inc @ base
    if need.max(initial=0) > j:
        return []
    free = np.flatnonzero(base < 0.5)
    rows1 = inc[need >= 1][:, free]
    if j == 1:
        ok = rows1.min(axis=0, initial=1) > 0.5
        return [(int(free[i]),) for i in np.flatnonzero(ok)]
    miss = 1.0 - rows1
    both_missing = miss.T @ miss  # rows needing a hit that neither edge of the pair hits
    rows2 = inc[need >= 2][:, free]
    n2 = rows2.shape[0]
    bad2 = n2 - rows2.T @ rows2  # rows needing two hits that miss an edge of the pair
    ok = (both_missing < 0.5) & (bad2 < 0.5)
    a, b = np.nonzero(np.triu(ok, 1))
    return [(int(free[x]), int(free[y])) for x, y in zip(a.tolist(), b.tolist(), strict=True)]


def _extend_previous(ctx: _Target, lb: int, tries: int = 6) -> str | None:
    """Primal heuristic before the integer master: the witness of τ − 1 plus one or two edges.

    α_t(τ) ≥ lb is proven, so an attack of exactly lb edges with ρ_t ≥ τ settles the target.
    Candidates must already meet every pooled row (a matrix product picks the pairs); each is
    then checked like a master solution, and every failure adds rows to the master.
    """
    if not ctx.state["attack"]:
        return None
    base = np.zeros(ctx.eg.m, dtype=bool)
    base[ctx.state["attack"][-1]] = True
    j = lb - int(base.sum())
    if j not in (1, 2):
        return None
    if ctx.orbit.rows:
        cands = _extension_pairs(ctx.orbit.incidence(), base.astype(float), ctx.tau, j)[:tries]
    else:  # no rows yet (the top level often has none): every set of j edges qualifies
        cands = list(itertools.islice(itertools.combinations(np.flatnonzero(~base).tolist(), j), tries))
    for cand in cands:
        attacked = base.copy()
        attacked[list(cand)] = True
        ctx.stats["extensions"] = ctx.stats.get("extensions", 0) + 1
        try:
            restore = _check_attack(ctx, attacked)
        except _OutOfTime:
            return None  # the caller meets the deadline at its next solve
        if restore is not None:
            return _accept(ctx.state, np.flatnonzero(attacked).tolist(), np.flatnonzero(restore).tolist(), ctx.eg.m)
    return None


def local_seed(k: int, tau: int, lb: int) -> int:
    """The local search's seed for target τ of a level (k = t + 1) at lower bound lb: fixed per
    target and bound, so a run repeats itself (plain and protected levels alike)."""
    return 1_000_003 * k + tau + 7919 * lb


def local_candidate(
    inc: np.ndarray,
    tau: int,
    lb: int,
    start: np.ndarray | None,
    steps: int,
    seed: int,
    allowed: np.ndarray | None = None,
    deadline: float | None = None,
) -> np.ndarray | None:
    """An attack of exactly lb edges (among the ``allowed`` ones) that meets every row of the
    0/1 matrix ``inc`` (the pooled certificates) τ times, found by a swap local search, or None
    (also once ``deadline`` has passed: a move costs rows × M, milliseconds on large graphs).

    When α_t(τ) ≥ lb is proven, such an attack is an optimal solution of the integer master (any
    set of lb edges feasible for the pooled rows is one), so it is checked exactly like a master
    solution, at a fraction of a HiGHS solve's cost. The search only ever proposes; a None sends
    the target to the master, which decides.

    Moves swap one attacked edge i for one unattacked edge j. With s_r = τ − (row r's hits), the
    total deficit Σ_r max(0, s_r) changes by P_i − Q_j − T_ij, where P_i counts the rows through
    i with s_r ≥ 0 (they lose a hit they need), Q_j those through j with s_r ≥ 1 (they gain one
    they need) and T_ij the rows with s_r = 0 through both (they lose and gain). The best move
    not undoing one of the last few is taken (min-conflicts with a short tabu list).
    """
    m = inc.shape[1]
    ok = np.ones(m, dtype=bool) if allowed is None else np.asarray(allowed, dtype=bool)
    if not inc.shape[0] or not 0 < lb < int(ok.sum()):
        return None
    rng = np.random.default_rng(seed)
    y = np.zeros(m, dtype=bool)
    if start is not None:
        y[np.flatnonzero(np.asarray(start, dtype=bool) & ok)[:lb]] = True
    while y.sum() < lb:  # fill up with the edges on the most rows short of τ
        short = (inc @ y) < tau
        score = inc[short].sum(axis=0) + rng.random(m) * 0.5
        score[y | ~ok] = -np.inf
        y[int(np.argmax(score))] = True
    tabu = np.full(m, -1)
    for step in range(steps):
        slack = tau - inc @ y
        if slack.max() <= 0:
            return y
        if deadline is not None and time.time() > deadline:
            return None
        need, short, tight = slack >= 0, slack >= 1, slack == 0
        inside, outside = np.flatnonzero(y), np.flatnonzero(~y & ok)
        if not outside.size:
            return None
        p_i = need @ inc[:, inside]
        q_j = short @ inc[:, outside]
        t_ij = inc[tight][:, inside].T @ inc[tight][:, outside]
        delta = p_i[:, None] - q_j[None, :] - t_ij + rng.random(t_ij.shape) * 0.01
        delta[tabu[inside] > step, :] = np.inf
        delta[:, tabu[outside] > step] = np.inf
        if not np.isfinite(delta).any():
            return None
        a, b = np.unravel_index(int(np.argmin(delta)), delta.shape)
        i, j = int(inside[a]), int(outside[b])
        y[i], y[j] = False, True
        tabu[i] = tabu[j] = step + 3
    return None


class _NodeLP:
    """The master LP of the orbital search over a working subset of the pooled rows.

    A HiGHS re-solve costs time in proportion to the rows even when nothing changed (about
    6 µs a row here: 20 ms at 3,451 rows of hypercube:5), and at a node with fixings most pooled
    rows are slack. So the node LP starts with no certificate rows and takes in the pooled rows
    its solution violates, most violated first, until it violates none: that solution is then
    feasible, hence optimal, for the LP over the whole pool, so every bound and pruning is the
    one of the full LP (and any subset of certificate rows would still give a valid bound).
    """

    CHUNK = 100  # most rows taken in per round
    AGE = 2  # a row slack at this many node solutions in a row leaves the LP (icosahedron: 1–5 all 21–25 s)

    def __init__(self, ctx: _Target, size: int):
        self.ctx = ctx
        self.lp = CoverMaster(ctx.eg.m)
        self.lp.set_targets(ctx.tau, size)
        self.order = np.zeros(0, dtype=np.int64)  # the orbit row of each LP certificate row
        self.age = np.zeros(0, dtype=np.int64)
        self.seen: tuple[np.ndarray, np.ndarray] | None = None  # (y, pooled rows' values) of the last take_violated

    def settled(self, y: np.ndarray) -> None:
        """After a node's last LP: age the slack rows and drop the old ones (a slack row is
        basic, so dropping it keeps the basis and the next solve warm)."""
        if not self.order.size:
            return
        # take_violated has just computed the pooled rows' values at this y (and found none violated)
        value = self.seen[1] if self.seen is not None and self.seen[0] is y else self.ctx.orbit.incidence() @ y
        slack = value[self.order] > self.ctx.tau + EPS
        self.age = np.where(slack, self.age + 1, 0)
        old = np.flatnonzero(self.age >= self.AGE)
        if old.size:
            self.ctx.stats["node_rows_dropped"] = self.ctx.stats.get("node_rows_dropped", 0) + int(old.size)
            self.lp.drop(old)
            self.order = np.delete(self.order, old)
            self.age = np.delete(self.age, old)

    def take_violated(self, y: np.ndarray) -> bool:
        """Add the pooled rows that y violates (up to CHUNK); True if there were any."""
        value = self.ctx.orbit.incidence() @ y
        self.seen = (y, value)
        short = value < self.ctx.tau - EPS
        short[self.order] = False  # rows already in the LP
        bad = np.flatnonzero(short)
        if not bad.size:
            return False
        bad = bad[np.argsort(value[bad], kind="stable")[: self.CHUNK]]
        self.order = np.r_[self.order, bad]
        self.age = np.r_[self.age, np.zeros(bad.size, dtype=np.int64)]
        self.lp.add([self.ctx.orbit.rows[i] for i in bad.tolist()])
        return True


def _node_lp(ctx: _Target, size: int, node: _NodeLP | None = None) -> np.ndarray | None:
    """The master LP at the current bounds, separated (exactly with options.node_exact); None when no attack of ``size``
    edges can satisfy it (LP infeasible or above ``size``), else the fractional point. With
    ``node`` the LP is solved over its working rows (:class:`_NodeLP`), else on the master."""
    lp = ctx.master if node is None else node.lp
    for _ in range(ctx.options.exact_lp_rounds):
        rem = _remaining(ctx.deadline)
        if rem is not None and rem <= 0:
            raise _OutOfTime
        sol = lp.solve(integer=False, time_limit=rem)
        ctx.stats["lp"] += 1
        if sol.status == INFEASIBLE:
            return None
        if sol.status != OPTIMAL:
            raise _OutOfTime
        if sol.objective > size + EPS:
            return None
        y = np.clip(sol.x, 0.0, 1.0)
        if node is not None and node.take_violated(y):
            continue
        added = _separate_point(ctx, y, ctx.options.node_exact)
        if added is None:
            raise _OutOfTime
        if added:
            continue
        if node is not None:
            node.settled(y)
        return y
    raise _OutOfTime  # pragma: no cover - exact_lp_rounds is far above what any graph needed


def _orbital_search(ctx: _Target, size: int) -> tuple[str, np.ndarray | None, np.ndarray | None]:
    """Is there an attack of exactly ``size`` edges with ρ_t ≥ τ? Orbital branching.

    Depth-first branch-and-bound on the master LP (rows from pooled images and reverse-delete
    at every node, exact separation with options.node_exact; integer nodes are checked exactly), branching on
    an orbit O of the edges under the automorphisms that keep the node's fixings: one child
    fixes a representative e ∈ O to 1 (by symmetry it stands for every attack using some edge
    of O), the other fixes all of O to 0 (Ostrowski, Linderoth, Rossi and Smriglio, "Orbital
    branching", Math. Program. 2011). Every row found is global, so the pool only grows.
    Returns ("found", attack, restore), ("infeasible", None, None) or ("gave_up", None, None)
    after options.orbital_nodes nodes; raises _OutOfTime at the deadline.
    """
    perms = ctx.orbit.perms
    empty = np.zeros(0, dtype=np.int64)
    stack: list[tuple[np.ndarray, np.ndarray]] = [(empty, empty)]
    nodes = 0
    node = _NodeLP(ctx, size) if ctx.options.node_rows and isinstance(ctx.master, CoverMaster) else None
    lp = ctx.master if node is None else node.lp  # (the node LP has no symmetry-breaking rows)
    lex = node is None and getattr(ctx.master, "order_active", False)
    if lex:
        ctx.master.use_order(False)
    try:
        while stack:
            ones, zeros = stack.pop()
            nodes += 1
            ctx.stats["orbital_nodes"] = ctx.stats.get("orbital_nodes", 0) + 1
            if nodes > ctx.options.orbital_nodes:
                return "gave_up", None, None
            lp.set_fixings(ones, zeros)
            y = _node_lp(ctx, size, node)
            if y is None:
                continue
            frac = (y > EPS) & (y < 1 - EPS)
            if not frac.any():
                attacked = y > 0.5
                restore = _check_attack(ctx, attacked)
                if restore is not None:
                    return "found", attacked, restore
                stack.append((ones, zeros))  # a row was added: solve this node again
                continue
            e = int(np.flatnonzero(frac)[np.argmax(y[frac])])
            label = edge_orbits(stabiliser(perms, ones, zeros))
            orb = np.flatnonzero(label == label[e])
            stack.append((ones, np.union1d(zeros, orb)))
            stack.append((np.union1d(ones, [e]), zeros))
        return "infeasible", None, None
    finally:
        lp.set_fixings(empty, empty)
        if lex:
            ctx.master.use_order(True)


def _solve_tau(
    eg: EdgeGraph,
    k: int,
    tau: int,
    lb: int,
    state: dict,
    master: Any,
    orbit: OrbitPool,
    deadline: float | None,
    stats: dict,
    augment: Any,
    options: EngineOptions = DEFAULT,
    limit: int | None = None,
) -> str:
    m = eg.m
    limit = m if limit is None else limit
    # Column 0 bounds every level: ρ_t ≥ ρ_0, so α_t(τ) ≤ α_0(τ) with the same witness.
    hint = state.get("hint") or {"alpha": [], "attack": []}
    hint_ub = hint["alpha"][tau - 1] if tau <= len(hint["alpha"]) else m + 1
    # (it is not passed as a MIP start: measured, that slows HiGHS down several times)
    ctx = _Target(eg, k, tau, state, master, orbit, deadline, stats, augment, hint_ub, hint["attack"], options, limit)
    if lb >= hint_ub:
        return ctx.accept_hint()
    # (highspy only: with --solver NAME every master goes to that solver, as asked; the local
    # search below only proposes candidates, which are checked exactly either way)
    if m <= options.small_master_edges and isinstance(master, CoverMaster) and not stats.get("small_master_gave_up"):
        stop, lb = _small_master(ctx, lb)
        if stop is not None:
            return stop
    stop, lb = _lp_phase(ctx, lb, exact=False)
    if stop is not None:
        return stop
    exact_done = not options.exact_lp
    tried_extend = False
    orbital_ok = hasattr(master, "set_fixings") and len(orbit.perms) >= options.orbital_min_group
    use_orbital = False
    # HiGHS's seconds on the current lb, and the lb at which orbital B&B gave up (if any)
    mip_spent, mip_lb, gave_up_lb = 0.0, lb, -1
    seed_tried = -1  # the lb on which the seeded orbits alone were tried
    # the local search's start (the last candidate that failed) and its misses on this lb
    last: np.ndarray | None = None
    local_misses = 0
    while True:
        if lb > m:
            state["done"] = True
            return OPTIMAL
        if lb > limit:
            return _pause(state, tau, lb)
        if lb != mip_lb:
            mip_spent, mip_lb, local_misses = 0.0, lb, 0
        master.set_targets(tau, lb)
        if not tried_extend:
            tried_extend = True
            stop = _extend_previous(ctx, lb)
            if stop is not None:
                return stop
            if options.exact_before_mip and not exact_done:
                exact_done = True
                stop, lb2 = _lp_phase(ctx, lb, exact=True)
                if stop is not None:
                    return stop
                if lb2 > lb:
                    lb, tried_extend = lb2, False
                continue
        if use_orbital:
            use_orbital = False
            if seed_tried != lb:
                seed_tried = lb
                if _seed_proof(ctx, lb):
                    lb += 1
                    if lb >= hint_ub:
                        return ctx.accept_hint()
                    continue
            try:
                verdict, attack, restore = _orbital_search(ctx, lb)
            except _OutOfTime:
                return _pause(state, tau, lb)
            if verdict == "found":
                return _accept(state, np.flatnonzero(attack).tolist(), np.flatnonzero(restore).tolist(), m)
            if verdict == "infeasible":  # proven: no attack of lb edges forces τ restorations
                lb += 1
                if lb >= hint_ub:
                    return ctx.accept_hint()
                continue
            gave_up_lb = lb
        if options.local_steps and exact_done and local_misses < 2:
            # a cheap proposal first: most master solves only find a candidate that then fails
            seed = local_seed(k, tau, lb)
            cand = local_candidate(orbit.incidence(), tau, lb, last, options.local_steps, seed, deadline=deadline)
            if cand is None:
                local_misses += 1
            else:
                stats["local"] = stats.get("local", 0) + 1
                stop = _settle(ctx, cand, lb)
                if stop is not None:
                    return stop
                last = cand
                continue
        # HiGHS first, for options.mip_first_seconds in all on this lb (one long solve or many short
        # re-solves that each find a candidate that fails); then a symmetric proof goes to
        # orbital B&B
        short = orbital_ok and exact_done and gave_up_lb != lb
        budget = max(options.mip_first_seconds - mip_spent, 0.05) if short else None
        started = time.perf_counter()
        stop, sol = _master_step(master, True, deadline, state, tau, lb, stats, budget)
        mip_spent += time.perf_counter() - started
        if stop is not None:
            return stop
        out_of_budget = (
            short
            and (mip_spent >= options.mip_first_seconds or sol.status == TIME_LIMIT)
            and (deadline is None or time.time() < deadline)
        )
        if out_of_budget and sol.status == TIME_LIMIT:
            use_orbital = True
            continue
        if sol.status != OPTIMAL:
            bound = sol.bound if math.isfinite(sol.bound) else lb
            return _pause(state, tau, max(lb, math.ceil(bound - EPS)))
        attacked = sol.x > 0.5
        size = int(attacked.sum())
        lb = max(lb, size)
        if lb >= hint_ub:
            return ctx.accept_hint()
        stop = _settle(ctx, attacked, lb)
        if stop is not None:
            return stop
        last, local_misses = attacked, 0
        use_orbital = out_of_budget and size == lb
        if not exact_done:
            # the master's first candidate failed: α_t(τ) may exceed lb, so tighten the LP first
            exact_done = True
            stop, lb = _lp_phase(ctx, lb, exact=True)
            if stop is not None:
                return stop
