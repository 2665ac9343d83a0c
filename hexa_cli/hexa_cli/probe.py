"""A probe: a real rclpy node, in its own context and thread, that records what crosses DDS (with receive
times) and can set other nodes' parameters. Used by the demo, the benchmarks and the integration tests.
"""
from __future__ import annotations

import os
import threading
import time
from collections import defaultdict

import rclpy
from rclpy.node import Node

from hexa_msgs_py.node import make_executor

__all__ = ["Probe", "call_trigger", "get_parameter", "set_parameter"]


class Probe:
    """Subscribes to ``topics`` ({name: type}) in its own context and thread; ``messages[name]`` holds
    (receive time [s, monotonic], message) pairs.
    """

    def __init__(self, topics: dict, depth: int = 1000) -> None:
        from rclpy.qos import QoSProfile

        from hexa_msgs_py.qos import STATE_QOS

        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node(f"hexa_probe_{os.getpid()}_{id(self) % 100000}", context=self.context)
        self.messages = defaultdict(list)
        self._lock = threading.Lock()
        self._subscriptions = {}
        for name, kind in topics.items():
            # a deep queue: the probe may be descheduled for a while, but must not drop what was sent
            qos = QoSProfile(history=STATE_QOS.history, depth=depth, reliability=STATE_QOS.reliability,
                             durability=STATE_QOS.durability)
            self._subscriptions[name] = self.node.create_subscription(kind, name,
                                                                      lambda m, n=name: self._store(n, m), qos)
        # the nodes' executor: on four 200 Hz topics it takes this process 15 % of a core, SingleThreaded 33 %
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)
        self._running = True
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self._running:
            self.executor.spin_once(timeout_sec=0.05)

    def _store(self, name, msg) -> None:
        with self._lock:
            self.messages[name].append((time.monotonic(), msg))

    def take(self, name) -> list:
        with self._lock:
            return list(self.messages[name])

    def clear(self) -> None:
        with self._lock:
            self.messages.clear()

    def wait_for(self, name, count: int = 1, timeout: float = 20.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if len(self.take(name)) >= count:
                return True
            time.sleep(0.05)
        return False

    def wait_for_publishers(self, timeout: float = 20.0) -> list[str]:
        """Wait up to ``timeout`` [s] until each topic's subscription is matched to a publisher (what is published
        from then on arrives); the topics that are not, by then (empty: all are).
        """
        deadline = time.monotonic() + timeout
        while True:
            unmatched = [name for name, sub in self._subscriptions.items() if sub.get_publisher_count() == 0]
            if not unmatched or time.monotonic() > deadline:
                return unmatched
            time.sleep(0.02)

    def close(self) -> None:
        """Stop and destroy the probe's node (again: nothing)."""
        if self.context.ok() is False:
            return
        self._running = False
        self._thread.join(timeout=5.0)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def call_trigger(probe: Probe, service: str, timeout: float = 10.0):
    """Call a std_srvs/Trigger ``service`` from the probe's node; returns its response. TimeoutError when the
    service is not offered or does not answer within ``timeout`` [s].
    """
    from std_srvs.srv import Trigger

    client = probe.node.create_client(Trigger, service)
    try:
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"{service} is not offered")
        future = client.call_async(Trigger.Request())
        deadline = time.monotonic() + timeout
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.01)
        if not future.done():
            raise TimeoutError(f"{service} did not answer within {timeout} s")
        return future.result()
    finally:
        probe.node.destroy_client(client)


def set_parameter(probe: Probe, node_name: str, name: str, value, timeout: float = 10.0):
    """Set ``name`` on ``node_name`` through its parameter services; returns rcl_interfaces SetParametersResult."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(probe.node, node_name)
    if not client.wait_for_services(timeout_sec=timeout):
        raise TimeoutError(f"no parameter services of {node_name}")
    future = client.set_parameters([Parameter(name, value=value)])
    deadline = time.monotonic() + timeout
    while not future.done() and time.monotonic() < deadline:
        time.sleep(0.01)
    if not future.done():
        raise TimeoutError(f"setting {name} on {node_name} timed out")
    return future.result().results[0]


def get_parameter(probe: Probe, node_name: str, name: str, timeout: float = 10.0):
    """The value of ``name`` on ``node_name`` (a Python bool, int, float, str or list), through its parameter
    services. TimeoutError when they do not answer within ``timeout`` [s]; LookupError when it is not declared.
    """
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(probe.node, node_name)
    if not client.wait_for_services(timeout_sec=timeout):
        raise TimeoutError(f"no parameter services of {node_name}")
    future = client.get_parameters([name])
    deadline = time.monotonic() + timeout
    while not future.done() and time.monotonic() < deadline:
        time.sleep(0.01)
    if not future.done():
        raise TimeoutError(f"getting {name} from {node_name} timed out")
    value = future.result().values[0]
    if value.type == ParameterType.PARAMETER_NOT_SET:
        raise LookupError(f"{node_name} has no parameter {name}")
    return parameter_value_to_python(value)
