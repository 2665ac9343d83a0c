"""The helix experiment through the node graph: ``hexa launch sim`` (PyBullet plant, kinematics, six motor PID
nodes in one mode, trajectory) with the experiment's helix and gains, judged on what crosses DDS: /joint_states
(the encoders) against /joint_reference (the IK of the helix), interpolated at the state stamps.
"""
from __future__ import annotations

import tempfile
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState

from hexa_msgs_py import names
from hexa_msgs_py.cli.launch import Launcher
from hexa_msgs_py.graph import load_graph, override
from hexa_msgs_py.probe import Probe

from .pid import PidParams
from .position_experiment import HelixRun, PositionExperiment
from .position_loop import LoopParams
from .report import joint_series, pose_series, resample
from .trajectory import Helix

__all__ = ["run_helix_graph"]


def run_helix_graph(mode: str, gains: list[PidParams], loop: LoopParams, experiment: PositionExperiment | None = None,
                    start_delay: float = 2.5, timeout: float = 60.0) -> HelixRun:
    """Track the experiment's helix through the sim graph with every PID node in ``mode``. The trajectory holds home
    for ``start_delay`` [s] once the graph is up (the PIDs first pull the arms back from where they sank while
    unpowered). Returns the run on the state stamps (rotor, arm, voltage and phase are not on DDS: None).
    """
    exp = experiment or PositionExperiment()
    helix = exp.helix
    params = {"hexa_trajectory": {"radius": helix.radius, "rise": helix.rise, "period": helix.period,
                                  "turns": helix.turns, "ramp": helix.ramp, "start_delay": start_delay,
                                  "rate_hz": exp.reference_rate_hz}}
    loop_params = asdict(loop) | {"mode": mode}
    for i, g in enumerate(gains):
        params[f"motor_{i + 1}_pid"] = {"kp": g.kp, "ki": g.ki, "kd": g.kd, "kff": g.kff,
                                        "rate_hz": exp.control_rate_hz, **loop_params}
    probe = Probe({names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState,
                   names.POSE_DESIRED: PoseStamped})
    duration = Helix(np.zeros(6), helix).duration
    try:
        with tempfile.TemporaryDirectory() as tmp:
            with Launcher(override(load_graph("sim", {"clock": "wall"}), Path(tmp), params), echo=lambda line: None):
                if not probe.wait_for(names.POSE_DESIRED, 1, timeout=timeout):
                    raise RuntimeError("the sim graph's trajectory did not start")
                time.sleep(start_delay + duration + 0.5)
        t_des, _ = pose_series(probe.take(names.POSE_DESIRED))
        t_js, js = joint_series(probe.take(names.JOINT_STATES))
        t_ref, ref = joint_series(probe.take(names.JOINT_REFERENCE))
    finally:
        probe.close()
    start = t_des[0] + start_delay
    keep = (t_js >= t_ref[0]) & (t_js <= t_ref[-1])
    t = t_js[keep] - start
    return HelixRun(mode=mode, time=t, desired=resample(t_js[keep], t_ref, ref), encoder=js[keep], rotor=None,
                    arm=None, voltage=None, phase=None, start=0.0, end=duration, loops=(), corrections=())
