"""The helix experiment through the node graph: the lockstep sim graph (PyBullet plant, kinematics, six motor PID
nodes in one mode, supervisor, trajectory) launched with the experiment's parameters, judged on what crosses DDS:
/joint_states (the encoders) against IK of /pose_desired (x_d) at the same stamps. It computes what
:func:`~.position_experiment.run_helix` computes in process, value for value.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState

from hexa_cli.launch import Launcher
from hexa_cli.probe import Probe
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_joints, msg_to_pose, stamp_to_ns

from ..pid import PidParams
from ..position_loop import LoopParams
from ..trajectory import Helix
from .closed_loop import experiment_graph
from .contact_graph import resume_plant
from .position_experiment import HelixRun, PositionExperiment, helix_parameters

__all__ = ["run_helix_graph"]


def run_helix_graph(mode: str, gains: list[PidParams], loop: LoopParams, experiment: PositionExperiment | None = None,
                    composed: bool = False, timeout: float = 120.0) -> HelixRun:
    """Track the experiment's helix through the launched lockstep sim graph with every PID node in ``mode``; the run
    on the stamps the probe received both the state and x_d of (rotor, arm, voltage and phase are not on DDS:
    None). RuntimeError when the graph does not reach the helix's end within ``timeout`` [s].
    """
    exp = experiment or PositionExperiment()
    duration = Helix(np.zeros(6), exp.helix).duration
    seconds = exp.hold + duration + 0.5
    probe = Probe({names.JOINT_STATES: JointState, names.POSE_DESIRED: PoseStamped}, depth=100_000)
    last = lambda: max((stamp_to_ns(m.header.stamp) for _, m in probe.take(names.JOINT_STATES)), default=-1)  # noqa
    try:
        with tempfile.TemporaryDirectory() as tmp:
            params = helix_parameters(mode, gains, loop, exp)
            # the plant starts paused until the probe is matched: a clean clone's graph, up sooner than the probe,
            # ran its first 1.5 s unseen
            params["hexa_plant"] = params.get("hexa_plant", {}) | {"paused": True}
            graph = experiment_graph(Path(tmp), params)
            with Launcher(graph, composed=composed, echo=lambda line: None):
                unmatched = probe.wait_for_publishers(timeout)
                if unmatched:
                    raise RuntimeError(f"no publisher of {', '.join(unmatched)} matched the probe within {timeout} s")
                resume_plant(probe)
                deadline = time.monotonic() + timeout
                while last() < seconds * 1e9 and time.monotonic() < deadline:
                    time.sleep(0.1)
        states = {stamp_to_ns(m.header.stamp): msg_to_joints(m)[0] for _, m in probe.take(names.JOINT_STATES)}
        desired = {stamp_to_ns(m.header.stamp): msg_to_pose(m) for _, m in probe.take(names.POSE_DESIRED)}
    finally:
        probe.close()
    stamps = sorted(s for s in set(states) & set(desired) if s < seconds * 1e9)
    if not stamps or stamps[-1] < (exp.hold + duration) * 1e9:
        raise RuntimeError(f"the sim graph did not reach the helix's end ({exp.hold + duration} s of simulated "
                           f"time) within {timeout} s")
    return HelixRun(mode=mode, time=np.array(stamps) * 1e-9,
                    desired=HexaKinematics().inverse(np.array([desired[s] for s in stamps])),
                    encoder=np.array([states[s] for s in stamps]), rotor=None, arm=None, voltage=None, phase=None,
                    start=exp.hold, end=exp.hold + duration, loops=(), corrections=())
