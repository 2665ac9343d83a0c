"""Run one node the way ``ros2 run PKG EXE ARGS`` does: ``python -m hexa_cli.entry PKG EXE ARGS``."""
from __future__ import annotations

import sys

from hexa_msgs_py import stop

stop.install(immediate=True)  # first: a SIGINT during the node's imports ends it at once, cleanly (exit 0)

from hexa_cli.graph import GraphError, resolve_entry_point  # noqa: E402


def run_executable(package: str, executable: str, args: list[str]) -> int:
    try:
        main = resolve_entry_point(package, executable).load()
    except GraphError as err:
        print(f"hexa run: {err}", file=sys.stderr)
        return 2
    stop.install()  # the node is about to be built: from now on a signal is a request that its runner honours
    if stop.requested():
        return 0  # stopped before the node existed
    return int(main([executable, *args]) or 0)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print("usage: python -m hexa_cli.entry PACKAGE EXECUTABLE [ARGS ...]", file=sys.stderr)
        sys.exit(2)
    sys.exit(run_executable(sys.argv[1], sys.argv[2], sys.argv[3:]))
