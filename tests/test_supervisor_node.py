"""The hybrid supervisor node in this process, over real DDS, on the wall clock: what it holds while its inputs are
stale. Before its first x_r it publishes none (the PIDs hold their own start angle and meet the first x_r through
their engagement ramp); after it, it republishes that last x_r unchanged.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from hexa_control.nodes.hybrid_supervisor_node import HybridSupervisorNode
from hexa_description import load_geometry
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import msg_to_pose, pose_to_msg, seconds_to_stamp

pytestmark = pytest.mark.slow

HOME = np.asarray(load_geometry().home_pose, dtype=float)
SUNK = HOME + np.array([0.0, 0.0, -0.004, 0.0, 0.0, 0.0])   # the plate 4 mm low: the unpowered arms sank


def test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = HybridSupervisorNode(cli_args=["--ros-args", "-p", "clock:=wall"], context=context)
    peer = Node("supervisor_peer", context=context)
    current = peer.create_publisher(PoseStamped, names.PLATE_POSE, qos.STATE_QOS)
    desired = peer.create_publisher(PoseStamped, names.POSE_DESIRED, qos.STATE_QOS)
    references: list[tuple[float, np.ndarray]] = []
    peer.create_subscription(PoseStamped, names.POSE_REFERENCE,
                             lambda m: references.append((time.monotonic(), msg_to_pose(m))), qos.STATE_QOS)
    executor = SingleThreadedExecutor(context=context)
    for n in (node, peer):
        executor.add_node(n)

    def run(seconds: float, x_c: np.ndarray | None = None, x_d: np.ndarray | None = None) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            stamp = seconds_to_stamp(time.time())
            for publisher, pose in ((current, x_c), (desired, x_d)):
                if pose is not None:
                    publisher.publish(pose_to_msg(pose, stamp))
            deadline = time.monotonic() + 0.02   # 50 Hz
            while time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.005)

    try:
        run(1.0)   # discovery
        run(0.1, x_c=SUNK)   # x_c for 0.1 s, then nothing: stale after the supervisor's 0.2 s
        start = time.monotonic()
        run(0.8)
        before_any = [p for t, p in references if t >= start]
        run(0.5, x_c=SUNK, x_d=HOME)   # the inputs: x_r follows x_d
        last = references[-1][1] if references else None
        stale = time.monotonic()
        run(0.8, x_d=HOME)   # x_c stale again: the last x_r, republished every 50 ms
        held = [p for t, p in references if t >= stale + 0.3]
    finally:
        executor.shutdown()
        node.destroy_node()
        peer.destroy_node()
        rclpy.try_shutdown(context=context)
    print(f"{len(before_any)} references while stale before the first; last {last}; {len(held)} held after")
    assert before_any == [], before_any   # (before, x_c was republished: the PIDs' first reference, the sunk pose)
    assert last is not None and np.allclose(last, HOME, atol=1e-9)
    assert len(held) >= 6 and all(np.array_equal(p, last) for p in held), held[:3]


def test_the_motor_force_path_refuses_an_approach_it_cannot_serve():
    """Under force_path motor the approach must stay guarded: a request for follow is refused with the reason, and
    the parameter and the core keep guarded.
    """
    from rclpy.parameter import Parameter

    context = rclpy.Context()
    rclpy.init(context=context)
    node = HybridSupervisorNode(cli_args=["--ros-args", "-p", "clock:=wall", "-p", "force_path:=motor",
                                          "-p", "approach:=guarded", "-p", "selection:=[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]",
                                          "-p", "force_desired:=[0.0, 0.0, 0.3, 0.0, 0.0, 0.0]"], context=context)
    try:
        result = node.set_parameters([Parameter("approach", value="follow")])[0]
        kept = node.get_parameter("approach").value, node.core.approach.params.approach
        touch = node.set_parameters([Parameter("touch_force", value=0.25)])[0]   # the others still change
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    assert not result.successful and "needs 'guarded'" in result.reason
    assert kept == ("guarded", "guarded")
    assert touch.successful
