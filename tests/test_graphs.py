import json

import networkx as nx
import pytest

from resgame_milp.errors import GraphError
from resgame_milp.graphs import as_network, load_graph


@pytest.mark.parametrize(
    "spec,n,m",
    [
        ("paper-fig1", 4, 5),
        ("path:5", 5, 4),
        ("cycle:6", 6, 6),
        ("complete:5", 5, 10),
        ("star:5", 5, 4),
        ("petersen", 10, 15),
        ("dodecahedron", 20, 30),
        ("icosahedron", 12, 30),
        ("hypercube:3", 8, 12),
        ("grid:3x4", 12, 17),
        ("random-regular:3:10:1", 10, 15),
        ("karate", 34, 78),
        ("wheel:6", 6, 10),
        ("ladder:4", 8, 10),
        ("prism:5", 10, 15),
        ("torus:3x4", 12, 24),
        ("complete-bipartite:3:4", 7, 12),
        ("circulant:12:1,4", 12, 24),
        ("circulant:8:4,1", 8, 12),  # the jump N/2 gives N/2 edges
        ("barbell:4:0", 8, 13),
        ("barbell:3:2", 8, 9),
        ("gnm:8:14:3", 8, 14),
    ],
)
def test_named_graphs(spec, n, m):
    net = load_graph(spec)
    assert (net.n, net.m) == (n, m)
    assert all(i < j for i, j in net.edges)
    assert list(net.edges) == sorted(net.edges)


def test_paper_fig1_edges():
    # Fig. 1 of the paper: edges e12, e13, e23, e34, e14
    assert sorted(load_graph("paper-fig1").edge_labels()) == [(1, 2), (1, 3), (1, 4), (2, 3), (3, 4)]


def test_files_round_trip(tmp_path):
    g = nx.petersen_graph()
    (tmp_path / "g.txt").write_text("# petersen\n" + "\n".join(f"{u} {v}" for u, v in g.edges()))
    nx.write_graphml(g, tmp_path / "g.graphml")
    nx.write_gml(g, tmp_path / "g.gml")
    (tmp_path / "g.json").write_text(json.dumps(nx.node_link_data(g, edges="links")))
    ref = load_graph("petersen")
    for name in ("g.txt", "g.graphml", "g.gml", "g.json"):
        net = load_graph(tmp_path / name)
        assert net.m == 15 and net.n == 10, name
        assert net.key == ref.key or name != "g.txt"


def test_a_file_is_parsed_once_until_it_changes(tmp_path, monkeypatch):
    """A scenario with an x0 table, its command and compare load the same file: one parse,
    and an edited file (same size, same second) is read again."""
    from resgame_milp import graphs

    calls = []
    real = graphs._load_file
    monkeypatch.setattr(graphs, "_load_file", lambda path, text, data: calls.append(path) or real(path, text, data))
    f = tmp_path / "g.txt"
    f.write_text("a b\nb c\nc a\n")
    first = load_graph(f)
    assert load_graph(str(f)).key == first.key and len(calls) == 1
    f.write_text("a b\nb c\nc d\n")  # a path now, not a triangle
    second = load_graph(f)
    assert len(calls) == 2 and second.m == 3 and sorted(second.edge_labels()) == [("a", "b"), ("b", "c"), ("c", "d")]
    assert second.key != first.key


def test_a_graph_file_is_read_once_per_load(tmp_path, monkeypatch):
    """load_graph hashes and parses the same bytes: one read of the file per load, so a file
    edited between the hash and the parse cannot be cached under the old contents' key."""
    import pathlib

    reads = []
    real = pathlib.Path.read_bytes
    monkeypatch.setattr(pathlib.Path, "read_bytes", lambda self: reads.append(self.name) or real(self))
    for name, write in (
        ("r.txt", lambda f: f.write_text("a b\nb c\nc a\n")),
        ("r.gml", lambda f: nx.write_gml(nx.cycle_graph(4), f)),
        ("r.graphml", lambda f: nx.write_graphml(nx.cycle_graph(5), f)),
        ("r.net", lambda f: nx.write_pajek(nx.cycle_graph(6), f)),
    ):
        f = tmp_path / name
        write(f)
        reads.clear()
        net = load_graph(f)
        assert reads == [name], (name, reads)
        assert net.m == {"r.txt": 3, "r.gml": 4, "r.graphml": 5, "r.net": 6}[name]


def test_an_unreadable_candidates_file_names_its_argument(tmp_path, monkeypatch):
    import pathlib

    from resgame_milp.errors import InputError
    from resgame_milp.graphs import read_edge_list_file

    f = tmp_path / "cands.txt"
    f.write_text("1 2\n2 3\n")
    assert read_edge_list_file(f, "--candidates") == [("1", "2"), ("2", "3")]

    def refuse(self):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(pathlib.Path, "read_bytes", refuse)
    with pytest.raises(InputError, match="--candidates: file .*cands.txt' cannot be read: Permission denied"):
        read_edge_list_file(f, "--candidates")


def test_gml_with_repeated_or_missing_labels_is_read_by_ids(tmp_path, capsys):
    edges = ["edge [ source 0 target 1 ]", "edge [ source 1 target 2 ]", "edge [ source 2 target 0 ]"]
    edges.append("edge [ source 2 target 3 ]")
    for labels, why in (("abac", "label 'a' is duplicated"), ("abc", "#3 has no 'label'")):
        nodes = [f'node [ id {i} label "{x}" ]' for i, x in enumerate(labels)]
        nodes += [f"node [ id {i} ]" for i in range(len(labels), 4)]
        path = tmp_path / f"zoo-{labels}.gml"
        path.write_text("graph [\n" + "\n".join(nodes + edges) + "\n]\n")
        for _ in range(2):
            net = load_graph(path)
            assert net.labels == (0, 1, 2, 3) and net.m == 4
        assert capsys.readouterr().err.count(why) == 1  # once per file
    path = tmp_path / "petersen.gml"
    nx.write_gml(nx.petersen_graph(), path)  # unique labels: named by them, no warning
    assert load_graph(path).n == 10 and capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "edges,match",
    [
        ([(1, 1), (1, 2)], "self-loop"),
        ([(1, 2), (3, 4)], "must be connected"),
        ([], "at least 2 nodes"),
    ],
)
def test_bad_graphs(edges, match):
    with pytest.raises(GraphError, match=match):
        as_network(edges)


def test_parallel_edges_rejected(tmp_path):
    (tmp_path / "multi.txt").write_text("1 2\n2 1\n2 3\n")
    with pytest.raises(GraphError, match="parallel edge"):
        load_graph(tmp_path / "multi.txt")
    mg = nx.MultiGraph([(0, 1), (0, 1), (1, 2)])
    with pytest.raises(GraphError, match="parallel edge"):
        as_network(mg)


def test_single_node_and_unknown():
    g = nx.Graph()
    g.add_node(0)
    with pytest.raises(GraphError, match="at least 2 nodes"):
        as_network(g)
    with pytest.raises(GraphError, match="unknown graph"):
        load_graph("nonsense")
    with pytest.raises(GraphError, match="does not exist"):
        load_graph("missing/file.txt")
    with pytest.raises(GraphError, match="D < N"):
        load_graph("random-regular:5:5:1")


@pytest.mark.parametrize(
    "spec,match",
    [
        ("wheel:3", "N must be >= 4"),
        ("torus:2x5", "R must be >= 3"),
        ("torus:4", "torus:RxC"),
        ("complete-bipartite:0:3", "A must be >= 1"),
        ("circulant:8:5", "1..N/2 = 4"),
        ("circulant:8:", "circulant:N:J1,J2"),
        ("circulant:8:1,x", "J must be an integer"),
        ("barbell:4", "barbell:K:L"),
        ("gnm:4:7:1", "at most N"),
        ("gnm:8:5:1", "must be connected"),
        ("gnm:100000:100000000:1", "at most 50,000 nodes"),
        ("ladder:60000", "at most 50,000 nodes"),
    ],
)
def test_named_graph_family_errors(spec, match):
    with pytest.raises(GraphError, match=match):
        load_graph(spec)


def test_named_families_have_their_structure():
    # the expected degrees, bridges and connectivity follow from the families' definitions
    assert sorted(d for _, d in load_graph("wheel:7").to_networkx().degree()) == [3] * 6 + [6]
    assert {d for _, d in load_graph("prism:6").to_networkx().degree()} == {3}
    assert {d for _, d in load_graph("torus:4x5").to_networkx().degree()} == {4}
    assert {d for _, d in load_graph("circulant:13:1,5").to_networkx().degree()} == {4}
    kab = load_graph("complete-bipartite:2:5").to_networkx()
    assert sorted(d for _, d in kab.degree()) == [2] * 5 + [5, 5] and nx.is_bipartite(kab)
    assert len(list(nx.bridges(load_graph("barbell:4:2").to_networkx()))) == 3
    assert nx.edge_connectivity(load_graph("ladder:5").to_networkx()) == 2


def test_edge_lists_as_networkx_writes_them(tmp_path, capsys):
    import resgame_milp.graphs as graphs

    g = nx.petersen_graph()
    nx.set_edge_attributes(g, {e: {"weight": i + 1, "kind": "fibre"} for i, e in enumerate(g.edges())})
    ref = load_graph("petersen")
    nx.write_edgelist(g, tmp_path / "data.edgelist")  # "u v {'weight': 1, 'kind': 'fibre'}"
    nx.write_weighted_edgelist(g, tmp_path / "weighted.txt")  # "u v 1"
    (tmp_path / "header.csv").write_text("source,target,weight\n" + "\n".join(f"{u},{v},1.5" for u, v in g.edges()))
    nx.write_adjlist(g, tmp_path / "g.adjlist")
    nx.write_pajek(g, tmp_path / "g.net")
    # a Gephi edge table: named columns in any order and case, an empty Label field
    rows = "\n".join(f'{i},{v},"{u}",Undirected,,1.0' for i, (u, v) in enumerate(g.edges()))
    (tmp_path / "gephi.csv").write_text("Id,Target,Source,Type,Label,Weight\n# exported\n" + rows + "\n")
    (tmp_path / "table.txt").write_text("target source\n" + "\n".join(f"{v} {u}" for u, v in g.edges()))
    for name in ("data.edgelist", "weighted.txt", "header.csv", "g.adjlist", "g.net", "gephi.csv", "table.txt"):
        graphs._TOLD.clear()
        net = load_graph(tmp_path / name)
        assert net.key == ref.key, name
        err = capsys.readouterr().err
        # the dropped columns are named once on stderr; the others have none to drop
        assert ("ignored" in err) == (name not in ("g.adjlist", "g.net", "table.txt")), (name, err)
    graphs._TOLD.clear()
    graphs._LOADED.clear()
    load_graph(tmp_path / "weighted.txt")
    graphs._LOADED.clear()  # parsed again: the note is still printed once per file
    load_graph(tmp_path / "weighted.txt")
    assert capsys.readouterr().err.count("ignored") == 1


@pytest.mark.parametrize(
    "name,text,match",
    [
        ("a.txt", "0 1 {bad\n1 2 {}\n", "dict of edge data"),
        ("b.txt", "0 1 [1]\n", "exactly two node names"),
        ("c.txt", "0 1 x\n", "exactly two node names"),
        ("d.txt", "0 1 2 3\n", "exactly two node names"),
        ("e.txt", "1 2\nsource target\n", "must be connected"),  # a header only counts before the first edge
        ("f.adjlist", "1 2 3\n2 1\n", "parallel edge"),
        ("g.adjlist", "1 2 3\n2 3\n4\n", "must be connected"),  # a node alone on its line is kept
        ("h.adjlist", "1 1 2\n2 3\n", "self-loop"),
        ("i.csv", "Source,Target\n1,2\n2,3,4\n", "need 2 fields as in the header"),
        ("j.csv", "source,target,weight\n1,,2\n", "empty source or target"),
        ("k.net", "garbage\n", "no \\*Edges or \\*Arcs"),
        ("l.net", "*Vertices 3\n1 a\n2 b\n3 c\n*Arcs\n1 2\n2 3\n3 1\n", "must be undirected"),
        ("m.net", "*Vertices 2\n1 a\n2 b\n*Edges\n1 2\n2 1\n", "parallel edge"),
    ],
)
def test_edge_list_and_adjacency_list_errors(tmp_path, name, text, match):
    (tmp_path / name).write_text(text)
    with pytest.raises(GraphError, match=match):
        load_graph(tmp_path / name)


def test_every_loader_words_an_unreadable_file_the_same_way(tmp_path, monkeypatch):
    """Graph, scenario, matrix and candidates files: '<what> cannot be read: <reason>', the
    reason without errno or path, and bytes that are not UTF-8 named as such."""
    import pathlib

    from resgame_milp.errors import InputError
    from resgame_milp.graphs import load_graph
    from resgame_milp.matrix import load_matrix_file
    from resgame_milp.scenarios import load_scenario

    graph = tmp_path / "g.txt"
    graph.write_text("1 2\n2 3\n3 1\n")
    scenario = tmp_path / "s.toml"
    scenario.write_text("[graph]\nspec = 'paper-fig1'\n")
    matrix = tmp_path / "m.json"
    matrix.write_text("{}")
    loaders = [
        (lambda: load_graph(str(graph)), "graph file .*g.txt' cannot be read: Permission denied$"),
        (lambda: load_scenario(scenario), "scenario s.toml: cannot be read: Permission denied$"),
        (lambda: load_matrix_file(matrix), "matrix file .*m.json' cannot be read: Permission denied$"),
    ]

    def refuse(self):
        raise PermissionError(13, "Permission denied")

    with monkeypatch.context() as patch:
        patch.setattr(pathlib.Path, "read_bytes", refuse)
        for load, message in loaders:
            with pytest.raises(InputError, match=message):
                load()
    for path in (graph, scenario, matrix):
        path.write_bytes(b"\xff\xfe 1 2\n")
    for load, _ in loaders:
        with pytest.raises(InputError, match=r"not UTF-8 text \(byte 0\)"):
            load()


@pytest.mark.parametrize(
    "name,text,match",
    [
        ("bad.gml", "graph [\n node [ id 0 \n", "graph file 'bad.gml' cannot be parsed: NetworkXError: expected ']'"),
        (
            "bad.graphml",
            '<graphml><graph><node id="a"/></graph',
            "graph file 'bad.graphml' cannot be parsed: ParseError",
        ),
        ("bad.net", '*Vertices 2\n1 "a"\n*Edges\n1 x y\n', "graph file 'bad.net' cannot be parsed: ValueError"),
        ("bad.json", '{"nodes": [', "graph file 'bad.json' is not valid JSON"),
    ],
)
def test_a_graph_file_that_does_not_parse_is_one_line(name, text, match, tmp_path, monkeypatch, capsys):
    """A parser's exception (not an OSError: the bytes were read already) names the file and the
    parser's complaint; exit 2, one line."""
    from resgame_milp.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text(text)
    assert main(["matrix", name, "--no-cache"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("resgame: error: ") and match in lines[0], captured.err


def test_a_directory_named_as_a_graph_file_is_not_a_regular_file(tmp_path):
    from resgame_milp.errors import GraphError
    from resgame_milp.graphs import load_graph

    (tmp_path / "g.txt").mkdir()
    with pytest.raises(GraphError, match="graph file '.*g.txt' is not a regular file"):
        load_graph(str(tmp_path / "g.txt"))
    with pytest.raises(GraphError, match="graph file '.*h.txt' does not exist"):
        load_graph(str(tmp_path / "h.txt"))


def test_plain_edge_list_lines_split_as_shlex_splits_them():
    """graphs._split_line's str.split path for plain lines gives shlex's fields (commas and
    blanks between fields, "#" ending them anywhere), and lines with quotes, backslashes or
    other characters still go through shlex, so every line splits as before."""
    import random
    import shlex

    from resgame_milp.graphs import _NEEDS_SHLEX, _split_line

    def by_shlex(raw: str) -> list[str] | str:
        lex = shlex.shlex(raw, posix=True)
        lex.whitespace += ","
        lex.whitespace_split = True
        lex.commenters = "#"
        try:
            return list(lex)
        except ValueError:
            return "unclosed quote"

    def ours(raw: str) -> list[str] | str:
        try:
            return _split_line(raw)
        except ValueError:
            return "unclosed quote"

    r = random.Random(5)
    alphabet = list("ab19 ,,#\t\r\n'\"\\é\x0b\x1c-_.")
    plain = 0
    for _ in range(20_000):
        raw = "".join(r.choice(alphabet) for _ in range(r.randint(0, 12)))
        assert ours(raw) == by_shlex(raw), repr(raw)
        plain += _NEEDS_SHLEX.search(raw) is None
    assert plain > 2_000  # the fast path was taken often
    assert _split_line("1, 2 # a comment") == ["1", "2"] and _split_line("1#2 3") == ["1"]
