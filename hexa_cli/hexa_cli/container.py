"""All nodes of a graph in one process on one executor (``hexa launch G --composed``).

``python -m hexa_cli.container GRAPH [name:=value ...]``: each node class (its module's COMPOSABLE)
is built with the same --ros-args a separate process would get, then all spin on one EventsExecutor; the
subscriptions the nodes make through hexa_msgs_py.shared (the motor PIDs' inputs) are one per topic and QoS.
"""
from __future__ import annotations

import importlib
import sys

from hexa_msgs_py import stop

# first, as hexa_cli.entry: a SIGINT during the imports below (rclpy, the node runner: seconds on a loaded host) ends
# the container at once, cleanly (exit 0); Python's handler had killed it with a KeyboardInterrupt traceback (exit
# -2), which a clean clone's `hexa launch sim --duration 1` test caught
stop.install(immediate=True)

import rclpy  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from hexa_cli.graph import load_graph, resolve_entry_point  # noqa: E402
from hexa_msgs_py import shared  # noqa: E402
from hexa_msgs_py.node import spin_until_signal  # noqa: E402

from .launch import parse_overrides  # noqa: E402


def main(argv: list[str]) -> int:
    stop.install()  # a SIGINT while the nodes are built ends the container cleanly (see hexa_msgs_py.stop)
    graph = load_graph(argv[0], parse_overrides(argv[1:]))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    shared.enable()   # the nodes here live and end together, so they may share their input subscriptions
    nodes = []
    try:
        for entry in graph.nodes:
            module = importlib.import_module(resolve_entry_point(entry.package, entry.executable).module)
            nodes.append(module.COMPOSABLE(cli_args=entry.ros_args(graph.params_file)))
            print(f"[container] loaded {nodes[-1].get_fully_qualified_name()}", flush=True)
    except BaseException:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
        raise
    spin_until_signal(nodes)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
