"""``hexa node list|info``: the graph's nodes, and one node's topics and services, as ``ros2 node`` prints them."""
from __future__ import annotations

import argparse

from ._ros import cli_errors, discovery_timeout_option, node_names, ros_session, spin_time_option, wait_for_node

__all__ = ["register"]


@cli_errors("node list")
def _list(args: argparse.Namespace) -> int:
    with ros_session() as session:
        print("\n".join(session.spin_until_settled(lambda: node_names(session), args.spin_time)))
    return 0


@cli_errors("node info")
def _info(args: argparse.Namespace) -> int:
    with ros_session() as session:
        name, namespace = wait_for_node(session, args.node, args.timeout)
        session.spin_for(0.3)   # the node's endpoints arrive after the node itself
        node = session.node
        print(f"{namespace.rstrip('/')}/{name}")
        for title, query in (("Subscribers", node.get_subscriber_names_and_types_by_node),
                             ("Publishers", node.get_publisher_names_and_types_by_node),
                             ("Service Servers", node.get_service_names_and_types_by_node),
                             ("Service Clients", node.get_client_names_and_types_by_node)):
            print(f"  {title}:")
            for endpoint, types in sorted(query(name, namespace)):
                print(f"    {endpoint}: {', '.join(types)}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``node`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("node", help="list the nodes, or show one node's topics and services")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")
    p = verbs.add_parser("list", help="print the nodes in the graph")
    spin_time_option(p)
    p.set_defaults(func=_list)
    p = verbs.add_parser("info", help="print a node's subscribers, publishers, service servers and clients")
    p.add_argument("node", help="node name, e.g. /motor_1_pid")
    discovery_timeout_option(p, "node")
    p.set_defaults(func=_info)
