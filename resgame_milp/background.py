"""Native solves that an interrupted command may leave running (docs/design.md, "Interrupts").

A Ctrl-C or SIGTERM is raised in the main thread between bytecodes, so a long solve in native
code runs in a helper thread while the main thread waits in short slices (``highs.run``,
:func:`run`). The helper cannot always be stopped at once: HiGHS looks for an interruption only at
its callbacks, and inside a large MIP's root LP and cut rounds those were up to 25 s apart
(grid:12x12's partition MILP of column 0, measured with a timestamp per callback); Clarabel has
no way to be stopped at all.

The command line, and only it (:func:`resgame_milp.cli.console` calls :func:`allow`), may
therefore *leave a solve behind*: the main thread stops waiting for the helper, the interruption
unwinds as usual (finished work goes to the cache, results are written whole or not at all), and
the process then ends with ``os._exit``. A normal interpreter exit with native code still running
in another thread aborts: HiGHS printed "terminate called" and exited 134, and Clarabel's Python
binding panicked on the finalized interpreter. A library caller keeps the waiting behaviour: its
interpreter goes on, and a solve left running would compete for the CPU and make the eventual
exit abort.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

#: Seconds an interrupted solve is given to stop by itself before it is left behind.
GRACE = 1.0

_allowed = False
_left: list[str] = []


def allow(flag: bool = True) -> None:
    """Let interrupted solves be left behind (the command line's process, which then exits hard)."""
    global _allowed
    _allowed = bool(flag)


def leave(what: str) -> None:
    """Record that a solve (``what``) was left running; the process must end with ``os._exit``."""
    _left.append(what)


def left() -> tuple[str, ...]:
    """The solves left running, oldest first."""
    return tuple(_left)


def wait_after_interrupt(done: threading.Event, thread: threading.Thread) -> bool:
    """After an interruption: wait for ``done``, set when the helper ``thread``, told to stop, has
    finished; return whether it did (a thread that never started counts as finished).

    Without :func:`allow`, wait however long it takes; with it, at most :data:`GRACE` seconds.
    Further signals (a second Ctrl-C or SIGTERM) do not cut the wait short: the first one is
    raised by the caller."""
    import time

    end = None if not _allowed else time.monotonic() + GRACE
    while not done.is_set() and thread.is_alive():
        if end is not None and time.monotonic() >= end:
            return False
        try:
            done.wait(0.05)
        except BaseException:  # only a signal's exception can arrive here
            continue
    return True


def run(work: Callable[[], None], what: str, stop: Callable[[], None] | None = None) -> None:
    """``work()`` in a helper thread while the main thread waits in short slices, so that a
    Ctrl-C or SIGTERM is raised at once; an exception inside ``work`` is raised here.

    ``stop`` asks the work to end (HiGHS: through its interrupt callbacks). Work with a ``stop``
    always runs in a helper thread in the main thread; after an interruption ``stop()`` is called
    and the helper is waited for (:func:`wait_after_interrupt`: however long in a library, at
    most :data:`GRACE` seconds on the command line). Work without one cannot be stopped
    (Clarabel's solve): it runs in a helper thread only when solves may be left behind, and is
    not waited for then; otherwise it runs in this thread, and an interruption waits for it to
    return. A helper still running when the interruption is raised is recorded (:func:`leave`).
    Outside the main thread no signal can arrive: ``work`` runs in this thread."""
    if threading.current_thread() is not threading.main_thread() or (stop is None and not _allowed):
        work()
        return
    done = threading.Event()
    failed: list[BaseException] = []

    def target() -> None:
        try:
            work()
        except BaseException as exc:  # raised again in the caller's thread
            failed.append(exc)
        finally:
            done.set()

    thread = threading.Thread(target=target, name=f"{what}-solve", daemon=True)
    try:
        thread.start()
        # an Event, not Thread.join: a KeyboardInterrupt inside join can leave the thread marked
        # as stopped while it still runs (CPython 3.11), and the process then aborted at exit
        while not done.wait(0.05):
            pass
    except BaseException:
        if stop is not None:
            stop()
            finished = wait_after_interrupt(done, thread)
        else:
            finished = done.is_set() or not thread.is_alive()
        if not finished:
            leave(what)
        raise
    if failed:
        raise failed[0]
