"""``hexa <command> ...``: launch graphs, run nodes, inspect the graph and bags, as ros2's commands of these names.

Nodes, topics, services, parameters, lifecycle states, interfaces and rosbag2 bags.

Each sub-command lives in its own module with a ``register(subparsers)`` function that adds its parser and
sets ``func(args) -> int`` as the default. Other packages add commands through the ``hexa.commands`` entry-point
group (name = command, value = such a module): hexa_control's ``sysid``, ``tune`` and ``experiment``.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from importlib.metadata import entry_points

COMMANDS = ("launch", "run", "node", "topic", "service", "param", "lifecycle", "interface", "bag")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hexa", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="command")
    for name in COMMANDS:
        importlib.import_module(f"hexa_cli.{name}").register(sub)
    for entry in sorted(entry_points(group="hexa.commands"), key=lambda e: e.name):
        try:
            module = entry.load()
        except Exception as exc:  # a broken plug-in must not take the other commands with it
            print(f"hexa: command {entry.name!r} ({entry.value}) is unavailable: {exc}", file=sys.stderr)
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    # options may come after the positional name:=value arguments (``hexa launch hw --composed port:=/dev/x``),
    # as ros2 takes them: argparse leaves those arguments over once an option has ended the positionals
    args, extra = parser.parse_known_args(argv)
    if extra:
        if not (hasattr(args, "arguments") and all(":=" in e for e in extra)):
            parser.error(f"unrecognized arguments: {' '.join(extra)}")
        args.arguments = list(args.arguments) + extra
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:
        # the reader of the output went away (``hexa topic echo /joint_states | head``): stop without a traceback,
        # and point stdout at devnull so the interpreter's last flush does not fail too (Python's documented recipe,
        # signal module, "Note on SIGPIPE")
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
