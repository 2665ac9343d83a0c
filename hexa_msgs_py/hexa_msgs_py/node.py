"""What every Hexa node shares: the ``main()`` runner and diagnostics messages."""
from __future__ import annotations

import contextlib
import faulthandler
import sys
import threading
import time
import weakref
from collections.abc import Callable

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from . import qos, stop
from .lockstep import ClockParams
from .params import declare

__all__ = ["TEARDOWN_LIMIT", "TEARDOWN_STALL", "TEARDOWN_EXIT", "declare_clock", "run", "spin_until_signal",
           "make_executor", "teardown",
           "diagnostic_array", "now_seconds", "Drops", "Throttle", "LevelLog", "LatestSamples", "sampled_topics",
           "ServiceThread", "threaded_services", "OK", "WARN", "ERROR", "LEVELS"]

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
LEVELS = {"ok": OK, "warning": WARN, "error": ERROR}   # the rclpy-free cores' levels, as diagnostic levels
# [s] a stopped node's rclpy/DDS teardown taking longer than this dumps every thread's Python stack on stderr and
# ends the process at once with TEARDOWN_EXIT (faulthandler: from a C thread, so also while a C++ call holds the GIL,
# where rclpy's C++ teardown hung in destroy_when_not_in_use past hexa launch's 5 s SIGINT grace, until its SIGTERM;
# cf. ros2/rclpy#944, ros2/launch#124): teardown is bounded. Above the waits the nodes build in (the bridge's I/O
# and service threads, about 4 s at most; the F/T driver's 3 s), below that grace. The dump names where;
# tests/graph_tools.assert_clean_exit reports such a stop apart from a crash, and fails a node that needed the
# launcher's SIGTERM. Exiting skips what teardown had left (a bridge's link.close(): the board's watchdog then
# stops the motors, as it does when the launcher's SIGKILL ends a hung one).
TEARDOWN_LIMIT = 4.5
TEARDOWN_STALL = "Timeout ("   # how faulthandler's dump begins
TEARDOWN_EXIT = 1              # the exit status faulthandler's dump_traceback_later(exit=True) ends the process with


def make_executor(context=None):
    """The executor our nodes spin on: rclpy's EventsExecutor (about half the CPU of SingleThreaded here).

    It calls ``faulthandler.enable()``, which needs ``sys.stderr`` to have a file descriptor; where it has none
    (pytest's capsys, a probe inside a test) the process's own stderr is given instead, where a crash's trace goes.
    """
    from rclpy.experimental import EventsExecutor

    with contextlib.redirect_stderr(sys.stderr if _has_fileno(sys.stderr) else sys.__stderr__):
        return EventsExecutor(context=context)


def _has_fileno(stream) -> bool:
    try:
        stream.fileno()
    except (AttributeError, OSError, ValueError):   # io.UnsupportedOperation is an OSError and a ValueError
        return False
    return True


def spin_until_signal(nodes: list[Node]) -> None:
    """Spin ``nodes`` on one executor until SIGINT or SIGTERM, then destroy them and shut rclpy down.

    rclpy's own signal handlers are off (see :func:`run`): the EventsExecutor does not return from ``spin()``
    when they fire, so a node ignored SIGINT and SIGTERM. Spinning in short slices lets
    Python run our handler within 0.1 s.
    """
    stop.install()
    executor = make_executor()
    try:
        for node in nodes:
            executor.add_node(node)
            # a line now, before the loop runs: rclpy's first log line in a process scans every loaded module
            # (inspect.getframeinfo, to name the call site) for tens of ms, which would otherwise stall the loop
            # at its first warning, e.g. the first dropped message
            node.get_logger().info("spinning")
        while not stop.requested():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        stop.restore()
        teardown(executor, nodes)


def teardown(executor, nodes: list[Node], limit: float = TEARDOWN_LIMIT) -> None:
    """Shut ``executor`` down, destroy ``nodes`` and shut rclpy down; if that takes longer than ``limit`` [s], every
    thread's stack goes to stderr and the process ends with TEARDOWN_EXIT (bounded: a node whose teardown hangs in
    the library still stops). For a node process's end only: it may end the process.
    """
    faulthandler.dump_traceback_later(limit, exit=True, file=sys.stderr)
    try:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    finally:
        faulthandler.cancel_dump_traceback_later()


def run(factory: Callable[..., Node], args: list[str] | None = None) -> None:
    """``main()`` of a node: init, spin, and a clean exit on Ctrl-C, SIGTERM or external shutdown, also when the
    signal comes while the node is still being built.
    """
    stop.install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = factory()
    except BaseException:
        stop.restore()
        rclpy.try_shutdown()
        raise
    if stop.requested():
        stop.restore()
        node.destroy_node()
        rclpy.try_shutdown()
        return
    spin_until_signal([node])


def declare_clock(node: Node, sim_time: bool = True) -> bool:
    """Declare ``clock`` (:class:`~hexa_msgs_py.lockstep.ClockParams`); True in lockstep, where the node then runs
    on simulated time (``use_sim_time``, unless ``sim_time`` is False: the plant, which publishes /clock).
    """
    lockstep = declare(node, ClockParams).value.clock == "lockstep"
    if lockstep and sim_time:
        node.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, True)])
    return lockstep


def now_seconds(node: Node) -> float:
    """The node's clock [s] (ROS time: wall time, or /clock with use_sim_time)."""
    return node.get_clock().now().nanoseconds * 1e-9


class Throttle:
    """``log(text)`` at most once per ``period`` [s, monotonic]; the calls in between cost a clock read.

    Instead of rclpy's ``throttle_duration_sec``, which identifies its call site (inspect.getframeinfo and
    os.path.realpath) on every call, suppressed or not: hundreds of microseconds, more than a PID's whole step, paid
    for each message a node drops.
    """

    def __init__(self, log: Callable[[str], object], period: float) -> None:
        self._log, self.period = log, period
        self._last = -float("inf")

    def __call__(self, text: str) -> None:
        now = time.monotonic()
        if now - self._last >= self.period:
            self._last = now
            self._log(text)


class LevelLog:
    """``log(level, text, throttle=0.0)``: a node's report by a level given as data ('info', 'warning' or 'error'), as
    the rclpy-free cores report (hexa_hw_bridge.supervision.Outputs.log, hexa_ft_driver.driver.Outputs.log). With
    ``throttle`` [s] a report that repeats goes out at most that often per subject (the text before its first ':').

    One call site per severity: rclpy's logger refuses a call site whose severity changes.
    """

    def __init__(self, node: Node) -> None:
        self._logger = node.get_logger()
        self._throttles: dict[tuple[str, float, str], Throttle] = {}

    def __call__(self, level: str, text: str, throttle: float = 0.0) -> None:
        logger = self._logger
        if throttle:
            key = (level, throttle, text.split(":", 1)[0])
            if key not in self._throttles:   # (a Throttle calls from its own line: one per severity here)
                if level == "error":
                    self._throttles[key] = Throttle(lambda t: logger.error(t), throttle)
                else:
                    self._throttles[key] = Throttle(lambda t: logger.warning(t), throttle)
            self._throttles[key](text)
        elif level == "info":
            logger.info(text)
        elif level == "warning":
            logger.warning(text)
        else:
            logger.error(text)


_SAMPLED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()   # node -> {topic: type} it samples


def sampled_topics(node: Node) -> dict[str, type]:
    """The topics ``node`` takes through :class:`LatestSamples` (for the interface reference)."""
    return dict(_SAMPLED.get(node, {}))


class LatestSamples:
    """The newest message of each of ``topics`` ({topic: message type}), taken serialised when asked instead of on
    arrival: for a viewer that shows a few updates a second of topics published hundreds of times a second.

    The subscriptions belong to a helper node (``<node>_sampler``, in the same context and so the same DDS
    participant) that no executor waits on: DDS keeps the newest sample in each reader (best effort, depth 1, never
    holding a publisher back) and :meth:`take` takes it. Subscribed the usual way, rclpy would wake and run a
    Python callback for every message. The helper has no parameter or type-description services (nobody would
    answer them) and takes no command-line remapping: the topics are given by their full names.
    """

    def __init__(self, node: Node, topics: dict[str, type]) -> None:
        self._node = Node(f"{node.get_name()}_sampler", namespace=node.get_namespace(), context=node.context,
                          use_global_arguments=False, start_parameter_services=False, enable_rosout=False,
                          parameter_overrides=[Parameter("start_type_description_service", value=False)])
        self.topics = dict(topics)
        _SAMPLED.setdefault(node, {}).update(topics)
        self._subscriptions = {topic: self._node.create_subscription(kind, topic, lambda _msg: None, qos.SAMPLE_QOS,
                                                                     raw=True)
                               for topic, kind in topics.items()}

    def take(self, topic: str) -> bytes | None:
        """The newest message on ``topic`` since the last take, serialised (CDR), or None."""
        sub = self._subscriptions[topic]
        with sub.handle:   # as rclpy's executor takes a message (rclpy has no public take)
            taken = sub.handle.take_message(sub.msg_type, True)
        return None if taken is None else taken[0]

    def destroy(self) -> None:
        self._node.destroy_node()


_THREADED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()   # node -> {service: type} answered on a thread


def threaded_services(node: Node) -> dict[str, type]:
    """The services a :class:`ServiceThread` answers on ``node``'s behalf (for the interface reference)."""
    return dict(_THREADED.get(node, {}))


class ServiceThread:
    """Services of ``node`` answered on a thread of their own: for a handler that waits for something another node
    or thread provides (a service it forwards to, a device's answer). Answered on the node's executor, such a handler
    blocks it while it waits; in a composed process (``hexa launch --composed``: every node on one executor) it then
    blocks the very node it waits for, and the call can only time out.

    ``services``: (type, name, handler) each; a name ``~/x`` resolves under ``node``. They belong to a helper node
    (``<node>_services``, in the same context: the same DDS participant) spun by its own executor in a thread; it has
    no parameter or type-description services and takes no command-line remapping.
    """

    def __init__(self, node: Node, services: list[tuple[type, str, Callable]]) -> None:
        self._node = Node(f"{node.get_name()}_services", namespace=node.get_namespace(), context=node.context,
                          use_global_arguments=False, start_parameter_services=False, enable_rosout=False,
                          parameter_overrides=[Parameter("start_type_description_service", value=False)])
        base = node.get_fully_qualified_name()
        for kind, name, handler in services:
            full = f"{base}/{name[2:]}" if name.startswith("~/") else name
            _THREADED.setdefault(node, {})[full] = kind
            self._node.create_service(kind, full, handler)
        self._executor = SingleThreadedExecutor(context=node.context)
        self._executor.add_node(self._node)
        self._thread = threading.Thread(target=self._spin, name=f"{node.get_name()}_services", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:  # noqa: BLE001 - the context shut down with the node: the thread ends
            pass

    def destroy(self) -> None:
        self._executor.shutdown(timeout_sec=1.0)
        self._thread.join(timeout=2.0)
        self._node.destroy_node()


class Drops:
    """The input messages a node dropped: counted, warned about (throttled to one line a second, with the reason)
    and reported in its diagnostics (:meth:`values`). A dropped message changes nothing else.
    """

    def __init__(self, node: Node) -> None:
        self._warn = Throttle(node.get_logger().warning, 1.0)
        self.count = 0
        self.by_input: dict[str, int] = {}
        self.last = ""

    def __call__(self, what: str, err: Exception) -> None:
        self.count += 1
        self.by_input[what] = self.by_input.get(what, 0) + 1
        self.last = f"{what}: {err}"
        self._warn(f"dropped {self.last}")

    def values(self) -> dict:
        """``dropped_messages`` (all), ``dropped_by_input`` ("what: n, ..."), ``last_dropped`` (with the reason)."""
        return {"dropped_messages": self.count, "last_dropped": self.last,
                "dropped_by_input": ", ".join(f"{k}: {n}" for k, n in sorted(self.by_input.items()))}


def diagnostic_array(node: Node, level: int, message: str, values: dict) -> DiagnosticArray:
    """One DiagnosticStatus named after the node, with ``values`` as key/value strings."""
    status = DiagnosticStatus(level=level, name=node.get_fully_qualified_name(), message=message,
                              hardware_id="hexa")
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
    out = DiagnosticArray()
    out.header.stamp = node.get_clock().now().to_msg()
    out.status = [status]
    return out
