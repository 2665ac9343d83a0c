"""Impedance learning through the node graph: the lockstep sim graph on the PyBullet plant with the contact
experiment's parameters (:func:`~.contact_experiment.contact_parameters`: the flat obstacle, z force-controlled,
the touch repeated, a learning trial scheduled on every touch), launched and recorded in a rosbag2 bag. It
computes what :func:`~.contact_experiment.run_ilc` computes in process, value for value.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray

from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names
from hexa_msgs_py.cli.bag import BagRecorder
from hexa_msgs_py.cli.launch import Launcher
from hexa_msgs_py.probe import Probe

from ..ilc import IlcParams
from .closed_loop import experiment_graph
from .contact_experiment import ContactSetup, contact_parameters, z_impedance

__all__ = ["BAG_TOPICS", "ITERATION_TOPIC", "run_contact_graph"]

ITERATION_TOPIC = "/hexa_supervisor/iteration"
# what the contact figures need (not /joint_states: the recorder is one more Python process on this 2-core machine)
BAG_TOPICS = (names.FT_WRENCH, names.POSE_DESIRED, names.POSE_REFERENCE, names.PLATE_POSE,
              names.TRUE_CONTACT_FORCE, "/hexa_supervisor/impedance", ITERATION_TOPIC)


def run_contact_graph(bag: Path, initial: float = 1.0, ilc: IlcParams | None = None, trials: int = 3,
                      setup: ContactSetup | None = None, timeout: float = 120.0, echo=print,
                      node_log=lambda line: None, force_desired: float = 0.0) -> list[dict[str, str]]:
    """Launch the graph, run ``trials`` learning trials from B_d^1 = K_d^1 = ``initial`` (paper units) toward
    f_d = ``force_desired`` [N] up on the plate, record ``bag`` (a new directory); returns the supervisor's
    iteration logs ({key: value} of its ~/iteration messages). ``node_log`` hears the nodes' output. RuntimeError
    when a trial takes longer than ``timeout`` [s].
    """
    setup = setup or ContactSetup()
    imp = z_impedance(HexaKinematics(), 1000.0 * initial, 1000.0 * initial, force_desired)
    params = contact_parameters(setup, imp, ilc or IlcParams(), trials)
    probe = Probe({ITERATION_TOPIC: DiagnosticArray})
    logs = lambda: [{v.key: v.value for v in d.status[0].values} for _, d in probe.take(ITERATION_TOPIC)]  # noqa
    try:
        with tempfile.TemporaryDirectory() as tmp:
            launcher = Launcher(experiment_graph(Path(tmp), params), echo=node_log)
            echo("launching the lockstep sim graph with the hybrid supervisor (flat obstacle, z force-controlled) ...")
            with launcher, BagRecorder(bag, BAG_TOPICS) as recorder:
                while len(logs()) < trials:
                    done, deadline = len(logs()), time.monotonic() + timeout
                    while len(logs()) == done:
                        if time.monotonic() > deadline:
                            raise RuntimeError(f"graph trial {done + 1} did not end within {timeout} s")
                        time.sleep(0.1)
                    for log in logs()[done:]:
                        echo(f"graph trial {log['iteration']}: peak {float(log['peak_force']):.2f} N, final "
                             f"{float(log['final_force']):.3f} N, next B_d {float(log['next_damping']):.1f} N s/m, "
                             f"K_d {float(log['next_stiffness']):.2f} N/m")
                counts = dict(recorder.counts)
    finally:
        probe.close()
    echo(f"bag {bag}: " + ", ".join(f"{t} {n}" for t, n in counts.items()))
    return logs()[:trials]
