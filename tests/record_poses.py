"""Record /plate/pose (x_c) and /plate/pose_desired (x_d) for a while and save them: what tests/test_two_hosts.py
runs inside a network namespace, as a client on that host would (``python record_poses.py OUT.npz SECONDS
[RUN_SERVICE]``), or until SIGINT. With RUN_SERVICE (a std_srvs/Trigger, the trajectory's ``~/run_helix``), once
both topics arrive (x_c from the robot host, x_d from the operator's: the hosts found each other) it calls the
service, prints ``run_started TIME`` ([s], the wall clock of the stamps, at the accepted answer) or
``run_refused REASON``, and records SECONDS from then.
The npz holds, per topic (``current``, ``desired``): the receive times [s, monotonic], the stamps [s] and the
poses (N, 6).
"""
from __future__ import annotations

import sys
import time

import numpy as np
from geometry_msgs.msg import PoseStamped

from hexa_cli.probe import Probe, call_trigger
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_pose, stamp_to_seconds

DISCOVERY = 60.0   # [s] at most, for both topics to arrive before the run


def main(out: str, seconds: float, run: str | None = None) -> None:
    probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped})
    end = time.monotonic() + seconds
    try:
        if run and all(probe.wait_for(t, 1, timeout=DISCOVERY) for t in (names.PLATE_POSE, names.POSE_DESIRED)):
            answer = call_trigger(probe, run, timeout=30.0)
            print(f"run_started {time.time():.6f}" if answer.success else f"run_refused {answer.message}", flush=True)
            end = time.monotonic() + seconds
        try:
            time.sleep(max(0.0, end - time.monotonic()))
        except KeyboardInterrupt:
            pass   # stopped early: what came so far is saved
        arrays = {}
        for key, topic in (("current", names.PLATE_POSE), ("desired", names.POSE_DESIRED)):
            samples = probe.take(topic)
            arrays[f"{key}_received"] = np.array([t for t, _ in samples])
            arrays[f"{key}_stamp"] = np.array([stamp_to_seconds(m.header.stamp) for _, m in samples])
            arrays[f"{key}_pose"] = np.array([msg_to_pose(m) for _, m in samples]).reshape(-1, 6)
        np.savez(out, **arrays)
    finally:
        probe.close()


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]), *sys.argv[3:4])
