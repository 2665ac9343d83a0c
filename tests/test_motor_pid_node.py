"""The motor PID node in this process, over real DDS: on wall time, a PID that fell behind acts on the newest
measurement, not on a queue of stale ones (hexa_msgs_py.qos.LOOP_INPUT_QOS). With a 10-deep queue the hw graph's
PIDs, starved while the rest of the graph started, ran 50 ms behind the board and their hold oscillated into a
following-error trip.
"""
from __future__ import annotations

import time

import numpy as np
import rclpy
from sensor_msgs.msg import JointState

from hexa_control.nodes.motor_pid_node import MotorPidNode
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import joints_to_msg, seconds_to_stamp, stamp_to_seconds
from hexa_msgs_py.node import make_executor, now_seconds

BACKLOG = 8   # measurements that arrive while the PID's executor does not run
PERIOD = 0.005   # [s] between their stamps, the board's 200 Hz


def test_a_pid_that_fell_behind_commands_for_the_newest_measurement_only():
    """A reference, then BACKLOG measurements published while the PID's executor is held: once it runs again, the
    PID commands once, for the last of them (its stamp), and the motor's next measurement gets its command as usual.
    """
    context = rclpy.Context()
    rclpy.init(context=context)
    node = MotorPidNode(context=context, cli_args=["--ros-args", "-p", "clock:=wall"])
    peer = rclpy.create_node("pid_peer", context=context)
    states = peer.create_publisher(JointState, names.JOINT_STATES, qos.STATE_QOS)
    references = peer.create_publisher(JointState, names.JOINT_REFERENCE, qos.STATE_QOS)
    commands: list[JointState] = []
    peer.create_subscription(JointState, names.motor_command(1), commands.append, qos.COMMAND_QOS)
    executor = make_executor(context)
    for n in (node, peer):
        executor.add_node(n)

    def spin(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)

    def measurement(t: float) -> JointState:
        return joints_to_msg(np.full(6, 0.5), seconds_to_stamp(t))

    try:
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and not (states.get_subscription_count()
                                                   and references.get_subscription_count()
                                                   and peer.count_publishers(names.motor_command(1))):
            spin(0.05)
        references.publish(joints_to_msg(np.full(6, 0.5), seconds_to_stamp(now_seconds(node)), velocity=np.zeros(6)))
        spin(0.2)
        assert node.core.reference is not None
        start = now_seconds(node)
        stamps = [start + k * PERIOD for k in range(BACKLOG)]
        for t in stamps:   # the executor held: they queue in the PID's reader
            states.publish(measurement(t))
        time.sleep(0.2)
        spin(0.3)
        assert [stamp_to_seconds(m.header.stamp) for m in commands] == [stamp_to_seconds(seconds_to_stamp(stamps[-1]))]
        states.publish(measurement(stamps[-1] + PERIOD))
        spin(0.3)
        assert len(commands) == 2
    finally:
        executor.shutdown()
        node.destroy_node()
        peer.destroy_node()
        rclpy.try_shutdown(context=context)
