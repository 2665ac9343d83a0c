"""The plant node in this process, over real DDS, on the wall clock: it paces simulated time at ``real_time_factor``,
drops a non-finite motor command without applying it, and offers its own topics and services under its name; on the
lockstep clock, started paused, it holds its first tick until resumed.
"""
from __future__ import annotations

import math
import time

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import stamp_to_ns
from hexa_sim.plant_node import PlantNode
from hexa_sim.plant_params import PlantParams

pytestmark = pytest.mark.slow


class PlantInProcess:
    """A plant node (motor-model backend unless told) at 200 Hz on the wall clock and a listener in one executor;
    ``spin(seconds)``.
    """

    def __init__(self, *args: str, backend: str = "motor_model") -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = PlantNode(cli_args=["--ros-args", "-p", f"backend:={backend}", "-p", "clock:=wall",
                                        "-p", "publish_rate_hz:=200.0", *args], context=self.context)
        self.listener = Node("plant_listener", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        for node in (self.node, self.listener):
            self.executor.add_node(node)

    def subscribe(self, msg_type, topic: str, profile) -> list:
        """(wall time [s], message) pairs as they arrive."""
        got: list = []
        self.listener.create_subscription(msg_type, topic, lambda m: got.append((time.monotonic(), m)), profile)
        return got

    def spin(self, seconds: float, each=None) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.002)
            if each is not None:
                each()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.listener.destroy_node()
        rclpy.try_shutdown(context=self.context)


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_real_time_factor_paces_simulated_time(factor):
    """/clock advances ``factor`` simulated seconds per wall second, judged over 3 s after a 1 s start, within 3 %
    (the pacing keeps absolute deadlines, so a late tick does not shift the ones after it).
    """
    plant = PlantInProcess("-p", "publish_clock:=true", "-p", f"real_time_factor:={factor}")
    try:
        clock = plant.subscribe(Clock, names.CLOCK, qos.CLOCK_QOS)
        plant.spin(4.0)
    finally:
        plant.close()
    window = [(t, stamp_to_ns(m.clock) * 1e-9) for t, m in clock if t >= clock[0][0] + 1.0]
    (t0, s0), (t1, s1) = window[0], window[-1]
    assert t1 - t0 >= 2.5, (t0, t1)
    assert (s1 - s0) / (t1 - t0) == pytest.approx(factor, rel=0.03), ((s1 - s0), (t1 - t0))


def test_a_non_finite_command_is_dropped_and_changes_nothing():
    """Valid 1.5 V and NaN / inf commands to motor 1, alternating: the applied voltage is 1.5 V in every report
    once the first valid command has arrived (never the NaN, never 0 V), the joint states stay finite, and the
    diagnostics count the dropped commands, with the reason.
    """
    plant = PlantInProcess("-p", "input_timeout:=0.1")
    applied = plant.subscribe(JointState, names.APPLIED_VOLTAGE, qos.STATE_QOS)
    states = plant.subscribe(JointState, names.JOINT_STATES, qos.STATE_QOS)
    status = plant.subscribe(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
    command = plant.listener.create_publisher(JointState, names.motor_command(1), qos.COMMAND_QOS)
    sent = {"valid": 0, "bad": 0}
    next_send = [time.monotonic()]

    def send() -> None:
        if time.monotonic() < next_send[0]:
            return
        next_send[0] += 0.01
        bad = sent["valid"] > 0 and (sent["valid"] + sent["bad"]) % 2 == 1
        value = (math.nan if sent["bad"] % 2 == 0 else math.inf) if bad else 1.5
        command.publish(JointState(name=[names.JOINT_NAMES[0]], effort=[value]))
        sent["bad" if bad else "valid"] += 1

    try:
        plant.spin(0.5)   # discovery
        applied.clear()
        plant.spin(2.5, send)
        plant.spin(1.1)   # the next per-second diagnostics
    finally:
        plant.close()
    assert sent["bad"] >= 100, sent
    first = next(i for i, (_, m) in enumerate(applied) if m.effort[0] != 0.0)
    tail = [m.effort[0] for t, m in applied[first:] if t < next_send[0] - 0.05]
    # ~/applied_voltage comes at wrench_rate_hz (100 Hz) on the wall clock: about 240 in the 2.4 s judged
    assert len(tail) >= 200 and set(tail) == {1.5}, (len(tail), sorted(set(tail)))
    assert all(math.isfinite(v) for _, m in states for v in [*m.position, *m.velocity])
    values = [{v.key: v.value for v in s.values} for _, d in status for s in d.status if s.name == "/hexa_plant"]
    # each drop counted is a bad message; a few of them may never reach the plant: this one executor runs the
    # plant's 800 Hz pacing timer and the sender, which then sends in bursts into a reader of depth 10 (142 of 150)
    dropped = int(values[-1]["dropped_messages"])
    assert 0.9 * sent["bad"] <= dropped <= sent["bad"], (values[-1], sent)
    assert values[-1]["dropped_by_input"] == f"motor command: {dropped}", values[-1]
    assert "finite" in values[-1]["last_dropped"], values[-1]


def test_a_renamed_plant_offers_its_own_topics_and_services_under_its_name():
    """Renamed plant_b, the PyBullet plant publishes its applied voltage and its ground truth, and offers its tare
    and reset, under /plant_b (``~/...``), and nothing under /hexa_plant.
    """
    plant = PlantInProcess("-r", "__node:=plant_b", backend="pybullet")
    try:
        plant.spin(1.0)
        topics = dict(plant.listener.get_topic_names_and_types())
        services = dict(plant.listener.get_service_names_and_types())
    finally:
        plant.close()
    assert {name: topics.get(name) for name in ("/plant_b/applied_voltage", "/plant_b/ground_truth/plate_pose",
                                                "/plant_b/ground_truth/contact_force")} == {
        "/plant_b/applied_voltage": ["sensor_msgs/msg/JointState"],
        "/plant_b/ground_truth/plate_pose": ["geometry_msgs/msg/PoseStamped"],
        "/plant_b/ground_truth/contact_force": ["geometry_msgs/msg/Vector3Stamped"]}, sorted(topics)
    assert services.get("/plant_b/zero_ft_sensor") == ["std_srvs/srv/Trigger"], sorted(services)
    assert services.get("/plant_b/reset") == ["std_srvs/srv/Trigger"], sorted(services)
    assert not [n for n in [*topics, *services] if n.startswith("/hexa_plant/")], sorted([*topics, *services])


def test_own_names():
    assert names.own(names.TRUE_PLATE_POSE) == "~/ground_truth/plate_pose"
    assert names.own(names.BRIDGE_VOLTAGE) == names.own(names.APPLIED_VOLTAGE) == "~/applied_voltage"
    for name in ("/joint_states", "/hexa_plant", "/hexa_plant/", "hexa_plant/reset", "/motor_1_pid/state"):
        with pytest.raises(ValueError, match="is not a name of the plant, the bridge or the F/T driver"):
            names.own(name)


def test_a_paused_lockstep_plant_publishes_no_tick_until_resumed_and_a_wall_plant_refuses_paused():
    """Started paused, the lockstep plant publishes nothing (0.5 s); set false live, it publishes tick 0 (stamp 0).
    On the wall clock, paused is refused at the start and live, saying why.
    """
    plant = PlantInProcess("-p", "clock:=lockstep", "-p", "paused:=true")
    got = plant.subscribe(JointState, names.JOINT_STATES, qos.STATE_QOS)
    try:
        plant.spin(0.5)
        held = list(got)
        resumed = plant.node.set_parameters([Parameter("paused", value=False)])[0]
        plant.spin(0.5)
    finally:
        plant.close()
    assert held == [] and resumed.successful, resumed.reason
    assert got and {stamp_to_ns(m.header.stamp) for _, m in got} == {0}   # tick 0, resent while unanswered
    with pytest.raises(ValueError, match="paused needs clock: lockstep"):
        PlantParams(paused=True).check_clock(lockstep=False)
    wall = PlantInProcess()
    try:
        refused = wall.node.set_parameters([Parameter("paused", value=True)])[0]
        paused = wall.node.get_parameter("paused").value
    finally:
        wall.close()
    assert not refused.successful and "paused needs clock: lockstep" in refused.reason and paused is False
