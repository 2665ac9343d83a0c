"""A SIGINT/SIGTERM stop request, handled from the first line of a node process (no heavy imports here).

A node process may get SIGINT while it still imports (numba compiling on a fresh clone) or builds its node;
Python's default handler would then kill it with KeyboardInterrupt (exit -2) instead of letting it stop
cleanly. :func:`install` replaces the handlers: with ``immediate``, for the imports before any node or DDS
participant exists, the signal ends the process at once with exit code 0 (``os._exit`` after flushing the output:
there is nothing to tear down, and a SystemExit raised into an import in progress became an ImportError, exit code 1,
when it landed in rclpy's C extension's initialisation); otherwise it sets a flag that the runner checks once the
node exists and while it spins. (A flag alone would wait for the imports to end, which on a loaded host can take
longer than the launcher waits before its SIGTERM.)
"""
from __future__ import annotations

import os
import signal
import sys

__all__ = ["install", "requested", "restore"]

_requested: list[int] = []
_previous: dict = {}


def _record(signum, _frame) -> None:
    _requested.append(signum)


def _exit(signum, _frame) -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(0)


def install(immediate: bool = False) -> None:
    """Record SIGINT and SIGTERM from now on, or with ``immediate`` end the process at them (exit code 0); each call
    sets the mode (idempotent), and :func:`restore` puts back the handlers from before the first.
    """
    handler = _exit if immediate else _record
    for sig in (signal.SIGINT, signal.SIGTERM):
        current = signal.getsignal(sig)
        if current is not handler:
            if current not in (_record, _exit):
                _previous[sig] = current
            signal.signal(sig, handler)


def requested() -> bool:
    """Whether a stop signal arrived since :func:`install`."""
    return bool(_requested)


def restore() -> None:
    """Put back the handlers that :func:`install` replaced and forget the request (for in-process callers)."""
    for sig, handler in _previous.items():
        signal.signal(sig, handler)
    _previous.clear()
    _requested.clear()
