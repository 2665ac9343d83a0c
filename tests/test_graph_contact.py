"""The hybrid supervisor in the sim graph on the PyBullet plant over real DDS:
one learning trial through the graph agrees with the same trial in-process; the supervisor's services (tare
forwarding, learning, collision latch and reset) and its live, validated parameters.
"""
from __future__ import annotations

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from graph_tools import assert_clean_exit, last_stamp, poses, sim_graph, start, wait_in_graph_time, wait_until
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from test_graph_pybullet import at_rest

from hexa_cli.probe import Probe, call_trigger, get_parameter, set_parameter
from hexa_control.experiments.contact_experiment import ContactConfig
from hexa_description import load_geometry
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_pose, msg_to_vector, msg_to_wrench, stamp_to_ns

pytestmark = [pytest.mark.slow, pytest.mark.graph]

SUPERVISOR = "/hexa_supervisor"
IMPEDANCE, FORCE_ERROR, ITERATION = (f"{SUPERVISOR}/{t}" for t in ("impedance", "force_error", "iteration"))
K_Z, ZETA_Z = 6 + 2, 12 + 2   # ~/impedance: rows B_d, K_d, zeta over x, y, z, alpha, beta, gamma
HOME = np.asarray(load_geometry().home_pose, dtype=float)


def supervisor_diagnostics(probe: Probe) -> list[dict]:
    return [{v.key: v.value for v in s.values} | {"message": s.message} for _, d in probe.take(names.DIAGNOSTICS)
            for s in d.status if s.name == SUPERVISOR]


@pytest.mark.lockstep
def test_the_supervisors_services_and_parameters_on_the_lockstep_graph(tmp_path):
    """The tare forwarded, a learning trial framed by the services, its ~/iteration, ~/impedance and ~/force_error,
    ~/reset_learning, the compliance, live parameters (zeta_policy reject and project), the collision latch and its
    reset. In lockstep, with the trial's moments taken in the graph's time: on clock wall a loaded CI host could not
    keep the PyBullet graph's rate, and the plate pressed 2.2 N where 3 N was the bound. What the trial computes is
    compared with in-process in test_graph_lockstep.py, where it is exactly equal; the services on clock wall
    through the bridge in test_graph_hw.py and test_panel.py.
    """
    setup = ContactConfig()
    trial, env = setup.trial, setup.environment
    start_delay = 10.0
    graph = sim_graph(tmp_path, backend="pybullet", clock="lockstep",
                      hexa_plant={"environment": "flat", "surface_height": env.height,
                                  "surface_stiffness": env.stiffness},
                      hexa_supervisor={"selection": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
                                       "collision_force": setup.safety.collision_force},
                      hexa_trajectory={"mode": "point_to_point", "segment_time": trial.segment,
                                       "waypoints": trial.waypoints(HOME).ravel().tolist(),
                                       "start_delay": start_delay})
    probe = Probe({names.POSE_DESIRED: PoseStamped, names.POSE_REFERENCE: PoseStamped, names.PLATE_POSE: PoseStamped,
                   names.JOINT_STATES: JointState, names.FT_WRENCH: WrenchStamped,
                   names.TRUE_CONTACT_FORCE: Vector3Stamped,
                   names.DIAGNOSTICS: DiagnosticArray, IMPEDANCE: Float64MultiArray, FORCE_ERROR: WrenchStamped,
                   ITERATION: DiagnosticArray})
    launcher = start(graph)
    try:
        assert probe.wait_for(names.POSE_DESIRED, 1, timeout=40), "\n".join(launcher.lines[-30:])
        t_first = last_stamp(probe, names.POSE_DESIRED)
        assert wait_in_graph_time(lambda: at_rest(probe), probe, t_first + start_delay - 3.0), \
            "the arms did not settle"
        reply = call_trigger(probe, f"{SUPERVISOR}/zero_ft_sensor")
        assert reply.success and "forwarded" in reply.message, reply.message
        # one trial: from hold (0.5 s before the move) to the end of the dwell, in the graph's time
        graph_time = lambda t: wait_until(lambda: last_stamp(probe) >= t, 120.0) is not None   # noqa: E731
        assert graph_time(t_first + start_delay - trial.hold)
        assert call_trigger(probe, f"{SUPERVISOR}/start_learning").success
        assert graph_time(last_stamp(probe) + trial.duration)
        reply = call_trigger(probe, f"{SUPERVISOR}/stop_learning")
        assert reply.success, reply.message
        graph_log = dict(item.split("=", 1) for item in reply.message.split(", "))
        # pressing harder than f_d = 0 in contact: K_d learns down (eq. 31)
        assert int(graph_log["contact_samples"]) > 0 and float(graph_log["next_stiffness"]) < 1000.0, graph_log
        # ~/iteration carries the same log; ~/impedance the learnt K_d of z (row K_d, column z) once the next
        # steps run with it; ~/force_error (f_d - f in the task frame) was published while pressing
        assert wait_until(lambda: probe.take(ITERATION), 30.0) is not None, "no ~/iteration message"
        topic_log = {v.key: v.value for v in probe.take(ITERATION)[-1][1].status[0].values}
        for key, value in topic_log.items():   # the reply: "key=value, ...", numbers to 6 significant digits,
            shown = reply.message.split(f"{key}=", 1)[1]   # the notes last (they may hold ", ")
            shown = shown if key == "notes" else shown.split(", ", 1)[0]
            try:
                assert float(shown) == pytest.approx(float(value), rel=1e-5, abs=1e-9), (key, shown, value)
            except ValueError:
                assert shown == value, (key, shown, value)
        initial_k = probe.take(IMPEDANCE)[0][1].data[K_Z]
        learnt = float(topic_log["next_stiffness"])
        assert wait_until(lambda: abs(probe.take(IMPEDANCE)[-1][1].data[K_Z] - learnt) < 1e-6 * learnt, 30.0), (
            probe.take(IMPEDANCE)[-1][1].data[K_Z], learnt)
        # ~/force_error is f_d - f_a in the task frame, f_a = R(x_c) w the tared F/T reading turned into {O}, from
        # the x_c and the reading of the same tick (lockstep: every step has both stamped alike)
        errors = {stamp_to_ns(m.header.stamp): msg_to_wrench(m, "task") for _, m in probe.take(FORCE_ERROR)}
        readings = {stamp_to_ns(m.header.stamp): msg_to_wrench(m) for _, m in probe.take(names.FT_WRENCH)}
        plate = {stamp_to_ns(m.header.stamp): msg_to_pose(m) for _, m in probe.take(names.PLATE_POSE)}
        f_d = np.asarray(get_parameter(probe, SUPERVISOR, "force_desired"), dtype=float)
        task = Rotation.from_euler("ZYX", get_parameter(probe, SUPERVISOR, "task_frame")).as_matrix()
        ticks = sorted(set(errors) & set(readings) & set(plate))
        assert len(ticks) > 0.9 * len(errors) > 100, (len(ticks), len(errors))
        for tick in ticks:
            rot = task.T @ Rotation.from_euler("ZYX", plate[tick][3:]).as_matrix()
            f_a = np.concatenate([rot @ readings[tick][:3], rot @ readings[tick][3:]])
            np.testing.assert_allclose(errors[tick], f_d - f_a, rtol=0, atol=1e-9, err_msg=str(tick))
        pressing = np.array([errors[t][2] for t in ticks])
        assert pressing.min() < -1.0, pressing.min()   # the plate pressed, harder than f_d = 0 (F_z up on it)
        # ~/reset_learning: back to the B_d, K_d parameters
        reply = call_trigger(probe, f"{SUPERVISOR}/reset_learning")
        assert reply.success, reply.message
        assert wait_until(lambda: probe.take(IMPEDANCE)[-1][1].data[K_Z] == initial_k, 30.0), (
            probe.take(IMPEDANCE)[-1][1].data[K_Z], initial_k)
        true_force = np.array([msg_to_vector(m)[2] for _, m in probe.take(names.TRUE_CONTACT_FORCE)])
        assert true_force.max() > 3.0, "the plate touched the obstacle"
        # the compliance: while pressing, x_r sits above x_d
        _, ref = poses(probe.take(names.POSE_REFERENCE))
        _, des = poses(probe.take(names.POSE_DESIRED))
        assert ref[-1, 2] - des[-1, 2] > 0.005, (ref[-1], des[-1])

        # live parameters: an under-damped request is refused under 'reject' and projected under 'project'
        assert set_parameter(probe, SUPERVISOR, "zeta_policy", "reject").successful
        refused = set_parameter(probe, SUPERVISOR, "damping", [1000.0, 1000.0, 1.0, 1.0, 1.0, 1.0])
        assert not refused.successful and "eq. 26" in refused.reason, refused.reason
        assert set_parameter(probe, SUPERVISOR, "zeta_policy", "project").successful
        damping = get_parameter(probe, SUPERVISOR, "damping")
        assert set_parameter(probe, SUPERVISOR, "damping", [1000.0, 1000.0, 1.0, 1.0, 1.0, 1.0]).successful
        zeta_min = get_parameter(probe, SUPERVISOR, "zeta_min")
        # projected: K_d of z lowered until zeta of z is back at zeta_min (eq. 26)
        projected = lambda: probe.take(IMPEDANCE)[-1][1].data   # noqa: E731
        assert wait_until(lambda: projected()[ZETA_Z] == pytest.approx(zeta_min, rel=1e-9), 30.0), projected()
        assert projected()[K_Z] < initial_k, (projected()[K_Z], initial_k)
        assert set_parameter(probe, SUPERVISOR, "damping", damping).successful
        # a collision threshold below the pressing force: retract, latch, report; reset releases it
        assert not any("collision" in d["message"] for d in supervisor_diagnostics(probe)), "a collision in the trial"
        # the reference at rest before (the damping just set back moves it: a loaded CI host read it 4.3 mm before its
        # new rest) and after (it retracts at the speed limit, 50 mm/s)
        def settled() -> bool:
            z = poses(probe.take(names.POSE_REFERENCE))[1][-20:, 2]
            return len(z) == 20 and np.ptp(z) < 1e-4
        assert wait_until(settled, 30.0) is not None, "the reference did not come to rest in contact"
        z_before = poses(probe.take(names.POSE_REFERENCE))[1][-1, 2]
        assert set_parameter(probe, SUPERVISOR, "collision_force", 1.0).successful
        assert wait_until(lambda: any("collision" in d["message"] for d in supervisor_diagnostics(probe)), 30.0)
        assert wait_until(settled, 30.0) is not None
        z_after = poses(probe.take(names.POSE_REFERENCE))[1][-1, 2]
        assert z_after - z_before == pytest.approx(0.01, abs=0.003)   # retract_distance up the contact normal
        assert set_parameter(probe, SUPERVISOR, "collision_force", setup.safety.collision_force).successful
        reply = call_trigger(probe, f"{SUPERVISOR}/reset_collision")
        assert reply.success and reply.message == "collision released", reply.message
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
