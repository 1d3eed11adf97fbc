"""The cache never costs the user their result: odd entries are misses, unwritable caches warn."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import resgame_milp.matrix.cache as cache
from resgame_milp.graphs import load_graph
from resgame_milp.matrix import lambda_hat_matrix
from tests.hardening import assert_one_line_error, run, snapshot, strict_json


def _reset_warnings():
    cache._warned.clear()


def test_cache_location_that_is_a_file_warns_and_goes_on(tmp_path, capsys):
    _reset_warnings()
    spot = tmp_path / "cache-is-a-file"
    spot.write_text("not a directory")
    code, out, err = run(["matrix", "grid:4x4", "--cache-dir", str(spot), "--format", "json"], capsys)
    assert code == 0 and strict_json(out)["exact"] is True
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("resgame: warning: cannot write the cache")
    assert spot.read_text() == "not a directory"


def test_unwritable_cache_location_warns_and_goes_on(capsys):
    _reset_warnings()
    code, out, err = run(["matrix", "grid:3x5", "--method", "milp", "--cache-dir", "/proc/resgame-cache"], capsys)
    assert code == 0 and "λ = 2" in out
    assert err.count("resgame: warning: cannot write the cache") == 1  # once, though every level saves


def test_cache_entry_that_is_a_directory_is_a_miss(tmp_path, capsys):
    _reset_warnings()
    net = load_graph("petersen")
    (tmp_path / f"{net.key}-v{cache.ENGINE_VERSION}-matrix.json").mkdir()
    code, out, err = run(["matrix", "petersen", "--cache-dir", str(tmp_path), "--format", "json"], capsys)
    assert code == 0 and strict_json(out)["exact"] is True
    assert "not a regular file" in err or "cannot write the cache" in err
    assert not list(tmp_path.glob(".resgame-tmp-*"))


def _forge(tmp_path, net, kind, payload):
    """A cache file with a valid checksum around ``payload``."""
    payload = dict(payload, graph_key_n=net.n, graph_key_edges=[list(e) for e in net.edges])
    text = json.dumps(payload, sort_keys=True)
    doc = {"sha256": hashlib.sha256(text.encode()).hexdigest(), "payload": json.loads(text)}
    path = tmp_path / f"{net.key}-v{cache.ENGINE_VERSION}-{kind}.json"
    path.write_text(json.dumps(doc))
    return path


def test_valid_checksum_but_wrong_kind_or_shape_is_not_trusted(tmp_path, capsys):
    _reset_warnings()
    net = load_graph("petersen")
    other = lambda_hat_matrix("cycle:5", use_cache=False)
    # the right kind and checksum, but another graph's matrix inside
    _forge(tmp_path, net, "matrix", {"kind": "matrix", "matrix": other.to_json()})
    res = lambda_hat_matrix(net, cache_dir=tmp_path)
    assert not res.stats.get("cached") and res.size == 15
    assert "unusable cache entry" in capsys.readouterr().err
    # a level state filed as a matrix
    _reset_warnings()
    _forge(tmp_path, net, "matrix", {"kind": "level3", "level": {"t": 3}})
    res = lambda_hat_matrix(net, cache_dir=tmp_path)
    assert not res.stats.get("cached")
    # a level state of the wrong shape
    g = load_graph("grid:3x4")
    _reset_warnings()
    _forge(tmp_path, g, "level1", {"kind": "level1", "level": {"t": 1, "alpha": [3, 2], "attack": [], "restore": []}})
    res = lambda_hat_matrix(g, method="milp", cache_dir=tmp_path)
    assert res.is_exact and "unusable cache entry" in capsys.readouterr().err


def test_temporaries_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".resgame-tmp-{dead.pid}-abc.json"
    stale.write_text("")
    lambda_hat_matrix("petersen", cache_dir=tmp_path)
    assert not stale.exists()


def test_temporaries_from_another_host_are_kept_until_a_day_old(tmp_path):
    """A cache directory shared by the nodes of a cluster: a temporary named by another host's
    process is not judged by its PID (meaningless here), only by its age; this host's are judged
    by their PID (the bare-PID form of older versions: the test above)."""
    from resgame_milp import output

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    here = output.owner_tag().split("@")[1]
    other = "0" * 8 if here != "0" * 8 else "1" * 8
    fresh_foreign = tmp_path / f".resgame-tmp-{dead.pid}@{other}-a.json"
    old_foreign = tmp_path / f".resgame-tmp-{dead.pid}@{other}-b.json"
    dead_here = tmp_path / f".resgame-tmp-{dead.pid}@{here}-c.json"
    alive_here = tmp_path / f".resgame-tmp-{os.getppid()}@{here}-d.json"
    for p in (fresh_foreign, old_foreign, dead_here, alive_here):
        p.write_text("")
    day_ago = time.time() - output.FOREIGN_STALE_SECONDS - 60
    os.utime(old_foreign, (day_ago, day_ago))
    lambda_hat_matrix("petersen", cache_dir=tmp_path)
    assert fresh_foreign.exists() and alive_here.exists()
    assert not old_foreign.exists() and not dead_here.exists()
    # and the cache's own temporaries carry this process's tag
    assert output.owner_tag() == f"{os.getpid()}@{here}" and len(here) == 8 and "-" not in here


def test_bad_scenario_input_computes_and_caches_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'graph = "grid:4x4"\nepsilon = 0.5\nx0 = [1, 2, 3]\n'
        "[attacker]\nbeta = 0.4\nkappa = 0.5\nrho = 0.3\ngamma = 0.1\n"
        "[defender]\nbeta = 0.6\nkappa = 1.0\nrho = 0.1\ngamma = 0.3\n"
    )
    cdir = tmp_path / "cache"
    for argv, match in [
        (["simulate", str(bad)], "x0 must have one value per agent (n = 16)"),
        (["simulate", str(bad), "--horizon", "10"], "x0 must have one value per agent"),
    ]:
        code, out, err = run([*argv, "--cache-dir", str(cdir)], capsys)
        assert_one_line_error(code, out, err, match)
    assert snapshot(cdir) == {}


def test_sigterm_leaves_no_temporary_in_the_cache(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "resgame_milp.cli",
            "matrix",
            "hypercube:5",
            "--method",
            "milp",
            "--cache-dir",
            str(tmp_path),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    t0 = time.time()
    while not list(tmp_path.glob("*level*.json")) and time.time() - t0 < 60:
        time.sleep(0.05)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert not list(tmp_path.glob(".resgame-tmp-*"))
    for p in tmp_path.glob("*.json"):  # what is there is whole and resumable
        assert p.stat().st_size > 0
        json.loads(p.read_text())
    assert os.listdir(tmp_path)


def test_half_recorded_target_is_dropped_before_saving():
    """A signal between the appends that record one target must not leave an unloadable state."""
    from resgame_milp.matrix.milp.levels import check_level_state, consistent_prefix, new_level_state

    st = new_level_state(0)
    st.update(alpha=[1, 2], attack=[[0], [0, 1]], restore=[[0]], done=True)  # restore of τ = 2 missing
    fixed = consistent_prefix(st)
    check_level_state(fixed, 0, 4, 4)
    assert fixed["alpha"] == [1] and fixed["attack"] == [[0]] and not fixed["done"]
    core = new_level_state(0)
    core.update(alpha=[2], attack=[[1, 2]], restore=[])
    st2 = new_level_state(0)
    st2.update(alpha=[1], attack=[[0]], restore=[[0]], core=core)
    try:
        check_level_state(st2, 0, 4, 4)
    except ValueError:
        pass
    else:
        raise AssertionError("an inconsistent core state passed the check")
    check_level_state(consistent_prefix(st2), 0, 4, 4)


def test_interrupt_inside_pendant_column0_leaves_a_resumable_cache(tmp_path, monkeypatch):
    """Ctrl-C while the pendant-peeling level records its restorations (found by killing a run
    on path:2000): the saved level state loads, and the resumed matrix is the enumerated one."""
    import networkx as nx

    from resgame_milp.graphs import as_network
    from resgame_milp.matrix import enumerate_matrix
    from resgame_milp.matrix.milp import levels
    from resgame_milp.matrix.milp.graphops import EdgeGraph

    g = nx.cycle_graph(5)
    nx.add_path(g, [4, 5, 6, 7, 8])
    net = as_network(g, name="cycle-with-tail")
    calls = {"n": 0}
    real = EdgeGraph.min_spanning_tree

    def flaky(self, weight):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(self, weight)

    monkeypatch.setattr(EdgeGraph, "min_spanning_tree", flaky)
    try:
        lambda_hat_matrix(net, method="milp", cache_dir=tmp_path, progress=False)
    except KeyboardInterrupt:
        pass
    monkeypatch.setattr(EdgeGraph, "min_spanning_tree", real)
    _reset_warnings()
    entries = list(tmp_path.glob("*level0.json"))
    assert entries, "nothing was saved"
    payload = cache.load(
        tmp_path, net, kind="level0", check=lambda p: levels.check_level_state(p["level"], 0, net.n, net.m)
    )
    assert payload is not None
    res = lambda_hat_matrix(net, method="milp", cache_dir=tmp_path, progress=False)
    assert (res.lower == enumerate_matrix(net).lower).all() and res.is_exact


def test_sigterm_inside_a_destructor_still_terminates_quietly(monkeypatch, capsys):
    """A signal landing inside ``__del__`` cannot propagate (Python prints "Exception ignored"
    and goes on); the CLI sends it again so the run still stops with one line, no traceback."""
    from resgame_milp import cli

    class Dying:
        def __del__(self):
            raise cli._Terminated

    def command(args):
        Dying()  # freed at once: the exception is unraisable
        import time

        time.sleep(2)  # ordinary code, where the interruption is raised again
        return 0

    monkeypatch.setitem(cli.COMMANDS, "game", command)
    code = cli.main(["game", "paper-fig1-set1"])
    err = capsys.readouterr().err
    assert code == cli.EXIT_TERM, err
    assert "Traceback" not in err and "Exception ignored" not in err
    assert err.strip() == "resgame: terminated; finished work is kept in the cache"


class _Term(Exception):
    """Stands for the exception a SIGTERM handler raises (cli._Terminated)."""


def _raise_once_a_temporary_exists(monkeypatch):
    """os.open that raises _Term right after it has created a ``.resgame-tmp-*`` file."""
    real_open = os.open

    def open_then_raise(path, flags, *args, **kwargs):
        fd = real_open(path, flags, *args, **kwargs)
        if ".resgame-tmp-" in str(path):
            os.close(fd)
            raise _Term
        return fd

    monkeypatch.setattr(os, "open", open_then_raise)


def test_an_exception_right_after_the_temporary_is_created_leaves_none(tmp_path, monkeypatch):
    """A SIGTERM handler's exception may land anywhere, also between the temporary's creation
    and the moment save() knows its name (inside mkstemp, before this was fixed: 1 of 150 random
    SIGTERMs left a temporary, measured 2026-12-24). Raised right after the file is opened, it
    leaves no temporary, and the cache file of an earlier save stays whole."""
    net = load_graph("cycle:5")
    first = cache.save(tmp_path, net, {"x": [1, 2, 3]}, kind="level1")
    before = first.read_bytes()
    _raise_once_a_temporary_exists(monkeypatch)
    with pytest.raises(_Term):
        cache.save(tmp_path, net, {"x": [4, 5, 6]}, kind="level1")
    monkeypatch.undo()
    assert not list(tmp_path.glob(".resgame-tmp-*"))
    assert first.read_bytes() == before


def test_output_files_and_probes_leave_no_temporary_when_interrupted(tmp_path, monkeypatch):
    """The same for results (output.write_atomic, and the writability probe before any work):
    an exception right after the temporary is created leaves none, and the target is untouched."""
    from resgame_milp import output

    target = tmp_path / "out.json"
    target.write_text("earlier")
    _raise_once_a_temporary_exists(monkeypatch)
    with pytest.raises(_Term):
        output.write_atomic(target, lambda p: p.write_text("new"))
    with pytest.raises(_Term):
        output.check_output_file(tmp_path / "other.json", "--output")
    monkeypatch.undo()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]
    assert target.read_text() == "earlier"
