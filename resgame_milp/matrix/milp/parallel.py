"""Where the MILP engine's levels run: this process, a process pool, or a Dask cluster.

* Worker processes die with their parent. On Linux each worker asks the kernel for SIGKILL when
  its parent dies (``prctl(PR_SET_PDEATHSIG)``); everywhere, a watchdog thread in each worker
  exits once its parent is gone. Workers also drop the parent's stdout (they print nothing), so a
  killed run never leaves a process holding a pipe such as ``resgame ... | jq``.
* A Dask scheduler address is checked for its form before any work and contacted with a bounded
  timeout (:data:`CONNECT_TIMEOUT`); failures are one-line :class:`~resgame_milp.errors.SchedulerError`.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

from ...errors import InputError, SchedulerError

#: Seconds to wait for a Dask scheduler.
CONNECT_TIMEOUT = 5.0


def _die_with_parent(parent: int) -> None:
    """Worker initializer (see module docstring)."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before we got here
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(0.5)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True, name="resgame-parent-watch").start()
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)
    except OSError:
        pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # the parent's handler is inherited by fork


def process_pool(jobs: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=jobs, initializer=_die_with_parent, initargs=(os.getpid(),))


def stop_workers(pool: ProcessPoolExecutor) -> None:
    """Terminate a pool's worker processes (an interrupted run must not wait for their levels)."""
    for proc in list(getattr(pool, "_processes", {}).values()):  # no public API before 3.14
        try:
            proc.terminate()
        except (OSError, AttributeError):
            pass


def check_scheduler_address(address: str) -> str:
    """``tcp://HOST:PORT`` (or another Dask protocol), checked for its form only."""
    text = str(address).strip()
    if not text:
        raise InputError("--scheduler must be an address such as tcp://127.0.0.1:8786, got ''")
    proto, sep, rest = text.partition("://")
    if not sep:
        proto, rest = "tcp", text
    if proto not in ("tcp", "tls", "inproc", "ws", "wss", "ucx"):
        raise InputError(f"--scheduler: unknown protocol {proto!r} in {text!r} (use tcp://HOST:PORT)")
    host, colon, port = rest.rpartition(":")
    if proto in ("tcp", "tls", "ws", "wss") and (
        not colon or not host or not port.isdigit() or not 0 < int(port) < 65536
    ):
        raise InputError(f"--scheduler must be PROTOCOL://HOST:PORT with a port in 1..65535, got {text!r}")
    return f"{proto}://{rest}"


def executor(jobs: int, scheduler: str | None) -> tuple[Executor | None, Any]:
    """(executor or None for inline, Dask client or None)."""
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise InputError("--scheduler needs the distributed extra: pip install -e '.[distributed]'") from None
        address = check_scheduler_address(scheduler)
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise SchedulerError(
                f"--scheduler: cannot reach the Dask scheduler at {address} within {CONNECT_TIMEOUT:g} s ({type(exc).__name__})"
            ) from None
        return client.get_executor(pure=False), client
    if jobs > 1:
        return process_pool(jobs), None
    return None, None
