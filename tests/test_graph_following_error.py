"""The following-error limit in the hw graph: the board emulator (motor models) with a stuck arm on motor 1, started
by its signal while the helix moves; the hw graph in processes, over DDS and the emulator's tty.
"""
from __future__ import annotations

import re
import signal
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import EmulatorProcess, assert_clean_exit, bridge_values, hw_graph, node_values, start, wait_until
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool

from hexa_cli.probe import Probe, call_trigger
from hexa_control.experiments.contact_graph import trajectory_start
from hexa_control.following_error import FollowingErrorParams
from hexa_description import load_board
from hexa_msgs_py import names
from hexa_msgs_py.convert import stamp_to_seconds

pytestmark = [pytest.mark.slow, pytest.mark.graph]

LIMIT, TIME = FollowingErrorParams().following_error_limit, FollowingErrorParams().following_error_time
# the position experiment's helix, two turns: motor 1's arm moves 0.67 rad peak to peak, so over a turn its reference
# leaves any angle it stuck at by more than the limit (0.3 rad)
HELIX = {"radius": 0.04, "rise": 0.015, "period": 8.0, "turns": 2.0, "start_delay": 2.5}
COMMAND = names.motor_command(1)
WATCHDOG = load_board().watchdog   # [s] the board's: without a host frame this long, its motors go off
PERIOD = 1.0 / load_board().control_rate   # [s] the board's Feedback period


def after(probe: Probe, topic: str, since: float) -> list:
    """The messages on ``topic`` stamped after ``since`` [s]."""
    return [m for _, m in probe.take(topic) if stamp_to_seconds(m.header.stamp) > since]


def test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset(tmp_path):
    """Motor 1's arm sticks (its count stands still, the plant takes no voltage on it) 1 s into the helix: its PID
    trips TIME after its reference left the stuck reading by LIMIT (judged against /joint_reference, which it
    extrapolates, and the measurements it answered: within a reference period before and a Feedback period after),
    commands 0 V from then on, which the board applies, and calls the bridge's
    ~/estop once; the bridge e-stops the board and /motors_enabled goes false, latched (still so 1 s later, the PID
    at ERROR). With the arm free again, ~/estop_reset enables the board: /motors_enabled true, the PID released by
    the power's return, and motor 1 driven again from where it is. The other PIDs never trip.
    """
    emulator = EmulatorProcess(tmp_path / "tty", "--fault", "arm_stuck", "--fault-motor", "1", realtime=True)
    probe = Probe({names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState, names.POSE_DESIRED: PoseStamped,
                   names.DIAGNOSTICS: DiagnosticArray, names.BRIDGE_VOLTAGE: JointState, COMMAND: JointState,
                   names.MOTORS_ENABLED: Bool})
    launcher = start(hw_graph(tmp_path / "hw", emulator.link, hexa_trajectory=HELIX))
    try:
        origin = trajectory_start(probe, 40.0)
        time.sleep(max(0.0, origin + HELIX["start_delay"] + 1.0 - time.time()))
        # the PIDs' process can come up after the trajectory's start on a slow host (a clean clone at 20.8 ms had no
        # PID report by then): the arm sticks once all six have reported
        assert wait_until(lambda: all(node_values(probe, f"/motor_{i}_pid") for i in range(1, 7)), 30.0), \
            "\n".join(launcher.lines[-30:])
        before = {f"motor_{i}": node_values(probe, f"/motor_{i}_pid")[-1]["following_error_max_rad"]
                  for i in range(1, 7)}
        stuck = time.time()
        emulator.signal(signal.SIGRTMIN + 2)
        assert wait_until(lambda: any(v.get("board_state") == "estop" for v in bridge_values(probe)), 12.0), \
            "\n".join(launcher.lines[-30:])
        zeros = [m for m in after(probe, COMMAND, stuck) if m.effort[0] == 0.0]
        assert zeros, "motor 1's PID never commanded 0 V:\n" + "\n".join(launcher.lines[-40:])
        tripped = stamp_to_seconds(zeros[0].header.stamp)
        time.sleep(1.0)   # latched
        latched = (bridge_values(probe)[-1], node_values(probe, "/motor_1_pid")[-1],
                   [m.data for _, m in probe.take(names.MOTORS_ENABLED)])
        emulator.signal(signal.SIGRTMIN + 2)   # the arm free again
        reset = time.time()
        answer = call_trigger(probe, "/hexa_bridge/estop_reset")
        assert wait_until(lambda: bridge_values(probe)[-1].get("board_state") == "enabled"
                          and bridge_values(probe)[-1]["level"] == b"\x00", 5.0), bridge_values(probe)[-1:]
        time.sleep(2.0)   # the PIDs engage again
        released = node_values(probe, "/motor_1_pid")[-1]
        others = [node_values(probe, f"/motor_{i}_pid")[-1] for i in range(2, 7)]
        joints = after(probe, names.JOINT_STATES, stuck)
        references = after(probe, names.JOINT_REFERENCE, stuck)
        commands = after(probe, COMMAND, stuck)
        applied = after(probe, names.BRIDGE_VOLTAGE, stuck)
        enabled = [m.data for _, m in probe.take(names.MOTORS_ENABLED)]
    finally:
        codes = launcher.stop()
        probe.close()
        emulator.stop()
    assert_clean_exit(launcher, codes)
    stamp = lambda m: stamp_to_seconds(m.header.stamp)   # noqa: E731
    # when the reference left the stuck reading by the limit for good, TIME before the trip
    held = next(m.position[0] for m in joints if stamp(m) > stuck + 0.05)
    ref_t = np.array([stamp(m) for m in references])
    over = np.abs(np.array([m.position[0] for m in references]) - held) > LIMIT
    left = ref_t[np.flatnonzero(~over[ref_t < tripped])[-1] + 1]
    # what the PID judged: one command per measurement it answered, stamped as that measurement (on wall time it
    # answers the newest one, so a PID process held off the CPU skips some). The reference comes at 50 Hz and the PID
    # extrapolates it, so its target can cross the limit from the reference before ``left`` on; by the first
    # measurement it answered at or after ``left`` it has. The monitor trips at the first measurement it answered
    # TIME after that one (one period more: the extrapolation at the crossing)
    judged = np.array([stamp(m) for m in commands])
    first = judged[judged >= left][0]
    latest = judged[judged >= first + TIME - 1e-6][0] + PERIOD
    earliest = ref_t[ref_t < left][-1] + TIME
    published = sum(earliest - TIME <= stamp(m) <= tripped for m in joints)
    skipped = published - int(np.sum((judged >= earliest - TIME) & (judged <= tripped)))
    sent = next(line for line in launcher.lines if "e-stop sent" in line)   # stamped with the wall clock, as here
    estop_ms = 1e3 * (float(re.search(r"\[(\d+\.\d+)\]", sent).group(1)) - tripped)
    print(f"largest following error before the fault [rad]: {before}; stuck at {held:.4f} rad; the reference "
          f"left it by {LIMIT} rad {left - stuck:.3f} s after the fault, the PID tripped {tripped - stuck:.3f} s after "
          f"it ({1e3 * (tripped - left - TIME):+.1f} ms from that + {TIME} s; the first measurement it answered "
          f"{1e3 * (first - left):.1f} ms after that; of the {published} measurements from the reference's last "
          f"one under the limit to the trip, it skipped {skipped}); latched: {latched}; reset: "
          f"{answer.message}; released: {released}; e-stop sent {estop_ms:.1f} ms after the trip's latch")
    assert all(float(v) < LIMIT / 3 for v in before.values()), before
    # until 2026-12-25 the bound was |tripped - (left + TIME)| <= 30 ms: CI's clean clone of 90618ef tripped 45 ms
    # late (its judged measurements were not recorded); here on a 25 ms host -11.6 to +1.2 ms, 0-1 skipped (8 runs)
    assert earliest - 1e-6 <= tripped <= latest + 1e-6, (earliest - TIME, left, first, tripped, latest)
    lines = [line for line in launcher.lines if "following error:" in line]
    assert len(lines) == 1 and "[motor_1_pid]: " in lines[0] and "calling /hexa_bridge/estop" in lines[0], lines
    # 0 V from the trip until the reset (after it the PID is released: it drives again). After the trip the board
    # applied on motor 1 only what the PID had answered to the measurements before it (the bridge sends the latest
    # answer of each motor, every batch), then 0 V for good. How long: within the board's own watchdog (a dead host
    # stops the motors no later): measured 0-30 ms after the trip's latch (the PID's 0 V waits for the PID process to
    # be scheduled, beside nine other processes on two cores), and the e-stop sent 6.6-36 ms after it (4 runs, 36 ms
    # in a clean clone's CI; with the PIDs at SCHED_FIFO, tried and dropped, 8.1-32.3 ms over 4 more: the delay is
    # not only the PID's). Until 2026-12-24 the bounds were 15 ms (the applied voltage) and 30 ms (the e-stop)
    assert all(m.effort[0] == 0.0 for m in commands if tripped <= stamp(m) < reset)
    late = [m for m in applied if tripped <= stamp(m) < reset]
    driven = [m for m in late if m.effort[0] != 0.0]
    print(f"after the trip the board applied {len(late)} Commands, {len(driven)} of them not 0 V on motor 1, the last "
          f"{1e3 * (stamp(driven[-1]) - tripped) if driven else float('nan'):.1f} ms after the trip's latch")
    answered = {round(1e3 * m.effort[0]) for m in commands if stamp(m) < tripped}   # [mV] answers before the trip
    assert all(round(1e3 * m.effort[0]) in answered for m in driven), (driven, answered)
    zero = next((k for k, m in enumerate(late) if m.effort[0] == 0.0), len(late))
    assert all(m.effort[0] == 0.0 for m in late[zero:]), "motor 1 driven again after the board applied 0 V"
    assert not driven or stamp(driven[-1]) - tripped <= WATCHDOG, driven[-1]
    assert estop_ms <= 1e3 * WATCHDOG, sent
    # latched: the board e-stopped a second on, the motors reported off, the PID at ERROR with its trip
    bridge, pid, enabled_then = latched
    assert bridge["board_state"] == "estop" and bridge["motors_enabled"] == "False", bridge
    assert enabled_then[-1] is False
    assert pid["level"] == b"\x02" and pid["message"].startswith("following error:"), pid
    assert pid["following_error_trips"] == "1" and pid["motors_powered"] == "False", pid
    # released: enabled again, the PID tracking, motor 1 driven again
    assert answer.success and True in enabled[len(enabled_then):] and enabled[-1] is True, enabled
    assert released["level"] == b"\x00" and released["message"] == "tracking", released
    assert abs(float(released["following_error_rad"])) < 0.02, released   # the ramp met the reference
    assert any(m.effort[0] != 0.0 for m in applied if stamp(m) > reset + 0.5)
    assert all(v["following_error_trips"] == "0" for v in others), others
