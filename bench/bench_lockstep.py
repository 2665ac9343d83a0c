"""Lockstep benchmarks (``make bench``): the real-time factor of the lockstep sim graph at real_time_factor:=0 (as
fast as the graph answers), in processes (a PID each, and the graphs' default: the six PIDs in one) and composed, on
the PyBullet plant (1 kHz physics, 200 Hz control), beside the in-process runner
(hexa_control.experiments.closed_loop) on the same graph: simulated seconds per wall second, over ``--seconds`` of
wall time once the graph runs.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

from sensor_msgs.msg import JointState

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from graph_tools import free_port, sim_graph, start, wait_until  # noqa: E402

from hexa_cli.probe import Probe  # noqa: E402
from hexa_control.experiments.closed_loop import ClosedLoop  # noqa: E402
from hexa_msgs_py import names  # noqa: E402
from hexa_msgs_py.convert import stamp_to_seconds  # noqa: E402
from hexa_panel.browser import open_panel  # noqa: E402


def graph_rtf(graph, composed: bool, seconds: float, viewer=contextlib.nullcontext) -> float:
    """Simulated seconds (of /joint_states stamps) per wall second over ``seconds``, with ``viewer()`` (a context
    manager) entered once the graph runs.
    """
    probe = Probe({names.JOINT_STATES: JointState}, depth=100_000)
    launcher = start(graph, composed)
    last = lambda: stamp_to_seconds(probe.take(names.JOINT_STATES)[-1][1].header.stamp)  # noqa: E731
    try:
        if wait_until(lambda: len(probe.take(names.JOINT_STATES)) > 100, 90.0) is None:
            raise RuntimeError("\n".join(launcher.lines[-20:]))
        with viewer():
            t0, s0 = time.monotonic(), last()
            time.sleep(seconds)
            return (last() - s0) / (time.monotonic() - t0)
    finally:
        launcher.stop()
        probe.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    os.environ.setdefault("ROS_DOMAIN_ID", str(50 + os.getpid() % 40))
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}")
    with tempfile.TemporaryDirectory() as tmp:
        graph = sim_graph(Path(tmp), backend="pybullet", clock="lockstep", real_time_factor=0.0)
        loop = ClosedLoop(graph)
        t0 = time.perf_counter()
        loop.run(args.seconds)
        runner = args.seconds / (time.perf_counter() - t0)
        print(f"in-process runner: {runner:.2f}x real time")
        (Path(tmp) / "separate").mkdir()
        separate = sim_graph(Path(tmp) / "separate", backend="pybullet", clock="lockstep", pid_processes=True,
                             real_time_factor=0.0)
        for label, g, composed in (("processes, a PID each", separate, False),
                                   ("processes (the PIDs in motor_pids)", graph, False), ("composed", graph, True)):
            print(f"lockstep graph, {label}: {graph_rtf(g, composed, args.seconds):.2f}x real time")
        # what `hexa launch sim` starts (real_time_factor 1, the panel on), the page open in headless Chromium
        (Path(tmp) / "default").mkdir()
        port = free_port()
        default = sim_graph(Path(tmp) / "default", backend="pybullet", clock="lockstep", panel=True,
                            hexa_panel={"port": port})
        rtf = graph_rtf(default, False, args.seconds, viewer=lambda: open_panel(port))
        print(f"the default graph (`hexa launch sim`: real_time_factor 1, the panel open in headless Chromium): "
              f"{rtf:.2f}x real time")


if __name__ == "__main__":
    main()
