"""Helpers of the node-graph integration tests (and benchmarks): the sim graph and the hw graph on the board emulator
with test parameters, and measurements.
"""
from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import numpy as np

from hexa_cli.graph import Graph, load_graph, override
from hexa_cli.launch import Launcher
from hexa_cli.probe import Probe
from hexa_control.experiments.contact_graph import trajectory_start
from hexa_control.experiments.report import joint_series as joints
from hexa_control.experiments.report import pose_series as poses
from hexa_control.experiments.report import resample
from hexa_hw_emulators.emulator_process import EmulatorProcess, FtConnection, ft_connection
from hexa_hw_emulators.emulator_process import hw_graph as emulated_hw_graph
from hexa_msgs_py import names
from hexa_msgs_py.convert import stamp_to_seconds
from hexa_msgs_py.node import TEARDOWN_EXIT, TEARDOWN_STALL
from hexa_msgs_py.ports import free_port

__all__ = ["sim_graph", "hw_graph", "EmulatorProcess", "FtConnection", "ft_connection", "node_values", "bridge_values",
           "kill_and_wait_for_zero_volts", "start",
           "assert_clean_exit", "last_stamp", "poses", "joints", "tracking_error", "cpu_seconds",
           "wait_until", "wait_in_graph_time", "free_port", "HELIX", "WINDOW", "PERIOD", "helix_rms", "helix_error"]


def sim_graph(tmp_path: Path, drop=(), backend: str = "motor_model", clock: str = "wall", panel: bool = False,
              foxglove: bool = False, pid_processes: bool = False, real_time_factor: float | None = None,
              **parameters) -> Graph:
    """The shipped sim graph on ``backend`` and ``clock`` with ``parameters`` ({node: {name: value}}) on top of its
    params file; without the operator panel unless ``panel`` (its port is one per machine, and the control tests
    measure the graph without it), with the Foxglove node if ``foxglove``; each PID in a process of its own if
    ``pid_processes`` (to kill one), else the six in the graph's container; lockstep at most ``real_time_factor``
    times real time (0: as fast as it answers; None: the graph's default). (A graph argument: the plant's entry
    passes it as -p, which a params file's value does not override.)

    The node-graph tests run on the motor model (fast, no contact); tests/test_graph_pybullet.py on PyBullet.
    """
    graph = load_graph("sim", {"backend": backend, "clock": clock, "panel": str(panel).lower(),
                               "foxglove": str(foxglove).lower(), **(PID_PROCESSES if pid_processes else {}),
                               **({} if real_time_factor is None else {"real_time_factor": str(real_time_factor)})})
    return override(graph, tmp_path, parameters, drop)


def hw_graph(directory: Path, link: Path, drop: tuple[str, ...] = (), panel: bool = False,
             ft: FtConnection | None = None, pid_processes: bool = False, **parameters) -> Graph:
    """The shipped hw graph on the emulator's tty ``link`` and its F/T sensor on ``ft`` (none: the motor models have
    none), with ``parameters`` on top, without ``drop``; the panel and the PIDs' processes as in :func:`sim_graph`.
    """
    return emulated_hw_graph(directory, link, ft or ft_connection("none", directory), parameters, panel, drop,
                             PID_PROCESSES if pid_processes else None)


PID_PROCESSES = {"pid_container": ""}   # the graphs' argument that runs each PID in a process of its own


PERIOD = 0.005   # the board's control period at 200 Hz [s]
HELIX = {"turns": 1.75, "rise": 0.006, "start_delay": 2.5, "period": 8.0}   # 14 s of motion
WINDOW = (1.0, 13.0)   # [s] of the motion judged: the longer, the less one stall of the host weighs


def helix_rms(launcher, probe: Probe) -> tuple[float, float]:
    """:func:`helix_error` of the running ``launcher``'s graph, which is then stopped (each node cleanly)."""
    try:
        rms = helix_error(probe)
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)
    return rms


def helix_error(probe: Probe) -> tuple[float, float]:
    """RMS plate error [m] (FK of the encoders against x_d) over WINDOW of the helix's motion, and the median of
    its four 3 s quarters' RMS (waits for the trajectory to start and for the window to pass).
    """
    t0 = trajectory_start(probe, 40.0) + HELIX["start_delay"]   # (``probe`` records /diagnostics too)
    time.sleep(max(0.0, t0 + WINDOW[1] + 0.5 - time.time()))
    desired = probe.take(names.POSE_DESIRED)
    actual = probe.take(names.PLATE_POSE)
    err = tracking_error(actual, desired, t0 + WINDOW[0], t0 + WINDOW[1])
    edges = np.linspace(t0 + WINDOW[0], t0 + WINDOW[1], 5)
    quarters = [tracking_error(actual, desired, a, b) for a, b in zip(edges, edges[1:], strict=False)]
    assert len(err) > 0.5 * (WINDOW[1] - WINDOW[0]) / PERIOD, len(err)   # FK at >= 100 Hz received
    # a quarter without a plate pose is a stall of 3 s or more (seen once, with the 2 cores loaded beside the test:
    # the bridge's watchdog tripped 39 times); said as such rather than compared as NaN
    assert all(len(q) for q in quarters), f"no plate pose in a quarter of the window: {[len(q) for q in quarters]}"
    return float(np.sqrt(np.mean(err ** 2))), float(np.median([np.sqrt(np.mean(q ** 2)) for q in quarters]))


def kill_and_wait_for_zero_volts(launcher, probe: Probe, topic: str, node: str, k: int,
                                 settle: float = 0.3) -> tuple[float, int]:
    """SIGKILL PID ``node`` once ``topic`` (JointState, effort = voltages [V]) drives motor ``k``; asserts that motor
    ``k`` then goes to 0 V and stays there over ``settle`` s while the others are driven in half of the messages at
    least (a stall of the host over the timeout cuts them all); returns when motor ``k`` got 0 V, the stamp of the
    first message at 0 V after the kill less the kill's time [s] (a stall of the publisher delays it and counts), and
    how many messages drove it between (the plant's simulated ticks: a plant stall longer than its MAX_CATCH_UP
    pauses its world, and drives nothing).
    """
    voltages = lambda: probe.take(topic)   # noqa: E731
    assert wait_until(lambda: voltages() and voltages()[-1][1].effort[k] != 0.0, 5.0) is not None, \
        f"motor {k + 1} was never driven"
    os.kill(launcher.processes[node].pid, signal.SIGKILL)
    killed = time.time()
    stamp = lambda m: m.header.stamp.sec + m.header.stamp.nanosec * 1e-9   # noqa: E731
    after = lambda: [m for _, m in voltages() if stamp(m) > killed]   # noqa: E731
    assert wait_until(lambda: any(m.effort[k] == 0.0 for m in after()), 5.0) is not None, f"motor {k + 1} never 0 V"
    zero = next(stamp(m) for m in after() if m.effort[k] == 0.0)
    driven = [stamp(m) for m in after() if stamp(m) < zero]
    print(f"{node} killed: motor {k + 1} driven until {((driven or [killed])[-1] - killed) * 1e3:.1f} ms after, "
          f"0 V from {(zero - killed) * 1e3:.1f} ms ({len(driven)} messages between, the largest stamp gap "
          f"{np.diff([killed, *driven, zero]).max() * 1e3:.1f} ms)")
    time.sleep(settle)
    since = [m.effort for m in after() if stamp(m) >= zero]
    assert all(e[k] == 0.0 for e in since), f"motor {k + 1} stays at 0 V"
    others = np.mean([any(v != 0.0 for i, v in enumerate(e) if i != k) for e in since])
    assert others >= 0.5, f"the other motors were driven in only {others:.0%} of the messages"
    return zero - killed, len(driven)


def node_values(probe: Probe, node: str, since: float = 0.0) -> list[dict]:
    """A node's /diagnostics key/values (and message, level), received after ``since`` [s, monotonic], oldest first."""
    return [{v.key: v.value for v in s.values} | {"message": s.message, "level": s.level}
            for t, d in probe.take(names.DIAGNOSTICS) if t >= since for s in d.status if s.name == node]


def bridge_values(probe: Probe) -> list[dict]:
    """The bridge's :func:`node_values`."""
    return node_values(probe, "/hexa_bridge")


def start(graph: Graph, composed: bool = False) -> Launcher:
    lines: list[str] = []
    launcher = Launcher(graph, composed=composed, echo=lines.append)
    launcher.lines = lines
    return launcher.start()


def assert_clean_exit(launcher: Launcher, codes: dict[str, int]) -> None:
    """Assert that no process of ``launcher`` died while it ran and that each exited with 0 when stopped (``codes``,
    from ``launcher.stop()``); name those that did not, with their exit code (negative: the signal that ended them)
    and their last output lines.

    One exception, printed and not failed: a node that stopped as asked, whose teardown then stalled in rclpy's C++
    and ended itself at the limit (hexa_msgs_py.node: the dump, TEARDOWN_STALL, and TEARDOWN_EXIT), a library fault
    seen 3 times in two full runs of the graph tests (docs/testing.md). A teardown that is not
    bounded (the launcher had to SIGTERM or SIGKILL the node) fails.
    """
    bad = dict(launcher.exits) | {label: code for label, code in codes.items() if code != 0}
    lines = {label: [line for line in launcher.lines if line.startswith(f"[{label}]")] for label in bad}
    stalled = {label for label, code in codes.items() if code == TEARDOWN_EXIT and label not in launcher.exits
               and any(TEARDOWN_STALL in line for line in lines.get(label, []))}
    for label in stalled:
        print(f"{label}: its rclpy teardown stalled and ended at the limit:\n  " + "\n  ".join(lines[label][-40:]))
    bad = {label: code for label, code in bad.items() if label not in stalled}
    assert not bad, "\n".join(f"{label} exited with {code}:\n  " + "\n  ".join(lines[label][-15:])
                               for label, code in bad.items())


def last_stamp(probe: Probe, topic: str = names.JOINT_STATES, recent: int = 50) -> float:
    """The newest stamp [s] among the last ``recent`` messages ``probe`` received on ``topic`` (-inf before the
    first; only the recent ones, so that polling it does not cost the test's process more as the run goes on).
    """
    return max((stamp_to_seconds(m.header.stamp) for _, m in probe.take(topic)[-recent:]), default=-np.inf)


def wait_in_graph_time(predicate, probe: Probe, deadline: float, topic: str = names.JOINT_STATES,
                       timeout: float = 300.0) -> bool:
    """Poll ``predicate()`` until it holds (True), or until the graph's time, the newest stamp on ``topic``, passed
    ``deadline`` [s] without it (False; ``timeout`` [s] of wall time at most). In lockstep the graph's time runs
    slower than the wall's on a loaded host, and a wall-clock timeout would judge the host's load.
    """
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return True
        if last_stamp(probe, topic) > deadline:
            return bool(predicate())
        time.sleep(0.05)
    return False


def tracking_error(actual, desired, t_from: float, t_to: float) -> np.ndarray:
    """|x_c(t) - x_d(t)| [m] at the actual pose stamps in [t_from, t_to], x_d interpolated at those stamps."""
    ta, pa = poses(actual)
    td, pd = poses(desired)
    m = (ta >= t_from) & (ta <= t_to) & (ta >= td[0]) & (ta <= td[-1])
    ref = resample(ta[m], td, pd[:, :3])
    return np.linalg.norm(pa[m, :3] - ref, axis=1)


def cpu_seconds(pid: int) -> float:
    """User + system CPU time [s] a process has used (/proc/PID/stat)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def wait_until(predicate, timeout: float, step: float = 0.05) -> float | None:
    """Seconds until ``predicate()`` held, or None after ``timeout``."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return time.monotonic() - t0
        time.sleep(step)
    return None


