"""On-disk cache of λ̂_G matrices.

Entries are keyed by the canonical graph (:attr:`Network.key`: nodes relabelled in sorted
order, edges sorted) and by :data:`ENGINE_VERSION`. Each file holds the matrix JSON and a
SHA-256 checksum of it; a file that fails to parse, fails its checksum or describes another
graph is reported on stderr and ignored (then overwritten), never trusted. Writes are atomic.

The directory is ``--cache-dir``, else ``$RESGAME_CACHE_DIR``, else ``$XDG_CACHE_HOME/resgame_milp``
(``~/.cache/resgame_milp``).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from ..graphs import Network

#: Bump when an engine change could alter cached results.
ENGINE_VERSION = "1"


def default_cache_dir() -> Path:
    env = os.environ.get("RESGAME_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "resgame_milp"


def _path(cache_dir: Path, net: Network, kind: str) -> Path:
    return cache_dir / f"{net.key}-v{ENGINE_VERSION}-{kind}.json"


def load(cache_dir: Path, net: Network, kind: str = "matrix") -> dict[str, Any] | None:
    """The cached payload for ``net``, or None (missing or damaged)."""
    path = _path(cache_dir, net, kind)
    if not path.is_file():
        return None
    try:
        doc = json.loads(path.read_text())
        payload = doc["payload"]
        text = json.dumps(payload, sort_keys=True)
        if hashlib.sha256(text.encode()).hexdigest() != doc["sha256"]:
            raise ValueError("checksum mismatch")
        edges = [tuple(e) for e in payload["graph_key_edges"]]
        if edges != [tuple(e) for e in net.edges] or payload["graph_key_n"] != net.n:
            raise ValueError("entry describes another graph")
    except Exception as exc:  # damaged in any way: recompute
        print(f"resgame: warning: ignoring damaged cache file {path}: {exc}", file=sys.stderr)
        return None
    return payload


def save(cache_dir: Path, net: Network, payload: dict[str, Any], kind: str = "matrix") -> Path:
    """Store ``payload`` atomically (a reader never sees a half-written file)."""
    cache_dir.mkdir(parents=True, exist_ok=True)
    payload = dict(payload, graph_key_n=net.n, graph_key_edges=[list(e) for e in net.edges])
    text = json.dumps(payload, sort_keys=True)
    doc = {"sha256": hashlib.sha256(text.encode()).hexdigest(), "payload": json.loads(text)}
    path = _path(cache_dir, net, kind)
    fd, tmp = tempfile.mkstemp(dir=cache_dir, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(doc, fh)
    os.replace(tmp, path)
    return path


def remove(cache_dir: Path, net: Network, kind: str) -> None:
    path = _path(cache_dir, net, kind)
    if path.exists():
        path.unlink()
