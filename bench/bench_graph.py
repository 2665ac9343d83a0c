"""Node-graph benchmarks (``make bench``): loop latency /joint_states -> six /motor_<i>/command over DDS.

Each PID publishes ``~/state`` right after its command, stamped with the /joint_states message it answered.
A probe node receives the six states and /joint_states; the loop latency of a /joint_states message is the
time from its stamp (the plant's tick time) to the arrival of the last of the six answers at the probe, an
upper bound that includes the answer's own trip to the probe. Lost: /joint_states messages that some PID
never answered. Run at each --rate (default 500 and 200 Hz: plant publish rate and PID rate) in process mode
and in composed mode, while the sim graph tracks the helix; with --busy, a process spins on one core meanwhile.

What a rate asks of the machine: the graph's CPU per tick at the lowest rate run, times the highest rate, against
what the mode can have (two cores in processes; one in composed mode, a single Python process).
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from sensor_msgs.msg import JointState

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from graph_tools import cpu_seconds, sim_graph, start  # noqa: E402

from hexa_cli.probe import Probe  # noqa: E402
from hexa_msgs_py import names  # noqa: E402


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec


def loop_latency(probe: Probe, clock_offset: float) -> tuple[np.ndarray, int, int, float]:
    """(latencies [s], state messages, lost, the span they came in [s]) from the probe's records (the last 0.5 s
    are not judged).

    ``clock_offset`` = wall clock - monotonic clock [s], to compare arrival times with message stamps.
    """
    states = probe.take(names.JOINT_STATES)
    answers = [{_stamp(m): t for t, m in probe.take(f"/motor_{i}_pid/state")} for i in range(1, 7)]
    end = states[-1][0] - 0.5
    lat, lost, count = [], 0, 0
    for t, msg in states:
        if t > end:
            break
        count += 1
        got = [a.get(_stamp(msg)) for a in answers]
        if None in got:
            lost += 1
        else:
            lat.append(max(got) + clock_offset - _stamp(msg) * 1e-9)
    return np.array(lat), count, lost, end - states[0][0]


def measure(rate: float, composed: bool, seconds: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        graph = sim_graph(Path(tmp), hexa_plant={"publish_rate_hz": rate},
                          **{f"motor_{i}_pid": {"rate_hz": rate, "publish_state": True} for i in range(1, 7)},
                          hexa_trajectory={"turns": 3.0, "start_delay": 0.5})
        topics = {names.JOINT_STATES: JointState} | {f"/motor_{i}_pid/state": JointState for i in range(1, 7)}
        probe = Probe(topics)
        launcher = start(graph, composed)
        try:
            probe.wait_for("/motor_6_pid/state", 10, timeout=60)
            time.sleep(1.0)
            pids = [p.pid for p in launcher.processes.values()]
            cpu0, t0 = sum(cpu_seconds(p) for p in pids), time.monotonic()
            probe.clear()
            time.sleep(seconds)
            lat, count, lost, span = loop_latency(probe, time.time() - time.monotonic())
            cpu = (sum(cpu_seconds(p) for p in pids) - cpu0) / (time.monotonic() - t0)
        finally:
            launcher.stop()
            probe.close()
    return {"median": np.median(lat), "p99": np.percentile(lat, 99), "count": count, "lost": lost, "cpu": cpu,
            "rate": count / span}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=float, nargs="+", default=[500.0, 200.0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--busy", action="store_true", help="keep one core busy meanwhile (a spinning process)")
    args = parser.parse_args()
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor())
    load = "one core busy" if args.busy else "both cores otherwise idle"
    print(f"\n## Node-graph loop latency ({cpu}, {os.cpu_count()} cores, {load})\n")
    print("| rate | mode | median | p99 | state messages | lost | achieved rate | CPU of the graph | per tick |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if args.busy else None
    per_tick = {}
    try:
        for rate in args.rate:
            for composed in (False, True):
                r = measure(rate, composed, args.seconds)
                mode = "composed" if composed else "processes"
                per_tick.setdefault(mode, {})[rate] = r["cpu"] / r["rate"]
                print(f"| {rate:.0f} Hz | {mode} | {r['median'] * 1e3:.2f} ms | {r['p99'] * 1e3:.2f} ms | {r['count']} "
                      f"| {r['lost']} | {r['rate']:.0f} Hz | {r['cpu'] * 100:.0f} % of one core "
                      f"| {r['cpu'] / r['rate'] * 1e6:.0f} us |", flush=True)
    finally:
        if busy is not None:
            busy.kill()
            busy.wait()
    low, high = min(args.rate), max(args.rate)
    if low < high:
        print()
        for mode, cores in (("processes", 2), ("composed", 1)):
            need = per_tick[mode][low] * high
            print(f"{mode} at {high:.0f} Hz needs {need * 100:.0f} % of one core (its CPU per tick at {low:.0f} Hz); "
                  f"it can have {cores * 100} %{' less the busy core' if args.busy and cores == 2 else ''}")


if __name__ == "__main__":
    main()
