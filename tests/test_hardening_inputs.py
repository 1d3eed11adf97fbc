"""Matrix files and graph files: validated on load, nothing merged or split silently."""

from __future__ import annotations

import json

import networkx as nx
import pytest

from resgame_milp.errors import GraphError
from resgame_milp.graphs import as_network, load_graph
from tests.hardening import assert_one_line_error, run


@pytest.fixture()
def saved(tmp_path, capsys):
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json"], capsys)
    assert code == 0
    return json.loads(out)


def _edit(doc, fn):
    doc = json.loads(json.dumps(doc))
    fn(doc)
    return doc


@pytest.mark.parametrize(
    "edit,match",
    [
        # an entry edited consistently in 'lower', 'upper' and 'matrix': the values are checked
        (lambda d: [d[k][3].__setitem__(1, 99) for k in ("lower", "upper", "matrix")], "outside [-(n-1), λ]"),
        (lambda d: [d[k][4].__setitem__(2, 0) for k in ("lower", "upper", "matrix")], "witness at (4,2) gives"),
        # ... edited in one place only: the document contradicts itself
        (lambda d: d["matrix"][4].__setitem__(2, 0), "'matrix' (4,2) is 0; it must be 'lower' there, 1"),
        (lambda d: d["matrix"][1].__setitem__(3, 5), "'matrix' (1,3) is 5; it must be 0 above the diagonal"),
        (lambda d: d["joint_value"][4].__setitem__(2, 2), "joint witness at (4,2) gives λ̂ = 1, not 2"),
        (lambda d: d.__setitem__("exact", False), "'exact' is false, but 'status' makes it true"),
        (lambda d: d.__setitem__("exact", "True"), "'exact' is \"True\", but 'status' makes it true"),
        (lambda d: d.__setitem__("complete", None), "'complete' is null, but 'status' makes it true"),
        (lambda d: d["edges"].__setitem__(0, [2, 4]), "'edges' must list the edges of 'graph.edges'"),
        (lambda d: d["graph"]["nodes"].append(5), "'graph.nodes' must list each endpoint"),
        (lambda d: d.__setitem__("format", "resgame-sweep"), "'format' must be 'resgame-matrix', got 'resgame-sweep'"),
        (lambda d: d.__setitem__("version", 3), "'version' must be 2, got 3"),
        (lambda d: d["lower"].pop(), "must be a 6 x 6 list"),
        (lambda d: d["upper"][2].__setitem__(0, -3), "bounds crossed at (2,0)"),
        (lambda d: d["lower"][2].__setitem__(0, 1.5), "entries must be integers"),
        (lambda d: d["status"][1].__setitem__(0, 7), "status (1,0) must be one of"),
        (lambda d: d["status"][1].__setitem__(0, "great"), "status (1,0) must be one of"),
        (lambda d: d["graph"].__setitem__("edges", [[1, 2], [2, 3]]), "'max_attack' must be an integer in 0..2"),
        (lambda d: d["witnesses"]["attack_sets"][1].append(9), "edge indices in 0..4"),
        (lambda d: d["witnesses"]["attack_sets"][1].append(10**30), "edge indices in 0..4"),
        (lambda d: d["witnesses"]["attack_sets"][1].append(d["witnesses"]["attack_sets"][1][0]), "lists an edge twice"),
        (lambda d: d["witnesses"]["attack_index"][2].__setitem__(0, 999), "refers to a set that does not exist"),
        # entry (2,0) pointed at the empty attack: padded, it removes e12 and e13, which leaves G connected
        (lambda d: d["witnesses"]["attack_index"][2].__setitem__(0, 0), "witness at (2,0) gives λ̂ = 1"),
        (lambda d: d.__setitem__("graph", "paper-fig1"), "'graph' must be an object"),
    ],
)
def test_game_matrix_file_is_validated(saved, edit, match, tmp_path, capsys):
    f = tmp_path / "m.json"
    f.write_text(json.dumps(_edit(saved, edit)))
    code, out, err = run(["game", "--matrix", str(f)], capsys)
    assert_one_line_error(code, out, err, match)


def test_matrix_file_that_is_not_json_or_nested_too_deeply(tmp_path, capsys):
    for name, text, match in [
        ("nested.json", "[" * 100_000 + "]" * 100_000, "matrix file"),
        ("text.json", "hello", "is not valid JSON"),
        ("list.json", "[1, 2]", "must be a JSON object"),
    ]:
        f = tmp_path / name
        f.write_text(text)
        code, out, err = run(["game", "--matrix", str(f)], capsys)
        assert_one_line_error(code, out, err, match)


def test_edge_list_names_are_kept_as_written(tmp_path):
    f = tmp_path / "g.txt"
    f.write_text('"node a" b   # a comment\nb,c\nc "node a"\n01 1\n1 b\n١ 1\n')
    net = load_graph(f)
    assert set(net.labels) == {"node a", "b", "c", "01", "1", "١"}  # 01, 1 and the Arabic-Indic one differ
    assert net.m == 6


@pytest.mark.parametrize(
    "text,match",
    [
        ("a b c\n", "need exactly two node names, got 3 fields"),
        ("a\n", "need exactly two node names, got 1 fields"),
        ('"a b\n', "No closing quotation"),
        ("# only a comment\n", "has no edges"),
    ],
)
def test_edge_list_errors(text, match, tmp_path):
    f = tmp_path / "g.txt"
    f.write_text(text)
    with pytest.raises(GraphError, match=match):
        load_graph(f)


@pytest.mark.parametrize(
    "nodes,links,match",
    [
        ([{"id": 1}, {"id": True}, {"id": 2}], [{"source": 1, "target": 2}, {"source": True, "target": 2}], "got true"),
        ([{"id": [1]}, {"id": 2}], [], "got [1]"),
        ([{"id": 1.5}, {"id": 2}], [], "got 1.5"),
        ([{"id": 1}, {"id": 1}], [{"source": 1, "target": 1}], "distinct"),
        ([{"id": 1}, {"id": 2}], [{"source": 1, "target": 3}], "among the node ids"),
    ],
)
def test_node_link_ids(nodes, links, match, tmp_path):
    f = tmp_path / "g.json"
    f.write_text(json.dumps({"nodes": nodes, "links": links}))
    with pytest.raises(GraphError, match=match.replace("[", "\\[").replace("]", "\\]")):
        load_graph(f)


def test_node_link_nan_id_is_refused(tmp_path):
    f = tmp_path / "g.json"
    f.write_text('{"nodes": [{"id": NaN}, {"id": 2}], "links": [{"source": 2, "target": 2}]}')
    with pytest.raises(GraphError, match="node ids must be strings or integers"):
        load_graph(f)


def test_networkx_graphs_with_ambiguous_ids_are_refused():
    g = nx.Graph()
    g.add_edge(float("nan"), 1)
    with pytest.raises(GraphError, match="NaN"):
        as_network(g)
    with pytest.raises(GraphError, match="booleans"):
        as_network([(True, 2), (2, 3)])


def test_argparse_errors_are_one_line(capsys):
    for argv, match in [
        (["matrix"], "the following arguments are required: graph"),
        (["matrix", "petersen", "--format", "xml"], "invalid choice: 'xml'"),
        (["nonsense"], "invalid choice: 'nonsense'"),
        (["game", "paper-fig1", "--beta-a", "-1"], "argument --beta-a: must be > 0, got -1"),
    ]:
        code, out, err = run(argv, capsys)
        assert_one_line_error(code, out, err, match)


def test_matrix_document_without_restated_keys_is_read(saved, tmp_path, capsys):
    """'format', 'version', 'exact', 'complete', 'matrix', 'edges' and 'graph.nodes' restate the
    rest; a hand-written document may leave them out and gives the same game."""
    full = tmp_path / "full.json"
    full.write_text(json.dumps(saved))
    code, expected, _ = run(["game", "--matrix", str(full), "--format", "json"], capsys)
    assert code == 0

    def strip(d):
        for key in ("format", "version", "exact", "complete", "matrix", "edges"):
            del d[key]
        del d["graph"]["nodes"]

    f = tmp_path / "m.json"
    f.write_text(json.dumps(_edit(saved, strip)))
    code, out, err = run(["game", "--matrix", str(f), "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(out) == json.loads(expected)


def test_full_form_witness_that_contradicts_the_grids_is_refused(tmp_path, capsys):
    code, out, _ = run(["matrix", "paper-fig1", "--no-cache", "--format", "json", "--witnesses", "full"], capsys)
    assert code == 0
    doc = json.loads(out)
    entry = next(w for w in doc["witnesses"] if (w["m_attack"], w["m_recover"]) == (3, 1))
    f = tmp_path / "m.json"

    def refused(edit, match):
        edited = json.loads(json.dumps(doc))
        edit(next(w for w in edited["witnesses"] if (w["m_attack"], w["m_recover"]) == (3, 1)), edited)
        f.write_text(json.dumps(edited))
        code, out, err = run(["game", "--matrix", str(f)], capsys)
        assert_one_line_error(code, out, err, match)

    assert len(entry["attacked_edges"]) == 3 and len(entry["recovered_edges"]) == 1
    refused(lambda w, _: w.update(lower=0, upper=0), "witness (3,1) has lower 0, but 'lower' says 1")
    refused(
        lambda w, _: w.update(status="time_limit"), "witness (3,1) has status 'time_limit', but 'status' says 'optimal'"
    )
    # the full form lists whole sets: no padding, no repeats, the recovery among the attacked edges
    refused(lambda w, _: w["attacked_edges"].pop(), "witness (3,1) attacked_edges must be 3 distinct edges, got 2")
    refused(
        lambda w, _: w["attacked_edges"].__setitem__(2, w["attacked_edges"][0]),
        "witness (3,1) attacked_edges must be 3 distinct edges, got 3",
    )
    refused(
        lambda w, _: w["recovered_edges"].clear(), "witness (3,1) recovered_edges must be 1 distinct attacked edges"
    )
    refused(lambda w, d: d["witnesses"].append(w), "witness (3,1) is listed twice")
    refused(lambda w, _: w.update(joint_value=10**30), "witness (3,1) joint_value must be an integer in -4..5, got 1")
