"""λ̂_G(m^A, m^D) (eq. (lam)): one interface over several engines.

>>> from resgame_milp.matrix import lambda_hat_matrix
>>> res = lambda_hat_matrix("paper-fig1", method="enumerate", use_cache=False)
>>> res.values[2].tolist()
[-1, 1, 2, 0, 0, 0]

Engines: ``"enumerate"`` (exhaustive, the oracle, |E| ≤ 22), ``"milp"`` (exact for large
graphs, HiGHS), ``"auto"`` (enumeration up to :data:`AUTO_ENUMERATE_MAX_EDGES` edges, else MILP).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import networkx as nx

from ..errors import InputError, os_reason, utf8_text
from ..graphs import Network, load_graph
from . import cache as _cache
from .enumeration import enumerate_matrix
from .result import LambdaHatMatrix, MatrixInvalid, from_json, validate_matrix

#: Most entries of a matrix that is computed ((K + 1)² for rows 0..K); about ENTRY_BYTES each in
#: memory (bounds, status, witness references), so about 200 MB at the limit (|E| = 2,048).
MAX_FULL_ENTRIES = 2049 * 2049
ENTRY_BYTES = 48
#: ``method="auto"`` enumerates up to this many edges (enumeration takes < 1 s there).
AUTO_ENUMERATE_MAX_EDGES = 16
METHODS = ("auto", "enumerate", "milp")


def lambda_hat_matrix(
    graph: str | Path | nx.Graph | Network,
    method: str = "auto",
    *,
    use_cache: bool = True,
    cache_dir: str | Path | None = None,
    time_limit: float | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
    solver: str = "highspy",
    progress: bool = False,
    options: Any = None,
    max_attack: int | None = None,
) -> LambdaHatMatrix:
    """Compute (or load from the cache) λ̂_G with witnesses.

    Parameters
    ----------
    graph : graph spec, file, networkx graph or Network
    method : {"auto", "enumerate", "milp"}
    use_cache, cache_dir : finished matrices are stored and reused (see :mod:`.cache`)
    time_limit : seconds for the whole matrix (MILP); unfinished entries carry bounds
    jobs, scheduler : parallel subproblems (process pool / Dask scheduler address)
    solver : "highspy" (default, fastest) or a Pyomo solver name ("highs", "gurobi", "cbc", ...)
    progress : show a progress bar on a terminal
    options : the MILP engine's variant (:class:`~.milp.options.EngineOptions`; default: the measured best)
    max_attack : compute the rows m^A = 0..K only (a truncated matrix; the N−k question)

    Size guards (README, "Size limits"): graphs above graphs.MAX_NODES / MAX_EDGES are refused when
    loaded, and a full matrix of more than :data:`MAX_FULL_ENTRIES` entries needs ``max_attack``.
    """
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if time_limit is not None:
        from ..energy import real_number

        tl = real_number("time_limit", time_limit)
        if not (math.isfinite(tl) and tl > 0):
            raise InputError(f"time_limit must be > 0 seconds, got {time_limit}")
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        raise TypeError(f"jobs must be an integer, got {type(jobs).__name__}")
    if jobs < 1:
        raise InputError(f"jobs must be >= 1, got {jobs}")
    if max_attack is not None and (isinstance(max_attack, bool) or not isinstance(max_attack, int) or max_attack < 0):
        raise InputError(f"max_attack must be an integer >= 0, got {max_attack!r}")
    net = load_graph(graph)
    rows = net.m + 1 if max_attack is None else min(max_attack, net.m) + 1
    if rows * rows > MAX_FULL_ENTRIES:
        what = "the full matrix" if max_attack is None else f"rows 0..{max_attack}"
        raise InputError(
            f"{what} of {net.name} (|E| = {net.m}) has {rows * rows:,} entries (about {ENTRY_BYTES * rows * rows / 1e9:.1f} GB); "
            f"at most {MAX_FULL_ENTRIES:,} are computed: use --max-attack K with K < {int(MAX_FULL_ENTRIES**0.5) - 1}"
        )
    if method == "auto":
        method = "enumerate" if net.m <= AUTO_ENUMERATE_MAX_EDGES else "milp"
    cdir = Path(cache_dir) if cache_dir is not None else _cache.default_cache_dir()
    if use_cache:
        parsed: list[LambdaHatMatrix] = []  # the check parses the entry once; keep what it read
        payload = _cache.load(cdir, net, check=lambda p: parsed.append(_check_cached_matrix(p, net)))
        if payload is not None:
            res = parsed[-1]
            res = LambdaHatMatrix(**{**res.__dict__, "network": net, "stats": {**res.stats, "cached": True}})
            return res if max_attack is None else res.truncated(max_attack)
    if method == "enumerate":
        res = enumerate_matrix(net)
        if use_cache:
            _cache.save(cdir, net, {"matrix": res.to_json()})
        return res if max_attack is None else res.truncated(max_attack)
    else:
        from .milp import milp_matrix

        res = milp_matrix(
            net,
            time_limit=time_limit,
            jobs=jobs,
            scheduler=scheduler,
            solver=solver,
            progress=progress,
            cache_dir=cdir if use_cache else None,
            options=options,
            max_attack=max_attack,
        )
    # is_exact implies complete: a truncated matrix is never stored under the graph's key (it
    # would be read back as the whole one); the level states of a truncated run stay cached
    if use_cache and res.is_exact:
        _cache.save(cdir, net, {"matrix": res.to_json()})
    return res


def protected_lambda_hat_matrix(
    graph: str | Path | nx.Graph | Network,
    protected: Any,
    method: str = "auto",
    time_limit: float | None = None,
    *,
    use_cache: bool = True,
    cache_dir: str | Path | None = None,
    base: LambdaHatMatrix | None = None,
) -> LambdaHatMatrix:
    """λ̂_G when the edges ``protected`` (node-label pairs or edge indices) cannot be attacked
    (docs/theory.md, "Protected edges"): rows m^A = 0..|E| − |P|, witnesses whose attacks avoid P.
    Enumeration up to :data:`AUTO_ENUMERATE_MAX_EDGES` edges (``method="auto"``), else the protected
    MILP engine (:mod:`.milp.protected`). Exact results are cached under the graph's key and the
    protected set (an interrupted ``harden`` resumes without recomputing them). ``base``, the exact
    unprotected matrix when the caller has it, lets the MILP engine reuse its staircases.

    >>> m = protected_lambda_hat_matrix("cycle:4", [(0, 1)])
    >>> m.max_attack, [int(x) for x in m.values[:, 0]]  # one jammed edge of C4 leaves a path
    (3, [2, 1, -1, -2])
    """
    from ..graphs import edge_indices

    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    net = load_graph(graph)
    idx = edge_indices(net, protected, "protected")
    if not idx:
        return lambda_hat_matrix(net, method=method, time_limit=time_limit, use_cache=use_cache, cache_dir=cache_dir)
    rows = net.m - len(idx) + 1
    if rows * rows > MAX_FULL_ENTRIES:
        raise InputError(
            f"λ̂_G of {net.name} with {len(idx)} protected edges has {rows * rows:,} entries; at most {MAX_FULL_ENTRIES:,}"
        )
    import hashlib

    kind = "protected-" + hashlib.sha256(json.dumps(list(idx)).encode()).hexdigest()[:16]
    cdir = Path(cache_dir) if cache_dir is not None else _cache.default_cache_dir()
    if use_cache:
        parsed: list[LambdaHatMatrix] = []

        def check(p: dict[str, Any]) -> None:
            res = from_json(p["matrix"])
            if res.network.edges != net.edges or res.protected != idx or not res.is_exact:
                raise ValueError("cached matrix does not fit this graph and protected set")
            parsed.append(res)

        if _cache.load(cdir, net, kind=kind, check=check) is not None:
            res = parsed[-1]
            return LambdaHatMatrix(**{**res.__dict__, "network": net, "stats": {**res.stats, "cached": True}})
    if method == "auto":
        method = "enumerate" if net.m <= AUTO_ENUMERATE_MAX_EDGES else "milp"
    if method == "enumerate":
        res = enumerate_matrix(net, protected=idx)
    else:
        from .milp.protected import protected_matrix

        res = protected_matrix(net, idx, time_limit=time_limit, base=base)
    if use_cache and res.is_exact:
        _cache.save(cdir, net, {"matrix": res.to_json()}, kind=kind)
    return res


def load_matrix_file(path: str | Path) -> LambdaHatMatrix:
    """Read a matrix saved with ``resgame matrix --format json``: parsed strictly
    (:func:`~.result.from_json`) and checked with :func:`~.result.validate_matrix`, the validator
    the engines' tests use (consistency, witnesses recomputed; the matrix is not recomputed)."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(f"matrix file {str(path)!r} cannot be read: {os_reason(exc)}") from None
    text = utf8_text(data, f"matrix file {str(path)!r}")
    try:
        data: Any = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise InputError(f"matrix file {str(path)!r} is not valid JSON: {type(exc).__name__}") from None
    try:
        res = from_json(data)
        validate_matrix(res)
    except MatrixInvalid as exc:
        raise InputError(f"matrix file {str(path)!r} is not a valid λ̂_G: {exc}") from None
    except RecursionError:
        raise InputError(f"matrix file {str(path)!r} is nested too deeply") from None
    return res


def _check_cached_matrix(payload: dict[str, Any], net: Network) -> LambdaHatMatrix:
    """Structure of a cached matrix (the checksum already passed): parses, right graph and shape."""
    res = from_json(payload["matrix"])
    if res.network.edges != net.edges or res.lower.shape != (net.m + 1, net.m + 1) or not res.is_exact:
        raise ValueError("cached matrix does not fit this graph or is not exact")
    return res


__all__ = ["LambdaHatMatrix", "lambda_hat_matrix", "load_matrix_file", "validate_matrix", "enumerate_matrix"]
