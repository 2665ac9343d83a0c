"""The lockstep sim graph (clock:=lockstep) over real DDS: it computes exactly what the in-process runner
(hexa_control.experiments.closed_loop) computes, in processes and composed, and the same on every run, whatever
the load of the machine. These comparisons replace absolute bounds on the graph's tracking.
"""
from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import assert_clean_exit, sim_graph, start, wait_until
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
from sensor_msgs.msg import JointState

from hexa_cli.bag import BagRecorder
from hexa_cli.probe import Probe, set_parameter
from hexa_control.experiments.closed_loop import ClosedLoop
from hexa_control.experiments.contact_experiment import TouchTrial, run_ilc
from hexa_control.experiments.contact_graph import run_contact_graph
from hexa_control.ilc import IlcParams
from hexa_control.supervisor_runtime import iteration_values
from hexa_description import load_geometry
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_pose, stamp_to_ns

pytestmark = [pytest.mark.slow, pytest.mark.graph]

SECONDS = 8.0   # of simulated time compared at least
RUN = 12.0      # of simulated time run: observers that join a graph running faster than real time miss its start
HOME = np.asarray(load_geometry().home_pose, dtype=float)
TOUCH = TouchTrial()


def contact_parameters() -> dict:
    """A touch of the flat obstacle under impedance control of z (no learning): down 14 mm, dwell."""
    return {"hexa_plant": {"environment": "flat", "surface_height": -0.337, "surface_stiffness": 5000.0},
            "hexa_supervisor": {"selection": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], "collision_force": 100.0},
            "hexa_trajectory": {"mode": "point_to_point", "segment_time": TOUCH.segment, "start_delay": 1.0,
                                "waypoints": TOUCH.waypoints(HOME).ravel().tolist()}}


def lockstep_graph(tmp_path, task: str):
    """The lockstep graph of ``task``, as fast as it answers, its plant paused until run_graph's probe subscribed."""
    params = contact_parameters() if task == "contact" else {}
    params["hexa_plant"] = params.get("hexa_plant", {}) | {"paused": True}
    return sim_graph(tmp_path, backend="pybullet", clock="lockstep", real_time_factor=0.0, **params)


def run_graph(graph, composed: bool = False, seconds: float = RUN, bag=None) -> dict[str, dict[int, np.ndarray]]:
    """Run ``graph`` until the tick at ``seconds`` of simulated time; {topic: {stamp [ns]: values}} of the joint
    states (positions), the applied voltages, x_c and x_r, as received by a probe (or read back from ``bag``).
    """
    topics = {names.JOINT_STATES: JointState, names.APPLIED_VOLTAGE: JointState, names.PLATE_POSE: PoseStamped,
              names.POSE_REFERENCE: PoseStamped}
    probe = Probe(topics, depth=100_000)
    recorder = BagRecorder(bag, [names.JOINT_STATES, names.APPLIED_VOLTAGE]) if bag is not None else None
    if recorder is not None:
        recorder.start()
    launcher = start(graph, composed)
    last = lambda: max((stamp_to_ns(m.header.stamp) for _, m in probe.take(names.JOINT_STATES)), default=-1)  # noqa
    try:
        # the plant starts paused (lockstep_graph) and resumes once the probe and the recorder subscribed: as fast
        # as it answers, the composed graph ran 5.5 s of simulated time before the probe's subscriptions matched
        unmatched = probe.wait_for_publishers(60.0)
        assert not unmatched, f"the probe never matched {unmatched}\n" + "\n".join(launcher.lines[-30:])
        assert recorder is None or recorder.wait_for_topics(timeout=20.0), "the recorder never matched its topics"
        assert set_parameter(probe, "/hexa_plant", "paused", False).successful
        assert wait_until(lambda: last() >= seconds * 1e9, 60 + 4 * seconds), "\n".join(launcher.lines[-30:])
        time.sleep(0.5)
    finally:
        codes = launcher.stop()
        if recorder is not None:
            recorder.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
    out = {}
    for topic in topics:
        key = "position" if topic == names.JOINT_STATES else "effort"
        convert = msg_to_pose if topics[topic] is PoseStamped else lambda m, k=key: np.array(getattr(m, k))
        out[topic] = {stamp_to_ns(m.header.stamp): convert(m) for _, m in probe.take(topic)}
    return out


def read_bag(path) -> dict[str, dict[int, np.ndarray]]:
    store = get_typestore(Stores.ROS2_JAZZY)
    out: dict[str, dict[int, np.ndarray]] = {}
    with Reader(path) as reader:
        for conn, _, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)
            values = msg.position if conn.topic == names.JOINT_STATES else msg.effort
            out.setdefault(conn.topic, {})[msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec] = np.array(values)
    return out


def assert_identical(a: dict[int, np.ndarray], b: dict[int, np.ndarray], what: str, seconds: float = SECONDS) -> None:
    common = sorted(set(a) & set(b))
    assert common and (common[-1] - common[0]) * 1e-9 >= seconds - 0.01, f"{what}: {len(common)} common stamps"
    worst = max(float(np.abs(a[s] - b[s]).max()) for s in common)
    assert worst == 0.0, f"{what}: differs by up to {worst:.3e} at common stamps"


def runner_trace(graph, seconds: float = RUN) -> dict[str, dict[int, np.ndarray]]:
    tr = ClosedLoop(graph).run(seconds + 0.005).arrays()
    as_dict = lambda key: dict(zip(tr["stamp"].tolist(), tr[key], strict=True))  # noqa: E731
    # the applied voltages stamped k are those held over the tick that ended at k (none before the first step)
    return {names.JOINT_STATES: as_dict("position"), names.PLATE_POSE: as_dict("current"),
            names.POSE_REFERENCE: as_dict("reference"),
            names.APPLIED_VOLTAGE: {s: v for s, v in as_dict("applied").items() if s > 0}}


@pytest.mark.lockstep
@pytest.mark.parametrize("task", ["helix", "contact"])
@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_lockstep_graph_equals_the_in_process_runner(tmp_path, composed, task):
    """What crosses DDS equals the in-process runner's trace, bit for bit. The contact trial in processes runs with
    both cores busy (two spinning processes beside the graph) and is recorded to a bag too: in lockstep the host's
    load shows in nothing that is computed, and the bag holds the same values.
    """
    graph = lockstep_graph(tmp_path, task)
    local = runner_trace(graph)
    busy = task == "contact" and not composed
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2 if busy else 0)]
    try:
        through_dds = run_graph(graph, composed, bag=tmp_path / "bag" if busy else None)
    finally:
        for b in burners:
            b.kill()
            b.wait()
    for topic, values in local.items():
        assert_identical(through_dds[topic], values, f"{topic} ({task}, {'composed' if composed else 'processes'})")
    if busy:
        recorded = read_bag(tmp_path / "bag")
        for topic in (names.JOINT_STATES, names.APPLIED_VOLTAGE):
            assert_identical(recorded[topic], local[topic], f"{topic} (the bag, {task})")
    if task == "contact":   # the touch happened: it is a contact trial, not free motion
        tr = ClosedLoop(graph).run(RUN).arrays()
        assert np.nanmax(np.linalg.norm(tr["true_force"], axis=1)) > 1.0


@pytest.mark.lockstep
def test_learning_trials_through_the_lockstep_graph_equal_in_process(tmp_path, hexa):
    """Two learning trials of the contact experiment (the demo's run_contact_graph against run_ilc): the iteration
    logs the supervisor publishes equal the in-process ones, value for value; ``hexa report BAG`` rebuilds them from
    the bag alone (bag_iterations.csv) with the contact figure.
    """
    through_dds = run_contact_graph(tmp_path / "bag", 1.0, IlcParams(), trials=2, echo=lambda line: None)
    local = run_ilc(1.0, IlcParams(), 2, keep=())
    assert all(log.contact > 0 for log in local.logs), "the trials touched the obstacle"
    assert through_dds == [{k: str(v) for k, v in iteration_values(log).items()} for log in local.logs]
    code, out, _ = hexa("report", str(tmp_path / "bag"), "--out", str(tmp_path / "report"))
    assert code == 0 and out.rstrip().endswith("2 learning iterations"), out
    assert (tmp_path / "report" / "bag_contact.png").stat().st_size > 10_000
    head, *rows = (tmp_path / "report" / "bag_iterations.csv").read_text().splitlines()
    assert [dict(zip(head.split(","), row.split(","), strict=True)) for row in rows] == [
        {k: v.replace(",", ";") for k, v in log.items()} for log in through_dds]


def test_an_unanswered_tick_is_reported_and_the_plant_waits(tmp_path):
    graph = sim_graph(tmp_path, clock="lockstep", pid_processes=True, hexa_plant={"lockstep_timeout": 1.0})
    probe = Probe({names.JOINT_STATES: JointState, names.DIAGNOSTICS: DiagnosticArray})
    launcher = start(graph)
    try:
        assert probe.wait_for(names.JOINT_STATES, 200, timeout=60), "\n".join(launcher.lines[-30:])
        launcher.processes["motor_4_pid"].kill()
        killed = time.monotonic()

        def plant_fault() -> str:
            return next((s.message for t, d in reversed(probe.take(names.DIAGNOSTICS)) for s in d.status
                         if t > killed and s.name == "/hexa_plant" and s.level == b"\x02"), "")
        assert wait_until(lambda: "unanswered" in plant_fault(), 10.0) is not None, plant_fault()
        # only the dead node's motor is named (its DDS publisher may outlive it by the lease duration)
        assert " by motor_4 (publishers: " in plant_fault(), plant_fault()
        stamps = lambda: {stamp_to_ns(m.header.stamp) for _, m in probe.take(names.JOINT_STATES)}  # noqa: E731
        before = max(stamps())
        time.sleep(1.5)
        assert max(stamps()) == before, "the plant never steps without every command of the tick"
    finally:
        launcher.stop()
        probe.close()

