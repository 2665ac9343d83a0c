"""Record /plate/pose (x_c) and /plate/pose_desired (x_d) for a while and save them: what tests/test_two_hosts.py
runs inside a network namespace, as a client on that host would (``python record_poses.py OUT.npz SECONDS``).
It prints ``first_desired STAMP`` when the first x_d arrives (the trajectory's start, [s] on the stamps' clock).
The npz holds, per topic (``current``, ``desired``): the receive times [s, monotonic], the stamps [s] and the
poses (N, 6).
"""
from __future__ import annotations

import sys
import time

import numpy as np
from geometry_msgs.msg import PoseStamped

from hexa_cli.probe import Probe
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_pose, stamp_to_seconds


def main(out: str, seconds: float) -> None:
    probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped})
    end = time.monotonic() + seconds
    try:
        if probe.wait_for(names.POSE_DESIRED, 1, timeout=seconds):
            print(f"first_desired {stamp_to_seconds(probe.take(names.POSE_DESIRED)[0][1].header.stamp):.6f}",
                  flush=True)
        time.sleep(max(0.0, end - time.monotonic()))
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
    main(sys.argv[1], float(sys.argv[2]))
