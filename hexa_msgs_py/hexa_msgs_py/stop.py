"""A SIGINT/SIGTERM stop request, recorded from the first line of a node process (no heavy imports here).

A node process may get SIGINT while it still imports (numba compiling on a fresh clone) or builds its node;
Python's default handler would then kill it with KeyboardInterrupt (exit -2) instead of letting it stop
cleanly. :func:`install` replaces the handlers by a flag that the runner checks once the node exists and while
it spins.
"""
from __future__ import annotations

import signal

__all__ = ["install", "requested", "restore"]

_requested: list[int] = []
_previous: dict = {}


def _record(signum, _frame) -> None:
    _requested.append(signum)


def install() -> None:
    """Record SIGINT and SIGTERM from now on (idempotent)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not _record:
            _previous[sig] = signal.signal(sig, _record)


def requested() -> bool:
    """Whether a stop signal arrived since :func:`install`."""
    return bool(_requested)


def restore() -> None:
    """Put back the handlers that :func:`install` replaced and forget the request (for in-process callers)."""
    for sig, handler in _previous.items():
        signal.signal(sig, handler)
    _previous.clear()
    _requested.clear()
