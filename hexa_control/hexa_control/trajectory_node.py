"""``hexa_trajectory``: publishes x_d on /plate/pose_desired (the hybrid supervisor turns it into x_r).

Modes (``mode``): ``helix`` (Fig. 14, hexa_control.trajectory.Helix) or ``point_to_point`` (minimum-jerk
moves through ``waypoints``, 6 numbers per pose). The whole path is checked against the workspace before it
starts; a path that leaves it is refused and nothing is published. It starts once the graph is up:
/plate/pose_reference has a publisher (the supervisor) and a subscriber (the kinematics node), and
``ready_topic`` (/joint_reference) has ``ready_subscribers`` (the six PIDs); then it holds the start pose for
``start_delay`` and, after the end, holds the last pose or starts over with ``loop``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node

from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import pose_to_msg
from hexa_msgs_py.node import ERROR, OK, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from .trajectory import Helix, HelixParams, PointToPoint, validate

__all__ = ["TrajectoryParams", "TrajectoryNode", "main"]


@dataclass(frozen=True)
class TrajectoryParams:
    mode: str = spec("helix", "trajectory kind", choices=("helix", "point_to_point"), read_only=True)
    rate_hz: float = spec(100.0, "publishing rate [Hz]", low=1.0, high=2000.0, read_only=True)
    start_delay: float = spec(0.5, "hold the start pose this long before moving [s]", low=0.0, high=60.0,
                              read_only=True)
    ready_topic: str = spec("/joint_reference", "start only when this topic has ready_subscribers subscribers",
                            read_only=True)
    ready_subscribers: int = spec(6, "subscribers of ready_topic that mean the graph is up (the six PIDs)",
                                  low=0, high=100, read_only=True)
    loop: bool = spec(False, "start over at the end", read_only=True)
    waypoints: tuple = spec((0.0,), "point_to_point: poses [x, y, z, alpha, beta, gamma] ... in m and rad",
                            read_only=True)
    segment_time: float = spec(2.0, "point_to_point: time per move [s]", low=0.05, high=600.0, read_only=True)


class TrajectoryNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_trajectory", **kwargs)
        self.params = declare(self, TrajectoryParams).value
        kin = HexaKinematics()
        home = kin.geometry.home_pose
        helix = declare(self, HelixParams).value
        self._pub_desired = self.create_publisher(PoseStamped, names.POSE_DESIRED, qos.STATE_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        try:
            if self.params.mode == "helix":
                self.path = Helix(home, helix)
            else:
                self.path = PointToPoint(home, self.params.waypoints, self.params.segment_time)
            start, end = self.path.sample([0.0, self.path.duration])[0]
            if self.params.loop and not np.allclose(start, end, atol=1e-9):
                raise ValueError(f"loop needs a path that ends where it starts; it ends at {end.round(4).tolist()}")
            validate(self.path, kin)
        except ValueError as err:
            self._refusal = str(err)
            self.get_logger().error(f"refusing the trajectory: {err}")
        else:
            self._refusal = ""
            self._t0: float | None = None
            self.create_timer(1.0 / self.params.rate_hz, self._on_tick)
        self.create_timer(1.0, self._publish_diagnostics)

    def elapsed(self) -> float:
        """Time on the path [s]: negative while waiting for subscribers and during start_delay."""
        if self._t0 is None:
            return -self.params.start_delay
        t = now_seconds(self) - self._t0
        return t % self.path.duration if self.params.loop and t > 0 else t

    def _on_tick(self) -> None:
        if self._t0 is None:
            ready = (self.count_subscribers(self.params.ready_topic) >= self.params.ready_subscribers
                     and self.count_publishers(names.POSE_REFERENCE) > 0
                     and self.count_subscribers(names.POSE_REFERENCE) > 0)
            if not ready:
                return
            self._t0 = now_seconds(self) + self.params.start_delay
        pose, _ = self.path.sample(self.elapsed())
        msg = pose_to_msg(pose[0], self.get_clock().now().to_msg())
        self._pub_desired.publish(msg)

    def _publish_diagnostics(self) -> None:
        if self._refusal:
            self._pub_diag.publish(diagnostic_array(self, ERROR, self._refusal, {}))
        else:
            self._pub_diag.publish(diagnostic_array(self, OK, "publishing", {
                "t": f"{self.elapsed():.2f}", "duration": f"{self.path.duration:.2f}"}))


def main(args: list[str] | None = None) -> None:
    run(TrajectoryNode, args)


COMPOSABLE = TrajectoryNode
