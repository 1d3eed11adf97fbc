"""On-disk cache of λ̂_G matrices and of unfinished MILP levels.

Entries are keyed by the canonical graph (:attr:`Network.key`: nodes relabelled in sorted order,
edges sorted), by :data:`ENGINE_VERSION` and by a kind ("matrix", "level3", ...). Each file holds
the payload and a SHA-256 checksum of it. The cache never costs the user a result:

* a file that fails to parse, fails its checksum, describes another graph or kind, or has the
  wrong structure (checked by the caller's ``check``) is reported once on stderr and treated as
  a miss (then overwritten); a directory where a file should be is a miss too;
* a cache location that cannot be written (read-only, a file instead of a directory, no space)
  is reported once per process and the run goes on without caching;
* writes go to a temporary file named after the writing process and its host, renamed into
  place when complete; the temporary is removed on every exit path, and those left by killed
  processes are removed by the next write (another host's only when a day old: a cache directory
  may be shared by the nodes of a cluster).

The directory is ``--cache-dir``, else ``$RESGAME_CACHE_DIR``, else ``$XDG_CACHE_HOME/resgame_milp``
(``~/.cache/resgame_milp``).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..graphs import Network
from ..output import create_new, left_behind, owner_tag, temporary_name
from .result import json_default

#: Bump when an engine change could alter cached results (older entries become misses).
ENGINE_VERSION = "3"  # 3: compact witness tables (issue 12), level states with a peeled core (issue 9)
_TMP = ".resgame-tmp-"
_warned: set[str] = set()


def default_cache_dir() -> Path:
    env = os.environ.get("RESGAME_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "resgame_milp"


def _warn_once(key: str, message: str) -> None:
    if key not in _warned:
        _warned.add(key)
        print(f"resgame: warning: {message}", file=sys.stderr)


def _path(cache_dir: Path, net: Network, kind: str) -> Path:
    return cache_dir / f"{net.key}-v{ENGINE_VERSION}-{kind}.json"


def load(
    cache_dir: Path, net: Network, kind: str = "matrix", check: Callable[[dict[str, Any]], None] | None = None
) -> dict[str, Any] | None:
    """The cached payload for ``net`` and ``kind``, or None (missing, damaged or unusable)."""
    path = _path(cache_dir, net, kind)
    try:
        if not path.exists():
            return None
        if not path.is_file():
            raise ValueError("not a regular file")
        doc = json.loads(path.read_text(encoding="utf-8"))
        payload = doc["payload"]
        text = json.dumps(payload, sort_keys=True)
        if hashlib.sha256(text.encode()).hexdigest() != doc["sha256"]:
            raise ValueError("checksum mismatch")
        if payload.get("kind") != kind:
            raise ValueError(f"holds a {payload.get('kind')!r} entry, not {kind!r}")
        edges = [tuple(e) for e in payload["graph_key_edges"]]
        if edges != [tuple(e) for e in net.edges] or payload["graph_key_n"] != net.n:
            raise ValueError("entry describes another graph")
        if check is not None:
            check(payload)
    except Exception as exc:  # damaged or odd in any way: recompute (never trusted)
        _warn_once(f"load:{path}", f"ignoring damaged or unusable cache entry {path}: {type(exc).__name__}: {exc}")
        return None
    return payload


def _remove_stale_temporaries(cache_dir: Path) -> None:
    """Remove the temporaries of writers that are gone (``output.left_behind``: on this host a
    dead PID; a file from another host sharing the directory only when a day old)."""
    for p in cache_dir.glob(f"{_TMP}*"):
        if left_behind(p.name[len(_TMP) :].split("-", 1)[0], p):
            with contextlib.suppress(OSError):
                p.unlink()


def save(cache_dir: Path, net: Network, payload: dict[str, Any], kind: str = "matrix") -> Path | None:
    """Store ``payload`` atomically; None (after one warning) when the cache cannot be written."""
    if f"save:{cache_dir}" in _warned:
        return None
    payload = dict(payload, kind=kind, graph_key_n=net.n, graph_key_edges=[list(e) for e in net.edges])
    text = json.dumps(payload, sort_keys=True, default=json_default, allow_nan=False)
    # the document {"sha256": ..., "payload": ...} written as text: json.dump would go through
    # the pure-Python encoder (minutes for a level state of tens of MB), json.dumps uses C
    doc = f'{{"sha256": "{hashlib.sha256(text.encode()).hexdigest()}", "payload": {text}}}'
    path = _path(cache_dir, net, kind)
    tmp = None
    try:
        cache_dir.mkdir(parents=True, exist_ok=True)
        _remove_stale_temporaries(cache_dir)
        tmp = temporary_name(cache_dir, f"{_TMP}{owner_tag()}-", ".json")  # (before it exists)
        fd = create_new(tmp)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(doc)
        if path.is_dir():
            raise IsADirectoryError(f"{path} is a directory")
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        _warn_once(
            f"save:{cache_dir}",
            f"cannot write the cache in {cache_dir} ({exc.strerror or exc}); going on without caching",
        )
        return None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return path


def remove(cache_dir: Path, net: Network, kind: str) -> None:
    path = _path(cache_dir, net, kind)
    with contextlib.suppress(OSError):
        if path.is_file():
            path.unlink()
