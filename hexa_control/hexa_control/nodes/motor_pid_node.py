"""``motor_<i>_pid``: one motor's controller (hexa_control.motor_controller: the position loop in mode
``continuous``, ``settle_stop`` or ``double_loop``, hold at start, rate gate, reference timeout, extrapolation)
between /joint_reference, /joint_states and /motor_<i>/command.

``clock: wall``: the loop runs on each /joint_states message with the latest reference. ``clock: lockstep``: it
runs when the measurement and the reference of the same tick (equal stamps) have both arrived, and answers every
tick. Gains default to Table 2 (motors.yaml), kff to a/c of Table 1 and the settle tolerances to half an encoder
count; all change live (a new mode starts afresh). Diagnostics say which mode, phase (tracking / driving /
stopped) and loop (1, or 2 for a double-loop correction) the motor is in.
"""
from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import JointState

from hexa_description import load_geometry, load_motors
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import (
    JOINT_READING_MARGIN,
    JOINT_SPEED_MARGIN,
    MessageError,
    check_stamp,
    command_to_msg,
    msg_to_joints,
    stamp_to_ns,
    stamp_to_seconds,
)
from hexa_msgs_py.lockstep import LastAnswer, StampSync
from hexa_msgs_py.node import OK, WARN, Drops, declare_clock, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare

from ..motor_controller import HOLDING, MotorController, MotorSelection
from ..pid import PidParams
from ..position_loop import LoopParams

__all__ = ["MotorPidNode", "main"]


class MotorPidNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("motor_pid", **kwargs)
        self.lockstep = declare_clock(self)
        selection = declare(self, MotorSelection).value
        i = selection.motor_index
        motors = load_motors()
        self.joint = names.JOINT_NAMES[i - 1]
        pid = declare(self, PidParams, MotorController.pid_defaults(motors, i),
                      on_change=lambda p: self.core.loop.set_params(pid=p)).value
        loop = declare(self, LoopParams, MotorController.loop_defaults(motors),
                       on_change=lambda p: self.core.loop.set_params(loop=p)).value
        self.core = MotorController(pid, loop, selection.hold_at_start, selection.hold_on_timeout)
        self._sync = StampSync(("measurement", "reference"))
        self._answer = LastAnswer()
        self._drops = Drops(self)
        low, high = load_geometry().limits.arm_angle   # the arm's mechanical stops
        self._range = (low - JOINT_READING_MARGIN, high + JOINT_READING_MARGIN, JOINT_SPEED_MARGIN * motors.top_speed)
        self._pub = self.create_publisher(JointState, names.motor_command(i), qos.COMMAND_QOS)
        self._pub_state = self.create_publisher(JointState, "~/state", qos.STATE_QOS) if selection.publish_state \
            else None
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.create_subscription(JointState, names.JOINT_REFERENCE, self._on_reference, qos.STATE_QOS)
        self.create_subscription(JointState, names.JOINT_STATES, self._on_measurement, qos.STATE_QOS)
        self.create_timer(1.0, self._publish_diagnostics)

    def _pick(self, msg: JointState, what: str, now: float | None) -> tuple[float, float] | None:
        """(position, velocity or 0) of this node's joint; None (dropped) for a message without it, malformed, with
        any entry out of the arms' range or speed (the whole message is judged: one bad joint makes every joint of
        it suspect) or, given ``now`` (clock wall, the node's clock [s]), stamped far from it.
        """
        try:
            carried = tuple(msg.name)
            if self.joint not in carried:
                raise MessageError(f"no {self.joint} in {list(carried)}")
            pos, vel = msg_to_joints(msg, carried, *self._range)
            k = carried.index(self.joint)
            if now is not None:
                check_stamp(msg.header.stamp, now)
        except MessageError as err:
            self._drops(what, err)
            return None
        return float(pos[k]), 0.0 if vel is None else float(vel[k])

    def _on_reference(self, msg: JointState) -> None:
        now = None if self.lockstep else now_seconds(self)
        picked = self._pick(msg, "joint reference", now)
        if picked is None:
            return
        if self.lockstep:
            self._arrived(msg, "reference", picked)
        else:
            self.core.set_reference(*picked, stamp_to_seconds(msg.header.stamp), now)

    def _on_measurement(self, msg: JointState) -> None:
        now = None if self.lockstep else now_seconds(self)
        picked = self._pick(msg, "joint state", now)
        if picked is None:
            return
        if self.lockstep:
            self._arrived(msg, "measurement", picked)
        else:
            self._command(msg, picked[0], now)

    def _arrived(self, msg: JointState, name: str, picked: tuple[float, float]) -> None:
        """Lockstep: command once the tick's measurement and reference are both in; a re-sent tick gets the same
        answer again.
        """
        stamp = stamp_to_ns(msg.header.stamp)
        repeat = self._answer.repeat(stamp)
        if repeat is not None:
            self._pub.publish(repeat[0])
            return
        inputs = self._sync.put(name, stamp, (msg, picked))
        if inputs is not None:
            t = stamp_to_seconds(msg.header.stamp)
            self.core.set_reference(*inputs["reference"][1], t, t)
            measured = inputs["measurement"]
            self._command(measured[0], measured[1][0], t)

    def _command(self, msg: JointState, measurement: float, now: float) -> None:
        voltage = self.core.step(stamp_to_seconds(msg.header.stamp), measurement, now)
        if voltage is None:
            return
        command = command_to_msg(self.joint, voltage, msg.header.stamp)
        self._answer.store(stamp_to_ns(msg.header.stamp), command)
        self._pub.publish(command)
        if self._pub_state is not None:
            ref = self.core.reference
            self._pub_state.publish(JointState(header=msg.header, name=[self.joint],
                                               position=[ref.position if ref else measurement],
                                               velocity=[ref.velocity if ref else 0.0], effort=[voltage]))

    def _publish_diagnostics(self) -> None:
        core = self.core
        status = core.status if core.silent_for(now_seconds(self)) <= 1.0 else \
            "no measurement for over 1 s: not commanding"
        state, gains = core.loop.state, core.loop.pid.params
        self._pub_diag.publish(diagnostic_array(self, OK if status in ("tracking", HOLDING) else WARN, status, {
            "joint": self.joint, "mode": state.mode, "phase": state.phase, "loop": state.loop,
            "settled": state.settled, "loops": state.loops, "corrections": state.corrections,
            "command_V": f"{core.command:.3f}", "integral_V": f"{core.loop.pid.integral:.3f}",
            "kp": gains.kp, "ki": gains.ki, "kd": gains.kd} | self._drops.values()))


def main(args: list[str] | None = None) -> None:
    run(MotorPidNode, args)


COMPOSABLE = MotorPidNode
