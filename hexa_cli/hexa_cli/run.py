"""``hexa run PKG EXE [ARGS]``: start one node in this process, as ``ros2 run`` does."""
from __future__ import annotations

import argparse

from .entry import run_executable


def register(sub) -> None:
    parser = sub.add_parser("run", help="run one node (like `ros2 run`)")
    parser.add_argument("package")
    parser.add_argument("executable")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="passed to the node, e.g. --ros-args -p k:=v")
    parser.set_defaults(func=lambda a: run_executable(a.package, a.executable, a.args))
