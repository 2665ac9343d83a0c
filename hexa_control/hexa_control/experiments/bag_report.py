"""Figures of a contact run from a rosbag2 bag (``hexa report BAG``): what the hybrid supervisor did, from the
topics alone, so a real-robot bag makes the same report as a simulated one.

Read (each optional but the F/T): /ft_sensor/wrench, /plate/pose_desired (x_d), /plate/pose_reference (x_r),
/plate/pose (x_c), /hexa_supervisor/impedance (B_d, K_d, zeta rows), /hexa_supervisor/iteration (the learning
logs) and, from the simulator, /hexa_plant/ground_truth/contact_force.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_pose, msg_to_vector, msg_to_wrench, stamp_to_seconds

from . import report

__all__ = ["BagRun", "read_bag", "write_bag_report", "IMPEDANCE_TOPIC", "ITERATION_TOPIC"]

IMPEDANCE_TOPIC = "/hexa_supervisor/impedance"
ITERATION_TOPIC = "/hexa_supervisor/iteration"


@dataclass
class BagRun:
    """Series [(stamps (N,) s, values (N, k))] per topic present in the bag, and the learning logs (dicts)."""

    series: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    iterations: list[dict[str, str]] = field(default_factory=list)


def read_bag(path: str | Path) -> BagRun:
    """The contact run's series from the bag at ``path``; ValueError when it has no F/T readings."""
    convert = {names.FT_WRENCH: msg_to_wrench, names.POSE_DESIRED: msg_to_pose, names.POSE_REFERENCE: msg_to_pose,
               names.PLATE_POSE: msg_to_pose, names.TRUE_CONTACT_FORCE: msg_to_vector}
    rows: dict[str, list] = {t: [] for t in (*convert, IMPEDANCE_TOPIC)}
    run = BagRun()
    clock: list[tuple[float, float]] = []   # (recording time, stamp) [s] of each F/T reading
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        wanted = [c for c in reader.connections if c.topic in rows or c.topic == ITERATION_TOPIC]
        for conn, t_ns, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == ITERATION_TOPIC:
                run.iterations += [{v.key: v.value for v in s.values} for s in msg.status]
            elif conn.topic == IMPEDANCE_TOPIC:
                rows[conn.topic].append((t_ns * 1e-9, np.asarray(msg.data, dtype=float)))
            else:
                rows[conn.topic].append((stamp_to_seconds(msg.header.stamp), convert[conn.topic](msg)))
                if conn.topic == names.FT_WRENCH:
                    clock.append((t_ns * 1e-9, rows[conn.topic][-1][0]))
    if not rows[names.FT_WRENCH]:
        raise ValueError(f"{path}: no {names.FT_WRENCH} messages, nothing to report on a contact run")
    # the impedance (Float64MultiArray) has no header: its recording times are put on the stamps' clock (wall
    # time on a robot, simulated time in lockstep) through the F/T readings' recording times and stamps
    received, stamped = np.array(clock).T
    rows[IMPEDANCE_TOPIC] = [(float(np.interp(t, received, stamped)), v) for t, v in rows[IMPEDANCE_TOPIC]]
    for topic, samples in rows.items():
        if samples:
            run.series[topic] = (np.array([s[0] for s in samples]), np.array([s[1] for s in samples]))
    return run


def write_bag_report(run: BagRun, folder: Path) -> list[Path]:
    """bag_contact.png (force, impedance, z tracking over time) and bag_iterations.csv; returns the files."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "bag_contact.png"
    report.plot_bag_contact(path, run.series, IMPEDANCE_TOPIC)
    out = [path]
    if run.iterations:
        path = folder / "bag_iterations.csv"
        keys = list(run.iterations[0])
        lines = [",".join(keys)] + [",".join(str(it.get(k, "")).replace(",", ";") for k in keys)
                                    for it in run.iterations]
        path.write_text("\n".join(lines) + "\n")
        out.append(path)
    return out
