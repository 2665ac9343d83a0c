"""The sim node graph over real DDS: helix tracking, live parameters, faults."""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import (
    assert_clean_exit,
    joints,
    kill_and_wait_for_zero_volts,
    last_stamp,
    poses,
    sim_graph,
    start,
    tracking_error,
    wait_until,
)
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
from sensor_msgs.msg import JointState

from hexa_cli.bag import BagRecorder, play_bag
from hexa_cli.probe import Probe, set_parameter
from hexa_control.experiments.report import resample
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import pose_to_msg

pytestmark = [pytest.mark.slow, pytest.mark.graph]

RATE = 200.0  # the graph's default /joint_states rate [Hz]


@pytest.fixture
def observer():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped,
                    names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState,
                    names.APPLIED_VOLTAGE: JointState, names.DIAGNOSTICS: DiagnosticArray})
    yield obs
    obs.close()


@pytest.mark.lockstep
@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_helix_tracking_and_live_gains(tmp_path, composed):
    observer = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped,
                      names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState})
    try:
        helix_tracking_and_live_gains(tmp_path, observer, composed)
    finally:
        observer.close()


def helix_tracking_and_live_gains(tmp_path, observer, composed):
    # lockstep, the sim graph's default (simulated time: what it computes does not depend on the host's load);
    # 21 s of helix: 2.5 turns of 25 mm radius, 8 s each, 15 mm of descent in all (6 mm per turn)
    graph = sim_graph(tmp_path, clock="lockstep", hexa_trajectory={"turns": 2.5, "rise": 0.006})
    recorder = BagRecorder(tmp_path / "bag", [names.JOINT_STATES, names.PLATE_POSE])
    recorder.start()
    launcher = start(graph, composed)
    try:
        assert observer.wait_for(names.POSE_DESIRED, 1, timeout=40), "\n".join(launcher.lines[-30:])
        t_first = last_stamp(observer, names.POSE_DESIRED)
        assert wait_until(lambda: last_stamp(observer) >= t_first + 2.5 + 12.5, 60.0), "\n".join(launcher.lines[-30:])
        # 1. plate tracking (FK of the encoders against x_d) over the first 12 s of motion, after the first second
        desired = observer.take(names.POSE_DESIRED)
        td, pd = poses(desired)
        t0 = td[np.argmax(np.linalg.norm(pd - pd[0], axis=1) > 1e-9)]  # the helix leaves its start pose
        err = tracking_error(observer.take(names.PLATE_POSE), desired, t0 + 1.0, t0 + 12.0)
        rms = float(np.sqrt(np.mean(err ** 2)))
        # measured 0.411 mm in processes and composed (a lost sample moves the figure by 0.001 mm): the bound of
        # the first graph test
        assert rms <= 1e-3, f"RMS plate error {rms * 1e3:.3f} mm"
        # 2. the ticks of the window crossed DDS, one period apart (a probe sharing the test's process with the bag
        # recorder may lose one from the publisher's keep-last-10 history now and then: 2200 of 2201 seen once)
        assert len(err) >= 0.99 * (11.0 * RATE + 1), len(err)
        periods = np.diff(joints(observer.take(names.JOINT_STATES))[0]) * RATE
        np.testing.assert_allclose(periods, np.round(periods), atol=1e-6)
        assert np.mean(np.round(periods) == 1) >= 0.99, "stamps one period apart"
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
    assert_clean_exit(launcher, codes)
    # 4. the bag holds what crossed DDS, and replays every message to a fresh subscriber
    with Reader(tmp_path / "bag") as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        offered = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
        conn = [c for c in reader.connections if c.topic == names.JOINT_STATES]
        store = get_typestore(Stores.ROS2_JAZZY)
        stamps = [store.deserialize_cdr(raw, c.msgtype).header.stamp
                  for c, _, raw in reader.messages(connections=conn)]
    assert counts == recorded
    # the recorder subscribed once it discovered the publisher: from then on it has every tick the probe saw
    bag_ns = [s.sec * 10 ** 9 + s.nanosec for s in stamps]
    seen = [m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec for _, m in observer.take(names.JOINT_STATES)]
    first, last = max(bag_ns[0], seen[0]), min(bag_ns[-1], seen[-1])  # the window both were listening
    assert last - first > 10e9
    # the stamps (the lockstep plant re-sends a tick nobody answered yet, so one stamp may come several times)
    assert sorted({t for t in bag_ns if first <= t <= last}) == sorted({t for t in seen if first <= t <= last})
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
    """RMS of theta_r - theta of motor k over the next ``seconds`` of the graph's time, after 0.5 s for the change
    to act.
    """
    t_from = last_stamp(observer) + 0.5
    assert wait_until(lambda: last_stamp(observer) >= t_from + seconds, 20.0) is not None, "the graph stopped"
    return motor_error(observer, k, t_from, t_from + seconds)


def motor_error(observer, k: int, t_from: float, t_to: float) -> float:
    """RMS of theta_r - theta [rad] for motor k over stamps in [t_from, t_to]."""
    tr, ref = joints(observer.take(names.JOINT_REFERENCE))
    tm, meas = joints(observer.take(names.JOINT_STATES))
    m = (tm >= t_from) & (tm <= t_to)
    return float(np.sqrt(np.mean((resample(tm[m], tr, ref[:, k:k + 1])[:, 0] - meas[m, k]) ** 2)))


def test_killed_pid_gets_zero_volts_within_the_timeout(tmp_path, observer):
    timeout = 0.1
    graph = sim_graph(tmp_path, pid_processes=True, hexa_plant={"input_timeout": timeout})
    launcher = start(graph)
    try:
        assert observer.wait_for(names.POSE_DESIRED, 1, timeout=40)
        time.sleep(2.0)
        zero, ticks = kill_and_wait_for_zero_volts(launcher, observer, names.APPLIED_VOLTAGE, "motor_3_pid", 2,
                                                   settle=0.5)
        # clock:=wall (the plant's command timeout is a wall-clock feature). The last command was sent before the
        # kill; the motor gets 0 V at the first 200 Hz tick after the timeout of its arrival: within the timeout plus
        # 20 ms of the plant's simulated time, the ticks it simulated after the kill. Measured with both cores loaded
        # (two busy loops and the in-process demo beside the graph), five runs: 0 V from 90-102 ms after the kill,
        # 18-20 ticks driven. A clean clone's run saw the plant publish nothing for 1002 ms after the kill, then 0 V:
        # a plant stall (the world paused through it: 0 ticks driven), which a wall-clock bound would fail
        assert ticks / RATE <= timeout + 0.02, f"motor 3 driven {ticks} ticks after the kill (0 V {zero * 1e3:.0f} ms)"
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
        # a reference stream at 20 Hz (the PIDs stop on a stale reference) until the plate's mean over its last 100
        # states (0.5 s) is at the target, for 3 s on an idle host; a loaded CI host had the plate 52 mm away after
        # those 3 s, still on its way
        def settled() -> bool:
            pub.publish(pose_to_msg(target, stamp()))
            last = poses(observer.take(names.PLATE_POSE))[1][-100:, :3].mean(axis=0)
            return bool(np.abs(last - target[:3]).max() < 1e-3)
        assert wait_until(settled, 30.0) is not None, poses(observer.take(names.PLATE_POSE))[1][-1]
        observer.clear()
        for _ in range(40):
            pub.publish(pose_to_msg(unreachable, stamp()))
            time.sleep(0.05)
        refs = joints(observer.take(names.JOINT_REFERENCE))[1]
        assert len(refs) > 0
        np.testing.assert_allclose(refs, np.tile(kin.inverse(target), (len(refs), 1)), atol=1e-9)
        held = poses(observer.take(names.PLATE_POSE))[1][:, :3]
        # holding, not heading 0.2 m away: on average at the target; single readings flicker by encoder counts
        # (0.367 deg = 0.64 mm at an arm tip). Measured with both cores loaded (two busy loops and the in-process
        # demo beside the graph), five runs: mean within 0.002-0.063 mm, single readings within 0.98-2.43 mm
        print(f"held plate: mean off by {np.abs(held.mean(axis=0) - target[:3]).max() * 1e3:.3f} mm, single readings "
              f"by up to {np.abs(held - target[:3]).max() * 1e3:.3f} mm")
        assert np.abs(held.mean(axis=0) - target[:3]).max() < 1e-3, "the plate must hold still"
        assert np.abs(held - target[:3]).max() < 3e-3
        msgs = [s.message for _, d in observer.take(names.DIAGNOSTICS) for s in d.status
                if s.name.endswith("hexa_kinematics")]
        assert any("outside the workspace" in m for m in msgs), msgs[-3:]
    finally:
        launcher.stop()
