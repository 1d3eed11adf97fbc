"""Writing files: nothing clobbered, nothing half-done, every failure one line and exit 2."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from resgame_milp import output
from tests.hardening import assert_one_line_error, run, run_process, snapshot


def test_plot_targets_that_are_not_regular_files_are_refused(tmp_path, capsys):
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    (tmp_path / "dir.png").mkdir()
    (tmp_path / "file.txt").write_text("keep me")
    os.symlink(fifo, tmp_path / "link.png")
    before = snapshot(tmp_path)
    cases = [
        (str(fifo), "not a regular file"),
        (str(tmp_path / "link.png"), "not a regular file"),
        (str(tmp_path / "dir.png"), "is a directory"),
        ("", "must name a file"),
        (str(tmp_path / "file.txt" / "x.png"), "is not a directory"),
        (str(tmp_path / "missing" / "x.png"), "does not exist"),
        ("/proc/resgame-test.png", "cannot write in directory"),  # a file system that takes no new files
        (str(tmp_path / "x.gif"), "must end in .png, .pdf or .svg"),
    ]
    for target, match in cases:
        code, out, err = run(["simulate", "paper-fig1-set1", "--no-cache", "--plot", target], capsys)
        assert_one_line_error(code, out, err, match)
    assert snapshot(tmp_path) == before


def test_a_device_is_never_replaced(tmp_path, capsys):
    dev = tmp_path / "full.png"
    try:
        os.mknod(dev, 0o666 | 0o020000, os.makedev(1, 7))  # a character device like /dev/full
    except PermissionError:
        pytest.skip("creating a device node needs CAP_MKNOD (the FIFO case above covers the rule)")
    code, out, err = run(["simulate", "paper-fig1-set1", "--no-cache", "--plot", str(dev)], capsys)
    assert_one_line_error(code, out, err, "not a regular file")
    assert dev.is_char_device()


def test_plot_formats_follow_the_suffix_and_links_are_followed(tmp_path, capsys):
    for name, magic in (("s.pdf", b"%PDF"), ("s.svg", b"<?xml"), ("s.png", b"\x89PNG")):
        code, _, _ = run(["simulate", "paper-fig1-set1", "--no-cache", "--plot", str(tmp_path / name)], capsys)
        assert code == 0 and (tmp_path / name).read_bytes().startswith(magic), name
    real = tmp_path / "real.png"
    real.write_text("old")
    os.symlink(real, tmp_path / "link.png")
    code, _, _ = run(["simulate", "paper-fig1-set1", "--no-cache", "--plot", str(tmp_path / "link.png")], capsys)
    assert code == 0 and (tmp_path / "link.png").is_symlink() and real.read_bytes().startswith(b"\x89PNG")
    assert not list(tmp_path.glob(".resgame-tmp-*"))


def test_reproduce_out_that_cannot_be_used(tmp_path, capsys):
    (tmp_path / "a-file").write_text("x")
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("my notes")
    before = snapshot(tmp_path)
    for out_dir, force, match in [
        (tmp_path / "a-file", False, "is not a directory"),
        ("", False, "must name a directory"),
        ("/proc/resgame-results", False, "cannot write in directory"),
        (foreign, False, "was not written by resgame"),
        (foreign, True, "was not written by resgame"),  # --force never deletes a foreign directory
        (tmp_path / "no" / "such" / "dir", False, "does not exist"),
    ]:
        argv = ["reproduce", "--out", str(out_dir), "--no-cache"] + (["--force"] if force else [])
        code, out, err = run(argv, capsys)
        assert_one_line_error(code, out, err, match)
    assert snapshot(tmp_path) == before


@pytest.fixture(scope="module")
def first_results(tmp_path_factory):
    """One reproduce run shared by the tests that need earlier results."""
    root = tmp_path_factory.mktemp("results")
    proc = run_process(["reproduce", "--out", str(root / "results"), "--no-cache"])
    assert proc.returncode == 0, proc.stderr
    return root / "results"


def test_earlier_results_need_force_and_are_replaced_as_a_whole(first_results, tmp_path, capsys):
    import shutil

    out_dir = tmp_path / "results"
    shutil.copytree(first_results, out_dir)
    before = snapshot(out_dir)
    code, out, err = run(["reproduce", "--out", str(out_dir), "--no-cache"], capsys)
    assert_one_line_error(code, out, err, "use --force")
    assert snapshot(out_dir) == before
    (out_dir / "stale-from-an-old-run.png").write_text("old")
    (out_dir / "summary.md").unlink()
    (out_dir / "summary.md").mkdir()  # a directory where the summary goes
    code, out, err = run(["reproduce", "--out", str(out_dir), "--no-cache", "--force"], capsys)
    assert code == 0, err
    assert not (out_dir / "stale-from-an-old-run.png").exists()
    assert (out_dir / "summary.md").is_file()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".resgame-")]


def test_disk_full_during_reproduce_leaves_the_target_as_it_was(first_results, tmp_path, capsys, monkeypatch):
    """Injected ENOSPC on the third figure (a real small tmpfs is the next test)."""
    import shutil

    import resgame_milp.plotting as plotting

    out_dir = tmp_path / "results"
    shutil.copytree(first_results, out_dir)
    before = snapshot(tmp_path)
    calls = {"n": 0}
    real = plotting.save_figure

    def failing(fig, path):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fig, path)

    monkeypatch.setattr(plotting, "save_figure", failing)
    code, out, err = run(["reproduce", "--out", str(out_dir), "--no-cache", "--force"], capsys)
    assert_one_line_error(code, out, err, "No space left on device")
    assert snapshot(tmp_path) == before  # the old results untouched, no partial directory left


def test_disk_full_on_a_real_tmpfs(tmp_path):
    mnt = tmp_path / "small"
    mnt.mkdir()
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(mnt)], capture_output=True)
    if proc.returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root); the injected ENOSPC test covers the path")
    try:
        res = run_process(["reproduce", "--out", str(mnt / "results"), "--no-cache"])
        assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
        assert "No space left on device" in res.stderr and "Traceback" not in res.stderr
        assert list(mnt.iterdir()) == []  # no partial output, no temporary directory
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


def _start_reproduce(out_dir: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "resgame_milp.cli", "reproduce", "--out", str(out_dir), "--no-cache"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )


def _wait_for_partial(parent: Path, timeout: float = 60.0) -> Path:
    t0 = time.time()
    while time.time() - t0 < timeout:
        found = list(parent.glob(".resgame-partial-*"))
        if found:
            return found[0]
        time.sleep(0.05)
    raise AssertionError("reproduce never started its staging directory")


def test_sigterm_during_reproduce_cleans_up(tmp_path):
    proc = _start_reproduce(tmp_path / "results")
    _wait_for_partial(tmp_path)
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_sigkill_leaves_only_a_named_partial_directory_that_the_next_run_removes(tmp_path):
    proc = _start_reproduce(tmp_path / "results")
    partial = _wait_for_partial(tmp_path)
    time.sleep(0.5)
    proc.kill()
    proc.communicate(timeout=60)
    assert [p.name for p in tmp_path.iterdir()] == [partial.name]
    assert partial.name.startswith(".resgame-partial-results-")
    assert partial.name.endswith(f"-{proc.pid}@{output.owner_tag().split('@')[1]}")  # PID@HOST
    res = run_process(["reproduce", "--out", str(tmp_path / "results"), "--no-cache"])
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]


def test_closed_stdout_pipe_exits_quietly():
    proc = subprocess.Popen(
        [sys.executable, "-m", "resgame_milp.cli", "matrix", "cycle:12", "--no-cache", "--format", "json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    proc.stdout.close()  # the reader is gone before anything is written (like `| head -c 0`)
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert proc.returncode == 141 and err == ""


def test_stdout_on_a_full_device_is_one_line(tmp_path):
    with open("/dev/full", "w") as full:
        proc = subprocess.run(
            [sys.executable, "-m", "resgame_milp.cli", "matrix", "petersen", "--no-cache", "--format", "json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
        )
    assert proc.returncode == 2 and proc.stderr.strip().splitlines() == [
        "resgame: error: cannot write to standard output: No space left on device"
    ]
