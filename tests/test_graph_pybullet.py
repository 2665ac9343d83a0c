"""The sim graph on the PyBullet plant over real DDS: F/T sensor and its tare service, ground truth, contact with
an unknown surface, the reset service, and the helix.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from graph_tools import (
    assert_clean_exit,
    joints,
    last_stamp,
    poses,
    sim_graph,
    start,
    tracking_error,
    wait_in_graph_time,
    wait_until,
)
from sensor_msgs.msg import JointState

from hexa_cli.probe import Probe, call_trigger
from hexa_description import load_geometry
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import msg_to_vector, msg_to_wrench, pose_to_msg, stamp_to_seconds

pytestmark = [pytest.mark.slow, pytest.mark.graph]

GEOMETRY = load_geometry()
TOOL_WEIGHT = GEOMETRY.inertia.tool.mass * 9.81


@pytest.fixture
def observer():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.JOINT_STATES: JointState,
                 names.FT_WRENCH: WrenchStamped, names.TRUE_PLATE_POSE: PoseStamped,
                 names.TRUE_CONTACT_FORCE: Vector3Stamped, names.DIAGNOSTICS: DiagnosticArray})
    yield obs
    obs.close()


def at_rest(observer: Probe, seconds: float = 0.5) -> bool:
    """Whether every motor's encoder stayed within one count over the last ``seconds`` of the graph's time (the
    /joint_states stamps; half of its 200 Hz states at least).
    """
    stamped = [(stamp_to_seconds(m.header.stamp), m) for _, m in observer.take(names.JOINT_STATES)[-400:]]
    if not stamped:
        return False
    newest = max(t for t, _ in stamped)
    recent = [(0.0, m) for t, m in stamped if t > newest - seconds]
    if len(recent) < 0.5 * 200 * seconds:
        return False
    positions = joints(recent)[1]
    return bool(np.all(np.ptp(positions, axis=0) <= 1.01 * 0.006405358))


def wrenches(observer: Probe, seconds: float) -> np.ndarray:
    """The F/T readings stamped in the next ``seconds`` of the graph's time. Judged by the stamp, not by the
    receive time: readings published before a tare may arrive after it.
    """
    t_from = last_stamp(observer, names.FT_WRENCH)
    # in lockstep the graph's time runs as fast as the host lets it (0.38x real time here idle; 1 s of it took more
    # than 12 s of wall time beside the parallel pass): the wall-clock bound only says that the graph stopped
    assert wait_until(lambda: last_stamp(observer, names.FT_WRENCH) >= t_from + seconds, 60.0 * seconds), \
        "the graph's time stopped"
    msgs = [m for _, m in observer.take(names.FT_WRENCH) if t_from < stamp_to_seconds(m.header.stamp)]
    assert msgs and all(m.header.frame_id == names.FT_FRAME for m in msgs)
    return np.array([msg_to_wrench(m) for m in msgs])


def closure_mm(observer: Probe, t_from: float) -> np.ndarray:
    """The plant's per-second peak closure errors [mm] reported since ``t_from`` (monotonic receive time)."""
    values = [float(v.value) for t, d in observer.take(names.DIAGNOSTICS) if t >= t_from for s in d.status
              if s.name.endswith("hexa_plant") for v in s.values if v.key == "closure_error_mm"]
    assert values, "the plant reports its closure error in the diagnostics"
    return np.array(values)


@pytest.mark.lockstep
def test_helix_on_pybullet_with_ft_tare(tmp_path, observer):
    """At rest before the helix: the F/T reads the tool's weight, and after the zero service ~0. Then one helix
    turn: the true plate pose (ground truth) follows x_d, the plant's closure error stays <= 0.05 mm. In lockstep
    (the sim graph's default), so the figures do not depend on the host's load.
    """
    start_delay = 10.0
    graph = sim_graph(tmp_path, backend="pybullet", clock="lockstep", hexa_trajectory={"start_delay": start_delay})
    launcher = start(graph)
    try:
        for topic, count in ((names.FT_WRENCH, 50), (names.POSE_DESIRED, 1), (names.TRUE_PLATE_POSE, 1)):
            assert observer.wait_for(topic, count, timeout=40), f"{topic}\n" + "\n".join(launcher.lines[-30:])
        t_first = last_stamp(observer, names.POSE_DESIRED)
        # the PIDs hold their start angles until the first reference, then take the start pose (the arms sink
        # wherever they are unpowered: the gearbox friction is below their load; the plant runs before the PIDs
        # are up): wait until every motor holds within one count over half a second
        assert wait_in_graph_time(lambda: at_rest(observer), observer, t_first + start_delay - 3.0), \
            "the arms did not settle"
        at_rest_wrench = wrenches(observer, 1.0).mean(axis=0)
        np.testing.assert_allclose(at_rest_wrench, [0, 0, -TOOL_WEIGHT, 0, 0, 0], atol=0.05)
        reply = call_trigger(observer, names.ZERO_FT_SERVICE)
        assert reply.success, reply.message
        np.testing.assert_allclose(wrenches(observer, 1.0).mean(axis=0), 0.0, atol=0.03)
        # ground truth vs FK of the encoders at rest: within the encoder's and the backlash's resolution
        truth = poses(observer.take(names.TRUE_PLATE_POSE))[1][-20:, :3].mean(axis=0)
        fk = poses(observer.take(names.PLATE_POSE))[1][-20:, :3].mean(axis=0)
        assert np.linalg.norm(truth - fk) < 1.5e-3
        t_helix = time.monotonic()
        # the rest of the delay, the turn and its ramps
        assert wait_until(lambda: last_stamp(observer, names.TRUE_PLATE_POSE) >= t_first + start_delay + 9.5,
                          120.0), (t_first, last_stamp(observer, names.TRUE_PLATE_POSE), last_stamp(observer))
        time.sleep(1.5)   # the plant's last per-second diagnostics
        desired = observer.take(names.POSE_DESIRED)
        td, pd = poses(desired)
        t0 = td[np.argmax(np.linalg.norm(pd - pd[0], axis=1) > 1e-6)]  # the helix leaves its start pose
        err = tracking_error(observer.take(names.TRUE_PLATE_POSE), desired, t0 + 1.0, t0 + 9.0)
        rms = float(np.sqrt(np.mean(err ** 2)))
        assert len(err) >= 0.99 * (200.0 * 8.0 + 1), len(err)   # the ticks crossed DDS (see test_graph_sim.py)
        # measured 1.008 mm; 1.0-1.3 mm in the library (tests/test_plant.py's PD loop)
        assert rms <= 1.3e-3, f"true plate RMS error {rms * 1e3:.3f} mm on the helix"
        # measured 0.0085 mm at most; in process the helix keeps it below 0.01 mm (tests/test_plant.py)
        closure = closure_mm(observer, t_helix)
        assert closure.max() <= 0.05, closure
        # free space: the ground truth publishes a contact force, and it is exactly zero throughout the helix
        free = np.array([msg_to_vector(m) for _, m in observer.take(names.TRUE_CONTACT_FORCE)])
        assert len(free) >= 100 and np.abs(free).max() == 0.0, (len(free), np.abs(free).max(initial=0.0))
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)


def test_contact_with_an_unknown_surface_and_reset(tmp_path, observer):
    """A flat obstacle 2 mm below the tool: a pose reference 5 mm down presses it; the F/T sensor reads the
    contact force the ground truth reports; the reset service brings the robot home.
    """
    kin = HexaKinematics()
    # the PIDs stop commanding when the pose reference goes stale (hold_on_timeout false): the reset's home pose is
    # then the plant's, not pulled back toward where the press left the arms
    stop = {f"motor_{i}_pid": {"hold_on_timeout": False} for i in range(1, 7)}
    graph = sim_graph(tmp_path, drop=("hexa_trajectory", "hexa_supervisor"), backend="pybullet",
                      hexa_plant={"environment": "flat", "surface_height": -0.337, "ft_noise_scale": 0.0}, **stop)
    launcher = start(graph)
    pub = observer.node.create_publisher(PoseStamped, names.POSE_REFERENCE, qos.STATE_QOS)
    try:
        assert observer.wait_for(names.JOINT_STATES, 50, timeout=40), "\n".join(launcher.lines[-30:])
        target = np.array(GEOMETRY.home_pose) + [0.0, 0.0, -0.005, 0.0, 0.0, 0.0]
        for _ in range(60):
            pub.publish(pose_to_msg(target, observer.node.get_clock().now().to_msg()))
            time.sleep(0.05)
        force = np.array([msg_to_vector(m) for _, m in observer.take(names.TRUE_CONTACT_FORCE)][-20:]).mean(axis=0)
        assert force[2] > 2.0, f"pressing 3 mm into the surface: contact force {force}"
        ft = np.array([msg_to_wrench(m) for _, m in observer.take(names.FT_WRENCH)][-20:]).mean(axis=0)
        assert ft[2] == pytest.approx(force[2] - TOOL_WEIGHT, abs=0.1)
        time.sleep(1.0)  # the reference goes stale: the PIDs stop commanding
        reply = call_trigger(observer, names.RESET_SERVICE)
        assert reply.success, reply.message
        # the first state stamped after the answer (states from before the reset, the arms sunk at 0 V, may still
        # be in flight; after it they sink again: the PIDs' reference is stale)
        asked = time.time()
        after_reset = lambda: [s for s in observer.take(names.JOINT_STATES)   # noqa: E731
                               if stamp_to_seconds(s[1].header.stamp) > asked]
        assert wait_until(after_reset, 5.0) is not None
        after = joints(after_reset())[1][0]
        # home, with each rotor half the backlash behind its arm, read in whole encoder counts (not the states
        # before the press: they depend on how far the arms sank before the PIDs were up, the gearbox friction
        # being below their gravity load)
        np.testing.assert_allclose(after, kin.inverse(GEOMETRY.home_pose) - 0.0087 / 2, atol=0.0065)
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)
