"""The robot through its topics, as a :class:`~.sysid.MotorIO`: commands on /motor_<i>/command, measurements from
/joint_states. What ``hexa sysid --source ros`` sweeps: the simulated plant node or, through the bridge, the real
robot; the motor PID nodes must not run meanwhile (they command the same topics).

It also logs every state and every /hexa_plant/applied_voltage message (the voltage the plant held over the period
that ends at its stamp), so :meth:`TopicMotorIO.applied_sweep` can give the fit what the motor really got: on a
loaded machine this process is sometimes late, and then the plant holds a command longer than this process thinks,
or applies 0 V after its command timeout (measured on this VM: a and c 20-48 % low from the commanded log).
"""
from __future__ import annotations

import numpy as np
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState

from hexa_msgs_py import names, qos
from hexa_msgs_py.cli._ros import RosSession
from hexa_msgs_py.convert import MessageError, command_to_msg, msg_to_joints, stamp_to_seconds

from ..sysid import Sweep

__all__ = ["TopicMotorIO"]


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
        self._span = []                             # stamps read since begin()
        node = session.node
        self._pubs = [node.create_publisher(JointState, names.motor_command(i + 1), qos.COMMAND_QOS) for i in range(6)]
        # deep queues: when this process is late, the log must still get every message
        deep = QoSProfile(history=qos.STATE_QOS.history, depth=1000, reliability=qos.STATE_QOS.reliability,
                          durability=qos.STATE_QOS.durability)
        node.create_subscription(JointState, names.JOINT_STATES, self._on_state, deep)
        node.create_subscription(JointState, names.APPLIED_VOLTAGE, self._on_applied, deep)

    def _on_state(self, msg: JointState) -> None:
        try:
            position, _ = msg_to_joints(msg)
        except MessageError:
            return
        self._latest = (stamp_to_seconds(msg.header.stamp), np.asarray(position, dtype=float))
        self.states[self._latest[0]] = self._latest[1]

    def _on_applied(self, msg: JointState) -> None:
        if len(msg.effort) == 6 and np.all(np.isfinite(msg.effort)):
            self.applied[stamp_to_seconds(msg.header.stamp)] = np.asarray(msg.effort, dtype=float)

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
        self._span: list[float] = []

    def applied_sweep(self, motor: int) -> Sweep | None:
        """The sweep of ``motor`` (0-based) since :meth:`begin`, rebuilt from the logs: every state from the first to
        the last one read, each with the voltage applied from it to the next (the applied message stamped at the
        next state); None when some state has no applied voltage (a bridge without that topic).
        """
        if len(self._span) < 2:
            return None
        stamps = np.array(sorted(t for t in self.states if self._span[0] <= t <= self._span[-1]))
        if len(stamps) < 2 or not all(t in self.applied for t in stamps[1:]):
            return None
        return Sweep(motor=motor, time=stamps[:-1] - stamps[0],
                     voltage=np.array([self.applied[t][motor] for t in stamps[1:]]),
                     angle=np.array([self.states[t][motor] for t in stamps[:-1]]))

    def apply(self, voltage: np.ndarray) -> None:
        stamp = self.session.node.get_clock().now().to_msg()
        for pub, joint, v in zip(self._pubs, names.JOINT_NAMES, np.asarray(voltage, dtype=float), strict=True):
            pub.publish(command_to_msg(joint, float(v), stamp))
