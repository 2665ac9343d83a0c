"""The position experiment through the node graph: it agrees with the in-process run, and
the motor PID nodes run the paper's modes, say so in their diagnostics and change mode live.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from graph_tools import assert_clean_exit, sim_graph, start, wait_until

from hexa_cli.main import main as hexa_main
from hexa_cli.probe import Probe, set_parameter
from hexa_control.experiments.position_experiment import PositionExperiment, run_helix
from hexa_control.experiments.position_graph import run_helix_graph
from hexa_control.experiments.position_study import study_gains
from hexa_control.position_loop import LoopParams, encoder_defaults
from hexa_control.trajectory import HelixParams
from hexa_description import load_motors
from hexa_msgs_py import names

pytestmark = [pytest.mark.slow, pytest.mark.graph]
MOTORS = load_motors()
LOOP = LoopParams(**encoder_defaults(MOTORS.encoder_resolution))
MODELS = [m.model for m in MOTORS.motors]
GAINS = study_gains(MODELS)


@pytest.mark.lockstep
@pytest.mark.parametrize("mode", ["continuous", "double_loop"])
def test_the_helix_through_the_lockstep_graph_equals_in_process(mode):
    """Hexa experiment position --graph: the encoders and x_d received over DDS are the in-process run's at every
    stamp, and so is Table 3.
    """
    exp = PositionExperiment()
    graph = run_helix_graph(mode, GAINS, LOOP, exp)
    inproc = run_helix(mode, GAINS, LOOP, exp)
    rows = np.searchsorted(inproc.time, graph.time)
    np.testing.assert_array_equal(inproc.time[rows], graph.time)
    np.testing.assert_array_equal(graph.encoder, inproc.encoder[rows])
    np.testing.assert_array_equal(graph.desired, inproc.desired[rows])
    assert graph.time[0] <= exp.hold and graph.time[-1] >= inproc.end, "the whole helix crossed DDS"
    for name in ("mse", "mae", "nrmse"):
        np.testing.assert_array_equal(getattr(graph.table(), name), getattr(inproc.table(), name))


def pid_status(probe: Probe, motor: int, after: float) -> dict[str, str]:
    """The key/values of the last diagnostics of motor_<motor>_pid received after ``after`` (monotonic s)."""
    for received, msg in reversed(probe.take(names.DIAGNOSTICS)):
        for status in msg.status:
            if received > after and status.name.endswith(f"motor_{motor}_pid"):
                return {kv.key: kv.value for kv in status.values}
    return {}


def test_pid_nodes_run_the_double_loop_and_switch_mode_live(tmp_path):
    helix = HelixParams(radius=0.04, rise=0.03, period=8.0, turns=1.0)
    params = {"hexa_trajectory": {"radius": helix.radius, "rise": helix.rise, "start_delay": 1.0}}
    for i in range(6):
        params[f"motor_{i + 1}_pid"] = {"mode": "double_loop"}
    probe = Probe({names.DIAGNOSTICS: DiagnosticArray})
    launcher = start(sim_graph(tmp_path, backend="pybullet", **params))
    try:
        t0 = time.monotonic()
        assert wait_until(lambda: pid_status(probe, 3, t0).get("corrections", "0") != "0", 30.0) is not None, \
            f"motor 3 made no double-loop correction: {pid_status(probe, 3, t0)}"
        status = pid_status(probe, 3, t0)
        assert status["mode"] == "double_loop" and status["phase"] in ("driving", "stopped"), status
        refused = set_parameter(probe, "/motor_3_pid", "mode", "normal")
        assert not refused.successful and "not one of" in refused.reason, refused.reason
        result = set_parameter(probe, "/motor_3_pid", "mode", "continuous")
        assert result.successful, result.reason
        t1 = time.monotonic()
        assert wait_until(lambda: pid_status(probe, 3, t1).get("mode") == "continuous", 5.0) is not None
        assert pid_status(probe, 3, t1)["phase"] == "tracking"
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)


def test_sysid_through_the_topics_of_a_running_plant(tmp_path):
    """`hexa sysid --source ros` against the plant node alone (motor-model backend: eq. (24) exactly, behind the
    encoder), over DDS: what it would do with the bridge on the real robot. The fit takes the voltages the plant
    reports it applied (when this process stalls, the plant holds a command longer than the command log says:
    fitted on the commands, two runs in three came out 20-48 % low). The plant stamps with simulated time: when
    the host stalls the plant, it pauses, and wall stamps would put holds in the log the motor never had.
    """
    others = ("hexa_kinematics", "hexa_trajectory", *(f"motor_{i}_pid" for i in range(1, 7)))
    launcher = start(sim_graph(tmp_path, drop=others, hexa_plant={"publish_clock": True}))
    try:
        out = tmp_path / "identified.yaml"
        assert hexa_main(["sysid", "--source", "ros", "--motors", "1", "2", "3", "--out", str(out)]) == 0
    finally:
        codes = launcher.stop()
    found = load_motors(out).motors
    for i in range(3):
        assert found[i].model.a == pytest.approx(MOTORS.motors[i].model.a, rel=0.05), (i, found[i].model)
        assert found[i].model.c == pytest.approx(MOTORS.motors[i].model.c, rel=0.05), (i, found[i].model)
    assert_clean_exit(launcher, codes)
