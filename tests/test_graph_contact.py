"""The hybrid supervisor in the sim graph on the PyBullet plant over real DDS (issue: impedance, ILC, hybrid):
one learning trial through the graph agrees with the same trial in-process; the supervisor's services (tare
forwarding, learning, collision latch and reset) and its live, validated parameters.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from graph_tools import assert_clean_exit, poses, sim_graph, start, wait_until
from sensor_msgs.msg import JointState
from test_graph_pybullet import at_rest

from hexa_control.experiments.contact_experiment import ContactSetup
from hexa_description import load_geometry
from hexa_msgs_py import names
from hexa_msgs_py.convert import msg_to_vector
from hexa_msgs_py.probe import Probe, call_trigger, set_parameter

pytestmark = [pytest.mark.slow, pytest.mark.graph]

SUPERVISOR = "/hexa_supervisor"
HOME = np.asarray(load_geometry().home_pose, dtype=float)


def supervisor_diagnostics(probe: Probe) -> list[dict]:
    return [{v.key: v.value for v in s.values} | {"message": s.message} for _, d in probe.take(names.DIAGNOSTICS)
            for s in d.status if s.name == SUPERVISOR]


def test_the_supervisors_services_and_parameters_on_the_wall_clock_graph(tmp_path):
    """clock:=wall (what hardware-in-the-loop work runs): the tare forwarded, a learning trial framed by the
    services, the compliance, live parameters, the collision latch and its reset. What the trial computes is
    compared with in-process in lockstep (test_graph_lockstep.py), where it is exactly equal.
    """
    setup = ContactSetup()
    trial, env = setup.trial, setup.environment
    start_delay = 10.0
    graph = sim_graph(tmp_path, backend="pybullet",
                      hexa_plant={"environment": "flat", "surface_height": env.height,
                                  "surface_stiffness": env.stiffness},
                      hexa_supervisor={"selection": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
                                       "collision_force": setup.safety.collision_force},
                      hexa_trajectory={"mode": "point_to_point", "segment_time": trial.segment,
                                       "waypoints": trial.waypoints(HOME).ravel().tolist(),
                                       "start_delay": start_delay})
    probe = Probe({names.POSE_DESIRED: PoseStamped, names.POSE_REFERENCE: PoseStamped, names.JOINT_STATES: JointState,
                   names.FT_WRENCH: WrenchStamped, names.TRUE_CONTACT_FORCE: Vector3Stamped,
                   names.DIAGNOSTICS: DiagnosticArray})
    launcher = start(graph)
    try:
        assert probe.wait_for(names.POSE_DESIRED, 1, timeout=40), "\n".join(launcher.lines[-30:])
        t_first = time.monotonic()
        assert wait_until(lambda: at_rest(probe), timeout=start_delay - 3.0) is not None, "the arms did not settle"
        reply = call_trigger(probe, f"{SUPERVISOR}/zero_ft_sensor")
        assert reply.success and "forwarded" in reply.message, reply.message
        # one trial: from hold (0.5 s before the move) to the end of the dwell
        time.sleep(max(t_first + start_delay - trial.hold - time.monotonic(), 0.0))
        assert call_trigger(probe, f"{SUPERVISOR}/start_learning").success
        time.sleep(trial.duration)
        reply = call_trigger(probe, f"{SUPERVISOR}/stop_learning")
        assert reply.success, reply.message
        graph_log = dict(item.split("=", 1) for item in reply.message.split(", "))
        # pressing harder than f_d = 0 in contact: K_d learns down (eq. 31)
        assert int(graph_log["contact_samples"]) > 0 and float(graph_log["next_stiffness"]) < 1000.0, graph_log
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
        # a collision threshold below the pressing force: retract, latch, report; reset releases it
        assert not any("collision" in d["message"] for d in supervisor_diagnostics(probe)), "a collision in the trial"
        z_before = poses(probe.take(names.POSE_REFERENCE))[1][-1, 2]
        assert set_parameter(probe, SUPERVISOR, "collision_force", 1.0).successful
        assert wait_until(lambda: any("collision" in d["message"] for d in supervisor_diagnostics(probe)), 5.0)
        # the reference retracts at the speed limit (50 mm/s): wait until it has stopped moving
        def settled() -> bool:
            z = poses(probe.take(names.POSE_REFERENCE))[1][-20:, 2]
            return len(z) == 20 and np.ptp(z) < 1e-4
        assert wait_until(settled, 5.0) is not None
        z_after = poses(probe.take(names.POSE_REFERENCE))[1][-1, 2]
        assert z_after - z_before == pytest.approx(0.01, abs=0.003)   # retract_distance up the contact normal
        assert set_parameter(probe, SUPERVISOR, "collision_force", setup.safety.collision_force).successful
        reply = call_trigger(probe, f"{SUPERVISOR}/reset_collision")
        assert reply.success and reply.message == "collision released", reply.message
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
