"""``motor_<i>_pid``: one motor's controller (hexa_control.motor_controller: the position loop in mode
``continuous``, ``settle_stop`` or ``double_loop``, hold at start, rate gate, reference timeout, extrapolation)
between /joint_reference, /joint_states and /motor_<i>/command.

``clock: wall``: the loop runs on each /joint_states message with the latest reference. ``clock: lockstep``: it
runs when the measurement and the reference of the same tick (equal stamps) have both arrived, and answers every
tick. Gains default to Table 2 (motors.yaml), kff to a/c of Table 1 and the settle tolerances to half an encoder
count; all change live (a new mode starts afresh). Diagnostics say which mode, phase (tracking / driving /
stopped) and loop (1, or 2 for a double-loop correction) the motor is in.

Following error (hexa_control.following_error): a trip commands 0 V, logs an error, calls ``estop_service`` once
(asynchronously: a callback never waits, also on a composed graph's one executor) and sets /diagnostics to ERROR
until ``~/reset_fault`` or until the motors' power comes back after having been off. /motors_enabled (the bridge's,
latched) says whether the motors are powered; a graph without it (the sim graph) is taken as always powered.
"""
from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from hexa_description import load_geometry, load_motors
from hexa_msgs_py import names, qos, shared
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
from hexa_msgs_py.node import ERROR, OK, WARN, Drops, declare_clock, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare

from ..following_error import FollowingErrorParams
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
        following = declare(self, FollowingErrorParams, on_change=self._on_following).value
        self.core = MotorController(pid, loop, selection.hold_at_start, selection.hold_on_timeout, following,
                                    *MotorController.effort_gain(motors, selection))
        self._trips = 0   # the trips acted on (logged, e-stop called)
        self._estop = self.create_client(Trigger, selection.estop_service) if selection.estop_service else None
        self._sync = StampSync(("measurement", "reference") + (("effort",) if selection.effort_input else ()))
        self._answer = LastAnswer()
        self._drops = Drops(self)
        low, high = load_geometry().limits.arm_angle   # the arm's mechanical stops
        self._range = (low - JOINT_READING_MARGIN, high + JOINT_READING_MARGIN, JOINT_SPEED_MARGIN * motors.top_speed)
        self._pub = self.create_publisher(JointState, names.motor_command(i), qos.COMMAND_QOS)
        self._pub_state = self.create_publisher(JointState, "~/state", qos.STATE_QOS) if selection.publish_state \
            else None
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        inputs = qos.STATE_QOS if self.lockstep else qos.LOOP_INPUT_QOS   # on wall time, the newest sample only
        # in a container the PIDs share their reading of the inputs (hexa_msgs_py.shared: at 200 Hz, 1200
        # /joint_states deliveries a second become 200). On the wall clock each keeps its own /joint_reference reader,
        # which the trajectory counts to know the PIDs are up (its ready_subscribers; in lockstep it does not wait)
        (shared.subscribe if self.lockstep else Node.create_subscription)(
            self, JointState, names.JOINT_REFERENCE, self._on_reference, inputs)
        shared.subscribe(self, JointState, names.JOINT_STATES, self._on_measurement, inputs)
        if selection.effort_input:
            shared.subscribe(self, JointState, names.JOINT_EFFORT, self._on_effort, inputs)
        shared.subscribe(self, Bool, names.MOTORS_ENABLED, lambda msg: self.core.set_powered(msg.data),
                         qos.LATCHED_QOS)
        self.create_service(Trigger, "~/reset_fault", self._reset_fault)
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_following(self, params: FollowingErrorParams) -> None:
        self.core.following.params = params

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

    def _on_effort(self, msg: JointState) -> None:
        now = None if self.lockstep else now_seconds(self)
        try:
            carried = tuple(msg.name)
            if self.joint not in carried or len(msg.effort) != len(carried):
                raise MessageError(f"need an effort for {self.joint}, got names {list(carried)} and "
                                   f"{len(msg.effort)} efforts")
            torque = float(msg.effort[carried.index(self.joint)])
            if not math.isfinite(torque):
                raise MessageError(f"non-finite effort {torque} for {self.joint}")
            if now is not None:
                check_stamp(msg.header.stamp, now)
        except MessageError as err:
            return self._drops("joint effort", err)
        if self.lockstep:
            self._arrived(msg, "effort", torque)
        else:
            self.core.set_effort(torque, now)

    def _on_measurement(self, msg: JointState) -> None:
        now = None if self.lockstep else now_seconds(self)
        picked = self._pick(msg, "joint state", now)
        if picked is None:
            return
        if self.lockstep:
            self._arrived(msg, "measurement", picked)
        else:
            self._command(msg, picked[0], now)

    def _arrived(self, msg: JointState, name: str, picked) -> None:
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
            if "effort" in inputs:
                self.core.set_effort(inputs["effort"][1], t)
            measured = inputs["measurement"]
            self._command(measured[0], measured[1][0], t)

    def _command(self, msg: JointState, measurement: float, now: float) -> None:
        voltage = self.core.step(stamp_to_seconds(msg.header.stamp), measurement, now)
        if self.core.following.trips > self._trips:
            self._tripped()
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

    def _tripped(self) -> None:
        """A new following-error trip: say so, and ask for the e-stop (once; the answer is logged when it comes)."""
        self._trips = self.core.following.trips
        logger = self.get_logger()
        if self._estop is None:
            logger.error(f"{self.joint}: {self.core.status}; no estop_service set")
        elif not self._estop.service_is_ready():
            logger.error(f"{self.joint}: {self.core.status}; {self._estop.srv_name} is not offered: no e-stop")
        else:
            logger.error(f"{self.joint}: {self.core.status}; calling {self._estop.srv_name}")
            self._estop.call_async(Trigger.Request()).add_done_callback(self._estop_answered)

    def _estop_answered(self, future) -> None:
        answer = future.result()
        if answer is None or not answer.success:
            why = answer.message if answer is not None else "no answer"
            self.get_logger().error(f"{self.joint}: the e-stop was refused: {why}")

    def _reset_fault(self, _request, response):
        response.success = True
        response.message = "following-error trip released: the target engages from the measured angle" \
            if self.core.reset_fault() else "no following-error trip latched"
        return response

    def _publish_diagnostics(self) -> None:
        core = self.core
        status = core.status if core.silent_for(now_seconds(self)) <= 1.0 else \
            "no measurement for over 1 s: not commanding"
        state, gains, following = core.loop.state, core.loop.pid.params, core.following
        level = ERROR if following.tripped is not None else OK if status in ("tracking", HOLDING) else WARN
        self._pub_diag.publish(diagnostic_array(self, level, status, {
            "joint": self.joint, "mode": state.mode, "phase": state.phase, "loop": state.loop,
            "settled": state.settled, "loops": state.loops, "corrections": state.corrections,
            "command_V": f"{core.command:.3f}", "integral_V": f"{core.loop.pid.integral:.3f}",
            "kp": gains.kp, "ki": gains.ki, "kd": gains.kd, "motors_powered": core.powered,
            "following_error_rad": f"{following.error:.4f}", "following_error_max_rad": f"{following.largest:.4f}",
            "following_error_trips": following.trips} | self._drops.values()))


def main(args: list[str] | None = None) -> None:
    run(MotorPidNode, args)


COMPOSABLE = MotorPidNode
