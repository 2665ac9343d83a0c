"""``hexa <command> ...``: launch graphs, run nodes, and inspect topics, parameters and bags.

Each sub-command lives in its own module with a ``register(subparsers)`` function that adds its parser and
sets ``func(args) -> int`` as the default. Other packages add commands through the ``hexa.commands`` entry-point
group (name = command, value = such a module): hexa_control's ``sysid``, ``tune`` and ``experiment``.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from importlib.metadata import entry_points

COMMANDS = ("launch", "run", "topic", "param", "bag")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hexa", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="command")
    for name in COMMANDS:
        importlib.import_module(f"hexa_msgs_py.cli.{name}").register(sub)
    for entry in sorted(entry_points(group="hexa.commands"), key=lambda e: e.name):
        try:
            module = entry.load()
        except Exception as exc:  # a broken plug-in must not take the other commands with it
            print(f"hexa: command {entry.name!r} ({entry.value}) is unavailable: {exc}", file=sys.stderr)
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
