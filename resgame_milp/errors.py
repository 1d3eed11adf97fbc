"""Exception types shared by every layer.

Every problem the command line reports as one line on stderr with exit status 2 is a
:class:`ResgameError`:

* :class:`InputError` (also a ``ValueError``): bad input; the message names the argument and the
  rule it broke, e.g. ``"rho_A must be in (0, 1), got 1.2"``;
* :class:`GraphError`: a graph the paper's model does not admit;
* :class:`OutputError`: a result cannot be written where it was asked to go (checked before the
  work where possible; a failure while writing leaves the target as it was);
* :class:`SchedulerError`: the Dask scheduler cannot be reached.
"""

from __future__ import annotations


class ResgameError(Exception):
    """A problem reported as one line and exit status 2 by the CLI."""


class InputError(ResgameError, ValueError):
    """Bad user input: the message names the argument and the rule."""


class GraphError(InputError):
    """A graph that the paper's model does not admit (Section II: simple, connected, n >= 2)."""


class OutputError(ResgameError):
    """An output path that cannot be written (or a write that failed and was undone)."""


class SchedulerError(ResgameError):
    """The Dask scheduler given with --scheduler is malformed or cannot be reached."""


def utf8_text(data: bytes, subject: str, error: type[InputError] = InputError) -> str:
    """``data`` decoded as UTF-8, or ``error`` "<subject> is not UTF-8 text (byte N)" naming the
    first byte that is not (the one wording for graph, scenario and matrix files)."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{subject} is not UTF-8 text (byte {exc.start})") from None


def os_reason(exc: OSError) -> str:
    """The reason an operating-system call failed, as the messages of every layer word it
    ("Permission denied", "Is a directory"), without the errno and path that ``str`` adds."""
    return getattr(exc, "strerror", None) or str(exc)
