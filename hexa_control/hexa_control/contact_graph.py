"""Impedance learning through the node graph: the sim graph on the PyBullet plant with a flat obstacle, the
supervisor force-controlling z, the trajectory repeating the touch (down, dwell, up: one segment each); each
trial, from the hold before the move to the end of the dwell, is framed by the supervisor's ~/start_learning and
~/stop_learning services, and the run is recorded in a rosbag2 bag.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from geometry_msgs.msg import PoseStamped

from hexa_description import load_geometry
from hexa_msgs_py import names
from hexa_msgs_py.cli.bag import BagRecorder
from hexa_msgs_py.cli.launch import Launcher
from hexa_msgs_py.graph import load_graph, override
from hexa_msgs_py.probe import Probe, call_trigger

from .contact_experiment import ContactSetup

__all__ = ["BAG_TOPICS", "run_contact_graph"]

# what the contact figures need (not /joint_states: the recorder is one more Python process on this 2-core machine)
BAG_TOPICS = (names.FT_WRENCH, names.POSE_DESIRED, names.POSE_REFERENCE, names.PLATE_POSE,
              names.TRUE_CONTACT_FORCE, "/hexa_supervisor/impedance", "/hexa_supervisor/iteration")
SUPERVISOR = "/hexa_supervisor"


def run_contact_graph(bag: Path, trials: int = 3, law: str = "normalised", start_delay: float = 8.0,
                      echo=print, node_log=lambda line: None) -> list[dict[str, str]]:
    """Launch the graph, tare, run ``trials`` learning trials, record ``bag`` (a new directory); returns the
    supervisor's iteration logs (its ~/stop_learning answers as {key: value}). ``node_log`` hears the nodes' output.
    """
    setup = ContactSetup()
    trial, env = setup.trial, setup.environment
    graph = load_graph("sim", {"backend": "pybullet", "clock": "wall"})
    home = np.asarray(load_geometry().home_pose, dtype=float)
    down = trial.waypoints(home)[-1]
    params = {"hexa_plant": {"environment": "flat", "surface_height": env.height, "surface_stiffness": env.stiffness},
              "hexa_supervisor": {"selection": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], "law": law},
              "hexa_trajectory": {"mode": "point_to_point", "segment_time": trial.segment, "loop": True,
                                  "waypoints": np.concatenate([down, down, home]).tolist(),
                                  "start_delay": start_delay}}
    period = 3 * trial.segment
    logs = []
    probe = Probe({names.POSE_DESIRED: PoseStamped})
    with tempfile.TemporaryDirectory() as tmp:
        launcher = Launcher(override(graph, Path(tmp), params), echo=node_log)
        echo("launching the sim graph with the hybrid supervisor (flat obstacle, z force-controlled) ...")
        with launcher, BagRecorder(bag, BAG_TOPICS) as recorder:
            if not probe.wait_for(names.POSE_DESIRED, 1, timeout=60):
                raise RuntimeError("the trajectory node did not start")
            t_first = time.monotonic()
            time.sleep(max(start_delay - 2.0, 0.0))   # the arms settle back from their unpowered sink
            reply = call_trigger(probe, f"{SUPERVISOR}/zero_ft_sensor")
            echo(f"tare: {reply.message}")
            for k in range(trials):   # each trial: the hold before the move, the move down and the dwell
                cycle = t_first + start_delay + k * period
                time.sleep(max(cycle - trial.hold - time.monotonic(), 0.0))
                call_trigger(probe, f"{SUPERVISOR}/start_learning")
                time.sleep(max(cycle + 2 * trial.segment - time.monotonic(), 0.0))
                reply = call_trigger(probe, f"{SUPERVISOR}/stop_learning")
                logs.append(dict(item.split("=", 1) for item in reply.message.split(", ") if "=" in item))
                echo(f"graph trial {k + 1}: {reply.message}")
            counts = dict(recorder.counts)
    probe.close()
    echo(f"bag {bag}: " + ", ".join(f"{t} {n}" for t, n in counts.items()))
    return logs

