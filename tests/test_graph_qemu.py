"""The real hw graph (hexa launch hw: the bridge, the PIDs, the kinematics, the trajectory) on the firmware booted in
QEMU: an emulated Cortex-M3 (lm3s6965evb) running the C core, with its UART0 on a pty and six motors of eq. (24)
simulated behind its PWM and encoder interface (ports/qemu). QEMU runs without -icount: its virtual clock is the
host's, so the board's 200 Hz is 200 Hz of wall time, as a real board's.

The bridge handshakes and enables the board; Feedback arrives at the board's rate; the voltages it commands reach
the PWM pins (the image's semihosting hook); the graph holds home and tracks the helix; an e-stop latches; the killed
bridge trips the watchdog within 50 ms and a frame.
"""
from __future__ import annotations

import os
import signal

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from firmware_tools import build_images
from geometry_msgs.msg import PoseStamped
from graph_tools import HELIX, bridge_values, helix_error, hw_graph, start, tracking_error, wait_until
from hexa_firmware.qemu import QemuBoard
from sensor_msgs.msg import JointState

from hexa_cli.probe import Probe, call_trigger
from hexa_control.experiments.contact_graph import trajectory_start
from hexa_hw_emulators.board import BoardConfig, firmware_config
from hexa_msgs_py import names
from hexa_msgs_py.convert import stamp_to_seconds

pytestmark = [pytest.mark.slow, pytest.mark.graph]

CONFIG = firmware_config(BoardConfig(), False)   # the image's numbers (board.yaml)
PERIOD_US, WATCHDOG_US = CONFIG.period_us, CONFIG.watchdog_us


@pytest.fixture
def probe():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.JOINT_STATES: JointState,
                 names.DIAGNOSTICS: DiagnosticArray})
    yield obs
    obs.close()   # its executor thread alive at exit aborts the interpreter


def test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3(tmp_path, probe):
    image, _ = build_images()
    with QemuBoard(image, tmp_path / "tty", realtime=True) as board:   # the board's clock, not this host's load
        assert board.realtime_error is None, board.realtime_error
        launcher = start(hw_graph(tmp_path / "hw", board.link, hexa_trajectory=HELIX))
        try:
            # the handshake (version and schema checked by the bridge) and the Enable
            assert wait_until(lambda: (v := bridge_values(probe)) and v[-1].get("board_state") == "enabled", 40.0), (
                "\n".join(launcher.lines[-30:]))
            assert not any("refus" in line for line in launcher.lines), [l for l in launcher.lines if "refus" in l]
            rms, quarter = helix_error(probe)   # the helix: ~18 s
            # before it, the graph held home (the trajectory's first start_delay): from 1 s after its start on
            t0 = trajectory_start(probe, 1.0)
            home = tracking_error(probe.take(names.PLATE_POSE), probe.take(names.POSE_DESIRED), t0 + 1.0,
                                  t0 + HELIX["start_delay"])
            home_rms = float(np.sqrt(np.mean(home ** 2)))
            # measured 0.58-0.72 mm (3 runs): the FK of encoder counts, a count apart (one count of an arm is about
            # 0.75 mm of plate z, docs/control.md); judged at two counts
            assert len(home) > 100 and home_rms <= 1.5e-3, (len(home), home_rms)
            # Feedback at the board's rate: the joint states carry the board's latch times, 5 ms apart, mapped to the
            # host's clock by the bridge's estimate of the offset, whose corrections (a frame read faster than any
            # before) are slewed at 0.5 %, a step shortened by at most 25 us (hexa_hw_bridge.board_clock; taken at
            # once, they put 4872-4938 us steps here on a loaded host, 2026-12-24 and 25)
            # Every step is judged on the board's grid, a multiple of the period: a sample this probe lost to DDS
            # (a 10001 us step once in 1000 on a host at 22.6 ms, 2026-12-25) is no step of the board's clock. That
            # each Feedback reached the bridge is judged by its sequence gaps (none); this probe's share of them
            # (at least 99 %) below
            states = probe.take(names.JOINT_STATES)
            stamps = np.array([stamp_to_seconds(m.header.stamp) for _, m in states[-1000:]])
            steps_us = np.diff(stamps) * 1e6
            periods = np.maximum(np.rint(steps_us / PERIOD_US), 1.0)
            off_grid = steps_us - periods * PERIOD_US
            assert abs(np.median(steps_us) - PERIOD_US) <= 1.0 and np.all(np.abs(off_grid) <= 100.0), (
                np.unique(np.rint(steps_us)))
            assert len(stamps) >= 0.99 * (periods.sum() + 1), (len(stamps), periods.sum() + 1)
            rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
            link = bridge_values(probe)[-1]
            assert link["sequence_gaps"] == "0", link
            # the commanded voltages at the PWM pins: the helix drives every motor both ways
            moving = [s for s in board.pwm if s.enable == 1 and any(s.duty)]
            assert len(moving) > 20 and all(any(s.duty[m] and s.reverse[m] == r for s in moving)
                                            for m in range(6) for r in (0, 1)), board.lines[-5:]
            # an e-stop latches: the board's state, the pins off, until the reset
            assert call_trigger(probe, "/hexa_bridge/estop").success
            assert wait_until(lambda: bridge_values(probe)[-1].get("board_state") == "estop", 5.0)
            off = board.wait_pwm(lambda s: s.enable == 0 and not any(s.duty), 2.0, len(moving))
            assert off is not None, board.lines[-5:]
            assert call_trigger(probe, "/hexa_bridge/estop_reset").success
            assert wait_until(lambda: bridge_values(probe)[-1].get("board_state") == "enabled", 5.0)
            # the killed bridge: the board's watchdog, 50 ms after the last frame it took, seen within a period
            os.kill(launcher.processes["hexa_bridge"].pid, signal.SIGKILL)
            trip = board.wait_line(lambda line: line.startswith("watchdog"), 5.0)
        finally:
            launcher.stop()
    assert trip is not None, board.lines[-10:]
    t_trip, t_last = (int(w) for w in trip.split()[1:3])
    delay_us = (t_trip - t_last) & 0xFFFF_FFFF
    assert WATCHDOG_US < delay_us <= WATCHDOG_US + PERIOD_US, trip
    print(f"QEMU board: home held within {1e3 * home_rms:.3f} mm RMS, helix RMS {1e3 * rms:.3f} mm (median quarter "
          f"{1e3 * quarter:.3f} mm), Feedback "
          f"{rate:.1f} a second, link {link}; watchdog tripped {delay_us / 1e3:.1f} ms after the last frame")
    # measured (AMD EPYC 2-core VM, 2026-12-24, QEMU at SCHED_FIFO): the median quarter 0.40-0.50 mm (4 runs), the
    # motor-model emulator's in processes 0.41 mm (make bench, bench_firmware.py); at normal priority QEMU lost SysTick
    # interrupts under the graph's load and measured 2.2 mm (hexa_firmware.qemu.QemuBoard). Judged at 1 mm: a stall of
    # the slower CI host's graph, not the board, is what moves it
    assert quarter <= 1e-3, (rms, quarter)
    assert 195.0 <= rate <= 205.0, rate   # measured 200.0
