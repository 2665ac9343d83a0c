"""``hexa topic list|echo|hz|pub|type|info``: what ``ros2 topic`` does, on a private node.

Messages print as YAML documents separated by ``---``; ``pub`` takes its values as YAML (``"{data: 1.5}"``)
and checks each field against the message definition.
"""
from __future__ import annotations

import argparse
import importlib
import math
import statistics
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import yaml
from rclpy.duration import Duration
from rosidl_parser.definition import (
    BOOLEAN_TYPE,
    FLOATING_POINT_TYPES,
    OCTET_TYPE,
    AbstractGenericString,
    AbstractNestedType,
    Array,
    BasicType,
    BoundedSequence,
    NamespacedType,
)

from hexa_msgs_py.qos import COMMAND_QOS

from ._ros import (
    DISCOVERY_TIMEOUT,
    absolute_name,
    cli_errors,
    compatible_qos,
    import_message,
    offered_qos,
    print_listing,
    ros_session,
    spin_time_option,
    stop_on_signals,
    topic_types,
    wait_for_topic_type,
)

__all__ = ["message_to_dict", "message_to_yaml", "set_message_fields", "RateStats", "rate_statistics", "register"]

_HZ_DEPTH = 100  # reader history of hz: arrivals are stamped by DDS, so a late spin must not drop any
_SIGNED_BITS = {"short": 16, "long": 32, "long long": 64, "int8": 8, "int16": 16, "int32": 32, "int64": 64}
_UNSIGNED_BITS = {"unsigned short": 16, "unsigned long": 32, "unsigned long long": 64, "uint8": 8, "uint16": 16,
                  "uint32": 32, "uint64": 64, "char": 8}
#: Integer IDL types -> (lowest, highest) value.
_INT_RANGES = {**{n: (-2 ** (b - 1), 2 ** (b - 1) - 1) for n, b in _SIGNED_BITS.items()},
               **{n: (0, 2 ** b - 1) for n, b in _UNSIGNED_BITS.items()}}


# --- messages <-> plain data ----------------------------------------------------------------------------------


def _is_message(value: Any) -> bool:
    return hasattr(type(value), "get_fields_and_field_types")


def _plain(value: Any) -> Any:
    if _is_message(value):
        return message_to_dict(value)
    if isinstance(value, bytes):  # an octet is one byte; octet arrays are lists of them
        return value[0] if len(value) == 1 else list(value)
    if isinstance(value, str):
        return value
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _plain(value.tolist())
    if isinstance(value, Sequence) or hasattr(value, "typecode"):  # list, tuple, array.array
        return [_plain(v) for v in value]
    return value


def message_to_dict(msg: Any) -> dict[str, Any]:
    """A message as nested dicts and lists of Python scalars, fields in definition order."""
    return {name: _plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}


def message_to_yaml(msg: Any) -> str:
    """A message as block-style YAML, as ``ros2 topic echo`` prints it (without the ``---`` separator)."""
    return yaml.safe_dump(message_to_dict(msg), sort_keys=False, default_flow_style=False, allow_unicode=True)


def _message_class(slot: NamespacedType) -> type:
    return getattr(importlib.import_module(".".join(slot.namespaces)), slot.name)


def _basic_value(slot: BasicType, value: Any, path: str) -> Any:
    name = slot.typename
    if name == BOOLEAN_TYPE:
        if not isinstance(value, bool):
            raise ValueError(f"field {path} is a boolean: expected true or false, got {value!r}")
        return value
    if name in FLOATING_POINT_TYPES:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"field {path} is a {name}: expected a number, got {value!r}")
        return float(value)
    if name in _INT_RANGES:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"field {path} is an {name}: expected an integer, got {value!r}")
        low, high = _INT_RANGES[name]
        if not low <= value <= high:
            raise ValueError(f"field {path} is an {name}: {value} is outside [{low}, {high}]")
        return value
    if name == OCTET_TYPE:
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 255:
            raise ValueError(f"field {path} is an octet: expected an integer in [0, 255], got {value!r}")
        return bytes([value])
    return str(value)  # wchar


def _field_value(slot: Any, value: Any, path: str) -> Any:
    if isinstance(slot, NamespacedType):
        msg = _message_class(slot)()
        set_message_fields(msg, value, path)
        return msg
    if isinstance(slot, AbstractNestedType):
        if not isinstance(value, list):
            raise ValueError(f"field {path} is a sequence: expected a list, got {value!r}")
        if isinstance(slot, Array) and len(value) != slot.size:
            raise ValueError(f"field {path} is an array of {slot.size}: got {len(value)} values")
        if isinstance(slot, BoundedSequence) and len(value) > slot.maximum_size:
            raise ValueError(f"field {path} holds at most {slot.maximum_size} values: got {len(value)}")
        return [_field_value(slot.value_type, v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(slot, AbstractGenericString):
        if isinstance(value, dict | list) or value is None:
            raise ValueError(f"field {path} is a string: got {value!r}")
        return str(value)
    return _basic_value(slot, value, path)


def set_message_fields(msg: Any, values: Any, path: str = "") -> None:
    """Fill ``msg`` from a mapping of field names to values (nested mappings for nested messages).

    Numbers are converted to the field's type (an integer into a float field); fields not named keep their
    defaults, like ``ros2 topic pub``.

    Raises
    ------
    ValueError
        For an unknown field (the message lists the allowed ones) or a value that does not fit its field.
    """
    if values is None:
        return
    if not isinstance(values, dict):
        raise ValueError(f"{path or type(msg).__name__}: expected a mapping of field names to values, "
                         f"got {values!r}")
    fields = list(msg.get_fields_and_field_types())
    slots = dict(zip(fields, msg.SLOT_TYPES, strict=True))
    for name, value in values.items():
        where = f"{path}.{name}" if path else name
        if name not in slots:
            raise ValueError(f"{type(msg).__name__} has no field {where!r}; its fields are: {', '.join(fields)}")
        setattr(msg, name, _field_value(slots[name], value, where))


# --- rate statistics ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RateStats:
    """Rate of a topic over a window of arrivals.

    Attributes
    ----------
    rate : float
        Average rate [Hz], 1 / mean period.
    min_period, max_period, std_period : float
        Smallest, largest period and its population standard deviation [s].
    window : int
        Number of periods in the window.
    """

    rate: float
    min_period: float
    max_period: float
    std_period: float
    window: int

    def __str__(self) -> str:
        return (f"average rate: {self.rate:.3f}\n\tmin: {self.min_period:.3f}s max: {self.max_period:.3f}s "
                f"std dev: {self.std_period:.5f}s window: {self.window}")


def rate_statistics(stamps_ns: Sequence[int]) -> RateStats | None:
    """Statistics of the periods between consecutive arrival times ``stamps_ns`` [ns]; None with < 2 stamps.

    >>> print(rate_statistics([0, 10_000_000, 20_000_000]).rate)
    100.0
    """
    periods = [(b - a) * 1e-9 for a, b in zip(stamps_ns, stamps_ns[1:], strict=False)]
    if not periods:
        return None
    mean = statistics.fmean(periods)
    return RateStats(rate=1.0 / mean if mean > 0 else math.inf, min_period=min(periods), max_period=max(periods),
                     std_period=statistics.pstdev(periods), window=len(periods))


# --- commands -------------------------------------------------------------------------------------------------


@cli_errors("topic list")
def _list(args: argparse.Namespace) -> int:
    with ros_session() as session:
        print_listing(session.spin_until_settled(lambda: topic_types(session.node), args.spin_time), args.show_types)
    return 0


@cli_errors("topic echo")
def _echo(args: argparse.Namespace) -> int:
    topic = absolute_name(args.topic)
    deadline = None if args.timeout is None else time.monotonic() + args.timeout
    received: list[Any] = []
    with ros_session() as session, stop_on_signals() as stop:
        msg_type = import_message(wait_for_topic_type(session, topic, args.timeout or DISCOVERY_TIMEOUT))

        def show(msg: Any) -> None:
            if args.count is None or len(received) < args.count:
                received.append(msg)
                print(message_to_yaml(msg) + "---", flush=True)

        session.node.create_subscription(msg_type, topic, show, compatible_qos(offered_qos(session.node, topic)))
        enough = lambda: stop.is_set() or (args.count is not None and len(received) >= args.count)
        session.spin_until(enough, None if deadline is None else max(0.0, deadline - time.monotonic()))
    if args.count is not None and len(received) < args.count and not stop.is_set():
        raise TimeoutError(f"received {len(received)} of {args.count} messages on {topic} within {args.timeout:g} s")
    return 0


@cli_errors("topic type")
def _type(args: argparse.Namespace) -> int:
    with ros_session() as session:
        wait_for_topic_type(session, args.topic, args.timeout)
        print("\n".join(topic_types(session.node)[absolute_name(args.topic)]))
    return 0


@cli_errors("topic info")
def _info(args: argparse.Namespace) -> int:
    topic = absolute_name(args.topic)
    with ros_session() as session:
        wait_for_topic_type(session, topic, args.timeout)
        session.spin_for(0.2)   # the other endpoints of a topic just discovered
        node = session.node
        print(f"Type: {', '.join(topic_types(node)[topic])}")
        for kind, infos in (("Publisher", node.get_publishers_info_by_topic(topic)),
                            ("Subscription", node.get_subscriptions_info_by_topic(topic))):
            infos = [i for i in infos if f"{i.node_namespace.rstrip('/')}/{i.node_name}"
                     != node.get_fully_qualified_name()]
            print(f"{kind} count: {len(infos)}")
            for i in infos if args.verbose else ():
                qos = i.qos_profile
                print(f"  Node name: {i.node_name}\n  Node namespace: {i.node_namespace}\n  Topic type: {i.topic_type}"
                      f"\n  Endpoint type: {i.endpoint_type.name}\n  QoS profile: {qos.reliability.name}, "
                      f"{qos.durability.name}, {qos.history.name} {qos.depth}")
    return 0


@cli_errors("topic hz")
def _hz(args: argparse.Namespace) -> int:
    topic = absolute_name(args.topic)
    stamps: deque[int] = deque(maxlen=args.window + 1)
    stats = None
    with ros_session() as session, stop_on_signals() as stop:
        msg_type = import_message(wait_for_topic_type(session, topic, DISCOVERY_TIMEOUT))
        session.node.create_subscription(msg_type, topic, lambda raw, info: stamps.append(info["received_timestamp"]),
                                         compatible_qos(offered_qos(session.node, topic), depth=_HZ_DEPTH), raw=True)
        end = None if args.duration is None else time.monotonic() + args.duration
        last = None
        while not stop.is_set() and (end is None or time.monotonic() < end):
            session.spin_until(stop.is_set, 1.0 if end is None else min(1.0, end - time.monotonic()))
            fresh = bool(stamps) and stamps[-1] != last
            if fresh:
                last = stamps[-1]
                stats = rate_statistics(list(stamps))
            print(stats if fresh and stats is not None else "no new messages", flush=True)
    if stats is None:
        raise TimeoutError(f"fewer than 2 messages received on {topic}: no rate to report")
    return 0


@cli_errors("topic pub")
def _pub(args: argparse.Namespace) -> int:
    topic = absolute_name(args.topic)
    msg_type = import_message(args.type)
    try:
        values = yaml.safe_load(args.values)
    except yaml.YAMLError as exc:
        raise ValueError(f"VALUES is not valid YAML ({exc}); expected e.g. \"{{data: 1.5}}\"") from None
    msg = msg_type()
    set_message_fields(msg, values)
    wanted = args.wait_matching_subscriptions
    if wanted is None:
        wanted = 1 if args.times else 0
    with ros_session() as session, stop_on_signals() as stop:
        publisher = session.node.create_publisher(msg_type, topic, COMMAND_QOS)  # reliable, volatile, keep last 10
        if not session.spin_until(lambda: stop.is_set() or publisher.get_subscription_count() >= wanted,
                                  args.timeout):
            raise TimeoutError(f"{publisher.get_subscription_count()} of {wanted} matching subscriptions on {topic} "
                               f"within {args.timeout:g} s")
        period = 1.0 / args.rate
        start = time.monotonic()
        count = 0
        while not stop.is_set() and (not args.times or count < args.times):
            publisher.publish(msg)
            count += 1
            print(f"publishing #{count}: {msg!r}", flush=True)
            if not args.times or count < args.times:
                stop.wait(max(0.0, start + count * period - time.monotonic()))
        publisher.wait_for_all_acked(Duration(seconds=1.0))
    return 0


def _positive(kind: type) -> Any:
    def parse(text: str) -> Any:
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        return value
    return parse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``topic`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("topic", help="list, echo, measure the rate of, or publish topics")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")

    p = verbs.add_parser("list", help="print the topics in the graph")
    p.add_argument("-t", "--show-types", action="store_true", help="print each topic's types too")
    spin_time_option(p)
    p.set_defaults(func=_list)

    p = verbs.add_parser("echo", help="print the messages of a topic as YAML")
    p.add_argument("topic")
    p.add_argument("--count", type=_positive(int), help="exit after N messages (default: run until interrupted)")
    p.add_argument("--once", dest="count", action="store_const", const=1, help="exit after one message")
    p.add_argument("--timeout", type=_positive(float), default=None,
                   help="give up after S seconds; with --count, fewer messages is an error (default: no limit, "
                        f"but the topic must be discovered within {DISCOVERY_TIMEOUT:g} s)")
    p.set_defaults(func=_echo)

    p = verbs.add_parser("type", help="print a topic's type")
    p.add_argument("topic")
    p.add_argument("--timeout", type=_positive(float), default=DISCOVERY_TIMEOUT,
                   help=f"longest wait for the topic to be discovered [s] (default {DISCOVERY_TIMEOUT:g})")
    p.set_defaults(func=_type)

    p = verbs.add_parser("info", help="print a topic's type and its publisher and subscription counts")
    p.add_argument("topic")
    p.add_argument("-v", "--verbose", action="store_true", help="each endpoint's node and QoS too")
    p.add_argument("--timeout", type=_positive(float), default=DISCOVERY_TIMEOUT,
                   help=f"longest wait for the topic to be discovered [s] (default {DISCOVERY_TIMEOUT:g})")
    p.set_defaults(func=_info)

    p = verbs.add_parser("hz", help="print the average rate and the period statistics of a topic")
    p.add_argument("topic")
    p.add_argument("--window", type=_positive(int), default=10000, help="periods averaged over (default 10000)")
    p.add_argument("--duration", type=_positive(float), help="exit after S seconds (default: until interrupted)")
    p.set_defaults(func=_hz)

    p = verbs.add_parser("pub", help="publish a message given as YAML")
    p.add_argument("topic")
    p.add_argument("type", help="message type, e.g. std_msgs/msg/Float64")
    p.add_argument("values", nargs="?", default="{}", help='field values as YAML, e.g. "{data: 1.5}"')
    p.add_argument("--rate", "-r", type=_positive(float), default=1.0, help="publishing rate [Hz] (default 1)")
    p.add_argument("--times", "-t", type=_positive(int), help="publish N messages, then exit (default: forever)")
    p.add_argument("--wait-matching-subscriptions", "-w", type=int,
                   help="wait for N matching subscriptions first (default 1 with --times, else 0)")
    p.add_argument("--timeout", type=_positive(float), default=DISCOVERY_TIMEOUT,
                   help=f"longest wait for the subscriptions [s] (default {DISCOVERY_TIMEOUT:g})")
    p.set_defaults(func=_pub)
