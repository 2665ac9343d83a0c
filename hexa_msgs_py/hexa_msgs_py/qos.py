"""QoS profiles of the Hexa topics.

Control and state topics are reliable, volatile, keep-last: a lost sample costs a control period, and
reliable delivery lets a recorder or replay see every message.
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ["SAMPLE_QOS", "STATE_QOS", "LOOP_INPUT_QOS", "COMMAND_QOS", "DIAGNOSTICS_QOS", "CLOCK_QOS",
           "LOCKSTEP_CLOCK_QOS", "LATCHED_QOS"]

STATE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
# A wall-clock control loop's inputs (the motor PIDs' measurement and reference): the newest sample only. A loop that
# fell behind then acts on the latest measurement, not on a queue of stale ones: with STATE_QOS's 10, the hw graph's
# six PIDs in one process, starved while the graph's other nodes started, ran a full queue (50 ms at 200 Hz) behind
# the board and the hold at start oscillated into a following-error trip (0.65-0.9 rad, 4 of 7 runs of
# test_graph_following_error). In lockstep every tick is answered: STATE_QOS there.
LOOP_INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                            durability=DurabilityPolicy.VOLATILE)
COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
DIAGNOSTICS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE)
# a viewer's reader of state topics (hexa_msgs_py.node.LatestSamples): the newest sample only, best effort (it
# matches the reliable publishers and never makes them resend)
SAMPLE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                        durability=DurabilityPolicy.VOLATILE)
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)
# In lockstep /clock is offered reliable (every tick matters to a node that answers ticks; a reliable offer also
# serves rclpy's own best-effort /clock subscription of use_sim_time)
LOCKSTEP_CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                durability=DurabilityPolicy.VOLATILE)
# A state published on change only (names.MOTORS_ENABLED): the last value is kept for a subscriber that joins later
LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
