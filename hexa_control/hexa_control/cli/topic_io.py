"""The robot through its topics, as a :class:`~.sysid.MotorIO`: commands on /motor_<i>/command, measurements from
/joint_states. What ``hexa sysid --source ros`` sweeps: the simulated plant node or, through the bridge, the real
robot; the motor PID nodes must not run meanwhile (they command the same topics).

It also logs every state and every /hexa_plant/applied_voltage message (the voltage the plant held over the period
that ends at its stamp) or, through the bridge, every /hexa_bridge/applied_voltage message (a Command frame the
board applied, stamped at its arrival there), so :meth:`TopicMotorIO.applied_sweep` can give the fit what the motor
really got: on a loaded machine this process is sometimes late, and then the plant holds a command longer than this
process thinks, or applies 0 V after its command timeout, and a fit of the commanded log comes out with a and c too
low (docs/control.md, Identification).
"""
from __future__ import annotations

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState

from hexa_cli._ros import RosSession
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import MessageError, command_to_msg, msg_to_joints, stamp_to_seconds

from ..sysid import Sweep

__all__ = ["TopicMotorIO", "BRIDGE_NODE"]

BRIDGE_NODE = "/hexa_bridge"   # its /diagnostics status name


class TopicMotorIO:
    """``read()`` waits (up to ``timeout`` [s]) for a /joint_states message newer than the last one read and gives
    its stamp [s] and positions [rad]; ``apply()`` publishes the six commands [V]. ``period`` [s] is the states'
    nominal period. A state stream that stops raises TimeoutError, naming the topic.
    """

    def __init__(self, session: RosSession, period: float = 0.005, timeout: float = 1.0) -> None:
        self.session, self.period, self.timeout = session, period, timeout
        self._latest: tuple[float, np.ndarray] | None = None
        self._read_stamp = -np.inf
        self.states: dict[float, np.ndarray] = {}   # stamp [s] -> positions [rad]
        self.applied: dict[float, np.ndarray] = {}  # stamp [s] -> voltages held over the period ending then [V]
        self.arrived: dict[float, np.ndarray] = {}  # stamp [s] -> voltages the board applied from then on [V]
        self._span = []                             # stamps read since begin()
        node = session.node
        self._pubs = [node.create_publisher(JointState, names.motor_command(i + 1), qos.COMMAND_QOS) for i in range(6)]
        # deep queues: when this process is late, the log must still get every message
        deep = QoSProfile(history=qos.STATE_QOS.history, depth=1000, reliability=qos.STATE_QOS.reliability,
                          durability=qos.STATE_QOS.durability)
        node.create_subscription(JointState, names.JOINT_STATES, self._on_state, deep)
        node.create_subscription(JointState, names.APPLIED_VOLTAGE, lambda m: self._on_voltage(self.applied, m), deep)
        node.create_subscription(JointState, names.BRIDGE_VOLTAGE, lambda m: self._on_voltage(self.arrived, m),
                                 deep)
        node.create_subscription(DiagnosticArray, names.DIAGNOSTICS, self._on_diagnostics, qos.DIAGNOSTICS_QOS)
        self.watchdog_trips = 0   # the bridge's count (its /diagnostics, 1 Hz): a trip means the motors were off

    def _on_state(self, msg: JointState) -> None:
        try:
            position, _ = msg_to_joints(msg)
        except MessageError:
            return
        self._latest = (stamp_to_seconds(msg.header.stamp), np.asarray(position, dtype=float))
        self.states[self._latest[0]] = self._latest[1]

    @staticmethod
    def _on_voltage(log: dict, msg: JointState) -> None:
        if len(msg.effort) == 6 and np.all(np.isfinite(msg.effort)):
            log[stamp_to_seconds(msg.header.stamp)] = np.asarray(msg.effort, dtype=float)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == BRIDGE_NODE:
                trips = next((v.value for v in status.values if v.key == "watchdog_trips"), "0")
                self.watchdog_trips = int(trips) if trips.isdigit() else self.watchdog_trips

    def wait_ready(self, timeout: float = 10.0) -> None:
        """Wait until the plant (or the bridge) listens to all six commands and a state arrived; else raise."""
        ok = self.session.spin_until(lambda: self._latest is not None
                                     and all(p.get_subscription_count() > 0 for p in self._pubs), timeout)
        if not ok:
            raise TimeoutError(f"within {timeout} s no {names.JOINT_STATES} arrived or no one subscribed to the "
                               f"motor commands: is the plant (or the bridge) running?")

    def read(self) -> tuple[float, np.ndarray]:
        fresh = self.session.spin_until(lambda: self._latest is not None and self._latest[0] > self._read_stamp,
                                        self.timeout)
        if not fresh:
            raise TimeoutError(f"no new {names.JOINT_STATES} within {self.timeout} s: is the plant (or the bridge) "
                               f"running?")
        self._read_stamp = self._latest[0]
        self._span.append(self._read_stamp)
        return self._latest

    def begin(self) -> None:
        """Start a new log (call before each sweep)."""
        self.states.clear()
        self.applied.clear()
        self.arrived = dict(sorted(self.arrived.items())[-1:])   # the frame in effect when the sweep starts
        self._span: list[float] = []

    def applied_sweep(self, motor: int) -> Sweep | None:
        """The sweep of ``motor`` (0-based) since :meth:`begin`, rebuilt from the logs: every state from the first to
        the last one read, each with the voltage applied from it to the next: the plant's applied message stamped at
        the next state or, through the bridge, the time average over that period of the frames the board applied,
        each in effect from its arrival (its stamp). The states before the first frame logged are dropped. None
        when neither log covers the sweep.
        """
        if len(self._span) < 2:
            return None
        stamps = np.array(sorted(t for t in self.states if self._span[0] <= t <= self._span[-1]))
        if len(stamps) >= 2 and all(t in self.applied for t in stamps[1:]):
            voltage = np.array([self.applied[t][motor] for t in stamps[1:]])
        elif self.arrived:
            arrived = sorted(self.arrived.items())
            stamps = stamps[stamps >= arrived[0][0]]   # from the first frame logged on
            if len(stamps) < 2:
                return None
            t_arrived = np.array([t for t, _ in arrived])
            v_arrived = np.array([v[motor] for _, v in arrived])
            voltage = np.array([_mean_held(t_arrived, v_arrived, a, b) for a, b in zip(stamps[:-1], stamps[1:],
                                                                                          strict=True)])
        else:
            return None
        return Sweep(motor=motor, time=stamps[:-1] - stamps[0], voltage=voltage,
                     angle=np.array([self.states[t][motor] for t in stamps[:-1]]))

    def apply(self, voltage: np.ndarray) -> None:
        stamp = self.session.node.get_clock().now().to_msg()
        for pub, joint, v in zip(self._pubs, names.JOINT_NAMES, np.asarray(voltage, dtype=float), strict=True):
            pub.publish(command_to_msg(joint, float(v), stamp))


def _mean_held(t: np.ndarray, v: np.ndarray, a: float, b: float) -> float:
    """The time average over [a, b) of the piecewise-constant signal that is v[k] from t[k] on (t sorted, t[0] <= a)."""
    inside = (t > a) & (t < b)
    edges = np.concatenate([[a], t[inside], [b]])
    values = np.concatenate([[v[np.searchsorted(t, a, side="right") - 1]], v[inside]])
    return float(np.sum(values * np.diff(edges)) / (b - a))
