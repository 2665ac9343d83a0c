"""``motor_<i>_pid``: one motor's position loop (hexa_control.position_loop: the PID of hexa_control.pid in mode
``continuous``, ``settle_stop`` or ``double_loop``) between /joint_reference, /joint_states and /motor_<i>/command.

The loop runs on each /joint_states message, at most once per 1/rate_hz of measurement time (so the command
follows the measurement with the least delay), with dt from the message stamps. The reference, which comes
at the trajectory's lower rate, is extrapolated to the measurement's stamp with its velocity. Until the first
reference arrives the loop holds the first measured angle (``hold_at_start``, as a controller holds its position
on activation: unpowered, the arms sink, the gearbox friction being below their load). No command is sent when
the reference is older than ``reference_timeout``: the plant's command timeout then applies 0 V. Gains default
to Table 2 (motors.yaml), kff to a/c of Table 1 and the settle tolerances to half an encoder count; all change
live (a new mode starts afresh). Diagnostics say which mode, phase (tracking / driving / stopped) and loop (1, or 2
for a double-loop correction) the motor is in.
"""
from __future__ import annotations

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from hexa_description import load_motors
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import MessageError, msg_to_joints, stamp_to_seconds
from hexa_msgs_py.node import OK, WARN, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from .pid import PidParams
from .position_loop import LoopParams, PositionLoop, encoder_defaults, extrapolate

__all__ = ["MotorPidNode", "main"]

HOLDING = "holding the start angle (no reference yet)"


@dataclass(frozen=True)
class MotorSelection:
    motor_index: int = spec(1, "which motor this node controls (1..6)", low=1, high=6, read_only=True)
    hold_at_start: bool = spec(True, "before the first reference, hold the first measured angle", read_only=True)
    publish_state: bool = spec(False, "publish ~/state after each command (stamp of the measurement used, "
                                      "position = reference [rad], velocity = its rate, effort = command [V])",
                               read_only=True)


class MotorPidNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("motor_pid", **kwargs)
        selection = declare(self, MotorSelection).value
        i = selection.motor_index
        motors = load_motors()
        motor = motors.motors[i - 1]
        self.joint = names.JOINT_NAMES[i - 1]
        defaults = {"kp": motor.pid.kp, "ki": motor.pid.ki, "kd": motor.pid.kd,
                    "kff": motor.model.a / motor.model.c, "voltage_limit": motors.rated.voltage}
        pid = declare(self, PidParams, defaults, on_change=lambda p: self.loop.set_params(pid=p)).value
        loop = declare(self, LoopParams, encoder_defaults(motors.encoder_resolution),
                       on_change=lambda p: self.loop.set_params(loop=p)).value
        self.loop = PositionLoop(pid, loop)
        # (theta_r [rad], theta_r_dot [rad/s], its stamp [s], receive time [s])
        self._reference: tuple[float, float, float, float] | None = None
        self._last_meas_time: float | None = None
        self._last_command = 0.0
        self._status = "waiting for a reference"
        self._hold_at_start = selection.hold_at_start
        self._start_angle: float | None = None   # the first measured angle, held until a reference arrives
        self._dropped = 0
        self._commanded_at: float | None = None
        self._pub = self.create_publisher(Float64, names.motor_command(i), qos.COMMAND_QOS)
        self._pub_state = self.create_publisher(JointState, "~/state", qos.STATE_QOS) if selection.publish_state \
            else None
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.create_subscription(JointState, names.JOINT_REFERENCE, self._on_reference, qos.STATE_QOS)
        self.create_subscription(JointState, names.JOINT_STATES, self._on_measurement, qos.STATE_QOS)
        self.create_timer(1.0, self._publish_diagnostics)

    def _pick(self, msg: JointState) -> tuple[float, float] | None:
        """(position, velocity or 0 when the message has none) of this node's joint; None for a message
        without this joint or with a non-finite or malformed entry (it is dropped and counted).
        """
        try:
            pos, vel = msg_to_joints(msg, (self.joint,))
        except MessageError:
            return None
        return float(pos[0]), 0.0 if vel is None else float(vel[0])

    def _on_reference(self, msg: JointState) -> None:
        picked = self._pick(msg)
        if picked is None:
            self._dropped += 1  # joint missing or not finite: keep the last reference
            return
        self._reference = (*picked, stamp_to_seconds(msg.header.stamp), now_seconds(self))

    def _on_measurement(self, msg: JointState) -> None:
        picked = self._pick(msg)
        if picked is None:
            self._dropped += 1
            return
        t = stamp_to_seconds(msg.header.stamp)
        if self._reference is None:
            if not self._hold_at_start:
                return
            if self._start_angle is None:
                self._start_angle = picked[0]
            reference = (self._start_angle, 0.0, t, now_seconds(self))
        else:
            reference = self._reference
        prev = self._last_meas_time
        if prev is not None and t <= prev:  # time went back (plant restarted, bag replay): start afresh
            prev = None
        params = self.loop.pid.params
        if prev is not None and t - prev < 0.8 / params.rate_hz:  # 20 % margin for stamp jitter
            return
        ref, ref_vel, ref_stamp, received = reference
        if now_seconds(self) - received > params.reference_timeout:
            self._status = "reference timed out: not commanding"
            self._last_meas_time = None  # the loop restarts from scratch when the reference comes back
            return
        self._last_meas_time = t
        if prev is None:
            self.loop.reset()
            dt = 1.0 / params.rate_hz
        else:
            dt = t - prev
        # the reference arrives at its own (lower) rate: extrapolate it to the measurement's time with its
        # velocity, over at most reference_timeout, instead of holding a staircase
        ref_now = extrapolate(ref, ref_vel, ref_stamp, t, params.reference_timeout)
        self._last_command = self.loop.update(t, ref_now, picked[0], dt, ref_vel)
        self._status = "tracking" if self._reference is not None else HOLDING
        self._commanded_at = now_seconds(self)
        self._pub.publish(Float64(data=self._last_command))
        if self._pub_state is not None:
            self._pub_state.publish(JointState(header=msg.header, name=[self.joint], position=[ref],
                                               velocity=[ref_vel], effort=[self._last_command]))

    def _publish_diagnostics(self) -> None:
        if self._commanded_at is not None and now_seconds(self) - self._commanded_at > 1.0:
            self._status = "no measurement for over 1 s: not commanding"
        level = OK if self._status in ("tracking", HOLDING) else WARN
        state, gains = self.loop.state, self.loop.pid.params
        self._pub_diag.publish(diagnostic_array(self, level, self._status, {
            "joint": self.joint, "mode": state.mode, "phase": state.phase, "loop": state.loop,
            "settled": state.settled, "loops": state.loops, "corrections": state.corrections,
            "command_V": f"{self._last_command:.3f}", "integral_V": f"{self.loop.pid.integral:.3f}",
            "kp": gains.kp, "ki": gains.ki, "kd": gains.kd, "dropped_messages": self._dropped}))


def main(args: list[str] | None = None) -> None:
    run(MotorPidNode, args)


COMPOSABLE = MotorPidNode
