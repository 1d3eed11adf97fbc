"""Graph input for the model of Section II: a simple, connected, undirected graph G = (V, E).

Every graph that enters the package passes through :func:`as_network`, the one place where
graphs are validated and put in canonical form:

* nodes are sorted (numbers numerically, everything else as strings) and relabelled 0..n-1;
* each edge is stored once as ``(i, j)`` with ``i < j``; edges are sorted, so "edge index e"
  means the same thing in every matrix, witness and cache entry;
* self-loops, parallel edges, disconnected graphs and graphs with fewer than two nodes are
  rejected with a :class:`~resgame_milp.errors.GraphError` (parallel edges are *rejected*,
  not merged: merging would silently change the edge count |E| that the game is played on).

Named graphs (:data:`NAMED_GRAPHS_HELP`: ``paper-fig1``, paths, cycles, complete, star, wheel,
ladder, prism, torus and complete bipartite graphs, circulants, barbells, ``hypercube:D``,
``grid:RxC``, seeded random G(n, m) and regular graphs, ``karate``, the IEEE ``ieee14`` and ``ieee30``
bus systems) and files (edge list or CSV table, adjacency list, GraphML, GML, node-link JSON,
Pajek) are read by
:func:`load_graph`.

>>> net = load_graph("paper-fig1")
>>> net.n, net.m
(4, 5)
>>> net.edge_labels()
[(1, 2), (1, 3), (1, 4), (2, 3), (3, 4)]
"""

from __future__ import annotations

import ast
import csv
import hashlib
import io
import json
import math
import re
import shlex
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from .errors import GraphError, InputError, os_reason, utf8_text

#: The graph of the paper's Fig. 1: edges e12, e13, e23, e34, e14.
PAPER_FIG1_EDGES: tuple[tuple[int, int], ...] = ((1, 2), (1, 3), (2, 3), (3, 4), (1, 4))

#: Branches of the IEEE 14-bus and 30-bus test systems (the University of Washington Power
#: Systems Test Case Archive, as distributed with MATPOWER's case14 and case_ieee30): the
#: topology only, one (from bus, to bus) pair per line. Neither has parallel lines.
IEEE14_EDGES: tuple[tuple[int, int], ...] = (
    (1, 2), (1, 5), (2, 3), (2, 4), (2, 5), (3, 4), (4, 5), (4, 7), (4, 9), (5, 6),
    (6, 11), (6, 12), (6, 13), (7, 8), (7, 9), (9, 10), (9, 14), (10, 11), (12, 13), (13, 14),
)  # fmt: skip
IEEE30_EDGES: tuple[tuple[int, int], ...] = (
    (1, 2), (1, 3), (2, 4), (3, 4), (2, 5), (2, 6), (4, 6), (5, 7), (6, 7), (6, 8), (6, 9),
    (6, 10), (9, 11), (9, 10), (4, 12), (12, 13), (12, 14), (12, 15), (12, 16), (14, 15),
    (16, 17), (15, 18), (18, 19), (19, 20), (10, 20), (10, 17), (10, 21), (10, 22), (21, 22),
    (15, 23), (22, 24), (23, 24), (24, 25), (25, 26), (25, 27), (28, 27), (27, 29), (27, 30),
    (29, 30), (8, 28), (6, 28),
)  # fmt: skip

#: Largest graph accepted at all (refused before it is built or read; README, "Size limits").
MAX_NODES = 50_000
MAX_EDGES = 100_000
#: Largest graph file read (bytes).
MAX_FILE_BYTES = 100_000_000

NAMED_GRAPHS_HELP = (
    "paper-fig1, path:N, cycle:N, complete:N, star:N, wheel:N, ladder:N, prism:N, petersen, "
    "dodecahedron, icosahedron, hypercube:D, grid:RxC, torus:RxC, complete-bipartite:A:B, "
    "circulant:N:J1,J2,..., barbell:K:L, gnm:N:M:SEED, random-regular:D:N:SEED, karate, ieee14, ieee30"
)


def _node_sort_key(node: Any) -> tuple[int, Any, str]:
    """Numbers in numeric order, then names; names of ASCII digits sort as their numbers
    ("2" before "10") but stay distinct from each other ("01" is not "1")."""
    if isinstance(node, int | float) and not isinstance(node, bool):
        return (0, node, "")
    text = str(node)
    if text.isascii() and text.isdigit():
        return (0, int(text), text)
    return (1, 0, text)


def _check_node_id(node: Any, where: str) -> None:
    """Node ids that cannot be told apart safely are refused (booleans equal 0/1, NaN equals
    nothing, unhashable ones cannot be keys)."""
    if isinstance(node, bool):
        raise GraphError(f"{where}: node ids must not be booleans, got {node!r} (it would merge with {int(node)})")
    if isinstance(node, float) and (node != node or node in (float("inf"), float("-inf"))):
        raise GraphError(f"{where}: node ids must not be NaN or infinite, got {node!r}")
    try:
        hash(node)
    except TypeError:
        raise GraphError(f"{where}: node ids must be names or numbers, got {type(node).__name__} {node!r}") from None


@dataclass(frozen=True)
class Network:
    """A validated graph in canonical form (see module docstring).

    Attributes
    ----------
    labels : tuple
        Original node labels; node ``i`` of every index-based structure is ``labels[i]``.
    edges : tuple of (int, int)
        Canonical edge list, ``i < j``, sorted. Edge index ``e`` refers to ``edges[e]``.
    name : str
        A human-readable description (the named-graph spec or file name).
    """

    labels: tuple[Any, ...]
    edges: tuple[tuple[int, int], ...]
    name: str = "graph"

    @property
    def n(self) -> int:
        """Number of agents |V|."""
        return len(self.labels)

    @property
    def m(self) -> int:
        """Number of links |E|."""
        return len(self.edges)

    def edge_labels(self, indices: Iterable[int] | None = None) -> list[tuple[Any, Any]]:
        """Edges as pairs of original node labels (all edges, or those at ``indices``)."""
        idx = range(self.m) if indices is None else indices
        return [(self.labels[self.edges[e][0]], self.labels[self.edges[e][1]]) for e in idx]

    def to_networkx(self, removed: Iterable[int] = ()) -> nx.Graph:
        """The graph on nodes 0..n-1 with the edges at indices ``removed`` deleted."""
        drop = set(removed)
        g = nx.Graph()
        g.add_nodes_from(range(self.n))
        g.add_edges_from(e for k, e in enumerate(self.edges) if k not in drop)
        return g

    @cached_property
    def key(self) -> str:
        """Content hash of the canonical edge list (cache key; labels do not matter)."""
        payload = json.dumps([self.n, [list(e) for e in self.edges]]).encode()
        return hashlib.sha256(payload).hexdigest()[:32]

    def to_json(self) -> dict[str, Any]:
        """Node-link-like JSON with original labels (used when saving matrices)."""
        return {"name": self.name, "nodes": list(self.labels), "edges": self.edge_labels()}


def as_network(graph: nx.Graph | Network | Sequence[tuple[Any, Any]], name: str = "graph") -> Network:
    """Validate ``graph`` and return it in canonical form (the one validator for graphs).

    Accepts a networkx graph, a :class:`Network` or a sequence of edges.
    """
    if isinstance(graph, Network):
        return graph
    if isinstance(graph, nx.Graph):
        if graph.is_directed():
            raise GraphError(f"graph {name!r} must be undirected (the paper's G is undirected)")
        if graph.is_multigraph():
            seen: set[frozenset[Any]] = set()
            for u, v in graph.edges():
                key = frozenset((u, v))
                if key in seen:
                    raise GraphError(
                        f"graph {name!r} must be simple: parallel edge {u!r}-{v!r} "
                        "(parallel edges are rejected, not merged)"
                    )
                seen.add(key)
        _check_size(name, graph.number_of_nodes(), graph.number_of_edges())
        nodes = list(graph.nodes())
        for x in nodes:
            _check_node_id(x, f"graph {name!r}")
        edge_list = list(graph.edges())
    else:
        edge_list = [tuple(e) for e in graph]
        nodes = []
        seen_nodes: set[Any] = set()
        for e in edge_list:
            if len(e) != 2:
                raise GraphError(f"graph {name!r}: every edge needs two end points, got {e!r}")
            for x in e:
                _check_node_id(x, f"graph {name!r}")
                if x not in seen_nodes:
                    seen_nodes.add(x)
                    nodes.append(x)
        _check_size(name, len(nodes), len(edge_list))
    labels = tuple(sorted(nodes, key=_node_sort_key))
    if len(labels) < 2:
        raise GraphError(f"graph {name!r} must have at least 2 nodes, got {len(labels)}")
    index = {x: i for i, x in enumerate(labels)}
    canon: set[tuple[int, int]] = set()
    for u, v in edge_list:
        if u == v:
            raise GraphError(f"graph {name!r} must be simple: self-loop at node {u!r}")
        i, j = sorted((index[u], index[v]))
        if (i, j) in canon:
            raise GraphError(
                f"graph {name!r} must be simple: parallel edge {u!r}-{v!r} (parallel edges are rejected, not merged)"
            )
        canon.add((i, j))
    net = Network(labels=labels, edges=tuple(sorted(canon)), name=name)
    g = net.to_networkx()
    if not nx.is_connected(g):
        comps = nx.number_connected_components(g)
        raise GraphError(
            f"graph {name!r} must be connected (Section II assumes G connected), it has {comps} components"
        )
    return net


def _int_arg(spec: str, text: str, what: str, minimum: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise GraphError(f"graph {spec!r}: {what} must be an integer, got {text!r}") from None
    if value < minimum:
        raise GraphError(f"graph {spec!r}: {what} must be >= {minimum}, got {value}")
    return value


def _rows_cols(spec: str, rest: str, family: str, minimum: int) -> tuple[int, int]:
    """R and C of ``family:RxC`` (grid, torus), each at least ``minimum``."""
    r, sep, c = rest.lower().partition("x")
    if not sep:
        raise GraphError(f"graph {spec!r}: {family} needs the form {family}:RxC, e.g. {family}:4x4")
    return _int_arg(spec, r, "R", minimum), _int_arg(spec, c, "C", minimum)


def _check_size(spec: str, n: int, m: int) -> None:
    if n > MAX_NODES or m > MAX_EDGES:
        raise GraphError(
            f"graph {spec!r} has {n:,} nodes and {m:,} edges; at most {MAX_NODES:,} nodes and {MAX_EDGES:,} edges are accepted"
        )


def named_graph(spec: str) -> nx.Graph:
    """Build a named graph (see :data:`NAMED_GRAPHS_HELP`); its size is checked against
    :data:`MAX_NODES` and :data:`MAX_EDGES` from the spec, before anything is built."""
    head, _, rest = spec.partition(":")
    head = head.lower()
    if head == "paper-fig1" and not rest:
        g = nx.Graph()
        g.add_edges_from(PAPER_FIG1_EDGES)
        return g
    if head in {"path", "cycle", "complete", "star"} and rest:
        k = _int_arg(spec, rest, "N", 3 if head == "cycle" else 2)
        edges = {"path": k - 1, "cycle": k, "complete": k * (k - 1) // 2, "star": k - 1}[head]
        _check_size(spec, k, edges)
        if head == "path":
            return nx.path_graph(k)
        if head == "cycle":
            return nx.cycle_graph(k)
        if head == "complete":
            return nx.complete_graph(k)
        return nx.star_graph(k - 1)  # star:N has N nodes
    if head in {"wheel", "ladder", "prism"} and rest:
        # wheel:N has N nodes (a hub and a cycle of N − 1); ladder:N and prism:N have 2N (N rungs;
        # the prism closes the ladder into a circular one)
        k = _int_arg(spec, rest, "N", {"wheel": 4, "ladder": 2, "prism": 3}[head])
        n_nodes, edges = {"wheel": (k, 2 * (k - 1)), "ladder": (2 * k, 3 * k - 2), "prism": (2 * k, 3 * k)}[head]
        _check_size(spec, n_nodes, edges)
        if head == "wheel":
            return nx.wheel_graph(k)
        return nx.ladder_graph(k) if head == "ladder" else nx.circular_ladder_graph(k)
    if head == "torus" and rest:
        rows, cols = _rows_cols(spec, rest, "torus", 3)  # below 3 a wrap doubles an edge
        _check_size(spec, rows * cols, 2 * rows * cols)
        g = nx.grid_2d_graph(rows, cols, periodic=True)
        return nx.convert_node_labels_to_integers(g, ordering="sorted")
    if head == "complete-bipartite" and rest:
        parts = rest.split(":")
        if len(parts) != 2:
            raise GraphError(f"graph {spec!r}: use complete-bipartite:A:B, e.g. complete-bipartite:3:4")
        a, b = _int_arg(spec, parts[0], "A", 1), _int_arg(spec, parts[1], "B", 1)
        _check_size(spec, a + b, a * b)
        return nx.complete_bipartite_graph(a, b)
    if head == "circulant" and rest:
        k_text, sep, jumps_text = rest.partition(":")
        if not sep or not jumps_text:
            raise GraphError(f"graph {spec!r}: use circulant:N:J1,J2,..., e.g. circulant:12:1,4")
        k = _int_arg(spec, k_text, "N", 3)
        jumps = sorted({_int_arg(spec, j, "J", 1) for j in jumps_text.split(",")})
        if jumps[-1] > k // 2:
            raise GraphError(f"graph {spec!r}: every jump J must be in 1..N/2 = {k // 2}, got {jumps[-1]}")
        _check_size(spec, k, sum(k // 2 if 2 * j == k else k for j in jumps))
        return nx.circulant_graph(k, jumps)
    if head == "barbell" and rest:
        # two complete graphs K_K joined by a path through L further nodes (L = 0: one bridge)
        parts = rest.split(":")
        if len(parts) != 2:
            raise GraphError(f"graph {spec!r}: use barbell:K:L, e.g. barbell:4:2")
        k, path = _int_arg(spec, parts[0], "K", 3), _int_arg(spec, parts[1], "L", 0)
        _check_size(spec, 2 * k + path, k * (k - 1) + path + 1)
        return nx.barbell_graph(k, path)
    if head == "gnm" and rest:
        parts = rest.split(":")
        if len(parts) != 3:
            raise GraphError(f"graph {spec!r}: use gnm:N:M:SEED (a uniform random graph; it must be connected)")
        k, m, seed = (
            _int_arg(spec, parts[0], "N", 2),
            _int_arg(spec, parts[1], "M", 1),
            _int_arg(spec, parts[2], "SEED", 0),
        )
        if m > k * (k - 1) // 2:
            raise GraphError(f"graph {spec!r}: M must be at most N(N − 1)/2 = {k * (k - 1) // 2}, got {m}")
        _check_size(spec, k, m)
        return nx.gnm_random_graph(k, m, seed=seed)
    if head == "petersen" and not rest:
        return nx.petersen_graph()
    if head == "dodecahedron" and not rest:
        return nx.dodecahedral_graph()
    if head == "icosahedron" and not rest:
        return nx.icosahedral_graph()
    if head == "karate" and not rest:
        return nx.karate_club_graph()
    if head in ("ieee14", "ieee30") and not rest:
        g = nx.Graph()
        g.add_edges_from(IEEE14_EDGES if head == "ieee14" else IEEE30_EDGES)
        return g
    if head == "hypercube" and rest:
        d = _int_arg(spec, rest, "D", 1)
        if d > 30:
            raise GraphError(f"graph {spec!r}: D must be at most 30 (2^D nodes), got {d}")
        _check_size(spec, 2**d, d * 2 ** (d - 1))
        return nx.convert_node_labels_to_integers(nx.hypercube_graph(d), ordering="sorted")
    if head == "grid" and rest:
        rows, cols = _rows_cols(spec, rest, "grid", 1)
        _check_size(spec, rows * cols, rows * (cols - 1) + cols * (rows - 1))
        return nx.convert_node_labels_to_integers(nx.grid_2d_graph(rows, cols), ordering="sorted")
    if head == "random-regular" and rest:
        parts = rest.split(":")
        if len(parts) != 3:
            raise GraphError(f"graph {spec!r}: use random-regular:D:N:SEED")
        d = _int_arg(spec, parts[0], "D", 1)
        k = _int_arg(spec, parts[1], "N", 2)
        seed = _int_arg(spec, parts[2], "SEED", 0)
        if d >= k or (d * k) % 2:
            raise GraphError(f"graph {spec!r}: need D < N and D*N even, got D={d}, N={k}")
        _check_size(spec, k, d * k // 2)
        return nx.random_regular_graph(d, k, seed=seed)
    raise GraphError(f"unknown graph {spec!r}; named graphs are: {NAMED_GRAPHS_HELP}, or a file path")


def _read_text(path: Path, data: bytes) -> str:
    """The file's contents ``data`` (read once by :func:`load_graph`) as UTF-8 text."""
    return utf8_text(data, f"graph file {str(path)!r}", GraphError)


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


_TOLD: set[tuple[str, str]] = set()


def _tell_once(path: Path, kind: str, message: str) -> None:
    """``resgame: {kind}: ...`` on stderr, once per file and kind (a file is parsed again when it
    changed, or when more than 8 files were loaded since; see :func:`load_graph`)."""
    if (str(path), kind) not in _TOLD:
        _TOLD.add((str(path), kind))
        print(f"resgame: {kind}: graph file {str(path)!r}: {message}", file=sys.stderr)


#: A line with a character outside printable ASCII, tab and CR, or a quote or backslash,
#: goes through shlex; any other line splits the same way with str.split (shlex took 3.2 s of the
#: 5.3 s that a 96,002-line file needed).
_NEEDS_SHLEX = re.compile(r"""[^\x20-\x7e\t\r]|['"\\]""")


def _split_line(raw: str) -> list[str]:
    """Fields of one edge-list line: spaces, tabs or commas between them, POSIX quotes, ``#``
    comments (ValueError on an unclosed quote)."""
    if _NEEDS_SHLEX.search(raw) is None:  # "#" ends a line's fields anywhere, as in shlex
        return raw.split("#", 1)[0].replace(",", " ").split()
    lex = shlex.shlex(raw, posix=True)
    lex.whitespace += ","
    lex.whitespace_split = True
    lex.commenters = "#"
    return list(lex)


def _header(parts: list[str]) -> tuple[int, int] | None:
    """The columns of ``source`` and ``target`` when a first line names them (any case), as in
    CSV exports (``Source,Target,Type,Id,Label,Weight`` from Gephi)."""
    names = [x.strip().lower() for x in parts]
    if "source" in names and "target" in names:
        return names.index("source"), names.index("target")
    return None


def read_edge_list_file(path: Path, argument: str) -> list[tuple[Any, Any]]:
    """The node pairs of an edge-list file (as :func:`_read_edge_list`), such as ``harden
    --candidates``; an unreadable file is an InputError naming ``argument``."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{argument}: file {str(path)!r} cannot be read: {os_reason(exc)}") from None
    return _read_edge_list(path, data)


def _read_edge_list(path: Path, data: bytes) -> list[tuple[Any, Any]]:
    """Edge list: one edge per line, two node names separated by spaces, tabs or a comma.

    Node names are strings exactly as written ("01" and "1" are two nodes); a name with spaces,
    commas or ``#`` is written in quotes (POSIX shell rules); ``#`` outside quotes starts a comment.
    What networkx writes is read too: a third field that is a number (``write_weighted_edgelist``)
    or a dict (``write_edgelist``'s edge data). A first line that names ``source`` and ``target``
    columns makes the file a table (CSV when that line has commas, with empty fields kept and ``#``
    a comment only at the start of a line), read from those two columns. Other data is dropped (λ̂_G is a property of the topology), with one
    note on stderr. A line with any other number of fields is an error.
    """
    edges: list[tuple[Any, Any]] = []
    dropped = ""
    columns: tuple[int, int, int] | None = None  # (source, target, fields) of a table
    comma = False
    where = f"graph file {str(path)!r}"
    for lineno, raw in enumerate(_read_text(path, data).splitlines(), start=1):
        if columns is not None and comma:
            if not raw.strip() or raw.lstrip().startswith("#"):
                continue
            parts = next(csv.reader([raw]))
        else:
            try:
                parts = _split_line(raw)
            except ValueError as exc:
                if "{" not in raw:
                    raise GraphError(f"{where} line {lineno}: {exc} in {raw!r}") from None
                parts = raw.split()  # a dict's quotes, as in "0 1 {'weight': 2}": checked below
        if not parts:
            continue
        if columns is not None:
            if len(parts) != columns[2]:
                raise GraphError(
                    f"{where} line {lineno}: need {columns[2]} fields as in the header line, got {len(parts)} in {raw!r}"
                )
            parts = [parts[columns[0]].strip(), parts[columns[1]].strip()]
            if not all(parts):
                raise GraphError(f"{where} line {lineno}: empty source or target in {raw!r}")
        elif not edges and (cols := _header(parts)) is not None:
            columns, comma = (*cols, len(parts)), "," in raw
            if len(parts) > 2:
                dropped = "the columns other than source and target"
            continue
        elif len(parts) > 2 and parts[2].startswith("{"):
            try:
                attrs = ast.literal_eval(raw[raw.index("{") :].strip())
            except (ValueError, SyntaxError, MemoryError, RecursionError):
                attrs = None
            if not isinstance(attrs, dict):
                raise GraphError(
                    f"{where} line {lineno}: the third field must be a dict of edge data, as networkx writes it, in {raw!r}"
                )
            parts, dropped = parts[:2], "edge data"
        elif len(parts) == 3 and _is_number(parts[2]):
            parts, dropped = parts[:2], "a weight column"
        if len(parts) != 2:
            raise GraphError(
                f"{where} line {lineno}: need exactly two node names, got {len(parts)} fields "
                f"in {raw!r} (quote a name that contains spaces or commas)"
            )
        edges.append((parts[0], parts[1]))
        if len(edges) > MAX_EDGES:
            raise GraphError(f"{where} has more than {MAX_EDGES:,} edges (the limit)")
    if not edges:
        raise GraphError(f"{where} has no edges")
    if dropped:
        _tell_once(
            path,
            "note",
            f"{dropped} ignored (λ̂_G depends on the topology only; "
            "link weights for consensus go in a scenario's [weights] table)",
        )
    return edges


def _read_adjlist(path: Path, data: bytes) -> nx.Graph:
    """Adjacency list (``.adjlist``, as networkx's ``write_adjlist``): a node, then its neighbours,
    on each line; ``#`` starts a comment. An edge written twice is a parallel edge (rejected, as
    in edge lists), and a node alone on its line is kept, so a graph with it is not connected."""
    g = nx.Graph()
    for lineno, raw in enumerate(_read_text(path, data).splitlines(), start=1):
        parts = raw.split("#", 1)[0].split()
        if not parts:
            continue
        g.add_node(parts[0])
        for v in parts[1:]:
            if g.has_edge(parts[0], v):
                raise GraphError(f"graph file {str(path)!r} line {lineno}: parallel edge {parts[0]}-{v}")
            g.add_edge(parts[0], v)
            if g.number_of_edges() > MAX_EDGES:
                raise GraphError(f"graph file {str(path)!r} has more than {MAX_EDGES:,} edges (the limit)")
    return g


def _node_link(path: Path, data: bytes) -> nx.Graph:
    """Node-link JSON, with every node id checked before networkx could merge equal ones."""
    try:
        doc = json.loads(_read_text(path, data))
    except (ValueError, RecursionError) as exc:
        raise GraphError(f"graph file {str(path)!r} is not valid JSON: {type(exc).__name__}") from None
    where = f"graph file {str(path)!r}"
    if not isinstance(doc, dict) or not isinstance(doc.get("nodes"), list):
        raise GraphError(f"{where}: node-link JSON needs a 'nodes' list")
    key = "links" if "links" in doc else "edges"
    if not isinstance(doc.get(key), list):
        raise GraphError(f"{where}: node-link JSON needs a 'links' (or 'edges') list")
    ids: list[Any] = []
    for node in doc["nodes"]:
        if not isinstance(node, dict) or "id" not in node:
            raise GraphError(f"{where}: every node needs an 'id'")
        x = node["id"]
        if isinstance(x, bool) or not isinstance(x, str | int):
            raise GraphError(f"{where}: node ids must be strings or integers, got {json.dumps(x)}")
        ids.append(x)
    if len(set(ids)) != len(ids):
        raise GraphError(f"{where}: node ids must be distinct")
    known = set(ids)
    for link in doc[key]:
        if not isinstance(link, dict) or link.get("source") not in known or link.get("target") not in known:
            raise GraphError(f"{where}: every link needs a 'source' and a 'target' among the node ids")
        for end in ("source", "target"):
            if isinstance(link[end], bool):
                raise GraphError(f"{where}: link ends must not be booleans")
    return nx.node_link_graph(doc, edges=key)


def _gml(path: Path, data: bytes) -> nx.Graph:
    """GML, its nodes named by their ``label``; by their ``id`` when some label is missing or
    repeated (as in many Internet Topology Zoo files), with a warning on stderr."""
    try:
        return nx.read_gml(io.BytesIO(data), label="label")
    except nx.NetworkXError as exc:
        if "label" not in str(exc):
            raise
        g = nx.read_gml(io.BytesIO(data), label="id")
        _tell_once(path, "warning", f"{exc}; nodes are named by their GML ids")
        return g


def load_graph(spec: str | Path | nx.Graph | Network) -> Network:
    """Load a graph from a networkx graph, a named-graph spec or a file, and validate it.

    Files: ``.graphml``, ``.gml``, ``.json`` (node-link), ``.adjlist``, Pajek ``.net``/``.pajek``;
    anything else is read as an edge list (two node names per line; ``#`` comments and commas
    allowed; a ``source``/``target`` header makes it a table).
    """
    if isinstance(spec, Network | nx.Graph):
        return as_network(spec, name=getattr(spec, "name", "") or "graph")
    if not isinstance(spec, str | Path):
        raise TypeError(f"graph must be a name, a file path, a networkx graph or a Network, got {type(spec).__name__}")
    text = str(spec)
    path = Path(text)
    if path.is_file():
        if path.stat().st_size > MAX_FILE_BYTES:
            raise GraphError(f"graph file {text!r} is larger than {MAX_FILE_BYTES:,} bytes (the limit)")
        # a scenario, its x0 draw and the command each load the same file: parse it once (keyed by
        # its contents, so an edited file is read again; a Network is immutable, so sharing is safe)
        # the bytes are read once and parsed from memory, so the key always matches what was parsed
        try:
            data = path.read_bytes()
            key = (str(path.resolve()), hashlib.sha256(data).hexdigest())
        except OSError as exc:
            raise GraphError(f"graph file {text!r} cannot be read: {os_reason(exc)}") from None
        if key not in _LOADED:
            if len(_LOADED) >= 8:
                _LOADED.pop(next(iter(_LOADED)))
            _LOADED[key] = _load_file(path, text, data)
        return _LOADED[key]
    if any(ch in text for ch in "/\\") or path.suffix.lower() in {
        ".graphml",
        ".gml",
        ".json",
        ".txt",
        ".edgelist",
        ".csv",
        ".adjlist",
        ".net",
        ".pajek",
    }:
        if path.exists():  # a directory, a FIFO, a device: not a file to read a graph from
            raise GraphError(f"graph file {text!r} is not a regular file")
        raise GraphError(f"graph file {text!r} does not exist")
    return as_network(named_graph(text), name=text)


#: Networks parsed from files, by (resolved path, SHA-256 of the contents); at most 8.
_LOADED: dict[tuple[str, str], Network] = {}


def _load_file(path: Path, text: str, data: bytes) -> Network:
    """Parse and validate one graph file (:func:`load_graph`) from its contents ``data``."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".graphml":
            g: Any = nx.read_graphml(io.BytesIO(data))
        elif suffix == ".gml":
            g = _gml(path, data)
        elif suffix == ".json":
            g = _node_link(path, data)
        elif suffix == ".adjlist":
            g = _read_adjlist(path, data)
        elif suffix in (".net", ".pajek"):
            g = nx.read_pajek(io.BytesIO(data))  # *Edges: a MultiGraph (parallel edges are then rejected)
            if g.number_of_edges() == 0:
                raise GraphError(f"graph file {text!r} has no *Edges or *Arcs lines (not a Pajek network?)")
        else:
            return as_network(_read_edge_list(path, data), name=path.name)
    except GraphError:
        raise
    except Exception as exc:  # parser errors of networkx/json/xml (not OSErrors: the bytes are in memory)
        raise GraphError(f"graph file {text!r} cannot be parsed: {type(exc).__name__}: {exc}") from None
    _check_size(text, g.number_of_nodes(), g.number_of_edges())
    return as_network(g, name=path.name)


def node_index(net: Network, label: Any, argument: str) -> int:
    """The index of node ``label`` (a label, or its text as typed on a command line)."""
    lookup = {lab: i for i, lab in enumerate(net.labels)}
    if label in lookup:
        return lookup[label]
    text = {str(lab): i for i, lab in enumerate(net.labels)}
    if str(label) in text:
        return text[str(label)]
    raise InputError(f"{argument}: node {label!r} is not in graph {net.name!r}")


def parse_pair(text: str, argument: str) -> tuple[str, str]:
    """One node pair written ``u-v``, or ``u:v`` when a name contains "-" (``"bus 1:bus 2"``)."""
    item = text.strip()
    sep = ":" if ":" in item else "-"
    parts = [p.strip() for p in item.split(sep)]
    if len(parts) != 2 or not all(parts):
        raise InputError(f"{argument} must name node pairs as u-v (or u:v when a name contains '-'), got {item!r}")
    return parts[0], parts[1]


def pair_text(u: Any, v: Any) -> str:
    """A node pair as :func:`parse_pair` reads it back: ``u-v``, or ``u:v`` when a name has "-"."""
    a, b = str(u), str(v)
    return f"{a}:{b}" if "-" in a + b else f"{a}-{b}"


def parse_pairs(text: str, argument: str) -> list[tuple[str, str]]:
    """Node pairs separated by commas (``"0-1, 2-3"``; names may then contain spaces) or, without
    commas, by spaces (``"0-1 2-3"``); each as :func:`parse_pair`."""
    items = text.split(",") if "," in text else text.split()
    return [parse_pair(item, argument) for item in items if item.strip()]


def edge_indices(net: Network, pairs: Iterable[Any], argument: str) -> tuple[int, ...]:
    """Indices of the edges named by ``pairs`` (label pairs, either order; or edge indices), sorted,
    each once; an InputError naming ``argument`` for a pair that is not an edge of ``net``."""
    index = {e: i for i, e in enumerate(net.edges)}
    out: set[int] = set()
    for p in pairs:
        if isinstance(p, int | np.integer) and not isinstance(p, bool):
            if not 0 <= int(p) < net.m:
                raise InputError(f"{argument}: edge index {p} is not in 0..{net.m - 1}")
            out.add(int(p))
            continue
        if not (isinstance(p, tuple | list) and len(p) == 2):
            raise InputError(f"{argument}: every edge must be a pair of nodes, got {p!r}")
        u, v = (node_index(net, x, argument) for x in p)
        e = index.get((min(u, v), max(u, v)))
        if e is None:
            raise InputError(f"{argument}: {p[0]}-{p[1]} is not an edge of {net.name!r}")
        out.add(e)
    return tuple(sorted(out))
