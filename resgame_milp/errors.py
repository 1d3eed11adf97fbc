"""Exception types shared by every layer.

All input problems raise :class:`InputError` (a ``ValueError``) whose message names the
argument and the rule it broke, e.g. ``"rho must be in (0, 1), got 1.2"``. The CLI turns
these into a one-line message on stderr and exit status 2.
"""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input: the message names the argument and the rule."""


class GraphError(InputError):
    """A graph that the paper's model does not admit (Section II: simple, connected, n >= 2)."""
