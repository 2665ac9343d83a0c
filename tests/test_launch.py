"""Graph files, the launcher and the hexa CLI (real processes)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from hexa_cli.graph import GraphError, load_graph
from hexa_cli.launch import Launcher


def test_sim_graph_loads():
    graph = load_graph("sim")
    assert [n.name for n in graph.nodes] == ["hexa_plant", "hexa_kinematics"] + [
        f"motor_{i}_pid" for i in range(1, 7)] + ["hexa_supervisor", "hexa_trajectory", "hexa_panel"]
    # a node's `if`: the panel only with panel:=true
    assert "hexa_panel" not in [n.name for n in load_graph("sim", {"panel": "false"}).nodes]
    args = graph.nodes[2].ros_args(graph.params_file)
    assert args[:3] == ["--ros-args", "-r", "__node:=motor_1_pid"]
    assert "motor_index:=1" in args


@pytest.mark.parametrize("text, message", [
    ("nodes: []", "no nodes"),
    ("nodes: [{package: hexa_sim, executable: nope, name: x}]", "has no executable 'nope'"),
    ("nodes: [{package: not_a_package, executable: x, name: x}]", "is not installed"),
    ("nodes: [{package: hexa_sim, executable: plant_node}]", "nodes\\[0\\]"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: x, if: maybe}]", "'if' must be true or false"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a}, "
     "{package: hexa_sim, executable: plant_node, name: a}]", "unique"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a, parameters: {x: $(arg y)}}]", "arg y"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a, parameters: {x: $(eval open)}}]",
     "cannot evaluate 'open'"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a, container: c, respawn: true}]",
     "cannot respawn alone"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a, container: 3}]", "container must be a name"),
    ("nodes: [{package: hexa_sim, executable: plant_node, name: a}, "
     "{package: hexa_sim, executable: plant_node, name: b, container: a}]", "cannot have a node's name"),
])
def test_bad_graphs_are_refused(tmp_path, text, message):
    path = tmp_path / "g.yaml"
    path.write_text(text)
    with pytest.raises(GraphError, match=message):
        load_graph(str(path))


def test_unknown_graph_and_argument():
    with pytest.raises(GraphError, match="known graphs: .*sim"):
        load_graph("no_such_graph")
    with pytest.raises(GraphError, match="unknown arguments"):
        load_graph("sim", {"speed": "1"})


def test_the_hw_graphs_ft_argument_chooses_who_reads_the_sensor_and_who_tares_it():
    """``ft`` is checked against its choices; ``$(eval ...)`` turns it into the F/T driver node (udp, serial), the
    bridge's F/T rate (board: 100 Hz) and the supervisor's tare service.
    """
    def nodes(ft: str) -> dict:
        return {n.name: n.parameters for n in load_graph("hw", {"ft": ft, "ft_address": "10.0.0.2"}).nodes}

    for ft, driver, rate, tare in (("udp", True, 0.0, "/hexa_ft_sensor/zero_ft_sensor"),
                                   ("serial", True, 0.0, "/hexa_ft_sensor/zero_ft_sensor"),
                                   ("board", False, 100.0, "/hexa_bridge/zero_ft_sensor"),
                                   ("none", False, 0.0, "/hexa_ft_sensor/zero_ft_sensor")):
        graph = nodes(ft)
        assert ("hexa_ft_sensor" in graph) == driver, ft
        assert graph["hexa_bridge"]["ft_rate_hz"] == rate and graph["hexa_supervisor"]["ft_service"] == tare, ft
    assert nodes("udp")["hexa_ft_sensor"] == {"transport": "udp", "address": "10.0.0.2", "port": 49152,
                                              "device": "/dev/ttyACM0"}
    with pytest.raises(GraphError, match=r"ft:=usb is not one of \['udp', 'serial', 'board', 'none'\]"):
        load_graph("hw", {"ft": "usb"})


@pytest.mark.slow
@pytest.mark.parametrize("duration", ["6", "1"])
def test_hexa_launch_runs_and_stops_cleanly(duration):
    """Every node exits by itself on the launcher's SIGINT, running (6 s) or still starting (1 s: most nodes are
    importing: the signal ends such a node at once, for a flag checked after the imports may come later than the
    launcher's SIGTERM, 5 s after its SIGINT, on a loaded 2-core host).
    """
    out = subprocess.run([sys.executable, "-m", "hexa_cli.main", "launch", "sim", "--duration", duration],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    for name in ("hexa_plant", "hexa_kinematics", "motor_pids", "hexa_trajectory"):   # (motor_pids: the six PIDs)
        assert f"[launch] started {name}" in out.stdout
    assert "died" not in out.stdout and "Traceback" not in out.stdout, out.stdout[-3000:]
    stopped = yaml.safe_load(out.stdout.split("[launch] stopped: ")[1])
    # a node that needed SIGTERM (-15) or SIGKILL (-9) is named, with the launcher's last lines
    assert set(stopped.values()) == {0}, (f"every node exits by itself on SIGINT within 5 s: {stopped}\n"
                                          + out.stdout[-2000:])


def test_the_six_pids_share_a_container_unless_pid_container_is_empty():
    """The graphs' PIDs: one process (a container running the six nodes of its part of the graph) by default, in the
    graph's order at the place of the first; a process each with pid_container:="".
    """
    pids = [f"motor_{i}_pid" for i in range(1, 7)]
    for name in ("sim", "hw"):
        shared = Launcher(load_graph(name, {"panel": "false"}))
        nodes = [n.name for n in load_graph(name, {"panel": "false"}).nodes]
        expected = [("motor_pids" if n == pids[0] else n) for n in nodes if n not in pids[1:]]
        assert [p.label for p in shared._procs] == expected, [p.label for p in shared._procs]
        container = next(p for p in shared._procs if p.label == "motor_pids")
        assert container.cmd[1:3] == ["-m", "hexa_cli.container"]
        part = load_graph(container.cmd[3])
        assert [n.name for n in part.nodes] == pids and part.params_file == load_graph(name).params_file
        assert [n.parameters["motor_index"] for n in part.nodes] == list(range(1, 7))
        separate = Launcher(load_graph(name, {"panel": "false", "pid_container": ""}))
        assert [p.label for p in separate._procs] == nodes
        assert all(p.cmd[1:3] == ["-m", "hexa_cli.entry"] for p in separate._procs)


@pytest.mark.slow
def test_a_dead_node_is_reported_and_respawned(tmp_path):
    graph = load_graph("sim")
    path = tmp_path / "g.yaml"
    path.write_text(yaml.safe_dump({"params_file": str(graph.params_file), "nodes": [
        {"package": "hexa_sim", "executable": "plant_node", "name": "hexa_plant", "respawn": True,
         "respawn_delay": 0.5},
        {"package": "hexa_control", "executable": "motor_pid_node", "name": "motor_1_pid"}]}))
    lines: list[str] = []
    with Launcher(load_graph(str(path)), echo=lines.append) as launcher:
        time.sleep(4)
        first = launcher.processes["hexa_plant"].pid
        os.kill(first, signal.SIGKILL)
        os.kill(launcher.processes["motor_1_pid"].pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and launcher.processes["hexa_plant"].pid == first:
            time.sleep(0.1)
        assert launcher.processes["hexa_plant"].pid != first, "respawned"
        assert launcher.processes["hexa_plant"].poll() is None
    assert any("hexa_plant died (exit code -9)" in line for line in lines)
    assert any("motor_1_pid died (exit code -9)" in line for line in lines)
    assert sum("started hexa_plant" in line for line in lines) == 2
    assert sum("started motor_1_pid" in line for line in lines) == 1, "no respawn unless asked"


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.2, 1.0, 2.5])
def test_sigint_during_start_up_is_a_clean_exit(delay):
    """A node stopped while it still imports or builds itself (a fresh clone compiles numba kernels first)
    exits 0, not by KeyboardInterrupt (exit -2).
    """
    proc = subprocess.Popen([sys.executable, "-m", "hexa_cli.entry", "hexa_sim", "plant_node"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    finally:   # a node that missed the signal must not run on beside the later tests (one did, at 57 % of a core)
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err[-2000:]


@pytest.mark.slow
def test_hexa_run_starts_one_node_with_its_ros_args():
    """``hexa run hexa_sim plant_node --ros-args ...``, as ``ros2 run``: the node runs under the name and with the
    parameters given (a motor-model plant renamed plant_run, at 50 Hz), and Ctrl-C ends it with 0.
    """
    from sensor_msgs.msg import JointState

    from hexa_cli.probe import Probe
    from hexa_msgs_py import names

    proc = subprocess.Popen([sys.executable, "-m", "hexa_cli.main", "run", "hexa_sim", "plant_node", "--ros-args",
                             "-r", "__node:=plant_run", "-p", "backend:=motor_model", "-p", "clock:=wall",
                             "-p", "publish_rate_hz:=50.0"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    probe = Probe({names.JOINT_STATES: JointState})
    try:
        assert probe.wait_for(names.JOINT_STATES, 100, timeout=60.0), len(probe.take(names.JOINT_STATES))
        got = [m for _, m in probe.take(names.JOINT_STATES)]
        topics = dict(probe.node.get_topic_names_and_types())
    finally:
        probe.close()
        proc.send_signal(signal.SIGINT)
        try:
            _, err = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in got[-50:]]
    assert (stamps[-1] - stamps[0]) / (len(stamps) - 1) == pytest.approx(1 / 50.0, rel=0.05), stamps
    assert "/plant_run/applied_voltage" in topics, sorted(topics)
    assert proc.returncode == 0, err[-2000:]
