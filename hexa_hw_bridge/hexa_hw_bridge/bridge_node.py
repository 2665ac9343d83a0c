"""``hexa_bridge``: the real robot's stand-in for the plant node. It talks PROTOCOL.md to the Arminno board over a
serial port (hexa_hw_bridge.link), publishes /joint_states from the board's Feedback and sends the six
/motor_<i>/command voltages back: one Command frame as soon as the six PIDs have answered a joint state (or
BATCH_WINDOW after the first of them), so the loop sees no more delay than the link's.

Lifecycle (rclpy LifecycleNode): configure opens ``port`` and checks the handshake (a board with another protocol
version or schema is refused, and the error says which); activate enables the motors; deactivate disables them;
cleanup closes the port. With ``autostart`` it configures and activates itself, retrying with backoff until the
port appears. A motor whose command is older than ``command_timeout`` gets 0 V (host side). The board's watchdog
covers a dead bridge; when it trips on a live one (a stall), the bridge enables the board again and counts it.
When the port fails the bridge reports it, reconnects with backoff and, if it was active, enables the board
again. No Feedback for ``missed_frames`` periods: the board is reported silent. A missing reading is never
published as a zero: /joint_states simply stops. /diagnostics carries the link quality (frames/s, CRC errors,
sequence gaps, round-trip time), the board's state and fault flags. Each Command frame sent is also published on
names.BRIDGE_VOLTAGE (JointState effort [V], stamped when sent), as the plant publishes what it applied.

Threads: the serial port is served by a thread of its own that sleeps in select() until bytes arrive or a deadline
(batch window, keepalive, silence) is due, so a Feedback is published as soon as it is read and the executor
carries only the command subscriptions, the services and the reconnection timer. (A 1 ms polling timer on the
executor cost this process a third of a core and missed the board's watchdog on a loaded machine.) One lock
guards the command state both threads touch.
"""
from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from sensor_msgs.msg import JointState
from std_msgs.msg import Header
from std_srvs.srv import Trigger

from hexa_description import load_motors
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import MessageError, joints_to_msg, msg_to_command, seconds_to_stamp
from hexa_msgs_py.node import ERROR, OK, WARN, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from . import protocol as p
from .board_clock import BoardClock
from .link import BoardLink, HandshakeError, LinkLost
from .realtime import set_fifo

__all__ = ["BridgeParams", "BridgeNode", "main"]

SUPERVISE_PERIOD = 0.02   # [s] reconnection attempts (on the executor: lifecycle transitions run there)
IDLE_WAIT = 0.01          # [s] the I/O thread's sleep while there is no link
BATCH_WINDOW = 0.002  # [s] after the first of the six commands, send without the missing ones
ENABLE_RETRY = 0.05  # [s] while active, a board still reporting itself off gets Enable again (a lost Enable)
KEEPALIVE = 0.01      # [s] without commands, a Command of what holds (stale motors 0 V) feeds the board's watchdog


@dataclass(frozen=True)
class BridgeParams:
    port: str = spec("/dev/ttyUSB0", "serial device of the board (read at configure)")
    baud: int = spec(115200, "UART speed (the board's jumper must agree)", choices=(115200, 1_000_000))
    rate_hz: float = spec(200.0, "the board's Feedback rate [Hz] (for the silence check)", low=1.0, high=5000.0,
                          read_only=True)
    command_timeout: float = spec(0.1, "a motor command older than this [s] is replaced by 0 V", low=0.001,
                                  high=10.0)
    missed_frames: int = spec(3, "Feedback periods without a frame before the board is reported silent", low=1,
                              high=1000)
    handshake_timeout: float = spec(1.0, "wait for HelloAck [s]", low=0.05, high=30.0)
    backoff_max: float = spec(5.0, "longest wait between reconnection attempts [s]", low=0.05, high=120.0)
    autostart: bool = spec(True, "configure and activate at start, retrying until the port appears",
                           read_only=True)
    thread_priority: int = spec(50, "SCHED_FIFO priority of this node's threads (1-99; 0: normal scheduling), as "
                                    "ros2_control's controller_manager takes; needs CAP_SYS_NICE or an rtprio limit",
                                low=0, high=99, read_only=True)


class BridgeNode(LifecycleNode):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_bridge", **kwargs)
        self.params = declare(self, BridgeParams, on_change=self._on_params).value
        motors = load_motors()
        self.resolution = motors.encoder_resolution
        self.voltage_limit = motors.rated.voltage
        self.link: BoardLink | None = None
        self._commands = [(0.0, -math.inf)] * 6   # (voltage [V], receive time [s])
        self._updated: set[int] = set()            # motors with a new command since the last Command frame
        self._batch_started = 0.0
        self._last_command_sent = -math.inf
        self._dropped = 0
        self._want_active = False     # activated: the board must be enabled, also after a reconnect
        self._active = False          # the lifecycle state is active (read by the I/O thread)
        self._last_enable = -math.inf
        self._next_attempt = 0.0
        self._backoff = 0.2
        self._last_feedback: float | None = None
        self._silent = False
        self._status: p.Status | None = None
        self._faults = 0
        self._reconnects = 0
        self._watchdog_trips = 0
        self._reboots = 0
        self._board_clock = BoardClock()
        self._message, self._level = "unconfigured", WARN
        self._pub_js = self.create_publisher(JointState, names.JOINT_STATES, qos.STATE_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self._pub_voltage = self.create_publisher(JointState, names.BRIDGE_VOLTAGE, qos.STATE_QOS)
        for i in range(1, 7):
            self.create_subscription(JointState, names.motor_command(i), lambda m, k=i - 1: self._on_command(k, m),
                                     qos.COMMAND_QOS)
        self.create_service(Trigger, "~/estop", self._estop)
        self.create_service(Trigger, "~/estop_reset", self._estop_reset)
        self._lock = threading.Lock()
        self._closing = threading.Event()
        self._realtime = self._set_priority(self.params.thread_priority)   # before the I/O thread: it inherits it
        self.create_timer(SUPERVISE_PERIOD, self._supervise)
        self.create_timer(1.0, self._publish_diagnostics)
        if self.params.autostart:
            self._want_active = True   # the supervise timer configures and activates when the port answers
        self._io = threading.Thread(target=self._serve, name="hexa_bridge_io", daemon=True)
        self._io.start()

    def _set_priority(self, priority: int) -> bool:
        """SCHED_FIFO for the calling (executor) thread and the threads it starts. Both threads must have it: the
        I/O thread needs the GIL, and a lower-priority executor thread preempted while holding it would stall
        the keepalive past the board's watchdog (measured: 20-40 trips in 20 s on a loaded 2-core machine).
        """
        if priority == 0:
            return False
        if (err := set_fifo(priority)) is not None:
            self.get_logger().warning(f"no real-time priority ({err}; allow it with CAP_SYS_NICE or an rtprio limit "
                                      f"in /etc/security/limits.conf): the link's timing will follow this machine's "
                                      f"load")
            return False
        return True

    def destroy_node(self) -> None:
        self._closing.set()
        self._io.join(timeout=1.0)
        super().destroy_node()

    def _on_params(self, params: BridgeParams) -> None:
        self.params = params

    # --- lifecycle ----------------------------------------------------------------------------------------
    def on_configure(self, state) -> TransitionCallbackReturn:
        return TransitionCallbackReturn.SUCCESS if self._connect() else TransitionCallbackReturn.FAILURE

    def on_activate(self, state) -> TransitionCallbackReturn:
        self._want_active = True
        if not self._enable(now_seconds(self)):
            return TransitionCallbackReturn.FAILURE
        self._active = True
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        self._want_active = self._active = False
        self._send(p.Disable())
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        self._active = False
        self._disconnect("closed (cleanup)")
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state) -> TransitionCallbackReturn:
        self._active = False
        self._send(p.Disable())
        self._disconnect("shut down")
        return TransitionCallbackReturn.SUCCESS

    # --- the link -----------------------------------------------------------------------------------------
    def _connect(self) -> bool:
        link = BoardLink(self.params.port, self.params.baud)
        try:
            ack = link.open(self.params.handshake_timeout)
        except HandshakeError as err:
            self._message, self._level = str(err), ERROR
            self.get_logger().error(str(err), throttle_duration_sec=5.0)
            return False
        except LinkLost as err:
            self._message, self._level = str(err), ERROR
            self.get_logger().warning(str(err), throttle_duration_sec=5.0)
            return False
        self._backoff = 0.2
        self._last_feedback = now_seconds(self)
        self._board_clock = BoardClock(transmission=p.frame_size(p.Feedback) * 10.0 / self.params.baud)
        self.link = link   # the I/O thread serves it from now on
        self._message, self._level = (f"connected to {self.params.port}: firmware {ack.firmware:#x}, board "
                                      f"{ack.board:#x}"), OK
        self.get_logger().info(self._message)
        return True

    def _disconnect(self, why: str) -> None:
        if self.link is not None:
            self.link.close()
        self.link = None
        self._message = why

    def _send(self, message) -> bool:
        if self.link is None:
            return False
        try:
            self.link.send(message)
            return True
        except LinkLost as err:
            self._lost(err)
            return False

    def _lost(self, err: Exception) -> None:
        if self.link is None:
            return   # closed here on purpose (cleanup, shutdown) while the I/O thread used it
        self._disconnect(f"port lost: {err}; reconnecting")
        self._level = ERROR
        self.get_logger().error(self._message)
        self._next_attempt = now_seconds(self) + self._backoff

    # --- the loop -----------------------------------------------------------------------------------------
    def _on_command(self, index: int, msg: JointState) -> None:
        try:
            voltage = msg_to_command(msg, names.JOINT_NAMES[index])
        except MessageError:
            self._dropped += 1
            return
        with self._lock:
            now = now_seconds(self)
            self._commands[index] = (voltage, now)
            if not self._updated:
                self._batch_started = now
            self._updated.add(index)
            if len(self._updated) == 6:   # the six PIDs answered the same joint state: send at once (least delay)
                self._send_command(now)

    def _send_command(self, now: float) -> None:
        """One Command frame with every motor's latest voltage, 0 V where it is older than command_timeout."""
        self._updated.clear()
        self._last_command_sent = now
        if self.link is None or not self._want_active:
            return
        timeout = self.params.command_timeout
        volts = [v if now - t <= timeout else 0.0 for v, t in self._commands]
        millivolts = tuple(int(round(1000.0 * max(-self.voltage_limit, min(self.voltage_limit, v)))) for v in volts)
        if self._send(p.Command(millivolts)):   # what the board applies on arrival [V], stamped when sent
            self._pub_voltage.publish(JointState(header=Header(stamp=seconds_to_stamp(now)),
                                                 name=list(names.JOINT_NAMES), effort=[1e-3 * mv for mv in millivolts]))

    def _supervise(self) -> None:
        """Without a link: configure and activate (autostart), or reconnect after a loss, with backoff."""
        now = now_seconds(self)
        if self.link is None and self._want_active and now >= self._next_attempt:
            self._reconnect(now)

    def _serve(self) -> None:
        """The I/O thread: wait for bytes or the next deadline, then handle what came and what is due."""
        while not self._closing.is_set():
            link = self.link
            if link is None:
                self._closing.wait(IDLE_WAIT)
                continue
            try:
                messages = link.poll(timeout=self._next_deadline() - now_seconds(self))
            except LinkLost as err:
                with self._lock:
                    if self.link is link:
                        self._lost(err)
                continue
            with self._lock:
                self._handle(messages, now_seconds(self))

    def _next_deadline(self) -> float:
        """The earliest of: the batch window's end, the keepalive, the silence report [s, node clock]."""
        deadlines = [self._last_command_sent + KEEPALIVE]
        if self._updated:
            deadlines.append(self._batch_started + BATCH_WINDOW)
        if self._last_feedback is not None and not self._silent:
            deadlines.append(self._last_feedback + self.params.missed_frames / self.params.rate_hz)
        return min(deadlines)

    def _handle(self, messages: list, now: float) -> None:
        for message in messages:
            if isinstance(message, p.Feedback):
                self._on_faults(message.faults, now)
                self._on_feedback(message, now)
            elif isinstance(message, p.Status):
                self._status = message
                self._on_faults(message.faults, now)
            elif isinstance(message, p.HelloAck):
                self._on_hello_ack(message)
        if self._updated and now - self._batch_started >= BATCH_WINDOW or now - self._last_command_sent >= KEEPALIVE:
            self._send_command(now)   # not all six answered, or none: send what holds (keeps the watchdog fed)
        silent = self._last_feedback is not None and \
            now - self._last_feedback > self.params.missed_frames / self.params.rate_hz
        if silent and not self._silent:
            self.get_logger().error(f"board silent: no Feedback for {1e3 * (now - self._last_feedback):.0f} ms "
                                    f"(more than {self.params.missed_frames} frames)")
        self._silent = silent

    def _reconnect(self, now: float) -> None:
        """Autostart's configure + activate, or, configured already, a new link after a lost one."""
        if self._state() == "unconfigured":
            ok = self.trigger_configure() == TransitionCallbackReturn.SUCCESS and \
                self.trigger_activate() == TransitionCallbackReturn.SUCCESS
        else:
            ok = self._connect() and (not self._active or self._enable(now))
            self._reconnects += ok
        if not ok:
            self._next_attempt = now + self._backoff
            self._backoff = min(2.0 * self._backoff, self.params.backoff_max)

    def _state(self) -> str:
        """The lifecycle state's label (unconfigured, inactive, active, finalized)."""
        return self._state_machine.current_state[1]

    def _on_faults(self, faults: int, now: float) -> None:
        """Count and report a watchdog trip; while active, enable a board that says it is off (the trip, or an
        Enable lost on the wire), at most every ENABLE_RETRY.
        """
        if faults & p.FaultFlags.WATCHDOG and not self._faults & p.FaultFlags.WATCHDOG and self._want_active:
            # the board switched the motors off because our frames stopped for its watchdog time (this process
            # stalled, or the link dropped them)
            self._watchdog_trips += 1
            self.get_logger().warning("the board's watchdog tripped (no frame from the bridge in time): enabling "
                                      "it again")
        self._faults = faults
        off = faults & p.FaultFlags.WATCHDOG or (self._status is not None
                                                 and self._status.state == p.BoardState.DISABLED)
        if self._active and off and not faults & p.FaultFlags.ESTOP and now - self._last_enable >= ENABLE_RETRY:
            # with a Hello first: a board that rebooted without its time going back (up for more than half a
            # wrap) ignores Enable until it is greeted again; a greeted board just answers HelloAck
            self._send(p.Hello(p.PROTOCOL_VERSION, p.SCHEMA_HASH))
            self._enable(now)

    def _enable(self, now: float) -> bool:
        self._last_enable = now
        return self._send(p.Enable())

    def _on_feedback(self, fb: p.Feedback, now: float) -> None:
        """Publish the encoder angles, stamped with the board's latch time on this node's clock."""
        self._last_feedback = now
        stamp, rebooted = self._board_clock.observe(fb.time_us, now)
        if rebooted:
            self._reboots += 1
            self.get_logger().warning("the board rebooted (its clock went back): handshaking again")
            self._send(p.Hello(p.PROTOCOL_VERSION, p.SCHEMA_HASH))
        self._pub_js.publish(joints_to_msg(np.asarray(fb.counts, dtype=float) * self.resolution,
                                           seconds_to_stamp(stamp)))
        if not self._want_active:
            self._send(p.Heartbeat(int(now * 1e6) & 0xFFFF_FFFF))

    def _on_hello_ack(self, ack: p.HelloAck) -> None:
        """The answer to the Hello after a reboot: check it as at configure, and enable the board if active."""
        link = self.link
        if link is None:
            return   # closed meanwhile (cleanup)
        try:
            link.accept(ack)
        except HandshakeError as err:
            self._disconnect(str(err))
            self._level = ERROR
            self.get_logger().error(self._message)
            self._next_attempt = now_seconds(self) + self._backoff
            return
        if self._active:
            self._enable(now_seconds(self))

    # --- services and diagnostics -------------------------------------------------------------------------
    def _estop(self, _request, response):
        response.success = self._send(p.EStop())
        response.message = "e-stop sent: latched until ~/estop_reset" if response.success else "no link to the board"
        return response

    def _estop_reset(self, _request, response):
        response.success = self._send(p.EStopReset()) and self._enable(now_seconds(self))
        response.message = "e-stop released, board enabled" if response.success else "no link to the board"
        return response

    def _publish_diagnostics(self) -> None:
        values = {"port": self.params.port, "baud": self.params.baud, "realtime": self._realtime,
                  "reconnects": self._reconnects,
                  "watchdog_trips": self._watchdog_trips,
                  "reboots": self._reboots,
                  "dropped_messages": self._dropped, "faults": f"{self._faults:#06x}"}
        level, message = self._level, self._message
        if self.link is not None:
            q = self.link.quality()
            values.update(frames_per_s=f"{q.frames_per_second:.0f}", crc_errors=q.crc_errors, frames_dropped=q.dropped,
                          sequence_gaps=q.sequence_gaps, rtt_median_ms=f"{q.rtt_median * 1e3:.2f}",
                          rtt_p99_ms=f"{q.rtt_p99 * 1e3:.2f}")
            if self._status is not None:
                values["board_state"] = ("disabled", "enabled", "estop")[min(self._status.state, 2)]
            if self._silent:
                level, message = ERROR, "board silent: no Feedback"
            elif self._faults & (p.FaultFlags.WATCHDOG | p.FaultFlags.ESTOP | p.FaultFlags.OVER_CURRENT):
                level, message = WARN, f"board faults {self._faults:#06x}"
            else:
                level, message = OK, "connected"
        self._pub_diag.publish(diagnostic_array(self, level, message, values))


def main(args: list[str] | None = None) -> None:
    run(BridgeNode, args)


COMPOSABLE = BridgeNode
