"""The motor PID node in this process, over real DDS: on wall time, a PID that fell behind acts on the newest
measurement, not on a queue of stale ones (hexa_msgs_py.qos.LOOP_INPUT_QOS). With a 10-deep queue the hw graph's
PIDs, starved while the rest of the graph started, ran 50 ms behind the board and their hold oscillated into a
following-error trip. In a container the PIDs share their input subscriptions (hexa_msgs_py.shared).
"""
from __future__ import annotations

import time

import numpy as np
import pytest
import rclpy
from sensor_msgs.msg import JointState

from hexa_control.nodes.motor_pid_node import MotorPidNode
from hexa_msgs_py import names, qos, shared
from hexa_msgs_py.convert import joints_to_msg, seconds_to_stamp, stamp_to_seconds
from hexa_msgs_py.node import make_executor, now_seconds

BACKLOG = 8   # measurements that arrive while the PID's executor does not run
PERIOD = 0.005   # [s] between their stamps, the board's 200 Hz


class Bench:
    """PID nodes for ``motors`` on the wall clock and a peer that publishes their inputs and records their commands,
    on one executor of their own context (a context manager: closed on exit). It waits, up to 10 s, until the peer's
    /joint_states and /joint_reference publishers are matched to ``readers`` readers each.
    """

    def __init__(self, motors: tuple[int, ...], readers: tuple[int, int] = (1, 1)) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.nodes = [MotorPidNode(context=self.context, cli_args=["--ros-args", "-r", f"__node:=motor_{i}_pid",
                                                                   "-p", "clock:=wall", "-p", f"motor_index:={i}"])
                      for i in motors]
        self.peer = rclpy.create_node("pid_peer", context=self.context)
        self.states = self.peer.create_publisher(JointState, names.JOINT_STATES, qos.STATE_QOS)
        self.references = self.peer.create_publisher(JointState, names.JOINT_REFERENCE, qos.STATE_QOS)
        self.commands: dict[int, list[JointState]] = {i: [] for i in motors}
        for i in motors:
            self.peer.create_subscription(JointState, names.motor_command(i), self.commands[i].append,
                                          qos.COMMAND_QOS)
        self.executor = make_executor(self.context)
        for n in (*self.nodes, self.peer):
            self.executor.add_node(n)
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and not (
                self.readers()[0] >= readers[0] and self.readers()[1] >= readers[1]
                and all(self.peer.count_publishers(names.motor_command(i)) for i in motors)):
            self.spin(0.05)

    def readers(self) -> tuple[int, int]:
        """The readers matched to the peer's /joint_states and /joint_reference publishers."""
        return self.states.get_subscription_count(), self.references.get_subscription_count()

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)

    def now(self) -> float:
        return now_seconds(self.peer)

    def __enter__(self) -> "Bench":
        return self

    def __exit__(self, *_exc) -> None:
        self.executor.shutdown()
        for n in (*self.nodes, self.peer):
            n.destroy_node()
        rclpy.try_shutdown(context=self.context)


def measurement(t: float) -> JointState:
    return joints_to_msg(np.full(6, 0.5), seconds_to_stamp(t))


def reference(t: float) -> JointState:
    return joints_to_msg(np.full(6, 0.5), seconds_to_stamp(t), velocity=np.zeros(6))


def test_a_pid_that_fell_behind_commands_for_the_newest_measurement_only():
    """A reference, then BACKLOG measurements published while the PID's executor is held: once it runs again, the
    PID commands once, for the last of them (its stamp), and the motor's next measurement gets its command as usual.
    """
    with Bench((1,)) as b:
        b.references.publish(reference(b.now()))
        b.spin(0.2)
        assert b.nodes[0].core.reference is not None
        start = b.now()
        stamps = [start + k * PERIOD for k in range(BACKLOG)]
        for t in stamps:   # the executor held: they queue in the PID's reader
            b.states.publish(measurement(t))
        time.sleep(0.2)
        b.spin(0.3)
        commands = b.commands[1]
        assert [stamp_to_seconds(m.header.stamp) for m in commands] == [stamp_to_seconds(seconds_to_stamp(stamps[-1]))]
        b.states.publish(measurement(stamps[-1] + PERIOD))
        b.spin(0.3)
        assert len(commands) == 2


@pytest.mark.parametrize("sharing", [False, True])
def test_pids_in_a_container_share_one_subscription_per_input(monkeypatch, sharing):
    """Six PIDs in one process: with sharing on (as hexa_cli.container sets it) the graph has one reader of
    /joint_states in it, not six, and still six of /joint_reference (the trajectory's ready_subscribers counts them);
    either way each PID commands its motor once for each measurement, stamped as that measurement.
    """
    monkeypatch.setattr(shared, "_enabled", sharing)
    monkeypatch.setattr(shared, "_shared", {})
    motors = tuple(range(1, 7))
    with Bench(motors, readers=(1 if sharing else 6, 6)) as b:
        readers = b.readers()
        b.references.publish(reference(b.now()))
        b.spin(0.2)
        stamps = [b.now() + k * PERIOD for k in range(3)]
        for t in stamps:
            b.states.publish(measurement(t))
            b.spin(0.1)
        b.spin(0.2)
        answered = {i: [stamp_to_seconds(m.header.stamp) for m in b.commands[i]] for i in motors}
    assert readers == ((1, 6) if sharing else (6, 6))
    expected = [stamp_to_seconds(seconds_to_stamp(t)) for t in stamps]
    assert all(answered[i] == expected for i in motors), answered
