"""``hexa lifecycle nodes|get|list|set``: managed (lifecycle) nodes, as ``ros2 lifecycle`` does: the bridge is one.

``set NODE TRANSITION`` takes a transition's label (configure, activate, deactivate, cleanup, shutdown) or id,
among those the node offers in its current state, and is sent once (a transition is not idempotent).
"""
from __future__ import annotations

import argparse

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState

from ._ros import (
    CALL_TIMEOUT,
    absolute_name,
    call,
    cli_errors,
    discovery_timeout_option,
    ros_session,
    service_types,
    spin_time_option,
)

__all__ = ["register"]

_GET_STATE = "lifecycle_msgs/srv/GetState"


def _client(session, node: str, srv, service: str, timeout: float):
    node = absolute_name(node)
    client = session.node.create_client(srv, f"{node}/{service}")
    if not session.spin_until(client.service_is_ready, timeout):
        managed = _managed(session)
        raise LookupError(f"{node} is not a lifecycle node reachable within {timeout:g} s (no {node}/{service}; "
                          f"lifecycle nodes: {', '.join(managed) or 'none'})")
    return client


def _managed(session) -> list[str]:
    return sorted(name.removesuffix("/get_state") for name, types in service_types(session.node).items()
                  if name.endswith("/get_state") and _GET_STATE in types)


def _transitions(session, node: str, timeout: float) -> list:
    client = _client(session, node, GetAvailableTransitions, "get_available_transitions", timeout)
    return list(call(session, lambda: client.call_async(GetAvailableTransitions.Request()),
                     f"{node}/get_available_transitions").available_transitions)


@cli_errors("lifecycle nodes")
def _nodes(args: argparse.Namespace) -> int:
    with ros_session() as session:
        print("\n".join(session.spin_until_settled(lambda: _managed(session), args.spin_time)))
    return 0


@cli_errors("lifecycle get")
def _get(args: argparse.Namespace) -> int:
    with ros_session() as session:
        client = _client(session, args.node, GetState, "get_state", args.timeout)
        state = call(session, lambda: client.call_async(GetState.Request()), f"{args.node}/get_state").current_state
    print(f"{state.label} [{state.id}]")
    return 0


@cli_errors("lifecycle list")
def _list(args: argparse.Namespace) -> int:
    with ros_session() as session:
        for t in _transitions(session, args.node, args.timeout):
            print(f"- {t.transition.label} [{t.transition.id}]\n\tStart: {t.start_state.label}\n"
                  f"\tGoal: {t.goal_state.label}")
    return 0


@cli_errors("lifecycle set")
def _set(args: argparse.Namespace) -> int:
    with ros_session() as session:
        offered = [t.transition for t in _transitions(session, args.node, args.timeout)]
        chosen = next((t for t in offered if args.transition in (t.label, str(t.id))), None)
        if chosen is None:
            raise ValueError(f"{absolute_name(args.node)} offers no transition {args.transition!r} now; it offers "
                             + (", ".join(f"{t.label} [{t.id}]" for t in offered) or "none"))
        client = _client(session, args.node, ChangeState, "change_state", args.timeout)
        future = client.call_async(ChangeState.Request(transition=Transition(id=chosen.id, label=chosen.label)))
        if not session.spin_until(future.done, CALL_TIMEOUT):
            raise TimeoutError(f"no answer from {absolute_name(args.node)}/change_state within {CALL_TIMEOUT:g} s")
        ok = future.result().success
    print("Transitioning successful" if ok else "Transitioning failed")
    return 0 if ok else 1


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``lifecycle`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("lifecycle", help="managed nodes: list them, get or change their state")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")
    p = verbs.add_parser("nodes", help="print the lifecycle nodes in the graph")
    spin_time_option(p)
    p.set_defaults(func=_nodes)
    for verb, handler, helptext in (("get", _get, "print a node's state"),
                                    ("list", _list, "print the transitions a node offers now"),
                                    ("set", _set, "trigger a transition (label or id)")):
        p = verbs.add_parser(verb, help=helptext)
        p.add_argument("node", help="node name, e.g. /hexa_bridge")
        if verb == "set":
            p.add_argument("transition", help="configure, activate, deactivate, cleanup, shutdown, or an id")
        discovery_timeout_option(p, "node")
        p.set_defaults(func=handler)
