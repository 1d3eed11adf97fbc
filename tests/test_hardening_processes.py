"""Processes: workers die with their parent, --jobs is bounded, schedulers fail in one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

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


# A native solve that cannot be stopped: it never reaches an interrupt check, and an interruption
# that lands in its own thread changes nothing (it models HiGHS between two callbacks, and
# Clarabel, which has no interrupt at all). The command's process must still end at once.
_STUCK = r"""
import sys, threading, time

def stuck(*args, **kwargs):
    said = False
    while True:
        try:  # from the first line: the interruption may arrive as soon as "solving" is out
            if not said:
                said = True
                sys.stderr.write("solving\n")
                sys.stderr.flush()
            time.sleep(3600)
        except KeyboardInterrupt:
            continue

{patch}
from resgame_milp import cli
sys.argv = ["resgame", *sys.argv[1:]]
cli.console()
"""

_STUCK_HIGHS = _STUCK.replace(
    "{patch}",
    """from resgame_milp.matrix.milp import highs
plain = highs.run_plain
# the solves in helper threads (highs.run: the interruptible MIPs) never end; the rest are real
highs.run_plain = lambda h: plain(h) if threading.current_thread() is threading.main_thread() else stuck()""",
)

_STUCK_CLARABEL = _STUCK.replace("{patch}", "import cvxpy\ncvxpy.Problem.solve = stuck")


def _interrupt_when_solving(script: str, argv: list[str], sig: int) -> subprocess.CompletedProcess:
    """Run ``script`` with ``argv``, send ``sig`` once it says "solving", and collect it (a hang is
    a failure: the timeout)."""
    import signal

    proc = subprocess.Popen(
        [sys.executable, "-c", script, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # see _LONG_MIP
    )
    try:
        lines = []
        while True:
            line = proc.stderr.readline()
            assert line, ("the solve was never reached", proc.wait(), "".join(lines))
            if line == "solving\n":
                break
            lines.append(line)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, "".join(lines) + err)


def _assert_interrupted(res: subprocess.CompletedProcess, sig: int) -> None:
    import signal

    want = {signal.SIGINT: (130, "interrupted"), signal.SIGTERM: (143, "terminated")}[sig]
    assert res.returncode == want[0], (res.returncode, res.stderr)
    assert res.stderr.strip().splitlines()[-1] == f"resgame: {want[1]}; finished work is kept in the cache", res.stderr
    assert "Traceback" not in res.stderr and "terminate called" not in res.stderr and "panicked" not in res.stderr


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_an_interrupt_does_not_wait_for_a_highs_solve_that_never_checks(tmp_path, sig):
    """The command line leaves a HiGHS solve behind that does not reach an interrupt check within
    background.GRACE and ends the process hard (resgame_milp/background.py): before, it waited for
    it (grid:12x12's partition MILP: up to 25 s between checks), and here it would hang. What was
    saved is whole: the same cache then gives the exact matrix."""
    import signal

    cache = tmp_path / "cache"
    argv = ["matrix", "petersen", "--method", "milp", "--cache-dir", str(cache), "--format", "json"]
    res = _interrupt_when_solving(_STUCK_HIGHS, argv, getattr(signal, sig))
    _assert_interrupted(res, getattr(signal, sig))
    assert res.stdout == ""
    again = run_process(argv)
    fresh = run_process(["matrix", "petersen", "--method", "milp", "--no-cache", "--format", "json"])
    assert again.returncode == 0 and fresh.returncode == 0, (again.stderr, fresh.stderr)
    assert json.loads(again.stdout)["matrix"] == json.loads(fresh.stdout)["matrix"]
    assert again.stderr == ""  # nothing in the cache was damaged


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_an_interrupt_does_not_wait_for_the_weights_sdp(sig):
    """Clarabel cannot be stopped: on the command line the weights SDP runs in a helper thread that
    an interruption leaves behind (before, the signal waited for the solve: grid:10x10 40 s,
    and here it would hang), and the process ends hard, without the pyo3 panic a normal exit
    gave with Clarabel still running."""
    import signal

    argv = ["weights", "--scenario", "paper-fig1-set1", "--no-cache"]
    res = _interrupt_when_solving(_STUCK_CLARABEL, argv, getattr(signal, sig))
    _assert_interrupted(res, getattr(signal, sig))
    assert res.stdout == ""


def test_an_interrupt_inside_a_large_partition_milp_ends_the_command(tmp_path):
    """The real case: grid:12x12's column-0 partition MILP (10,134 columns, 46,536 rows) runs from
    about 1 s to 80 s and goes up to 25 s between HiGHS's interrupt checks. A Ctrl-C at 6 s ends
    the command cleanly (exit 130, one line, no abort from the HiGHS thread left running), and
    the cache it leaves is loadable."""
    import signal

    env = {**os.environ, "MPLBACKEND": "Agg", "RESGAME_CACHE_DIR": str(tmp_path)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "resgame_milp.cli", "matrix", "grid:12x12", "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(6)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    _assert_interrupted(subprocess.CompletedProcess(proc.args, proc.returncode, out, err), signal.SIGINT)
    assert out == ""
    again = run_process(["matrix", "grid:12x12", "--quiet", "--time-limit", "3", "--format", "json"], env=env)
    assert again.returncode == 0, again.stderr
    assert "damaged" not in again.stderr
