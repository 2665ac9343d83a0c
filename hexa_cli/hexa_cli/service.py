"""``hexa service list|type|call``: the graph's services, as ``ros2 service`` does.

``call SERVICE TYPE [VALUES]`` fills the request from YAML (``"{data: true}"``, checked against the definition
as ``hexa topic pub`` checks a message), sends it once (a service may not be idempotent: a Trigger that starts a
trial) and prints the response as YAML.
"""
from __future__ import annotations

import argparse

import yaml

from ._ros import (
    CALL_TIMEOUT,
    absolute_name,
    cli_errors,
    discovery_timeout_option,
    import_interface,
    print_listing,
    ros_session,
    service_types,
    spin_time_option,
    wait_for_service_type,
)
from .topic import message_to_yaml, set_message_fields

__all__ = ["register"]

_MATCH_SETTLE = 0.2   # [s] after the server is seen, for its response writer to match our reader (Fast DDS)


@cli_errors("service list")
def _list(args: argparse.Namespace) -> int:
    with ros_session() as session:
        print_listing(session.spin_until_settled(lambda: service_types(session.node), args.spin_time),
                      args.show_types)
    return 0


@cli_errors("service type")
def _type(args: argparse.Namespace) -> int:
    with ros_session() as session:
        print(wait_for_service_type(session, args.service, args.timeout))
    return 0


@cli_errors("service call")
def _call(args: argparse.Namespace) -> int:
    service = absolute_name(args.service)
    srv = import_interface(args.type, ("srv",))
    try:
        values = yaml.safe_load(args.values)
    except yaml.YAMLError as exc:
        raise ValueError(f"VALUES is not valid YAML ({exc}); expected e.g. \"{{data: true}}\"") from None
    request = srv.Request()
    set_message_fields(request, values)
    with ros_session() as session:
        client = session.node.create_client(srv, service)
        if not session.spin_until(client.service_is_ready, args.timeout):
            raise LookupError(f"service {service} ({args.type}) not available within {args.timeout:g} s "
                              "(see hexa service list -t)")
        session.spin_for(_MATCH_SETTLE)
        print(f"requester: making request: {request!r}\n", flush=True)
        future = client.call_async(request)
        if not session.spin_until(future.done, CALL_TIMEOUT):
            raise TimeoutError(f"no answer from {service} within {CALL_TIMEOUT:g} s")
        print("response:\n" + message_to_yaml(future.result()), end="")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``service`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("service", help="list services, print a service's type, or call one")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")
    p = verbs.add_parser("list", help="print the services in the graph")
    p.add_argument("-t", "--show-types", action="store_true", help="print each service's type too")
    spin_time_option(p)
    p.set_defaults(func=_list)
    p = verbs.add_parser("type", help="print a service's type")
    p.add_argument("service")
    discovery_timeout_option(p, "service")
    p.set_defaults(func=_type)
    p = verbs.add_parser("call", help="call a service with a request given as YAML, print the response")
    p.add_argument("service")
    p.add_argument("type", help="service type, e.g. std_srvs/srv/Trigger")
    p.add_argument("values", nargs="?", default="{}", help='request fields as YAML, e.g. "{data: true}"')
    discovery_timeout_option(p, "service")
    p.set_defaults(func=_call)
