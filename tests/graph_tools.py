"""Helpers of the node-graph integration tests: a sim graph with test parameters, and measurements."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from hexa_control.report import joint_series as joints
from hexa_control.report import pose_series as poses
from hexa_control.report import resample
from hexa_msgs_py.cli.launch import Launcher
from hexa_msgs_py.graph import Graph, load_graph, override

__all__ = ["sim_graph", "start", "poses", "joints", "tracking_error", "wait_until"]


def sim_graph(tmp_path: Path, drop=(), backend: str = "motor_model", **parameters) -> Graph:
    """The shipped sim graph on ``backend`` with ``parameters`` ({node: {name: value}}) on top of its params file.

    The node-graph tests run on the motor model (fast, no contact); tests/test_graph_pybullet.py on PyBullet.
    """
    return override(load_graph("sim", {"backend": backend}), tmp_path, parameters, drop)


def start(graph: Graph, composed: bool = False) -> Launcher:
    lines: list[str] = []
    launcher = Launcher(graph, composed=composed, echo=lines.append)
    launcher.lines = lines
    return launcher.start()


def tracking_error(actual, desired, t_from: float, t_to: float) -> np.ndarray:
    """|x_c(t) - x_d(t)| [m] at the actual pose stamps in [t_from, t_to], x_d interpolated at those stamps."""
    ta, pa = poses(actual)
    td, pd = poses(desired)
    m = (ta >= t_from) & (ta <= t_to) & (ta >= td[0]) & (ta <= td[-1])
    ref = resample(ta[m], td, pd[:, :3])
    return np.linalg.norm(pa[m, :3] - ref, axis=1)


def wait_until(predicate, timeout: float, step: float = 0.05) -> float | None:
    """Seconds until ``predicate()`` held, or None after ``timeout``."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return time.monotonic() - t0
        time.sleep(step)
    return None
