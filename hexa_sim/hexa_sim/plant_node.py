"""``hexa_plant``: the simulated robot. Publishes /joint_states and /ft_sensor/wrench, takes /motor_<i>/command.

Backends (parameter ``backend``): ``pybullet``, the closed-chain multibody with DC motors, backlash, friction, the
F/T sensor and an environment (hexa_sim.plant); ``motor_model``, six independent motors of eq. (24)
(hexa_sim.motor_model), which has no F/T sensor and so publishes no wrench (rather than a zero that would look
measured).

``clock: wall``: paced at ``real_time_factor`` on the wall clock; a motor whose last command is older than
``input_timeout`` gets 0 V, and the diagnostics say so; publishes /clock (simulated time) when ``publish_clock``
is true. ``clock: lockstep`` (hexa_msgs_py.lockstep): the plant publishes tick k (/clock, /joint_states, the
wrench, all stamped k / publish_rate_hz) and steps to tick k+1 with the six commands stamped with tick k, once
all have arrived and no sooner than ``real_time_factor`` allows (0: as fast as the graph answers). It never steps
on a stale command: a tick unanswered for ``lockstep_timeout`` of wall time is reported on /diagnostics, naming
the motors and the nodes that did not answer, and the plant keeps waiting (re-sending the tick every
RESEND_PERIOD, for nodes that were not yet discovered). While ``paused`` (live) the simulated time holds; paused
from the start, the plant publishes no tick until it is set false, so that a recorder can subscribe first (as Gazebo
starts paused): hexa_control's contact graph records its bag so.

The pybullet backend also publishes ground truth for evaluation (names.TRUE_PLATE_POSE, TRUE_CONTACT_FORCE) and
offers the services names.ZERO_FT_SERVICE (tare) and RESET_SERVICE (home, at rest). If the simulated mechanism
breaks (loop-closure error over the limit) the plant stops, reports ERROR and waits for a reset.

Each command topic has one owner (hexa_msgs_py.ownership): a second publisher on any of them latches 0 V on every
motor, with an ERROR in /diagnostics, until ``~/release_commands`` (std_srvs/Trigger) finds one publisher per topic
again; meanwhile /motors_enabled (std_msgs/Bool, latched) is false, so the PIDs judge no following error.
"""
from __future__ import annotations

import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Header
from std_srvs.srv import Trigger

from hexa_description import load_motors
from hexa_msgs_py import names, qos
from hexa_msgs_py.commands import CommandSubscriptions
from hexa_msgs_py.convert import (
    MessageError,
    joints_to_msg,
    msg_to_command,
    ns_to_stamp,
    pose_to_msg,
    seconds_to_stamp,
    stamp_to_ns,
    vector_to_msg,
    wrench_to_msg,
)
from hexa_msgs_py.node import ERROR, OK, WARN, Drops, declare_clock, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare

from .lockstep import CommandBarrier
from .plant import HexaPlant, MechanismBrokenError
from .plant_params import PlantParams

__all__ = ["PlantNode", "main"]


class PlantNode(Node):
    RESEND_PERIOD = 0.25   # [s, wall] an unanswered lockstep tick is published again this often
    MAX_CATCH_UP = 0.025   # [s, wall] clock wall: a stall longer than this pauses the simulated world

    @property
    def params(self) -> PlantParams:
        return self._binding.value

    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_plant", **kwargs)
        self.lockstep = declare_clock(self, sim_time=False)   # the plant is the clock
        # input_timeout, lockstep_timeout and paused change live
        self._binding = declare(self, PlantParams, check=self._refused)
        p = self.params
        p.check_clock(self.lockstep)
        self._steps_per_tick = p.steps_per_tick
        self.plant = p.make_plant(load_motors())
        self._multibody = isinstance(self.plant, HexaPlant)  # the F/T sensor, ground truth and services come with it
        self._broken: str | None = None
        self._voltage = np.zeros(6)
        self._applied = np.zeros(6)
        self._last_command = [None] * 6   # node time [s] of each motor's last accepted command (clock wall)
        self._drops = Drops(self)
        self._voltage_limit = load_motors().rated.voltage
        self._timed_out = [True] * 6
        self._timeout_ticks = [0] * 6     # ticks each motor spent at 0 V by the command timeout, once commanded
        self._pub_js = self.create_publisher(JointState, names.JOINT_STATES, qos.STATE_QOS)
        if self._multibody:
            self._pub_wrench = self.create_publisher(WrenchStamped, names.FT_WRENCH, qos.STATE_QOS)
            self._pub_true_pose = self.create_publisher(PoseStamped, names.own(names.TRUE_PLATE_POSE), qos.STATE_QOS)
            self._pub_true_force = self.create_publisher(Vector3Stamped, names.own(names.TRUE_CONTACT_FORCE),
                                                           qos.STATE_QOS)
            self.create_service(Trigger, names.own(names.ZERO_FT_SERVICE), self._on_zero_ft)
            self.create_service(Trigger, names.own(names.RESET_SERVICE), self._on_reset)
        self._pub_clock = None
        if self.lockstep or p.publish_clock:
            self._pub_clock = self.create_publisher(Clock, names.CLOCK, qos.LOCKSTEP_CLOCK_QOS if self.lockstep
                                                    else qos.CLOCK_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self._pub_applied = self.create_publisher(JointState, names.own(names.APPLIED_VOLTAGE), qos.STATE_QOS)
        # while a command conflict refuses the PIDs' commands their motors are off: /motors_enabled says so
        self._pub_enabled = self.create_publisher(Bool, names.MOTORS_ENABLED, qos.LATCHED_QOS)
        self.commands = CommandSubscriptions(self, self._on_command,
                                             lambda refusing: self._pub_enabled.publish(Bool(data=not refusing)))
        self._wrench_every = max(1, int(round(p.publish_rate_hz / p.wrench_rate_hz)))
        self._tick = 0
        self.create_timer(1.0, self._publish_diagnostics)
        # Pacing to absolute deadlines: the EventsExecutor's timers re-arm from the end of the callback
        # (a 200 Hz timer then ticks slower than 200 Hz) and a separate pacing thread waits for the GIL, so a timer
        # at a quarter of the period checks the deadline and ticks when it is due.
        rate = p.publish_rate_hz * p.real_time_factor
        self._period = 1.0 / rate if rate > 0 else 0.0
        self._deadline = time.monotonic() + self._period
        if self.lockstep:
            self._period_ns = int(round(1e9 / p.publish_rate_hz))
            self._barrier = CommandBarrier(names.JOINT_NAMES)
            self._tick_messages: list = []
            self._fault = ""
            self._started = False   # tick 0 published (held while ``paused``)
            self.create_timer(self._period / 4 if self._period else 0.05, self._lockstep_timer)
        else:
            self.create_timer(self._period / 4, self._pace)

    def _refused(self, new: PlantParams) -> str | None:
        """Why a live change to ``new`` is refused (a pacing parameter this clock has not), or None."""
        try:
            new.check_clock(self.lockstep)
        except ValueError as err:
            return str(err)
        return None

    # --- clock wall ---------------------------------------------------------------------------------------
    def _pace(self) -> None:
        """After a short stall of the process the missed ticks are run at once; a longer one pauses the simulated
        world beyond MAX_CATCH_UP (a frozen simulator is not a frozen controller: catching up runs the robot open
        loop on a stale voltage).
        """
        now = time.monotonic()
        if now - self._deadline > self.MAX_CATCH_UP:
            self._deadline = now
        if now < self._deadline:
            return
        wall = now_seconds(self)
        while now >= self._deadline:
            self._on_tick(wall - (now - self._deadline))  # the tick's scheduled time, on the node's clock
            self._deadline += self._period

    def _on_command(self, i: int, msg: JointState) -> None:
        try:
            voltage = msg_to_command(msg, names.JOINT_NAMES[i], self._voltage_limit)
        except MessageError as err:
            self._drops("motor command", err)   # dropped, never applied as 0 V
            return
        if not self.commands.owned(i):
            voltage = 0.0   # a command conflict: every motor at 0 V (the lockstep ticks go on with 0 V)
        if self.lockstep:
            if self._barrier.put(i, stamp_to_ns(msg.header.stamp), voltage) and self._period == 0.0 \
                    and not self.params.paused:
                self._advance()
            return
        self._voltage[i] = voltage
        self._last_command[i] = now_seconds(self)

    def _on_tick(self, now: float) -> None:
        """One publish period of simulation ending at ``now`` [s, node clock]."""
        if self._broken is not None:
            return  # stopped until a reset; the diagnostics say why
        timeout = self.params.input_timeout
        self._timed_out = [t is None or now - t > timeout for t in self._last_command]
        for i, t in enumerate(self._last_command):
            if t is not None and self._timed_out[i]:
                self._timeout_ticks[i] += 1
        applied = np.zeros(6) if self.commands.ownership.conflict else np.where(self._timed_out, 0.0, self._voltage)
        if self._simulate(applied):
            self._publish_state(seconds_to_stamp(self.plant.time if self.params.publish_clock else now))

    # --- clock lockstep -----------------------------------------------------------------------------------
    def _lockstep_timer(self) -> None:
        if self.params.paused:   # the wait for an answer counts from the resumption; nothing is resent meanwhile
            self._barrier.opened = self._barrier.sent = time.monotonic()
            return
        if not self._started:
            self._started = True
            self._publish_tick()
            return
        now = time.monotonic()
        if self._barrier.complete and (self._period == 0.0 or now >= self._deadline):
            self._advance()
            return
        waited = now - self._barrier.opened
        missing = self._barrier.missing()
        if waited > self.params.lockstep_timeout and missing:
            nodes = sorted({info.node_name for i in missing
                            for info in self.get_publishers_info_by_topic(names.motor_command(i + 1))})
            fault = (f"tick {self._tick} (t = {self._tick * self._period_ns * 1e-9:.3f} s) unanswered for "
                     f"{waited:.1f} s by {', '.join(names.JOINT_NAMES[i] for i in missing)} (publishers: "
                     f"{', '.join(nodes) or 'none'}); waiting")
            if fault.split(" for ")[0] != self._fault.split(" for ")[0]:
                self.get_logger().error(fault)
            self._fault = fault
        if now - self._barrier.sent >= self.RESEND_PERIOD:
            self._resend()

    def _advance(self) -> None:
        """Step with tick k's six commands, then publish tick k+1."""
        if self._broken is not None:
            return
        now = time.monotonic()
        self._deadline = max(self._deadline + self._period, now - self.MAX_CATCH_UP) if self._period else now
        self._fault = ""
        if self._simulate(np.array(self._barrier.voltage, dtype=float)):
            self._tick += 1
            self._publish_tick()

    def _publish_tick(self) -> None:
        stamp = ns_to_stamp(self._tick * self._period_ns)
        if self._multibody and self.params.tare_due(stamp_to_ns(stamp)):
            self.plant.tare()
        self._barrier.open(stamp_to_ns(stamp), time.monotonic())
        self._tick_messages = []
        self._publish_state(stamp)

    def _resend(self) -> None:
        self._barrier.sent = time.monotonic()
        for publisher, msg in self._tick_messages:
            publisher.publish(msg)

    # --- both ---------------------------------------------------------------------------------------------
    def _simulate(self, applied: np.ndarray) -> bool:
        """Hold ``applied`` [V] for one publish period; False when the mechanism broke (the plant stops)."""
        try:
            self.plant.step(applied, self._steps_per_tick)
        except MechanismBrokenError as exc:
            self._broken = str(exc)
            self.get_logger().error(f"{exc}; call {names.RESET_SERVICE}")
            return False
        self._applied = applied
        return True

    def _send(self, publisher, msg) -> None:
        publisher.publish(msg)
        if self.lockstep:
            self._tick_messages.append((publisher, msg))

    def _publish_state(self, stamp) -> None:
        if self._pub_clock is not None:
            self._send(self._pub_clock, Clock(clock=stamp))
        self._send(self._pub_js, joints_to_msg(self.plant.encoder(), stamp, velocity=self.plant.rotor_velocity))
        if self.lockstep or self._tick % self._wrench_every == 0:   # lockstep: every tick
            if self._multibody:
                self._publish_sensor_and_truth(stamp)
            if self._pub_applied.get_subscription_count():   # the voltages held over the period that ended here
                self._send(self._pub_applied, JointState(header=Header(stamp=stamp), name=list(names.JOINT_NAMES),
                                                         effort=self._applied.tolist()))
        if not self.lockstep:
            self._tick += 1

    def _publish_sensor_and_truth(self, stamp) -> None:
        plant = self.plant
        self._send(self._pub_wrench, wrench_to_msg(plant.ft_reading(), stamp, plant.ft.frame_id))
        # the ground truth is for evaluation: built and sent only while someone subscribes
        if self._pub_true_pose.get_subscription_count():
            self._send(self._pub_true_pose, pose_to_msg(plant.plate_pose(), stamp))
        if self._pub_true_force.get_subscription_count():
            self._send(self._pub_true_force, vector_to_msg(plant.contact_force(), stamp))

    def _on_zero_ft(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self._broken is not None:
            response.success, response.message = False, "the simulated mechanism is broken; reset first"
            return response
        offset = self.plant.tare()
        response.success = True
        response.message = f"F/T zeroed; removed offset [N, N m] {np.round(offset, 4).tolist()}"
        return response

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        self.plant.reset()
        self._broken = None
        self._voltage[:] = 0.0
        self._last_command = [None] * 6  # commands from before the reset are not applied to the reset robot
        response.success, response.message = True, "robot at home, at rest; F/T tare cleared"
        return response

    def _publish_diagnostics(self) -> None:
        off = [] if self.lockstep else [names.JOINT_NAMES[i] for i in range(6) if self._timed_out[i]]
        level, message = (WARN, f"command timeout, 0 V applied to {', '.join(off)}") if off else (OK, "running")
        if self.lockstep and self._fault:
            level, message = ERROR, self._fault
        values = {"backend": self.params.backend, "sim_time": f"{self.plant.time:.3f}",
                  "timed_out": ",".join(off), "timeout_ticks": self._timeout_ticks,
                  "applied_voltage": np.round(self._applied, 3).tolist()}
        values |= self._drops.values()
        if self.lockstep:
            values["stale_commands"] = self._barrier.stale   # stamped for another tick than the open one: ignored
        if self._broken is not None:
            level, message = ERROR, f"stopped: {self._broken}"
        if self.commands.ownership.conflict:
            level, message = ERROR, f"command conflict: {self.commands.ownership.conflict}"
            values["refused_commands"] = self.commands.ownership.refused
        if self._multibody:
            values["closure_error_mm"] = f"{self.plant.take_peak_closure_error() * 1e3:.4f}"  # this period's peak
            values["max_closure_error_mm"] = f"{self.plant.max_closure_error * 1e3:.4f}"  # since start or reset
            values["environment"] = self.params.environment
        else:
            values["ft_sensor"] = "none in this backend (no wrench published)"
        self._pub_diag.publish(diagnostic_array(self, level, message, values))


def main(args: list[str] | None = None) -> None:
    run(PlantNode, args)


COMPOSABLE = PlantNode
