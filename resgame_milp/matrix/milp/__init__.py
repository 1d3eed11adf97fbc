"""The exact MILP engine for λ̂_G (``method="milp"``): levels, bounds, witnesses, resume.

λ̂_G is assembled from one staircase per connectivity level t = 0..λ−1 (see
:mod:`.levels`): with D_t(a) = max{τ : α_t(τ) ≤ a} − 1,

* d ≤ D_0(a): λ̂_G(a, d) = −(D_0(a) + 1) + d  (F2 with F3: the graph stays disconnected);
* otherwise  λ̂_G(a, d) = min{t ≥ 1 : d ≤ D_t(a)}, or λ when there is none (F5–F6).

Levels are independent, so they run in parallel (``jobs`` processes, or a Dask cluster via
``scheduler``). Each level's state is written to the cache after every solved target, so an
interrupted or timed-out run resumes where it stopped. When the time limit passes, every
entry carries proven bounds from the partial staircases (α_t strictly increasing, the F4
bounds) and the status ``"time_limit"``.
"""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

import numpy as np

from ...graphs import Network
from .. import cache as _cache
from ..result import OPTIMAL, LambdaHatMatrix
from ..witnesses import WitnessBuilder, WitnessTable
from .graphops import EdgeGraph, LambdaUnfinished
from .levels import (
    check_level_state,
    column0_dp_into,
    consistent_prefix,
    exact_restore,
    level_attack,
    new_level_state,
    next_target_bound,
    raise_by_ahead,
    restoration_heuristic,
    seed_level,
    settle_from_bounds,
    solve_level,
)
from .options import DEFAULT, EngineOptions
from .parallel import executor, stop_workers

__all__ = ["EngineOptions", "milp_matrix", "best_recovery"]

#: Seconds past the time limit that witness extraction may still use; the rows it does not reach
#: keep their proven values as bounds (lower == upper) with status "time_limit" and no witness.
WITNESS_GRACE = 1.0


def backend(solver: str, options: EngineOptions = DEFAULT) -> dict[str, Any]:
    """The three MILPs for ``solver``: highspy directly (default) or through Pyomo."""
    if solver in ("highspy", "", None):
        from .highs import CoverMaster, solve_augmentation, solve_kcut

        augment = functools.partial(
            solve_augmentation, small_columns=options.small_cover_columns, small_nodes=options.small_cover_nodes
        )
        return {"master_factory": CoverMaster, "kcut_factory": solve_kcut, "augment": augment}
    from .pyomo_backend import make_pyomo_augmentation, make_pyomo_kcut, make_pyomo_master

    return {
        "master_factory": make_pyomo_master(solver),
        "kcut_factory": make_pyomo_kcut(solver),
        "augment": make_pyomo_augmentation(solver),
    }


def _run_level(
    net: Network,
    t: int,
    state: dict,
    deadline: float | None,
    cache_dir: str | None,
    solver: str,
    options: EngineOptions = DEFAULT,
    show: Callable[[dict[str, Any]], None] | None = None,
    limit: int | None = None,
    share: float | None = None,
) -> dict[str, Any]:
    """One level, in this or a worker process; saves its state after every solved τ. The
    options travel with the call (a frozen dataclass pickles), so workers run the same variant.
    With ``share`` (a fraction in (0, 1]) the level's share of the time left when it starts
    ends after that fraction of it (options.level_shares; see solve_level's ``share_until``)."""
    share_until = None
    if share is not None and deadline is not None:
        now = time.time()
        share_until = min(deadline, now + share * max(0.0, deadline - now))

    def save(st: dict[str, Any]) -> None:
        if show is not None:
            show(st)
        if cache_dir is not None:
            _cache.save(Path(cache_dir), net, {"level": consistent_prefix(st)}, kind=f"level{t}")

    try:
        solve_level(
            net,
            t,
            state,
            deadline,
            on_progress=save,
            options=options,
            limit=limit,
            share_until=share_until,
            **backend(solver, options),
        )
    finally:
        save(state)
    return state


def _slots(jobs: int, client: Any) -> int:
    """How many levels run at once: the worker processes, or the Dask cluster's threads."""
    if client is None:
        return max(1, jobs)
    try:
        workers = client.scheduler_info().get("workers", {})
        return max(1, jobs, sum(int(w.get("nthreads", 1)) for w in workers.values()))
    except Exception:  # an unanswered query only costs parallelism, never a result
        return max(1, jobs)


def _first_turn_share(slots: int, waiting: int) -> float:
    """The fraction of the time left that a level starting its first turn may use
    (options.level_shares): ``slots`` levels run at once and ``waiting`` levels, this one
    included, still wait for their turn."""
    return min(1.0, slots / waiting)


def _run_in_pool(
    pool: Any,
    slots: int,
    net: Network,
    todo: list[int],
    first_turn: bool,
    states: list[dict],
    run_args: tuple[Any, ...],
) -> Iterator[int]:
    """Run the levels ``todo`` in ``pool``, at most ``slots`` at a time in this order, and yield each
    level once its state is back in ``states``. In a first turn (options.level_shares) a level
    submitted while w other levels wait gets at most slots / (w + 1) of the time left (all of it
    once no more levels than slots wait), as in the serial turn, so one stuck level cannot hold up
    the levels queued behind it. Levels already running are not counted: they may end at once, and
    a level paused too early loses its integer master's search (icosahedron, 2 jobs, 20 s:
    counting them left 66 entries open, 62 without shares)."""
    waiting = list(todo)
    running: dict[Any, int] = {}
    while waiting or running:
        while waiting and len(running) < slots:
            t = waiting.pop(0)
            share = _first_turn_share(slots, len(waiting) + 1) if first_turn else None
            running[pool.submit(_run_level, net, t, states[t], *run_args, share)] = t
        finished, _ = wait(list(running), return_when=FIRST_COMPLETED)
        for fut in finished:
            t = running.pop(fut)
            states[t] = fut.result()
            yield t


def _staircases(
    states: list[dict], m: int, lam: int, cols: int | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """D_lo, D_hi of shape (λ, cols) (default cols = M + 1: a = 0..M) from the (possibly partial)
    level states, and for each (t, a) the level whose own staircase gives D_lo[t, a] (its attack
    witnesses that bound). Every rule below acts on each column a alone, so a truncated matrix
    needs only its rows' columns (complete:447, K = 3: 3 × 446 × 99,682 entries otherwise)."""
    cols = m + 1 if cols is None else cols
    d_lo = np.full((lam, cols), -1, dtype=np.int64)
    d_hi = np.full((lam, cols), -1, dtype=np.int64)
    a = np.arange(cols)
    for t, st in enumerate(states):
        alpha = st["alpha"]
        for tau, al in enumerate(alpha, start=1):
            d_lo[t, a >= al] = tau - 1
        if st["done"]:
            d_hi[t] = d_lo[t]
            continue
        ahead = st.get("ahead") or {}
        for tt, att in ahead.get("attack", []):  # attacks known to force tt restorations
            if tt > len(alpha):
                d_lo[t, a >= len(att)] = np.maximum(d_lo[t, a >= len(att)], tt - 1)
        tau0, lb0 = next_target_bound(st, lam)
        # low[j] ≤ α_t(τ0 + j): α_t strictly increases from its proven bound at τ0, raised where
        # the ahead record proves more
        bound = np.zeros(tau0 + cols + 1, dtype=np.int64)
        bound[tau0:] = lb0 + np.arange(cols + 1)
        raise_by_ahead(bound, ahead, tau0, np.iinfo(np.int64).max)
        low = bound[tau0:]
        reach = np.searchsorted(low, a, side="right")  # targets τ0.. with a bound ≤ a
        hi = np.where(a >= lb0, tau0 + reach - 1, d_lo[t] + 1) - 1
        hi = np.minimum(hi, np.minimum(a - 1, a - lam + t))
        d_hi[t] = np.maximum(hi, d_lo[t])
    # D_0 ≤ D_1 ≤ ... ≤ D_{λ-1} (docs/theory.md, F6: ρ_t ≤ ρ_{t+1})
    src = np.tile(np.arange(lam)[:, None], (1, cols))
    for t in range(1, lam):
        below = d_lo[t - 1] > d_lo[t]
        d_lo[t] = np.where(below, d_lo[t - 1], d_lo[t])
        src[t] = np.where(below, src[t - 1], src[t])
    for t in range(lam - 2, -1, -1):
        d_hi[t] = np.minimum(d_hi[t], d_hi[t + 1])
    return d_lo, d_hi, src


def _value(stair: np.ndarray, a: int, d: int, lam: int) -> int:
    """Entry (a, d) from the staircases, one at a time: the rule :func:`_values` vectorises,
    kept as its reference (tests/test_milp.py)."""
    if d <= stair[0, a]:
        return int(-(stair[0, a] + 1) + d)
    for t in range(1, lam):
        if d <= stair[t, a]:
            return t
    return lam


def _values(stair: np.ndarray, rows: int, lam: int) -> np.ndarray:
    """:func:`_value` for every (a, d) of a rows × rows grid at once (loops only over t < λ)."""
    a = np.arange(rows)[:, None]
    d = np.arange(rows)[None, :]
    out = np.full((rows, rows), lam, dtype=np.int64)
    for t in range(lam - 1, 0, -1):  # the smallest t with d ≤ D_t(a) wins
        out = np.where(d <= stair[t, :rows][a], t, out)
    col0 = stair[0, :rows][a]
    return np.where(d <= col0, d - (col0 + 1), out)


def _pad(base: list[int], size: int, m: int, avoid: set[int] | None = None) -> list[int]:
    out = list(base)
    have = set(out)
    for e in range(m):
        if len(out) >= size:
            break
        if e not in have and (avoid is None or e not in avoid):
            out.append(e)
            have.add(e)
    return sorted(out)


def _witnesses(
    net: Network,
    states: list[dict],
    d_lo: np.ndarray,
    src: np.ndarray,
    lower: np.ndarray,
    exact: np.ndarray,
    lam: int,
    stats: dict,
    avoid: set[int] | None = None,
    stop_at: float | None = None,
) -> WitnessTable:
    """A witness for every exact entry, stored compactly (matrix/witnesses.py).

    Entry (a, d) with exact value v (docs/theory.md, F6):

    * v < 0 (column-0 band): the attack of level 0 forcing D_0(a) + 1 restorations (c*(a)
      components), padded to a edges; recovery: d of its merging edges (each joins two parts);
    * 1 ≤ v < λ: an attack forcing D_t(a) + 1 restorations for (t + 1)-connectivity, t = v, from
      the level whose staircase proves that bound; the defender reaches λ̂ = t against it
      (v(a, d) = t is the minimum over attacks), by its fewest restorations for t-connectivity;
    * v = λ: any a edges (the lowest-index ones); the fewest restorations for λ-connectivity.

    The attack sequences are the levels' stored attacks, shared by every a they serve; the
    recovery sequences depend on the padded attack, one per (a, band). Attacks are padded with
    edges outside ``avoid`` (the protected edges, which no attack may contain).

    ``stop_at`` (a time.time() value) ends the extraction there, between rows; ``stats["rows"]``
    records how many rows got their witnesses (the caller downgrades the exact entries of the
    others: an entry is only presented as exact with a witness).
    """
    eg = EdgeGraph(net)
    m = net.m
    rows = lower.shape[0]
    build = WitnessBuilder(m, rows, sorted(avoid or ()))
    cuts: dict[int, list[list[int]]] = {t: list(states[t - 1]["cuts"]) for t in range(1, lam + 1)}
    stats["rows"] = rows
    for a in range(rows):
        if stop_at is not None and time.time() > stop_at:
            stats["rows"] = a
            break
        # entries sharing a witness: the whole column-0 band (v < 0: one attack, one list of
        # merging edges, whatever d) and each value v >= 1; grouping the band by its values
        # instead would redo the merging edges for every d (O(M³) on a tree)
        by_value: dict[int, list[int]] = {}
        for d in range(a + 1):
            if exact[a, d]:
                by_value.setdefault(max(int(lower[a, d]), -1), []).append(d)
        for v, ds in by_value.items():
            if a == 0:
                build.add(0, 0, [], [])
                continue
            if v < 0:
                base = level_attack(states[0], int(d_lo[0, a]) + 1)  # τ = D_0(a) + 1
            elif v < lam:
                base = level_attack(states[int(src[v, a])], int(d_lo[v, a]) + 1)  # τ = D_v(a) + 1
            else:
                base = []
            att = _pad(base, a, m, avoid)
            amask = np.zeros(m, dtype=bool)
            amask[att] = True
            if v < 0:
                rest = eg.merging_edges(amask, att)
            else:
                k = min(v, lam)
                rest = np.flatnonzero(restoration_heuristic(eg, amask, k)).tolist()
                if len(rest) > min(ds):
                    _, _, rmask, _ = exact_restore(eg, amask, k, cuts[k], None, stats)
                    rest = np.flatnonzero(rmask).tolist()
            build.add_many(a, ds, base, rest)
    return build.table()


def open_status(states: list[dict], deadline: float | None) -> str:
    """The status of an entry left as a proven interval: "time_limit" under a time limit; without
    one, "size_limit" when a level stopped because its exact model is too large to build (the
    partition MILP of column 0 beyond ``EngineOptions.kcut_max_pairs``), else "not_proven" (a
    solver that ended without proving optimality)."""
    if deadline is not None:
        return "time_limit"

    def too_large(st: dict) -> bool:
        # column 0 of a graph with pendant vertices runs on its 2-core, and of a graph with a cut
        # vertex on its blocks, in nested states
        nested = [st["core"]] if st.get("core") is not None else []
        nested += st.get("blocks") or []
        return bool(st["stats"].get("kcut_too_large")) or any(too_large(x) and not x["done"] for x in nested)

    sized = any(too_large(st) and not st["done"] for st in states)
    return "size_limit" if sized else "not_proven"


def assemble(
    net: Network,
    states: list[dict],
    lam: int,
    rows: int,
    deadline: float | None,
    avoid: set[int] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, WitnessTable, dict[str, Any], int]:
    """Entries of rows 0..rows−1 from the level states: proven bounds, status and witnesses
    (shared by :func:`milp_matrix` and the protected engine, whose attacks avoid ``avoid``).

    Witness extraction stops :data:`WITNESS_GRACE` seconds after ``deadline``; the exact entries
    of the rows it did not reach keep lower == upper but get status "time_limit" (an entry is only
    presented as exact with a witness). Returns (lower, upper, status, table, witness stats, the
    number of entries so downgraded)."""
    d_lo, d_hi, src = _staircases(states, net.m, lam, rows)
    below = np.tril(np.ones((rows, rows), dtype=bool))  # d ≤ a: the game's entries
    # every λ̂ lies in [−(n−1), λ]: an unfinished staircase can give looser bounds
    lower = np.where(below, np.maximum(_values(d_hi, rows, lam), 1 - net.n), 0)
    upper = np.where(below, np.minimum(_values(d_lo, rows, lam), lam), 0)
    status = np.where(lower == upper, OPTIMAL, open_status(states, deadline)).astype(object)
    status[~below] = ""
    exact = status == OPTIMAL
    wstats: dict[str, Any] = {"augment": 0}
    stop_at = None if deadline is None else deadline + WITNESS_GRACE
    table = _witnesses(net, states, d_lo, src, lower, exact, lam, wstats, avoid=avoid, stop_at=stop_at)
    skipped = 0
    if wstats["rows"] < rows:  # out of time: the values of the later rows are proven, their witnesses not extracted
        late = exact.copy()
        late[: wstats["rows"]] = False
        skipped = int(late.sum())
        status[late] = "time_limit"
    return lower, upper, status, table, wstats, skipped


def milp_matrix(
    net: Network,
    time_limit: float | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
    solver: str = "highspy",
    progress: bool = False,
    cache_dir: str | Path | None = None,
    options: EngineOptions | None = None,
    max_attack: int | None = None,
) -> LambdaHatMatrix:
    """Exact λ̂_G by the level scheme on HiGHS (or a Pyomo solver), with witnesses.

    ``options`` (:class:`~.options.EngineOptions`) selects the engine's variant; it is passed
    to every level, inline or in worker processes. ``max_attack = K`` computes the rows
    m^A = 0..K only: every level stops once the proven lower bound of its next target exceeds K,
    so only the targets and k-cuts those rows need are solved.
    """
    from tqdm import tqdm

    opts = options if options is not None else DEFAULT
    cache_dir = Path(cache_dir) if cache_dir is not None else None
    if solver not in ("highspy", "", None):
        from .pyomo_backend import check_solver

        check_solver(solver)
    t0 = time.perf_counter()
    deadline = None if time_limit is None else time.time() + time_limit
    eg_full = EdgeGraph(net)
    eg_full.stop_at = deadline  # its reverse-deletes and cut searches stop there too (still valid)
    m = net.m
    limit = m if max_attack is None else max(0, min(int(max_attack), m))
    try:
        lam = eg_full.edge_connectivity(deadline)
    except LambdaUnfinished as exc:
        return _unsettled_matrix(net, limit + 1, exc.upper, time.perf_counter() - t0, solver, jobs)
    states: list[dict] = []
    for t in range(lam):
        st = None
        if cache_dir is not None:
            payload = _cache.load(
                cache_dir, net, kind=f"level{t}", check=lambda p, t=t: check_level_state(p["level"], t, net.n, net.m)
            )
            st = payload["level"] if payload else None
        states.append(st or new_level_state(t))
    resumed = sum(len(s["alpha"]) for s in states)
    for st in states:
        seed_level(eg_full, lam, st, limit)
    cdir = str(cache_dir) if cache_dir is not None else None
    # a named scheduler is contacted first, so that an unreachable one is reported before any work
    pool, client = executor(1, scheduler) if scheduler else (None, None)
    bar = tqdm(total=lam, desc=f"λ̂ levels ({net.name})", unit="level", disable=not progress, file=sys.stderr)

    def run_inline(t: int, share: float | None = None) -> None:
        def show(st: dict, t: int = t) -> None:
            bar.set_postfix(level=t, tau=len(st["alpha"]), masters=st["stats"]["master"])

        _run_level(net, t, states[t], deadline, cdir, solver, opts, show, limit, share)

    shares = opts.level_shares and deadline is not None
    run_args = (deadline, cdir, solver, opts, None, limit)

    try:
        # Column 0 first when it is cheap (frontier DP, or a serial run): its staircase bounds
        # every other level (α_t ≤ α_0). When the DP does not apply and workers are available,
        # column 0 runs beside the other levels instead of holding them up.
        parallel = jobs > 1 or scheduler is not None
        column0_dp_into(eg_full, states[0], opts, limit)
        had_turn: set[int] = set()  # levels that already had their first-turn share
        if not states[0]["done"] and not parallel:
            if shares:
                run_inline(0, _first_turn_share(1, sum(not st["done"] for st in states)))
                had_turn.add(0)
            else:
                run_inline(0)
        if states[0]["done"]:
            hint = {"alpha": states[0]["alpha"], "attack": states[0]["attack"]}
            for st in states[1:]:
                st["hint"] = hint
        # column 0 first (when the DP did not settle it), then the highest level first: it has
        # the fewest certificates to beat and finishes quickest, so with a time limit the
        # cheap levels are never left waiting behind the hard ones
        # a level whose next target is already past the limit needs no process, setup or save
        # (complete:447, K = 3: 446 levels, settled by their seeded targets alone)
        todo = [
            t
            for t in [0, *range(lam - 1, 0, -1)]
            if not states[t]["done"] and not (t > 0 and settle_from_bounds(states[t], lam, m, limit))
        ]
        bar.update(lam - len(todo))
        if pool is None and len(todo) > 1:
            pool, client = executor(jobs, None)
        # with a time limit, a first turn in which each level gets at most its share of the time
        # left, then a second turn for the unfinished ones with all that remains
        turns = 2 if shares and len(todo) > 1 else 1
        for turn in range(turns):
            if turn:
                # every level saved its state when its first turn ended
                if deadline is not None and time.time() > deadline:
                    break
                left = [t for t in todo if not states[t]["done"]]
                todo = [t for t in left if not settle_from_bounds(states[t], lam, m, limit)]
                bar.update(len(left) - len(todo))
                if not todo:
                    break
            if pool is None:
                serial = [t for t in todo if turn or t not in had_turn]
                for i, t in enumerate(serial):
                    if deadline is not None and time.time() > deadline:
                        # not started: no setup (automorphisms, rows) past the deadline; what a level
                        # already has (column 0 from the DP, seeded targets) is still cached
                        if cdir is not None and states[t]["alpha"]:
                            _cache.save(Path(cdir), net, {"level": consistent_prefix(states[t])}, kind=f"level{t}")
                        continue
                    run_inline(t, _first_turn_share(1, len(serial) - i) if turn + 1 < turns else None)
                    if states[t]["done"]:
                        bar.update(1)
            else:
                for t in _run_in_pool(pool, _slots(jobs, client), net, todo, turn + 1 < turns, states, run_args):
                    if states[t]["done"]:
                        bar.update(1)
    finally:
        bar.close()
        finished = sys.exc_info()[0] is None
        if isinstance(pool, ProcessPoolExecutor):
            if not finished:  # interrupted: stop the workers now (each saved its finished targets)
                stop_workers(pool)
            pool.shutdown(wait=finished, cancel_futures=True)
        elif pool is not None:
            pool.shutdown(wait=finished)
        if client is not None:
            client.close()
    rows = limit + 1
    lower, upper, status, table, wstats, skipped = assemble(net, states, lam, rows, deadline)
    stats = _run_stats(
        time.perf_counter() - t0,
        lam,
        states,
        jobs,
        solver,
        limit,
        witness_augmentations=wstats["augment"],
        witness_rows_skipped=rows - wstats["rows"],
        exact_without_witness=skipped,
        resumed_targets=resumed,
    )
    res = LambdaHatMatrix(
        network=net,
        lower=lower,
        upper=upper,
        status=status,
        witnesses=table,
        method="milp",
        stats=stats,
    )
    if cache_dir is not None and res.is_exact:  # complete: the level states are no longer needed
        for t in range(lam):
            _cache.remove(cache_dir, net, kind=f"level{t}")
    return res


def _run_stats(
    seconds: float,
    lam: int | None,
    states: list[dict],
    jobs: int,
    solver: str,
    max_attack: int,
    witness_augmentations: int = 0,
    witness_rows_skipped: int = 0,
    exact_without_witness: int = 0,
    resumed_targets: int = 0,
) -> dict[str, Any]:
    """The ``stats`` of a MILP matrix, one schema for every way a run ends (``lam`` None: the
    deadline came before λ(G) was known, and there are no level states)."""
    levels = [
        {k: st["stats"][k] for k in ("master", "lp", "separations", "augment", "seconds")}
        | {
            k: st["stats"].get(k, 0)
            for k in ("exact_lp", "extensions", "automorphisms", "orbital_nodes", "small_master", "local")
        }
        | {"alpha": list(st["alpha"]), "done": st["done"], "certificates": len(st["pool"])}
        | {"column0": st["stats"].get("column0", "partition" if st["t"] == 0 else "")}
        | {"blocks": len(st.get("blocks") or [])}  # solved block by block (docs/theory.md, "Reductions: blocks")
        for st in states
    ]
    return {
        "seconds": seconds,
        "lambda": lam,
        "levels": levels,
        "witness_augmentations": witness_augmentations,
        "witness_rows_skipped": witness_rows_skipped,
        "exact_without_witness": exact_without_witness,
        "resumed_targets": resumed_targets,
        "jobs": jobs,
        "solver": solver,
        "max_attack": max_attack,
    }


def _unsettled_matrix(
    net: Network, rows: int, lam_upper: int, seconds: float, solver: str, jobs: int
) -> LambdaHatMatrix:
    """Rows 0..rows−1 when the deadline came before λ(G) was known: proven intervals only.

    With r = a − d edges missing after the recovery, G − (those edges) has at most r + 1
    components, so λ̂(a, d) ≥ −r, and λ̂(a, a) = λ(G) ≥ 1 (G is connected); every entry is at most
    λ(G) ≤ ``lam_upper`` (F4: λ̂(a, d) ≤ λ̂(0, 0) = λ). No entry is exact and none has a witness."""
    a, d = np.indices((rows, rows))
    below = d <= a
    lower = np.where(below, np.maximum(np.where(a == d, 1, d - a), 1 - net.n), 0)
    upper = np.where(below, lam_upper, 0)
    status = np.where(below, "time_limit", "").astype(object)
    stats = _run_stats(seconds, None, [], jobs, solver, rows - 1, witness_rows_skipped=rows)
    stats["lambda_upper"] = lam_upper
    table = WitnessBuilder(net.m, rows).table()
    return LambdaHatMatrix(
        network=net, lower=lower, upper=upper, status=status, witnesses=table, method="milp", stats=stats
    )


def best_recovery(net: Network, attacked: tuple[int, ...], d: int) -> tuple[tuple[int, ...], int]:
    """The defender's best d restorations for one attack set and the λ̂ they reach (exact)."""
    from ...connectivity import lambda_hat_after

    eg = EdgeGraph(net)
    amask = np.zeros(net.m, dtype=bool)
    amask[list(attacked)] = True
    lam = eg.edge_connectivity()
    best: list[int] = []
    for k in range(lam, 0, -1):
        _, rho, rmask, _ = exact_restore(eg, amask, k, [[v] for v in range(net.n)], None, {})
        if rho <= d:
            best = np.flatnonzero(rmask).tolist()
            break
    else:
        # stays disconnected: merge components greedily (F3)
        best = np.flatnonzero(eg.reconnecting(amask)).tolist()[:d]
    rec = tuple(_pad(best, d, net.m, avoid=set(range(net.m)) - set(attacked)))
    return rec, lambda_hat_after(net.n, net.edges, attacked, rec)
