"""The F/T driver node (hexa_ft_sensor) in this process, over real DDS, reading the emulated Compute Box on a real UDP
socket on loopback (hexa_hw_emulators.ft_sensor.BoxServer, its netftcalapi.xml over real HTTP): it publishes the
sensor's readings as /ft_sensor/wrench in the box's own scale, tares, counts a faulty network, reports a silent
sensor as ERROR and an overload with the axis, and publishes nothing in their place.
"""
from __future__ import annotations

import random
import threading
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger

from hexa_ft_driver.ft_driver_node import FtDriverNode
from hexa_hw_emulators.ft_sensor import BoxServer, ComputeBox, ConstantSensor, NetworkFaults
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import msg_to_wrench
from hexa_msgs_py.ports import free_port

pytestmark = pytest.mark.slow

WRENCH = [1.25, -2.5, -0.49, 0.012, -0.034, 0.0005]
BOX_SCALE = (1e6, 2e6)   # counts per N and per N m the box's calibration says: 100 and 20 times the parameters'


class Rig:
    """The emulated box served from a thread (its loop every 0.5 ms, as the board emulator's), the driver node and a
    listener on one executor.
    """

    def __init__(self, faults: NetworkFaults | None = None) -> None:
        self.address = f"127.0.0.{random.randint(2, 254)}"
        port, http_port = free_port(self.address, udp=True), free_port(self.address)
        self.sensor = ConstantSensor(WRENCH)
        self.box = ComputeBox(self.sensor, *BOX_SCALE, time.monotonic(), faults)
        self.server = BoxServer(self.box, self.address, port, http_port)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = FtDriverNode(cli_args=["--ros-args", "-p", f"address:={self.address}", "-p", f"port:={port}",
                                           "-p", f"http_port:={http_port}", "-p", "rate_hz:=500.0"],
                                 context=self.context)
        self.listener = Node("ft_listener", context=self.context)
        self.wrenches: list[tuple[float, WrenchStamped]] = []
        self.diagnostics: list[DiagnosticArray] = []
        self.listener.create_subscription(WrenchStamped, names.FT_WRENCH,
                                          lambda m: self.wrenches.append((time.monotonic(), m)), qos.STATE_QOS)
        self.listener.create_subscription(DiagnosticArray, names.DIAGNOSTICS, self.diagnostics.append,
                                          qos.DIAGNOSTICS_QOS)
        self.tare = self.listener.create_client(Trigger, names.FT_SENSOR_ZERO_SERVICE)
        self.executor = SingleThreadedExecutor(context=self.context)
        for node in (self.node, self.listener):
            self.executor.add_node(node)

    def _serve(self) -> None:
        while not self._stop.is_set():
            self.server.step(time.monotonic())
            time.sleep(0.0005)

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.005)

    def call_tare(self) -> Trigger.Response:
        assert self.tare.wait_for_service(timeout_sec=5.0)
        future = self.tare.call_async(Trigger.Request())
        end = time.monotonic() + 5.0
        while not future.done() and time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)
        return future.result()

    def driver_status(self) -> tuple[int, str, dict]:
        status = [s for d in self.diagnostics for s in d.status if s.name == "/hexa_ft_sensor"][-1]
        return status.level[0], status.message, {v.key: v.value for v in status.values}

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.listener.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.server.close()


@pytest.fixture
def rig():
    made: list[Rig] = []
    yield lambda **kw: made.append(Rig(**kw)) or made[-1]
    for r in made:
        r.close()


@pytest.mark.wallclock   # it judges the box's 500 Hz at the subscriber: a clean clone's parallel pass, loaded, got 52
def test_the_driver_reads_the_box_in_its_calibrated_scale_and_tares(rig):
    r = rig()
    r.spin(2.0)
    since = time.monotonic() - 1.0
    recent = [m for t, m in r.wrenches if t >= since]
    level, message, values = r.driver_status()
    print(f"{len(recent)} readings in the last second; {message}; {values}")
    assert 450 <= len(recent) <= 510, len(recent)   # the box at 500 Hz, each datagram published once
    assert {m.header.frame_id for m in recent} == {names.FT_FRAME}
    # in the box's own scale, read over HTTP (the parameters' would give 100 and 20 times these values)
    assert np.allclose(msg_to_wrench(recent[-1]), WRENCH, atol=1e-6), msg_to_wrench(recent[-1])
    assert level == 0 and values["calibration"].startswith("netftcalapi.xml: 1e+06 counts/N")
    # the start-up the public drivers send: rate 500 Hz (divider 2), filter 50 Hz (3), bias off, start
    assert r.box.commands[:4] == [(0x0082, 2), (0x0081, 3), (0x0042, 0), (0x0002, 0)] and r.sensor.filter == 50.0
    answer = r.call_tare()
    r.spin(0.3)
    assert answer.success and "removed offset" in answer.message, answer.message
    assert np.allclose(msg_to_wrench(r.wrenches[-1][1]), 0.0, atol=1e-6)


def test_a_faulty_network_is_counted_and_nothing_is_invented(rig):
    """5 % of the records lost, 5 % reordered, 5 % duplicated, 5 % followed by a datagram that is no record."""
    r = rig(faults=NetworkFaults(loss=0.05, reorder=0.05, duplicate=0.05, garbage=0.05, seed=11))
    r.spin(3.0)
    level, message, values = r.driver_status()
    print(f"{len(r.wrenches)} readings; {message}; {values}")
    # nothing invented: every reading is the sensor's, and no more than the box sent (the order and the duplicates
    # are judged record by record in tests/test_ft_protocols.py)
    sent = r.box.rdt_sequence
    assert all(np.allclose(msg_to_wrench(m), WRENCH, atol=1e-6) for _, m in r.wrenches) and level == 0
    assert len(r.wrenches) <= sent - int(values["lost"]), (len(r.wrenches), sent, values["lost"])
    # each fault 5 % of the ~1500 records sent (75 +- 8.4): measured 75 lost, 62 late, 68 duplicated, 68 malformed
    for key in ("lost", "out_of_order", "duplicated", "malformed"):
        assert 0.025 * sent < int(values[key]) < 0.08 * sent, (key, values[key], sent)


def test_a_silent_or_overloaded_sensor_is_reported_and_publishes_nothing(rig):
    r = rig()
    r.spin(1.5)
    for what, seconds in (("silent", 1.0), ("overload", 1.0)):
        start = time.monotonic()
        # the records the box sent before the fault that had not reached the listener yet (under load the driver's
        # thread or the listener's spin may lag by tens of ms): they may still arrive; nothing sampled after may
        in_flight, received = r.box.rdt_sequence - len(r.wrenches), len(r.wrenches)
        setattr(r.box.stream, f"{what}_until", start + seconds)
        r.spin(0.9 * seconds)
        published = len(r.wrenches) - received
        level, message, values = r.driver_status()
        print(f"{what}: {message}; published {published} after, {in_flight} in flight at the fault")
        assert published <= in_flight and level == 2, (what, published, in_flight, message)
        assert ("stale" in message) if what == "silent" else ("overload Fz" in message and values["overload"] == "Fz")
        r.spin(1.3)   # back: readings again, and the driver says so
        assert [t for t, _ in r.wrenches if t > start + seconds + 0.2] and r.driver_status()[0] == 0
