"""Benchmark: how long a Ctrl-C (or SIGTERM) takes to end a command (docs/design.md, "Interrupts").

Each case starts a fresh process, sends the signal a fixed time after the start, and measures the
seconds from the signal to the process's exit. Two variants, same run, same case:

* ``command line``: ``python -m resgame_milp.cli ...`` (``cli.console``): an interrupted native
  solve gets ``background.GRACE`` seconds and is then left running while the process ends;
* ``baseline``: the same command through ``cli.main`` in a process that never calls
  ``background.allow``, which waits for the solve to stop, as every command did before.

Cases: grid:12x12's matrix, interrupted inside its column-0 partition MILP (HiGHS goes up to
25 s between its interrupt checks there), and the weights SDP of a ladder:45 scenario (written to
a temporary file), interrupted inside Clarabel, which cannot be stopped. The ratio is baseline /
command line. Usage::

    python benchmarks/bench_interrupt.py [--signal INT|TERM] [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BASELINE = "import sys; from resgame_milp import cli; sys.exit(cli.main(sys.argv[1:]))"


def _scenario(directory: Path) -> Path:
    """A ladder:45 scenario whose matrix is quick and whose SDP takes several seconds."""
    x0 = ", ".join(str((i % 7) - 3) for i in range(90))
    path = directory / "ladder45.toml"
    path.write_text(
        f'name = "ladder45"\ngraph = "ladder:45"\nepsilon = 0.1\nx0 = [{x0}]\n'
        "[attacker]\nbeta = 0.4\nkappa = 0.5\nrho = 0.3\ngamma = 0.1\n"
        "[defender]\nbeta = 0.6\nkappa = 1.0\nrho = 0.1\ngamma = 0.3\n"
    )
    return path


def _time_to_exit(prefix: list[str], argv: list[str], at: float, sig: int, cache: str) -> tuple[float, int]:
    env = {**os.environ, "MPLBACKEND": "Agg", "RESGAME_CACHE_DIR": cache}
    proc = subprocess.Popen(
        [*prefix, *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # a shell job ignores it
    )
    time.sleep(at)
    if proc.poll() is not None:
        return float("nan"), proc.returncode  # ended before the signal: the case is too short here
    sent = time.perf_counter()
    proc.send_signal(sig)
    code = proc.wait()
    return time.perf_counter() - sent, code


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--signal", choices=["INT", "TERM"], default="INT")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    sig = getattr(signal, "SIG" + args.signal)
    print(f"python {platform.python_version()}, {platform.machine()}, SIG{args.signal}")
    with tempfile.TemporaryDirectory() as tmp:
        scenario = _scenario(Path(tmp))
        cases = [
            ("grid:12x12 matrix", ["matrix", "grid:12x12", "--quiet", "--no-cache"], 6.0),
            ("ladder:45 weights", ["weights", "--scenario", str(scenario), "--quiet", "--no-cache"], 9.0),
        ]
        variants = [
            ("command line", [sys.executable, "-m", "resgame_milp.cli"]),
            ("baseline", [sys.executable, "-c", BASELINE]),
        ]
        print(f"{'case':<20} {'signal at s':>11} {'command line s':>15} {'baseline s':>11} {'ratio':>7} {'exit':>9}")
        for name, argv, at in cases:
            for _ in range(args.repeat):
                got = {}
                for label, prefix in variants:
                    got[label] = _time_to_exit(prefix, argv, at, sig, os.path.join(tmp, "cache"))
                fast, slow = got["command line"][0], got["baseline"][0]
                codes = f"{got['command line'][1]}/{got['baseline'][1]}"
                print(f"{name:<20} {at:>11.1f} {fast:>15.2f} {slow:>11.2f} {slow / fast:>7.1f} {codes:>9}")


if __name__ == "__main__":
    main()
