"""The hw graph (hexa launch hw) on the board emulator's pseudo-terminal, over real DDS and a real tty (issue:
serial bridge): the faults. (The closed-loop helix against the motor-model plant is not yet within its 2x: see
README "Serial bridge".)
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import start, wait_until
from sensor_msgs.msg import JointState

from hexa_msgs_py import names
from hexa_msgs_py.graph import load_graph, override
from hexa_msgs_py.probe import Probe, call_trigger

pytestmark = [pytest.mark.slow, pytest.mark.graph]

SIM_PARAMS = yaml.safe_load(load_graph("sim").params_file.read_text())
GAINS = {f"motor_{i}_pid": SIM_PARAMS[f"motor_{i}_pid"]["ros__parameters"] for i in range(1, 7)}


class EmulatorProcess:
    """hexa_board_emulator on ``link``; its stdout lines, as (monotonic receive time, text)."""

    def __init__(self, link: Path, *args: str) -> None:
        self.link = link
        self.proc = subprocess.Popen([sys.executable, "-m", "hexa_hw_bridge.emulator", "--link", str(link), *args],
                                     stdout=subprocess.PIPE, text=True)
        self.lines: list[tuple[float, str]] = []
        threading.Thread(target=self._read, daemon=True).start()
        if wait_until(link.exists, 20.0) is None:
            self.stop()
            raise AssertionError("the emulator did not publish its tty")

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append((time.monotonic(), line.strip()))

    def signal(self, sig: int) -> float:
        t = time.monotonic()
        os.kill(self.proc.pid, sig)
        return t

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            self.proc.wait(timeout=10)


@pytest.fixture
def probe():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.JOINT_STATES: JointState,
                 names.DIAGNOSTICS: DiagnosticArray})
    yield obs
    obs.close()


def hw_graph(directory: Path, link: Path, **parameters):
    directory.mkdir(parents=True, exist_ok=True)
    return override(load_graph("hw", {"port": str(link)}), directory, {**GAINS, **parameters})


@pytest.fixture
def emulators():
    """Start emulators with ``emulators(link, *args)``; all are stopped after the test."""
    started: list[EmulatorProcess] = []

    def make(link: Path, *args: str) -> EmulatorProcess:
        started.append(EmulatorProcess(link, *args))
        return started[-1]

    yield make
    for emulator in started:
        emulator.stop()


def silent_reports(launcher, since: float) -> list[str]:
    """The bridge's "board silent" log lines stamped (ROS time = wall clock here) after ``since``."""
    out = []
    for line in launcher.lines:
        if "board silent" in line:
            stamp = float(re.search(r"\[(\d+\.\d+)\]", line).group(1))
            if stamp >= since:
                out.append(line)
    return out


def bridge_values(probe: Probe) -> list[dict]:
    return [{v.key: v.value for v in s.values} | {"message": s.message, "level": s.level}
            for _, d in probe.take(names.DIAGNOSTICS) for s in d.status if s.name == "/hexa_bridge"]


def test_faults_on_the_emulator(tmp_path, probe, emulators):
    """E-stop latches until reset; a frozen board is reported within 3 frames; unplugged and replugged, the bridge
    reconnects and the joint states resume; a killed bridge: the board's watchdog switches the motors off.
    """
    emulator = emulators(tmp_path / "tty", "--freeze-seconds", "1.0", "--unplug-seconds", "1.0")
    graph = hw_graph(tmp_path / "hw", emulator.link)
    launcher = start(graph)
    try:
        assert probe.wait_for(names.JOINT_STATES, 100, timeout=40), "\n".join(launcher.lines[-30:])
        # e-stop
        assert call_trigger(probe, "/hexa_bridge/estop").success
        assert wait_until(lambda: any(v.get("board_state") == "estop" for v in bridge_values(probe)), 5.0)
        assert call_trigger(probe, "/hexa_bridge/estop_reset").success
        assert wait_until(lambda: bridge_values(probe)[-1].get("board_state") == "enabled", 5.0)
        # freeze: the bridge's log says so within 3 frames (15 ms at 200 Hz) plus its polling and this VM's
        # scheduling (a stall of the bridge alone also reads as a silent board: only reports after the freeze count)
        t_freeze = time.time()
        emulator.signal(signal.SIGUSR1)
        assert wait_until(lambda: silent_reports(launcher, t_freeze), 5.0)
        gap_ms = float(silent_reports(launcher, t_freeze)[0].split("no Feedback for ")[1].split(" ms")[0])
        assert gap_ms <= 3 * 5.0 + 20.0, silent_reports(launcher, t_freeze)
        time.sleep(1.5)   # the board thaws after 1 s
        # unplug and replug
        probe.clear()
        emulator.signal(signal.SIGHUP)
        assert wait_until(lambda: any("port lost" in line for line in launcher.lines), 5.0)
        probe.clear()
        assert probe.wait_for(names.JOINT_STATES, 50, timeout=15), "the bridge did not reconnect"
        assert wait_until(lambda: int(bridge_values(probe)[-1].get("reconnects", 0)) >= 1 if bridge_values(probe)
                          else False, 5.0)
        # kill the bridge: the board's watchdog
        bridge_pid = launcher.processes["hexa_bridge"].pid
        n_trips = len([line for _, line in emulator.lines if line.startswith("watchdog")])
        os.kill(bridge_pid, signal.SIGKILL)
        assert wait_until(lambda: len([line for _, line in emulator.lines if line.startswith("watchdog")]) > n_trips,
                          5.0)
    finally:
        launcher.stop()
    trip = [line for _, line in emulator.lines if line.startswith("watchdog")][-1]
    delay_ms = float(trip.split(", ")[1].split(" ms")[0])
    assert delay_ms <= 50.0 + 5.0, trip   # the 50 ms watchdog plus the emulator's loop
    print(f"frozen board reported after {gap_ms:.1f} ms; killed bridge: {trip}")
