"""Node-cost benchmark (``make bench``): CPU per node of the real-time sim graph and its helix tracking.

The sim graph on the PyBullet plant, clock ``wall`` (as hardware runs), its shipped 200 Hz rates, tracks the
helix. Over a window of the helix each process's CPU (user + system, /proc) is read: each node in a process of its
own, then the graphs' default (the six PIDs in the container motor_pids, the others a process each), then composed
(one process). An outside client (a probe node in this process) takes /plate/pose (FK of the encoders) and
/plate/pose_desired (x_d); the tracking figure is the RMS of |x_c - x_d| over the same window. Run once in each mode,
back to back, on the same machine.

The floor: rclpy's own cost per message, on a trivial node in a process of its own (the executor our nodes use),
fed /joint_states-like messages (six joints) at 200 Hz by another process: one that only receives them, one that
answers each with a one-joint command, and one with a PID node's messages without the PID: it also receives a
six-joint reference at 200 Hz and publishes a diagnostics array at 1 Hz.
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

import numpy as np
from geometry_msgs.msg import PoseStamped

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from graph_tools import cpu_seconds, last_stamp, sim_graph, start, tracking_error, wait_until  # noqa: E402

from hexa_cli.probe import Probe  # noqa: E402
from hexa_msgs_py import names  # noqa: E402

START_DELAY = 2.5   # [s] the trajectory's hold before the helix (sim_params.yaml)


def measure(composed: bool, seconds: float, viewers=None, **graph) -> dict:
    """{"cpu": {process: share of one core}, "rms": tracking RMS [m], "cycles": plate poses in the window}.

    ``graph``: more sim_graph arguments; ``viewers``: a context manager entered once the graph runs, before the
    window (what watches the graph meanwhile, e.g. the panel in a browser).
    """
    with tempfile.TemporaryDirectory() as tmp, contextlib.ExitStack() as stack:
        graph = sim_graph(Path(tmp), backend="pybullet", clock="wall",
                          hexa_trajectory={"turns": 3.0, "start_delay": START_DELAY}, **graph)
        probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped})
        launcher = start(graph, composed)
        try:
            assert probe.wait_for(names.POSE_DESIRED, 1, timeout=60), "\n".join(launcher.lines[-30:])
            if viewers is not None:
                stack.enter_context(viewers)
            t_first = last_stamp(probe, names.POSE_DESIRED)
            t0 = t_first + START_DELAY + 1.0   # one second into the helix
            assert wait_until(lambda: last_stamp(probe, names.PLATE_POSE) >= t0, 60.0)
            procs = {label: p.pid for label, p in launcher.processes.items()}
            cpu0, w0 = {k: cpu_seconds(p) for k, p in procs.items()}, time.monotonic()
            assert wait_until(lambda: last_stamp(probe, names.PLATE_POSE) >= t0 + seconds, seconds + 30.0)
            wall = time.monotonic() - w0
            cpu = {k: (cpu_seconds(p) - cpu0[k]) / wall for k, p in procs.items()}
            err = tracking_error(probe.take(names.PLATE_POSE), probe.take(names.POSE_DESIRED), t0, t0 + seconds)
        finally:
            launcher.stop()
            probe.close()
    return {"cpu": cpu, "rms": float(np.sqrt(np.mean(err ** 2))), "cycles": len(err)}


ROLES = {"receive": "receives each state", "answer": "receives each state and answers with a command",
         "pid": "a PID node's messages: also each reference, and diagnostics at 1 Hz"}


def trivial_node(role: str, seconds: float) -> None:
    """``feed``: publish six-joint JointStates at 200 Hz on a states and a reference topic; the ROLES: take them
    (answer each state with a one-joint JointState; take the references, publish diagnostics); after a warm-up of
    2 s, print this process's CPU share over ``seconds``.
    """
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from hexa_msgs_py import qos
    from hexa_msgs_py.node import OK, diagnostic_array, make_executor

    rclpy.init()
    node = Node(f"floor_{role}")
    if role == "feed":
        pubs = [node.create_publisher(JointState, topic, qos.STATE_QOS) for topic in ("/floor/states", "/floor/ref")]
        msg = JointState(name=list(names.JOINT_NAMES), position=[0.1] * 6, velocity=[0.0] * 6)
        node.create_timer(0.005, lambda: [pub.publish(msg) for pub in pubs])
    else:
        out = node.create_publisher(JointState, "/floor/command", qos.COMMAND_QOS)
        answer = lambda m: out.publish(JointState(header=m.header, name=["motor_1"], effort=[1.0]))  # noqa: E731
        node.create_subscription(JointState, "/floor/states", lambda m: None if role == "receive" else answer(m),
                                 qos.STATE_QOS)
        if role == "pid":
            node.create_subscription(JointState, "/floor/ref", lambda m: None, qos.STATE_QOS)
            diag = node.create_publisher(DiagnosticArray, "/floor/diagnostics", qos.STATE_QOS)
            values = {f"key_{k}": k for k in range(15)}   # as many values as a PID node reports
            node.create_timer(1.0, lambda: diag.publish(diagnostic_array(node, OK, "tracking", values)))
    executor = make_executor()
    executor.add_node(node)

    def spin(until: float) -> None:
        while time.monotonic() < until:
            executor.spin_once(timeout_sec=0.1)

    spin(time.monotonic() + 2.0)
    c0, w0 = time.process_time(), time.monotonic()
    spin(w0 + seconds)
    if role != "feed":
        print((time.process_time() - c0) / (time.monotonic() - w0))


def floor(seconds: float) -> dict[str, float]:
    """{role: CPU share of one core} of the trivial nodes, each against a feed process of its own."""
    import subprocess

    out = {}
    for role in ROLES:
        feed = subprocess.Popen([sys.executable, __file__, "--role", "feed", "--seconds", str(seconds + 1.0)])
        try:
            run = subprocess.run([sys.executable, __file__, "--role", role, "--seconds", str(seconds)],
                                 capture_output=True, text=True, check=True)
            out[role] = float(run.stdout.split()[-1])
        finally:
            feed.wait()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="measured window [s]")
    parser.add_argument("--role", choices=("feed", *ROLES), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role:
        return trivial_node(args.role, args.seconds)
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor())
    print(f"\n## Node cost, sim graph on PyBullet, clock wall, 200 Hz ({cpu}, {os.cpu_count()} cores)\n")
    runs = {"processes, a PID each": measure(False, args.seconds, pid_processes=True),
            "processes": measure(False, args.seconds),   # the default: the six PIDs in the container motor_pids
            "composed": measure(True, args.seconds)}
    print("| process | share of one core | per 5 ms cycle |")
    print("| --- | --- | --- |")
    for mode, r in runs.items():
        for label, share in sorted(r["cpu"].items()):
            print(f"| {mode}: {label} | {share * 100:.1f} % | {share * 5e3:.0f} us |")
        print(f"| **{mode}: the graph** | **{sum(r['cpu'].values()) * 100:.0f} %** | |")
    print("\n| mode | helix RMS (FK of the encoders vs x_d, outside client) | plate poses in the window |")
    print("| --- | --- | --- |")
    for mode, r in runs.items():
        print(f"| {mode} | {r['rms'] * 1e3:.3f} mm | {r['cycles']} |")
    print(f"\nprocesses / composed tracking: {runs['processes']['rms'] / runs['composed']['rms']:.2f}x (goal <= 1.25x)")
    print("\n| rclpy's floor: a trivial node at 200 Hz | share of one core | per message |")
    print("| --- | --- | --- |")
    for role, share in floor(args.seconds).items():
        print(f"| {ROLES[role]} | {share * 100:.1f} % | {share * 5e3:.0f} us |")


if __name__ == "__main__":
    main()
