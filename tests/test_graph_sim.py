"""The sim node graph over real DDS: helix tracking, live parameters, faults (issue: node graph)."""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import joints, kill_and_wait_for_zero_volts, poses, sim_graph, start, tracking_error
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
from sensor_msgs.msg import JointState

from hexa_control.report import resample
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.cli.bag import BagRecorder, play_bag
from hexa_msgs_py.convert import pose_to_msg
from hexa_msgs_py.probe import Probe, set_parameter

pytestmark = [pytest.mark.slow, pytest.mark.graph]

RATE = 200.0  # the graph's default /joint_states rate [Hz]


@pytest.fixture
def observer():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped,
                    names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState,
                    names.APPLIED_VOLTAGE: JointState, names.DIAGNOSTICS: DiagnosticArray})
    yield obs
    obs.close()


@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_helix_tracking_and_live_gains(tmp_path, composed):
    observer = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped,
                      names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState})
    try:
        helix_tracking_and_live_gains(tmp_path, observer, composed)
    finally:
        observer.close()


def helix_tracking_and_live_gains(tmp_path, observer, composed):
    # 21 s of helix: 2.5 turns of 25 mm radius, 8 s each, 15 mm of descent in all (6 mm per turn)
    graph = sim_graph(tmp_path, hexa_trajectory={"turns": 2.5, "rise": 0.006})
    recorder = BagRecorder(tmp_path / "bag", [names.JOINT_STATES, names.PLATE_POSE])
    recorder.start()
    launcher = start(graph, composed)
    try:
        assert observer.wait_for(names.POSE_DESIRED, 1, timeout=40), "\n".join(launcher.lines[-30:])
        t_start = time.monotonic()
        time.sleep(2.5 + 12.5)  # start_delay, then 12.5 s of motion
        # 1. plate tracking over the first 12 s of motion, after the first second (this VM's freezes of up to
        # 150 ms leave single spikes of several mm; the longer the window, the less one of them weighs)
        desired = observer.take(names.POSE_DESIRED)
        t0 = poses(desired)[0][0] + 2.5  # motion starts after start_delay
        err = tracking_error(observer.take(names.PLATE_POSE), desired, t0 + 1.0, t0 + 12.0)
        rms = float(np.sqrt(np.mean(err ** 2)))
        assert len(err) > 0.6 * RATE * 11.0  # enough samples (the plant pauses while this VM stalls it)
        # typically 0.45-0.6 mm; a stall of this VM pauses the plant while the trajectory's wall clock runs on, so
        # the plate falls behind by the stall's worth of motion (20 mm/s x 60-90 ms) and catches up: runs with
        # several stalls measured 1.1-1.6 mm, and a clean-clone run (ten processes on 2 cores) 3.0 mm
        assert rms <= 4e-3, f"RMS plate error {rms * 1e3:.3f} mm"
        # 2. /joint_states rate: every tick is one period after the previous one, and the received rate is the
        # plant's, less its pauses: the simulated world pauses when this VM stalls the plant's process for more
        # than 25 ms (measured here: 170-185 Hz received in loaded full runs, 192-195 Hz for a plant alone)
        js = [(t, m) for t, m in observer.take(names.JOINT_STATES) if t > t_start + 1.0]
        recv = np.array([t for t, _ in js])
        rate = (len(recv) - 1) / (recv[-1] - recv[0])
        assert rate >= 0.8 * RATE, f"/joint_states at {rate:.1f} Hz"
        steps = np.diff(joints(js)[0])
        on_time = np.mean(np.abs(steps - 1.0 / RATE) < 1e-4)
        assert on_time >= 0.95, f"only {on_time:.1%} of the stamps are one period apart"
        # 3. a live gain change takes effect; an invalid one is refused. With the feedforward, the velocity
        # term and the integral on, kp hardly matters (the error is the encoder's); so they go first, then the
        # error of the bare P loop is measured at the graph's kp (40) and at an 80th of it.
        for name in ("kff", "kd", "ki"):
            result = set_parameter(observer, "/motor_1_pid", name, 0.0)
            assert result.successful, result.reason
        nominal = motor_error_over(observer, 0, 2.0)
        result = set_parameter(observer, "/motor_1_pid", "kp", 0.5)
        assert result.successful, result.reason
        weak = motor_error_over(observer, 0, 2.0)
        assert weak > 2 * nominal, f"motor 1 RMS error {nominal:.2e} rad at kp = 40, {weak:.2e} rad at kp = 0.5"
        refused = set_parameter(observer, "/motor_1_pid", "kp", -3.0)
        assert not refused.successful and "out of range" in refused.reason, refused.reason
    finally:
        codes = launcher.stop()
        recorded = recorder.stop()
    assert launcher.exits == [], launcher.exits
    assert all(code == 0 for code in codes.values()), codes
    # 4. the bag holds what crossed DDS, and replays every message to a fresh subscriber
    with Reader(tmp_path / "bag") as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        offered = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
        conn = [c for c in reader.connections if c.topic == names.JOINT_STATES]
        store = get_typestore(Stores.ROS2_JAZZY)
        stamps = [store.deserialize_cdr(raw, c.msgtype).header.stamp
                  for c, _, raw in reader.messages(connections=conn)]
    assert counts == recorded
    # the recorder subscribed once it discovered the publisher: from then on it has every message the probe saw
    bag_ns = [s.sec * 10 ** 9 + s.nanosec for s in stamps]
    seen = [m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec for _, m in observer.take(names.JOINT_STATES)]
    first, last = max(bag_ns[0], seen[0]), min(bag_ns[-1], seen[-1])  # the window both were listening
    assert last - first > 10e9
    assert [t for t in bag_ns if first <= t <= last] == [t for t in seen if first <= t <= last]
    assert all(offered.values()), "offered QoS profiles are in the metadata"
    fresh = Probe({names.JOINT_STATES: JointState})
    try:
        played = play_bag(tmp_path / "bag", rate=4.0, topics=[names.JOINT_STATES], wait_for_subscribers=5.0)
        assert played[names.JOINT_STATES] == recorded[names.JOINT_STATES]
        assert fresh.wait_for(names.JOINT_STATES, played[names.JOINT_STATES], timeout=10.0)
        assert len(fresh.take(names.JOINT_STATES)) == played[names.JOINT_STATES]
    finally:
        fresh.close()


def motor_error_over(observer, k: int, seconds: float) -> float:
    """RMS of theta_r - theta of motor k over the next ``seconds``, after 0.5 s for the change to act."""
    t_from = time.time() + 0.5
    time.sleep(0.5 + seconds)
    return motor_error(observer, k, t_from, t_from + seconds)


def motor_error(observer, k: int, t_from: float, t_to: float) -> float:
    """RMS of theta_r - theta [rad] for motor k over stamps in [t_from, t_to]."""
    tr, ref = joints(observer.take(names.JOINT_REFERENCE))
    tm, meas = joints(observer.take(names.JOINT_STATES))
    m = (tm >= t_from) & (tm <= t_to)
    return float(np.sqrt(np.mean((resample(tm[m], tr, ref[:, k:k + 1])[:, 0] - meas[m, k]) ** 2)))


def test_killed_pid_gets_zero_volts_within_the_timeout(tmp_path, observer):
    timeout = 0.1
    graph = sim_graph(tmp_path, hexa_plant={"command_timeout": timeout})
    launcher = start(graph)
    try:
        assert observer.wait_for(names.POSE_DESIRED, 1, timeout=40)
        time.sleep(2.0)
        delay = kill_and_wait_for_zero_volts(launcher, observer, names.APPLIED_VOLTAGE, "motor_3_pid", 2, settle=0.5)
        # the last command was sent before the kill; 0 V must follow within the timeout of its arrival, sampled at
        # 100 Hz (+10 ms); the plant may take that last command in a few ms late when this VM stalls its process
        # (+10 ms: one run measured 113 ms)
        assert delay <= timeout + 0.02, f"0 V after {delay * 1e3:.0f} ms"
        time.sleep(1.2)
        msgs = [s.message for _, d in observer.take(names.DIAGNOSTICS) for s in d.status
                if s.name.endswith("hexa_plant")]
        assert any("motor_3" in m and "timeout" in m for m in msgs), msgs[-3:]
    finally:
        launcher.stop()
    assert [name for name, _ in launcher.exits] == ["motor_3_pid"]


def test_unreachable_reference_holds_the_last_valid_one(tmp_path, observer):
    kin = HexaKinematics()
    graph = sim_graph(tmp_path, drop=("hexa_trajectory", "hexa_supervisor"))
    launcher = start(graph)
    pub = observer.node.create_publisher(PoseStamped, names.POSE_REFERENCE, qos.STATE_QOS)
    try:
        assert observer.wait_for(names.PLATE_POSE, 1, timeout=40)
        target = np.array(kin.geometry.home_pose) + [0.01, -0.005, -0.01, 0.0, 0.05, 0.0]
        unreachable = np.array(kin.geometry.home_pose) + [0.0, 0.0, -0.2, 0.0, 0.0, 0.0]
        stamp = lambda: observer.node.get_clock().now().to_msg()
        for _ in range(60):  # a reference stream at 20 Hz for 3 s (the PIDs stop on a stale reference)
            pub.publish(pose_to_msg(target, stamp()))
            time.sleep(0.05)
        settled = poses(observer.take(names.PLATE_POSE))[1][-100:, :3].mean(axis=0)  # the last 0.5 s
        assert np.abs(settled - target[:3]).max() < 1e-3
        observer.clear()
        for _ in range(40):
            pub.publish(pose_to_msg(unreachable, stamp()))
            time.sleep(0.05)
        refs = joints(observer.take(names.JOINT_REFERENCE))[1]
        assert len(refs) > 0
        np.testing.assert_allclose(refs, np.tile(kin.inverse(target), (len(refs), 1)), atol=1e-9)
        held = poses(observer.take(names.PLATE_POSE))[1][:, :3]
        # holding, not heading 0.2 m away: on average at the target; single readings flicker by encoder
        # counts (0.367 deg = 0.64 mm at an arm tip), and a VM stall of a PID process can kick the plate for a
        # moment (8.8 mm seen in a clean-clone run)
        assert np.abs(held.mean(axis=0) - target[:3]).max() < 1e-3, "the plate must hold still"
        assert np.abs(held - target[:3]).max() < 15e-3
        msgs = [s.message for _, d in observer.take(names.DIAGNOSTICS) for s in d.status
                if s.name.endswith("hexa_kinematics")]
        assert any("outside the workspace" in m for m in msgs), msgs[-3:]
    finally:
        launcher.stop()
