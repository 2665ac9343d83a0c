"""The ``hexa`` verbs that behave as ros2's: node, service, lifecycle, interface, topic type/info, echo --once,
param describe/load, options anywhere, ``launch PKG FILE.launch.py``, against real rclpy nodes over Fast DDS.

The nodes under test spin in a background thread of this process (a plain node with a parameter, a publisher and
a Trigger service; a lifecycle node); each command runs through the ``hexa`` dispatcher on its own fresh node.
"""
from __future__ import annotations

import threading
import time
from collections.abc import Iterator

import pytest
import yaml
from graph_tools import wait_until
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from hexa_cli._ros import DISCOVERY_TIMEOUT, LISTING_QUIET, RosSession, ros_session
from hexa_cli.graph import GraphError
from hexa_cli.launch import launch_file_graph
from hexa_cli.main import main as hexa_main
from hexa_msgs_py.qos import STATE_QOS

pytestmark = pytest.mark.slow   # about 40 s: each command is a new DDS participant that discovers the graph

DISCOVERY = "10"   # [s] generous: on a loaded 2-core box a new participant can take seconds to be discovered


class Managed(LifecycleNode):
    """A lifecycle node whose configure succeeds and activate is refused while ``refuse`` is set."""

    def __init__(self, context) -> None:
        super().__init__("managed", context=context)
        self.refuse = False

    def on_activate(self, state) -> TransitionCallbackReturn:
        return TransitionCallbackReturn.FAILURE if self.refuse else TransitionCallbackReturn.SUCCESS


@pytest.fixture(scope="module")
def graph() -> Iterator[tuple[RosSession, Managed, list]]:
    """/verbs_server (parameter ``gain`` in [0, 10], /verbs/x at 50 Hz, ~/poke counting its calls) and the
    lifecycle node /managed.
    """
    with ros_session("verbs_server", parameter_services=True) as session:
        node = session.node
        node.declare_parameter("gain", 2.5, ParameterDescriptor(
            description="a gain [V/rad]", floating_point_range=[FloatingPointRange(from_value=0.0, to_value=10.0)]))
        node.declare_parameter("rate_hz", 100.0)
        pokes: list[int] = []

        def poke(_request, response):
            pokes.append(1)
            response.success, response.message = True, f"poked {len(pokes)} times"
            return response

        node.create_service(Trigger, "~/poke", poke)
        pub = node.create_publisher(Float64, "/verbs/x", STATE_QOS)
        managed = Managed(node.context)
        session.executor.add_node(managed)
        stop = threading.Event()
        ticker = threading.Thread(target=lambda: [pub.publish(Float64(data=1.5)) for _ in iter(
            lambda: stop.wait(0.02), True)], daemon=True)
        session.start_thread()
        ticker.start()
        yield session, managed, pokes
        stop.set()
        ticker.join()
        session.stop_thread()
        session.executor.remove_node(managed)
        managed.destroy_node()


def test_a_listing_waits_until_the_graph_has_settled():
    """What the list commands print: the listing once it has not changed for LISTING_QUIET, even when discovery
    brings its entries in steps a second apart (a running graph answers a new participant so); an unchanging one
    after ``--spin-time``, or LISTING_QUIET when that is shorter.
    """
    with ros_session("settle") as session:
        t0 = time.monotonic()
        steps = lambda: sorted(n for n, at in (("a", 0.0), ("b", 1.0), ("c", 2.2)) if time.monotonic() - t0 >= at)
        assert session.spin_until_settled(steps, minimum=0.5) == ["a", "b", "c"]
        assert 2.2 + LISTING_QUIET <= time.monotonic() - t0 <= DISCOVERY_TIMEOUT + 1.0
        t1 = time.monotonic()
        assert session.spin_until_settled(lambda: ["a"], minimum=2.0) == ["a"]
        assert 2.0 <= time.monotonic() - t1 <= DISCOVERY_TIMEOUT + 1.0
        t2 = time.monotonic()
        session.spin_until_settled(lambda: ["a"], minimum=0.1)
        assert LISTING_QUIET <= time.monotonic() - t2 <= DISCOVERY_TIMEOUT + 1.0


def test_node_list_and_info(graph, hexa):
    session = graph[0]
    name = session.node.get_fully_qualified_name()
    assert wait_until(lambda: {name, "/managed"} <= set(hexa("node", "list")[1].split()), float(DISCOVERY)) is not None
    code, out, _ = hexa("node", "info", name, "--timeout", DISCOVERY)
    lines = out.splitlines()
    assert code == 0 and lines[0] == name
    sections = {title: lines.index(f"  {title}:") for title in ("Subscribers", "Publishers", "Service Servers",
                                                                "Service Clients")}
    publishers = lines[sections["Publishers"] + 1:sections["Service Servers"]]
    servers = lines[sections["Service Servers"] + 1:sections["Service Clients"]]
    assert "    /verbs/x: std_msgs/msg/Float64" in publishers
    assert f"    {name}/poke: std_srvs/srv/Trigger" in servers
    code, _, err = hexa("node", "info", "/no_such_node", "--timeout", "1")
    assert code == 1 and "node /no_such_node not found within 1 s (known nodes: " in err


def test_service_list_type_and_call(graph, hexa):
    session, _, pokes = graph
    service = f"{session.node.get_fully_qualified_name()}/poke"
    listed = lambda: f"{service} [std_srvs/srv/Trigger]" in hexa("service", "list", "-t")[1].splitlines()  # noqa: E731
    assert wait_until(listed, float(DISCOVERY)) is not None
    assert hexa("service", "type", service, "--timeout", DISCOVERY)[:2] == (0, "std_srvs/srv/Trigger\n")
    before = len(pokes)
    code, out, _ = hexa("service", "call", service, "std_srvs/srv/Trigger", "--timeout", DISCOVERY)
    response = yaml.safe_load(out.split("response:\n", 1)[1])
    assert code == 0 and len(pokes) == before + 1   # sent once
    assert response == {"success": True, "message": f"poked {before + 1} times"}
    code, _, err = hexa("service", "call", service, "std_srvs/srv/Trigger", "{nope: 1}")
    assert code == 1 and "has no field 'nope'" in err
    code, _, err = hexa("service", "call", "/no/such", "std_srvs/srv/Trigger", "--timeout", "1")
    assert code == 1 and "service /no/such (std_srvs/srv/Trigger) not available within 1 s" in err
    code, _, err = hexa("service", "call", service, "std_msgs/msg/Float64")
    assert code == 1 and "expected 'package/srv/Name'" in err


def test_lifecycle_nodes_get_list_set(graph, hexa):
    managed = graph[1]
    assert wait_until(lambda: "/managed" in hexa("lifecycle", "nodes")[1].split(), float(DISCOVERY)) is not None
    assert hexa("lifecycle", "get", "/managed", "--timeout", DISCOVERY)[:2] == (0, "unconfigured [1]\n")
    code, out, _ = hexa("lifecycle", "list", "/managed", "--timeout", DISCOVERY)
    assert code == 0 and "- configure [1]" in out and "activate" not in out
    code, _, err = hexa("lifecycle", "set", "/managed", "activate", "--timeout", DISCOVERY)
    assert code == 1 and "offers no transition 'activate' now; it offers configure [1]" in err
    assert hexa("lifecycle", "set", "/managed", "configure")[:2] == (0, "Transitioning successful\n")
    assert hexa("lifecycle", "get", "/managed")[1] == "inactive [2]\n"
    managed.refuse = True
    assert hexa("lifecycle", "set", "/managed", "activate")[:2] == (1, "Transitioning failed\n")
    assert hexa("lifecycle", "get", "/managed")[1] == "inactive [2]\n"
    managed.refuse = False
    assert hexa("lifecycle", "set", "/managed", "3")[:2] == (0, "Transitioning successful\n")   # activate, by id
    assert hexa("lifecycle", "get", "/managed")[1] == "active [3]\n"
    code, _, err = hexa("lifecycle", "get", "/verbs_nothing", "--timeout", "1")
    assert code == 1 and "is not a lifecycle node" in err and "lifecycle nodes: " in err


def test_interface_show(hexa):
    code, out, _ = hexa("interface", "show", "sensor_msgs/msg/JointState")
    assert code == 0 and out.splitlines() == [
        "std_msgs/Header header", "\tbuiltin_interfaces/Time stamp", "\t\tint32 sec", "\t\tuint32 nanosec",
        "\tstring frame_id", "string[] name", "float64[] position", "float64[] velocity", "float64[] effort"]
    assert hexa("interface", "show", "std_srvs/srv/SetBool")[1].splitlines() == [
        "bool data", "---", "bool success", "string message"]
    code, _, err = hexa("interface", "show", "std_msgs/msg/Nope")
    assert code == 1 and "package 'std_msgs' has no message 'Nope'" in err


def test_topic_type_info_and_echo_once(graph, hexa):
    assert hexa("topic", "type", "/verbs/x", "--timeout", DISCOVERY)[:2] == (0, "std_msgs/msg/Float64\n")
    code, out, _ = hexa("topic", "info", "/verbs/x", "-v", "--timeout", DISCOVERY)
    assert code == 0 and out.startswith("Type: std_msgs/msg/Float64\nPublisher count: 1\n")
    assert "  Node name: verbs_server_" in out and "RELIABLE" in out
    code, out, _ = hexa("topic", "echo", "/verbs/x", "--once", "--timeout", DISCOVERY)
    assert code == 0 and [yaml.safe_load(d) for d in out.split("---\n") if d.strip()] == [{"data": 1.5}]


def test_param_describe_and_load(graph, hexa, tmp_path):
    session = graph[0]
    name = session.node.get_fully_qualified_name()
    code, out, _ = hexa("param", "describe", name, "gain", "--timeout", DISCOVERY)
    assert code == 0 and out.splitlines() == [
        "Parameter name: gain", "  Type: double", "  Description: a gain [V/rad]", "  Constraints:",
        "    Min value: 0.0", "    Max value: 10.0", "    Step: 0.0"]
    code, _, err = hexa("param", "describe", name, "nope")
    assert code == 1 and f"{name} has no parameter nope" in err
    good = tmp_path / "good.yaml"
    good.write_text(yaml.safe_dump({name: {"ros__parameters": {"gain": 4.0}}, "/**": {"ros__parameters": {
        "rate_hz": 50.0}}}))
    assert hexa("param", "load", name, str(good))[:2] == (0, "Set parameter rate_hz successful\n"
                                                              "Set parameter gain successful\n")
    assert session.node.get_parameter("gain").value == 4.0 and session.node.get_parameter("rate_hz").value == 50.0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({name.lstrip("/"): {"ros__parameters": {"gain": 20.0}}}))
    code, out, _ = hexa("param", "load", name, str(bad))
    assert code == 1 and out.startswith("Set parameter gain failed: ") and "10.0" in out
    assert session.node.get_parameter("gain").value == 4.0
    code, _, err = hexa("param", "load", name, str(tmp_path / "missing.yaml"))
    assert code == 1 and "cannot read the parameters file" in err


class Launched(Exception):
    """Raised by the stand-in launcher: what ``hexa launch`` would have started."""


def test_launch_takes_options_anywhere_and_ros2s_launch_file_form(hexa, capsys, monkeypatch):
    def launcher(graph, composed):
        raise Launched(graph, composed)

    monkeypatch.setattr("hexa_cli.launch.Launcher", launcher)
    with pytest.raises(Launched) as launched:
        hexa("launch", "hw", "--composed", "port:=/dev/ttyX", "panel:=false")
    graph, composed = launched.value.args
    assert composed is True
    assert next(n for n in graph.nodes if n.name == "hexa_bridge").parameters["port"] == "/dev/ttyX"
    assert all(n.name != "hexa_panel" for n in graph.nodes)
    with pytest.raises(Launched) as launched:
        hexa("launch", "hexa_sim", "sim.launch.py", "backend:=motor_model", "--duration", "1")
    graph, composed = launched.value.args
    assert next(n for n in graph.nodes if n.name == "hexa_plant").parameters["backend"] == "motor_model"
    assert composed is False and launch_file_graph("hexa_sim", "sim.launch.py") == "sim"
    with pytest.raises(GraphError, match="hexa_kinematics has no graph 'sim'"):
        launch_file_graph("hexa_kinematics", "sim.launch.py")
    with pytest.raises(SystemExit):   # only name:=value arguments may follow an option
        hexa_main(["topic", "list", "stray:=1"])
    assert "unrecognized arguments: stray:=1" in capsys.readouterr().err
