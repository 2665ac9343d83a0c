"""Helpers shared by the ``hexa`` commands: a private rclpy session, graph queries, message types, QoS, signals.

Every command runs in its own :class:`rclpy.context.Context`, so several commands (a recorder and a player, in
tests) can live in one process without touching the default context or the global executor.
"""
from __future__ import annotations

import functools
import importlib
import itertools
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import AbstractContextManager, contextmanager, nullcontext
from typing import Any

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

__all__ = ["RosSession", "ros_session", "absolute_name", "topic_types", "wait_for_topic_type", "import_message",
           "import_interface", "offered_qos", "compatible_qos", "stop_on_signals", "cli_errors", "call",
           "node_names", "wait_for_node", "service_types", "wait_for_service_type", "discovery_timeout_option",
           "print_listing", "spin_time_option", "DISCOVERY_TIMEOUT", "CALL_TIMEOUT", "LISTING_QUIET"]

#: Default time [s] to wait for a topic, node or service to show up in the graph.
DISCOVERY_TIMEOUT = 5.0
_SPIN_PERIOD = 0.05  # [s] longest a spin loop sleeps before re-checking its condition
#: [s] A listing of the graph (nodes, topics, services) is taken as complete once it has not changed for this long.
#: There is no daemon: each call is a new participant, and a running graph's participants answer it at their own
#: next announcements, so what it sees grows in steps that can come a second or more apart.
LISTING_QUIET = 1.5
# A request can go unanswered when the remote service has not yet matched our response reader (Fast DDS then
# warns "client will not receive response"), so an unanswered request is sent again every _RESEND_PERIOD.
CALL_TIMEOUT = 5.0   # [s]
_RESEND_PERIOD = 0.5  # [s]
_node_ids = itertools.count()


class RosSession:
    """An initialised context with one node and a single-threaded executor.

    Attributes
    ----------
    node : rclpy.node.Node
        The session's node, named ``<prefix>_<pid>_<n>``.
    executor : rclpy.executors.SingleThreadedExecutor
        Spins :attr:`node` only; call :meth:`spin_until`, :meth:`spin_for` or :meth:`start_thread`.
    """

    def __init__(self, node: Node, executor: SingleThreadedExecutor) -> None:
        self.node = node
        self.executor = executor
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None

    def spin_until(self, done: Callable[[], bool], timeout: float | None) -> bool:
        """Spin until ``done()`` is true or ``timeout`` [s] (None: forever) has passed; return its last answer."""
        self._check_not_threaded()
        end = None if timeout is None else time.monotonic() + timeout
        while not (ok := done()):
            left = _SPIN_PERIOD if end is None else min(_SPIN_PERIOD, end - time.monotonic())
            if left <= 0:
                break
            self.executor.spin_once(timeout_sec=left)
        return ok

    def spin_for(self, duration: float) -> None:
        """Spin for ``duration`` [s] (graph discovery, callbacks)."""
        self.spin_until(lambda: False, duration)

    def spin_until_settled(self, listing: Callable[[], Any], minimum: float, quiet: float = LISTING_QUIET,
                           limit: float = DISCOVERY_TIMEOUT) -> Any:
        """Spin at least ``minimum`` [s], then until ``listing()`` has not changed for ``quiet`` [s], at most
        ``max(limit, minimum)`` [s] in all; return its last value (what a list command prints).
        """
        self._check_not_threaded()
        start = time.monotonic()
        last, changed = listing(), start
        while True:
            now = time.monotonic()
            if now - start >= max(limit, minimum) or (now - start >= minimum and now - changed >= quiet):
                return last
            self.executor.spin_once(timeout_sec=_SPIN_PERIOD)
            current = listing()
            if current != last:
                last, changed = current, time.monotonic()

    def _check_not_threaded(self) -> None:
        if self._thread is not None:
            raise RuntimeError("the session spins in its thread: an executor must not be spun from two threads")

    def start_thread(self, within: Callable[[], AbstractContextManager] | None = None) -> None:
        """Spin the executor in a background thread until :meth:`stop_thread` (or :func:`ros_session` exits).

        Parameters
        ----------
        within : callable returning a context manager, optional
            The thread spins inside ``with within():``, for resources that must be used from the spinning thread
            only (an sqlite3 connection written to by callbacks).
        """
        self._check_not_threaded()

        def spin() -> None:
            try:
                with within() if within is not None else nullcontext():
                    while not self._stop.is_set() and self.node.context.ok():
                        self.executor.spin_once(timeout_sec=_SPIN_PERIOD)
            except BaseException as exc:  # handed to stop_thread's caller
                self._error = exc

        self._stop.clear()
        self._error = None
        self._thread = threading.Thread(target=spin, name=f"{self.node.get_name()}_spin", daemon=True)
        self._thread.start()

    @property
    def spinning(self) -> bool:
        """Whether the thread of :meth:`start_thread` is running (a callback that raised stops it)."""
        return self._thread is not None and self._thread.is_alive()

    def stop_thread(self) -> None:
        """Stop the thread of :meth:`start_thread` (no-op if not running) and wait for it.

        Raises
        ------
        BaseException
            Whatever a callback (or ``within``) raised in the thread, which stopped it.
        """
        if self._thread is None:
            return
        self._stop.set()
        self._thread.join()
        self._thread = None
        if self._error is not None:
            raise self._error


@contextmanager
def ros_session(prefix: str = "hexa_cli", *, parameter_services: bool = False) -> Iterator[RosSession]:
    """Init a private rclpy context, make a node named ``<prefix>_<pid>_<n>``, and shut everything down on exit.

    Parameters
    ----------
    prefix : str
        Start of the node name; the pid and a per-process counter make it unique in the graph.
    parameter_services : bool
        Whether the node offers the parameter services (the CLI's node does not need them).

    Yields
    ------
    RosSession
        The node and its executor. No signal handlers are installed (see :func:`stop_on_signals`).
    """
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = Node(f"{prefix}_{os.getpid()}_{next(_node_ids)}", context=context,
                    start_parameter_services=parameter_services)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        session = RosSession(node, executor)
        try:
            yield session
        finally:
            try:
                session.stop_thread()
            finally:
                executor.shutdown()
                node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def discovery_timeout_option(parser, what: str) -> None:
    """Add ``--timeout S``: the longest wait for ``what`` (a node, a topic, a service) to be discovered [s]."""
    parser.add_argument("--timeout", type=float, default=DISCOVERY_TIMEOUT,
                        help=f"longest wait for the {what} to be discovered [s] (default {DISCOVERY_TIMEOUT:g})")


def spin_time_option(parser) -> None:
    """Add ``--spin-time S``, as ros2's list commands take it: the least time to discover the graph [s]."""
    parser.add_argument("--spin-time", type=float, default=0.5,
                        help=f"least time to discover the graph [s] (default 0.5); the listing is printed once it has "
                             f"not changed for {LISTING_QUIET:g} s, at most {DISCOVERY_TIMEOUT:g} s in all")


def print_listing(items: dict[str, list[str]], show_types: bool) -> None:
    """Names sorted, one a line, ``name [type, ...]`` with ``show_types`` (as ``ros2 topic/service list -t``)."""
    for name, types in sorted(items.items()):
        print(f"{name} [{', '.join(types)}]" if show_types else name)


def absolute_name(name: str) -> str:
    """``name`` with a leading slash: topic and node names given relative are resolved in the root namespace."""
    name = name.strip()
    if not name or name == "/":
        raise ValueError("empty name: expected a topic or node name such as /joint_states or motor_1_pid")
    return name if name.startswith("/") else "/" + name


def topic_types(node: Node) -> dict[str, list[str]]:
    """The graph's topics: name -> list of type strings (``pkg/msg/Name``), as the node currently sees it."""
    return dict(node.get_topic_names_and_types())


def wait_for_topic_type(session: RosSession, topic: str, timeout: float = DISCOVERY_TIMEOUT) -> str:
    """The message type of ``topic``, waiting up to ``timeout`` [s] for it to be discovered.

    Raises
    ------
    LookupError
        If no endpoint of ``topic`` appears in time; the message lists the topics that are known.
    """
    topic = absolute_name(topic)
    session.spin_until(lambda: topic in topic_types(session.node), timeout)
    types = topic_types(session.node)
    if topic not in types:
        known = ", ".join(sorted(types)) or "none"
        raise LookupError(f"unknown topic {topic}: nothing publishes or subscribes to it within {timeout:g} s "
                          f"(known topics: {known})")
    return types[topic][0]


def import_interface(type_name: str, kinds: tuple[str, ...] = ("msg", "srv")) -> type:
    """The Python class of an interface ``pkg/msg/Name`` or ``pkg/srv/Name`` (of ``kinds``; ``pkg/Name`` means
    the first kind).

    Raises
    ------
    ValueError
        If the string is malformed or the package or interface is not installed.
    """
    parts = type_name.strip().split("/")
    if len(parts) == 2:
        parts = [parts[0], kinds[0], parts[1]]
    example = {"msg": "std_msgs/msg/Float64", "srv": "std_srvs/srv/Trigger"}
    if len(parts) != 3 or parts[1] not in kinds or not all(parts):
        raise ValueError(f"bad type {type_name!r}: expected " + " or ".join(f"'package/{k}/Name'" for k in kinds)
                         + ", e.g. " + " or ".join(example[k] for k in kinds))
    package, kind, name = parts
    word = {"msg": "message", "srv": "service"}[kind]
    try:
        module = importlib.import_module(f"{package}.{kind}")
    except ImportError:
        raise ValueError(f"unknown {word} type {type_name!r}: no installed {word} package {package!r}") from None
    cls = getattr(module, name, None)
    if not isinstance(cls, type):
        raise ValueError(f"unknown {word} type {type_name!r}: package {package!r} has no {word} {name!r}")
    return cls


def import_message(type_name: str) -> type:
    """The Python message class of a type string ``pkg/msg/Name`` (``pkg/Name`` is accepted too)."""
    return import_interface(type_name, ("msg",))


def call(session: RosSession, send: Callable[[], Any], what: str, timeout: float = CALL_TIMEOUT) -> Any:
    """The first response to ``send()`` (a client's call_async), sent again while unanswered (a repeated request
    must be harmless: a get, a set to the same value, a Trigger the node answers as already done).

    Raises
    ------
    TimeoutError
        If no request is answered within ``timeout`` [s].
    """
    futures: list = []
    end = time.monotonic() + timeout
    while (left := end - time.monotonic()) > 0:
        futures.append(send())
        if session.spin_until(lambda: any(f.done() for f in futures), min(_RESEND_PERIOD, left)):
            return next(f for f in futures if f.done()).result()
    raise TimeoutError(f"no answer from {what} within {timeout:g} s")


def node_names(session: RosSession) -> list[str]:
    """The fully qualified names of the graph's nodes, but the session's own, sorted."""
    own = session.node.get_fully_qualified_name()
    names = {ns.rstrip("/") + "/" + name for name, ns in session.node.get_node_names_and_namespaces()}
    return sorted(names - {own})


def wait_for_node(session: RosSession, name: str, timeout: float = DISCOVERY_TIMEOUT) -> tuple[str, str]:
    """(name, namespace) of the node ``name`` (``/ns/node`` or ``node``), waiting up to ``timeout`` [s].

    Raises
    ------
    LookupError
        If it does not appear; the message lists the known nodes.
    """
    name = absolute_name(name)
    if not session.spin_until(lambda: name in node_names(session), timeout):
        raise LookupError(f"node {name} not found within {timeout:g} s (known nodes: "
                          f"{', '.join(node_names(session)) or 'none'})")
    namespace, _, base = name.rpartition("/")
    return base, namespace or "/"


def service_types(node: Node) -> dict[str, list[str]]:
    """The graph's services: name -> list of type strings (``pkg/srv/Name``)."""
    return dict(node.get_service_names_and_types())


def wait_for_service_type(session: RosSession, service: str, timeout: float = DISCOVERY_TIMEOUT) -> str:
    """The type of ``service``, waiting up to ``timeout`` [s] for a server to be discovered.

    Raises
    ------
    LookupError
        If none appears; the message says how to list them.
    """
    service = absolute_name(service)
    session.spin_until(lambda: service in service_types(session.node), timeout)
    types = service_types(session.node)
    if service not in types:
        raise LookupError(f"unknown service {service}: no server within {timeout:g} s (see hexa service list)")
    return types[service][0]


def offered_qos(node: Node, topic: str) -> list[QoSProfile]:
    """QoS profiles offered by the publishers of ``topic`` (one per publisher, as the graph reports them)."""
    return [info.qos_profile for info in node.get_publishers_info_by_topic(absolute_name(topic))]


def compatible_qos(offers: Sequence[Any], depth: int = 10) -> QoSProfile:
    """A QoS that matches every offer (what ros2 topic echo, rosbag2 record and rosbag2 play choose).

    Reliable if every offer is reliable, else best effort; transient local if every offer is, else volatile;
    keep last ``depth``. With no offer: reliable, volatile. An offer is anything with ``reliability`` and
    ``durability`` enums named like rmw's (an rclpy ``QoSProfile`` or a rosbags ``Qos`` from a bag).
    """
    reliable = all(o.reliability.name == ReliabilityPolicy.RELIABLE.name for o in offers)
    latched = bool(offers) and all(o.durability.name == DurabilityPolicy.TRANSIENT_LOCAL.name for o in offers)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


@contextmanager
def stop_on_signals() -> Iterator[threading.Event]:
    """An event set by SIGINT or SIGTERM while the block runs (main thread only); old handlers are restored."""
    stop = threading.Event()
    handler = lambda signum, frame: stop.set()
    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def cli_errors(command: str) -> Callable[[Callable[..., int]], Callable[..., int]]:
    """Decorate a command handler: a LookupError, ValueError or TimeoutError becomes a message and exit code 1.

    The message, ``hexa <command>: error: <what was wrong>``, goes to stderr; other exceptions propagate.
    """
    def decorate(handler: Callable[..., int]) -> Callable[..., int]:
        @functools.wraps(handler)
        def run(*args: Any, **kwargs: Any) -> int:
            try:
                return handler(*args, **kwargs)
            except (LookupError, ValueError, TimeoutError) as exc:
                message = exc.args[0] if isinstance(exc, LookupError) and exc.args else exc
                print(f"hexa {command}: error: {message}", file=sys.stderr)
                return 1
        return run
    return decorate
