"""``hexa_kinematics``: IK of /plate/pose_reference -> /joint_reference, FK of /joint_states -> /plate/pose
(hexa_kinematics.kinematics_step: the rate of the joint reference, the hold on a refused reference, the FK warm
start).

An unreachable or singular reference is refused (throttled warning, diagnostics) and the last valid joint
reference is published again with zero velocity, so the motors hold. A non-finite message is dropped and
counted. Each answer carries its input's stamp; an input stamp seen again (a re-sent lockstep tick) gets the
same answer again.
"""
from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from hexa_description import load_motors
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import (
    JOINT_READING_MARGIN,
    JOINT_SPEED_MARGIN,
    MessageError,
    check_stamp,
    joints_to_msg,
    msg_to_joints,
    msg_to_pose,
    pose_to_msg,
    stamp_to_ns,
    stamp_to_seconds,
)
from hexa_msgs_py.lockstep import LastAnswer
from hexa_msgs_py.node import OK, WARN, Drops, Throttle, declare_clock, diagnostic_array, now_seconds, run

from .errors import ForwardKinematicsError
from .kinematics_step import KinematicsStep

__all__ = ["KinematicsNode", "main"]


class KinematicsNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_kinematics", **kwargs)
        self.lockstep = declare_clock(self)
        self.core = KinematicsStep()
        self._drops = Drops(self)
        self._warn_refused = Throttle(self.get_logger().warning, 1.0)
        self._warn_fk = Throttle(self.get_logger().warning, 1.0)
        low, high = self.core.kin.geometry.limits.arm_angle   # the arms' mechanical stops
        self._range = (low - JOINT_READING_MARGIN, high + JOINT_READING_MARGIN)
        self._speed = JOINT_SPEED_MARGIN * load_motors().top_speed
        self._ik_answer, self._fk_answer = LastAnswer(), LastAnswer()
        self._pub_ref = self.create_publisher(JointState, names.JOINT_REFERENCE, qos.STATE_QOS)
        self._pub_pose = self.create_publisher(PoseStamped, names.PLATE_POSE, qos.STATE_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.create_subscription(PoseStamped, names.POSE_REFERENCE, self._on_reference, qos.STATE_QOS)
        self.create_subscription(JointState, names.JOINT_STATES, self._on_joint_states, qos.STATE_QOS)
        self.create_timer(1.0, self._publish_diagnostics)

    def _check_stamp(self, msg) -> None:
        """Clock wall: MessageError for a stamp far from now (in lockstep the stamps are the ticks)."""
        if not self.lockstep:
            check_stamp(msg.header.stamp, now_seconds(self))

    def _on_reference(self, msg: PoseStamped) -> None:
        stamp = stamp_to_ns(msg.header.stamp)
        if (repeat := self._ik_answer.repeat(stamp)) is not None:
            self._pub_ref.publish(*repeat)
            return
        try:
            pose = msg_to_pose(msg)
            self._check_stamp(msg)
        except MessageError as err:
            return self._drops("pose reference", err)
        ref = self.core.reference(pose, stamp_to_seconds(msg.header.stamp))
        if ref is None or ref.refusal:
            self._warn_refused(f"refused reference, holding the last valid one: {self.core.last_refusal}")
            if ref is None:
                return
        out = joints_to_msg(ref.position, msg.header.stamp, velocity=ref.velocity)
        self._ik_answer.store(stamp, out)
        self._pub_ref.publish(out)

    def _on_joint_states(self, msg: JointState) -> None:
        stamp = stamp_to_ns(msg.header.stamp)
        if (repeat := self._fk_answer.repeat(stamp)) is not None:
            self._pub_pose.publish(*repeat)
            return
        try:
            theta, _ = msg_to_joints(msg, low=self._range[0], high=self._range[1], speed=self._speed)
            self._check_stamp(msg)
        except MessageError as err:
            return self._drops("joint state", err)
        try:
            pose = self.core.current(theta)
        except ForwardKinematicsError as err:
            self._warn_fk(str(err))
            return
        out = pose_to_msg(pose, msg.header.stamp)
        self._fk_answer.store(stamp, out)
        self._pub_pose.publish(out)

    def _publish_diagnostics(self) -> None:
        # WARN while the last reference was refused; the counters keep the history
        refusal = self.core.last_refusal
        self._pub_diag.publish(diagnostic_array(self, WARN if refusal else OK, refusal or "running",
                                                self.core.counts | self._drops.values()))


def main(args: list[str] | None = None) -> None:
    run(KinematicsNode, args)


COMPOSABLE = KinematicsNode
