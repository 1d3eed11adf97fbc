"""resgame_milp.background: how long an interrupted native solve is waited for, and what is recorded.

The processes that use it (the command line, a real Ctrl-C) are in test_hardening_processes.py."""

from __future__ import annotations

import threading

import pytest

from resgame_milp import background


@pytest.fixture
def command_line(monkeypatch):
    """background as the command line sets it up, with a short grace and nothing left behind yet."""
    monkeypatch.setattr(background, "_allowed", True)
    monkeypatch.setattr(background, "_left", [])
    monkeypatch.setattr(background, "GRACE", 0.2)


def _running() -> tuple[threading.Event, threading.Event, threading.Thread]:
    """A helper thread that runs until ``release`` is set, then sets ``done``."""
    release, done = threading.Event(), threading.Event()

    def work() -> None:
        release.wait(30)
        done.set()

    thread = threading.Thread(target=work, daemon=True)
    thread.start()
    return release, done, thread


def test_the_command_line_gives_up_after_the_grace(command_line):
    release, done, thread = _running()
    try:
        assert background.wait_after_interrupt(done, thread) is False
    finally:
        release.set()
    assert background.wait_after_interrupt(done, thread) is True  # finished: no wait at all


def test_a_library_caller_waits_until_the_solve_has_stopped(monkeypatch):
    monkeypatch.setattr(background, "_allowed", False)
    monkeypatch.setattr(background, "GRACE", 0.0)  # not used without allow()
    release, done, thread = _running()
    threading.Timer(0.5, release.set).start()
    assert background.wait_after_interrupt(done, thread) is True
    assert done.is_set()


def test_a_thread_that_never_started_is_not_waited_for(command_line):
    done = threading.Event()
    assert background.wait_after_interrupt(done, threading.Thread(target=lambda: None)) is True


def test_a_second_signal_does_not_cut_the_wait_short(monkeypatch):
    """A second Ctrl-C (or the CLI's SIGTERM exception) arriving while the stopped solve is waited
    for is swallowed: the wait goes on, and the first interruption is the one raised."""
    monkeypatch.setattr(background, "_allowed", False)
    release, done, thread = _running()
    calls = {"n": 0}
    real_wait = done.wait

    def noisy_wait(timeout=None):
        calls["n"] += 1
        if calls["n"] <= 2:
            raise KeyboardInterrupt if calls["n"] == 1 else SystemExit  # stands for _Terminated
        if calls["n"] == 3:
            release.set()
        return real_wait(timeout)

    monkeypatch.setattr(done, "wait", noisy_wait)
    assert background.wait_after_interrupt(done, thread) is True
    assert calls["n"] >= 3 and done.is_set()


def test_run_leaves_unstoppable_work_behind_only_on_the_command_line(command_line, monkeypatch):
    """background.run: on the command line the work runs in a helper thread, an interruption is
    raised at once and the work is recorded as left behind; a result or an error of the work
    comes back as usual."""
    out: list[int] = []
    background.run(lambda: out.append(1), "test")
    assert out == [1] and background.left() == ()

    def fails() -> None:
        raise ValueError("inside")

    with pytest.raises(ValueError, match="inside"):
        background.run(fails, "test")
    assert background.left() == ()

    release = threading.Event()
    real_wait = threading.Event.wait

    def interrupted_wait(self, timeout=None):  # the main thread's wait gets the Ctrl-C
        if threading.current_thread() is threading.main_thread() and timeout == 0.05:
            raise KeyboardInterrupt
        return real_wait(self, timeout)

    monkeypatch.setattr(threading.Event, "wait", interrupted_wait)
    try:
        with pytest.raises(KeyboardInterrupt):
            background.run(lambda: release.wait(30), "stuck")
    finally:
        release.set()
    assert background.left() == ("stuck",)


def test_run_is_a_plain_call_for_a_library_caller(monkeypatch):
    monkeypatch.setattr(background, "_allowed", False)
    seen: list[threading.Thread] = []
    background.run(lambda: seen.append(threading.current_thread()), "test")
    assert seen == [threading.main_thread()]
