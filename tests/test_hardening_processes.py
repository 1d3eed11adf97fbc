"""Processes: workers die with their parent, --jobs is bounded, schedulers fail in one line."""

from __future__ import annotations

import os
import subprocess
import sys
import time

from tests.hardening import assert_one_line_error, run, run_process


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(x) for x in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = open(f"/proc/{pid}/stat").read().split()  # a zombie counts as dead
    return stat[2] != "Z"


def test_kill_9_of_the_parent_takes_the_workers_and_the_pipe_with_it(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "resgame_milp.cli",
            "matrix",
            "hypercube:5",
            "--method",
            "milp",
            "--jobs",
            "2",
            "--cache-dir",
            str(tmp_path),
            "--format",
            "json",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    t0 = time.time()
    workers: list[int] = []
    while time.time() - t0 < 60 and len(workers) < 2:
        workers = _children(proc.pid)
        time.sleep(0.1)
    assert len(workers) == 2, "the run never started its two workers"
    proc.kill()
    proc.wait(timeout=10)
    t0 = time.time()
    while any(_alive(w) for w in workers) and time.time() - t0 < 10:
        time.sleep(0.1)
    assert not any(_alive(w) for w in workers)
    assert proc.stdout.read() == b""  # EOF: nobody holds the pipe any more (`| jq` would end)


def test_jobs_must_be_positive_and_is_capped(capsys):
    for bad in ("0", "-3"):
        code, out, err = run(["matrix", "petersen", "--no-cache", "--jobs", bad], capsys)
        assert_one_line_error(code, out, err, "--jobs must be >= 1")
    code, out, err = run(["matrix", "petersen", "--no-cache", "--jobs", "500"], capsys)
    cpus = os.cpu_count()
    assert code == 0 and err.strip() == f"resgame: warning: --jobs 500 is more than the {cpus} CPUs here; using {cpus}"


def test_malformed_scheduler_is_refused_before_any_work(capsys):
    for bad, match in [
        ("nonsense", "PROTOCOL://HOST:PORT"),
        ("tcp://127.0.0.1:99999", "port in 1..65535"),
        ("gopher://host:1", "unknown protocol"),
        ("", "--scheduler must be an address"),
    ]:
        code, out, err = run(["matrix", "petersen", "--no-cache", "--scheduler", bad], capsys)
        assert_one_line_error(code, out, err, match)


def test_unreachable_scheduler_is_one_line_within_the_timeout():
    t0 = time.time()
    res = run_process(["matrix", "grid:4x4", "--method", "milp", "--no-cache", "--scheduler", "tcp://127.0.0.1:1"])
    took = time.time() - t0
    assert_one_line_error(res.returncode, res.stdout, res.stderr, "cannot reach the Dask scheduler")
    assert took < 30  # the connect timeout is 5 s (parallel.CONNECT_TIMEOUT); not a timing test of speed


def test_library_is_silent_and_stdout_stays_json():
    code = "from resgame_milp.matrix import lambda_hat_matrix; lambda_hat_matrix('grid:4x4', method='milp', use_cache=False)"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout == "" and proc.stderr == ""  # no HiGHS banner anywhere
    res = run_process(["matrix", "grid:4x4", "--method", "milp", "--no-cache", "--format", "json"])
    assert res.returncode == 0 and res.stderr == "" and res.stdout.startswith("{")


_LONG_MIP = r"""
import os, signal, sys, threading
import numpy as np, highspy
from resgame_milp.matrix.milp.highs import new_highs, run

# a market-split instance (Cornuéjols–Dawande): hard for branch and bound, it runs far longer
# than the interruption below takes to arrive (HiGHS's own limit keeps a failure finite)
rng = np.random.default_rng(1)
m, n = 4, 40
a = rng.integers(0, 100, size=(m, n))
b = a.sum(axis=1) // 2
h = new_highs(time_limit=600)
for j in range(n):
    h.addVar(0, 1)
    h.changeColIntegrality(j, highspy.HighsVarType.kInteger)
for i in range(m):
    h.addVar(0, highspy.kHighsInf)
    h.addVar(0, highspy.kHighsInf)
for i in range(m):
    idx = np.array(list(range(n)) + [n + 2 * i, n + 2 * i + 1], dtype=np.int32)
    h.addRow(float(b[i]), float(b[i]), len(idx), idx, np.array([*map(float, a[i]), 1.0, -1.0]))
h.changeColsCost(2 * m, np.arange(n, n + 2 * m, dtype=np.int32), np.ones(2 * m))
# a shell starts background jobs with SIGINT ignored, and Python keeps an inherited SIG_IGN:
# install the usual Ctrl-C handler so the test does not depend on how pytest was launched
signal.signal(signal.SIGINT, signal.default_int_handler)
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    run(h)
except KeyboardInterrupt:
    print("interrupted", h.getModelStatus())
    sys.exit(0)
print("finished", h.getModelStatus())
sys.exit(1)
"""


def test_ctrl_c_reaches_a_long_highs_solve():
    """A Ctrl-C during a long MIP is raised at once, not when HiGHS returns (highs.run: the solve
    runs in a helper thread and is cancelled through HiGHS's interrupt callbacks); the process
    then exits normally (HiGHS's per-thread scheduler is released: no abort at exit)."""
    proc = subprocess.run([sys.executable, "-c", _LONG_MIP], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stdout.startswith("interrupted"), proc.stdout
    assert "terminate called" not in proc.stderr


_LONG_COVER = r"""
import os, signal, sys, threading
import numpy as np
from resgame_milp.matrix.milp import highs

# a random covering problem like the seed models of a symmetric level, far from solved in the
# second the interruption takes to arrive (40 columns, 400 rows of 12, each met 4 times: a gap
# of 16 to 20 after 20 s here)
rng = np.random.default_rng(1)
rows = [np.sort(rng.choice(40, 12, replace=False)).astype(np.int64) for _ in range(400)]
seen = []
plain = highs.run_plain
highs.run_plain = lambda h: (seen.append(h), plain(h))[1]  # to read the model status afterwards
signal.signal(signal.SIGINT, signal.default_int_handler)  # see _LONG_MIP
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    highs.solve_augmentation(40, rows, np.full(400, 4.0), time_limit=600, cutoff=20, interruptible=True)
except KeyboardInterrupt:
    print("interrupted", seen[-1].getModelStatus())
    sys.exit(0)
print("finished")
sys.exit(1)
"""


def test_ctrl_c_reaches_a_long_seed_model_solve():
    """The seed models of a symmetric level (levels._seed_proof, _seed_solo) can take minutes:
    they are solved with interruptible=True, and a Ctrl-C stops HiGHS at once. Without it the
    signal waited for the solve to end (hypercube:5, level 1: a SIGTERM took 71 s) and here the
    status would be HiGHS's time limit, not an interrupt."""
    proc = subprocess.run([sys.executable, "-c", _LONG_COVER], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stdout.strip() == "interrupted HighsModelStatus.kInterrupt", proc.stdout
    assert "terminate called" not in proc.stderr
