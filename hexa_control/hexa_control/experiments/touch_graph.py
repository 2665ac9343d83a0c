"""The touch task through the node graph (``hexa experiment touch --graph``): the launched lockstep sim graph with
the task's parameters, recorded in a rosbag2 bag, judged from the bag's topics alone (the F/T reading, x_c, x_d,
x_r and the simulator's true contact force), as :func:`~.touch_task.run_touch` judges its in-process trace. Through
the hardware path (``--graph hw``, :func:`run_touch_hw`) there is no ground truth: the supervisor's iteration logs
(the F/T sensor's figures) are what it gives.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from hexa_msgs_py import names

from ..ilc import IlcParams
from .bag_report import read_bag
from .contact_experiment import TrialRun
from .contact_graph import run_contact_graph
from .touch_task import TouchRecord, TouchTask, touch_config, touch_record

__all__ = ["bag_trial", "run_touch_graph", "run_touch_hw"]

TOPICS = (names.FT_WRENCH, names.PLATE_POSE, names.POSE_DESIRED, names.POSE_REFERENCE, names.TRUE_CONTACT_FORCE)


def bag_trial(series: dict, start: float, end: float, damping: float, stiffness: float) -> TrialRun:
    """The trial stamped [start, end) [s] from a bag's ``series`` (bag_report.BagRun.series): the ticks every topic
    of TOPICS has a message for. RuntimeError when some tick of the trial is missing from one of them (a trial judged
    on part of its trace is no figure of it).
    """
    stamps, counts = None, {}
    for topic in TOPICS:
        t = np.round(series[topic][0] * 1e9).astype(np.int64)
        stamps = t if stamps is None else np.intersect1d(stamps, t)
        counts[topic] = int(np.count_nonzero((t * 1e-9 >= start - 1e-12) & (t * 1e-9 < end - 1e-12)))
    if len(stamps) < 2:
        raise RuntimeError(f"the bag holds {len(stamps)} tick(s) on all of its topics (each: {counts})")
    period = int(np.median(np.diff(stamps)))   # [ns] the plant's tick
    stamps = stamps[(stamps * 1e-9 >= start - 1e-12) & (stamps * 1e-9 < end - 1e-12)]
    ticks = len(range(-(-round(start * 1e9) // period) * period, round(end * 1e9), period))
    if len(stamps) != ticks:
        raise RuntimeError(f"the bag holds {len(stamps)} of the {ticks} ticks of the trial [{start:.3f}, {end:.3f}) s "
                           f"on all of its topics (each: {counts})")

    def at(topic: str) -> np.ndarray:
        t, values = series[topic]
        index = {s: i for i, s in enumerate(np.round(t * 1e9).astype(np.int64))}
        return values[[index[s] for s in stamps]]

    n = len(stamps)
    return TrialRun.of(at(names.FT_WRENCH), at(names.PLATE_POSE), time=stamps * 1e-9 - start,
                       desired=at(names.POSE_DESIRED), reference=at(names.POSE_REFERENCE),
                       true_pose=np.full((n, 6), np.nan), true_force=at(names.TRUE_CONTACT_FORCE),
                       damping=np.full(n, damping), stiffness=np.full(n, stiffness))


def run_touch_graph(task: TouchTask, bag: Path, echo=print, node_log=lambda line: None) -> list[TouchRecord]:
    """The task's learning through the launched lockstep graph, recorded in ``bag`` (a new directory); one record
    per iteration, judged from the bag.
    """
    setup = touch_config(task)
    logs = run_contact_graph(bag, task.initial, IlcParams(law=task.law), task.iterations, setup, echo=echo,
                             node_log=node_log, force_desired=task.force_desired)
    series = read_bag(bag).series
    trial = setup.trial
    records = []
    for k, log in enumerate(logs):
        damping, stiffness = float(log["damping"]), float(log["stiffness"])
        run = bag_trial(series, trial.start(k), trial.start(k) + trial.duration, damping, stiffness)
        records.append(touch_record(int(log["iteration"]), damping, stiffness, run))
    return records


def run_touch_hw(task: TouchTask, bag: Path, ft: str = "udp", baud: int = 115200, echo=print,
                 node_log=lambda line: None) -> list[dict[str, str]]:
    """The task's learning through the hardware path (the bridge on the board emulator running the PyBullet robot
    with the task's obstacle, the F/T sensor over ``ft``), recorded in ``bag``; the supervisor's iteration logs.
    """
    return run_contact_graph(bag, task.initial, IlcParams(law=task.law), task.iterations, touch_config(task),
                             echo=echo, node_log=node_log, force_desired=task.force_desired, target="hw", baud=baud,
                             ft=ft)
