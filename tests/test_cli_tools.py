"""``hexa topic`` and ``hexa param`` against real rclpy nodes (Fast DDS; conftest picks the random domain).

The nodes under test spin in a background thread of this process; each command runs through the ``hexa``
dispatcher on its own fresh node, as from a shell, and has to discover them first.
"""
from __future__ import annotations

import subprocess
import sys
import threading
import time
from collections.abc import Iterator

import pytest
import yaml
from graph_tools import wait_until
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter

from hexa_cli._ros import RosSession, ros_session
from hexa_cli.param import parse_parameter_value
from hexa_cli.topic import message_to_dict, set_message_fields
from hexa_msgs_py.qos import STATE_QOS

pytestmark = pytest.mark.slow   # about 30 s: each command is a new DDS participant that discovers the graph

RATE = 100.0  # [Hz] of the test publishers
DISCOVERY = 10.0  # [s] generous: on a loaded 2-core box a new participant can take seconds to be discovered


@pytest.fixture(scope="module")
def talker() -> Iterator[RosSession]:
    """Publishes /test/x (Float64, data = 0.5 k) and /test/joint_states at 100 Hz; declares ``gain`` in [0, 10]."""
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    with ros_session("test_talker", parameter_services=True) as session:
        node = session.node
        node.declare_parameter("gain", 2.5, ParameterDescriptor(
            description="a gain", floating_point_range=[FloatingPointRange(from_value=0.0, to_value=10.0)]))
        node.declare_parameter("pid.kp", 1.0)
        x = node.create_publisher(Float64, "/test/x", STATE_QOS)
        joints = node.create_publisher(JointState, "/test/joint_states", STATE_QOS)
        stop = threading.Event()

        def publish() -> None:  # on a fixed schedule, catching up when late, so the mean rate holds under load
            start = time.monotonic()
            k = 0
            while not stop.wait(max(0.0, start + k / RATE - time.monotonic())):
                k += 1
                x.publish(Float64(data=0.5 * k))
                joints.publish(JointState(name=["motor_1", "motor_2"], position=[0.1, 0.001 * k]))

        publisher = threading.Thread(target=publish, daemon=True)
        session.start_thread()
        publisher.start()
        yield session
        stop.set()
        publisher.join()


@pytest.fixture(scope="module")
def namespaced(talker) -> Iterator[Node]:
    """A node /hexa_test/tuned with an int parameter ``k`` = 7, spun by the talker's executor."""
    node = Node("tuned", namespace="/hexa_test", context=talker.node.context)
    node.declare_parameter("k", 7)
    talker.executor.add_node(node)
    yield node
    talker.executor.remove_node(node)
    node.destroy_node()


# --- topic ----------------------------------------------------------------------------------------------------


def test_list_shows_topics_and_types(talker, hexa):
    # each run is a new participant: discovery may take longer than one --spin-time on a loaded machine
    assert wait_until(lambda: "/test/x [std_msgs/msg/Float64]" in hexa("topic", "list", "-t")[1].splitlines(),
                      DISCOVERY) is not None
    assert wait_until(lambda: "/test/joint_states" in hexa("topic", "list")[1].splitlines(), DISCOVERY) is not None
    code, out, _ = hexa("topic", "list")
    assert code == 0 and "/rosout" in out.splitlines() and "[" not in out


def test_echo_prints_count_messages_as_yaml(talker, hexa):
    code, out, _ = hexa("topic", "echo", "/test/x", "--count", "3", "--timeout", str(DISCOVERY))
    docs = [yaml.safe_load(d) for d in out.split("---\n") if d.strip()]
    assert code == 0 and len(docs) == 3
    data = [d["data"] for d in docs]
    # three consecutive messages of the talker's 0.5 k (reliable, depth 10: none skipped)
    assert all(v % 0.5 == 0.0 for v in data) and [data[1] - data[0], data[2] - data[1]] == [0.5, 0.5], data


def test_echo_into_a_closed_pipe_stops_without_a_traceback(talker):
    """``hexa topic echo /test/x | head -n 2``: once the reader has gone, the command ends (exit 1) and prints no
    traceback.
    """
    proc = subprocess.Popen([sys.executable, "-m", "hexa_cli.main", "topic", "echo", "/test/x", "--timeout",
                             str(DISCOVERY)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline()
        proc.stdout.close()
        err = proc.stderr.read()
        code = proc.wait(timeout=DISCOVERY)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert first.startswith("data: "), first
    assert code == 1 and "Traceback" not in err and "BrokenPipe" not in err, (code, err)


def test_echo_joint_state_nested_fields(talker, hexa):
    code, out, _ = hexa("topic", "echo", "test/joint_states", "--count", "1", "--timeout", str(DISCOVERY))
    (doc,) = [yaml.safe_load(d) for d in out.split("---\n") if d.strip()]
    assert code == 0
    assert doc["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
    assert doc["name"] == ["motor_1", "motor_2"] and doc["position"][0] == 0.1 and doc["velocity"] == []


def test_echo_unknown_topic_is_an_error(talker, hexa):
    code, out, err = hexa("topic", "echo", "/test/nothing_here", "--count", "1", "--timeout", "1")
    assert code == 1 and out == ""
    assert "unknown topic /test/nothing_here: nothing publishes or subscribes to it within 1 s" in err
    assert "known topics: " in err


def test_hz_reports_the_publisher_rate(talker, hexa):
    code, out, _ = hexa("topic", "hz", "/test/x", "--duration", "2")
    rates = [float(line.split()[-1]) for line in out.splitlines() if line.startswith("average rate:")]
    assert code == 0 and rates, out
    assert rates[-1] == pytest.approx(RATE, rel=0.1)
    assert "min:" in out and "std dev:" in out and "window:" in out


@pytest.fixture
def listener() -> Iterator[tuple[RosSession, list]]:
    """A session spinning in a thread; tests add subscriptions that append to the list."""
    with ros_session("test_listener") as session:
        session.start_thread()
        yield session, []


def test_pub_delivers_to_a_subscriber(listener, hexa):
    from std_msgs.msg import Float64

    session, got = listener
    session.node.create_subscription(Float64, "/test/cmd", got.append, STATE_QOS)
    code, out, _ = hexa("topic", "pub", "/test/cmd", "std_msgs/msg/Float64", "{data: 1.5}", "--times", "3",
                        "--rate", "20", "--timeout", str(DISCOVERY))
    assert code == 0 and out.count("publishing #") == 3
    assert wait_until(lambda: len(got) == 3, 2.0) is not None and [m.data for m in got] == [1.5] * 3


def test_pub_integer_into_float_field_and_nested_fields(listener, hexa):
    from geometry_msgs.msg import PoseStamped

    session, got = listener
    session.node.create_subscription(PoseStamped, "/test/pose", got.append, STATE_QOS)
    code, _, err = hexa("topic", "pub", "/test/pose", "geometry_msgs/PoseStamped",
                        "{header: {frame_id: base_link}, pose: {position: {x: 1, z: 0.25}}}", "--times", "1",
                        "--timeout", str(DISCOVERY))
    assert code == 0, err
    assert wait_until(lambda: len(got) == 1, 2.0) is not None
    assert got[0].header.frame_id == "base_link" and got[0].pose.position.x == 1.0 and got[0].pose.position.z == 0.25


@pytest.mark.parametrize("argv, message", [
    (["std_msgs/msg/Float64", "{dta: 1.5}"], "Float64 has no field 'dta'; its fields are: data"),
    (["std_msgs/msg/Float64", "{data: abc}"], "field data is a double: expected a number, got 'abc'"),
    (["std_msgs/msg/Float64", "{data: [1"], "VALUES is not valid YAML"),
    (["std_msgs/msg/Nope", "{}"], "package 'std_msgs' has no message 'Nope'"),
    (["nope_msgs/msg/X", "{}"], "no installed message package 'nope_msgs'"),
    (["Float64", "{}"], "expected 'package/msg/Name'"),
])
def test_pub_bad_arguments_are_explained(hexa, argv, message):
    code, _, err = hexa("topic", "pub", "/test/cmd", *argv, "--times", "1")
    assert code == 1 and message in err


def test_set_message_fields_checks_types_and_ranges():
    from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
    from std_msgs.msg import Byte, ByteMultiArray, Int8, UInt8MultiArray

    msg = PoseArray()
    set_message_fields(msg, {"header": {"stamp": {"sec": 3}}, "poses": [{"position": {"x": 1}}, {}]})
    assert msg.header.stamp.sec == 3 and len(msg.poses) == 2 and msg.poses[0].position.x == 1.0
    assert message_to_dict(msg)["poses"][1]["orientation"] == {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    with pytest.raises(ValueError, match=r"field data is an int8: 200 is outside \[-128, 127\]"):
        set_message_fields(Int8(), {"data": 200})
    with pytest.raises(ValueError, match="field poses is a sequence: expected a list"):
        set_message_fields(PoseArray(), {"poses": {"x": 1}})
    array = UInt8MultiArray()
    set_message_fields(array, {"data": [1, 2, 255]})
    assert message_to_dict(array)["data"] == [1, 2, 255]
    octets = ByteMultiArray()
    set_message_fields(octets, {"data": [7, 0]})
    assert octets.data == [b"\x07", b"\x00"] and message_to_dict(octets)["data"] == [7, 0]
    with pytest.raises(ValueError, match="field pose.covariance is an array of 36: got 3 values"):
        set_message_fields(PoseWithCovarianceStamped(), {"pose": {"covariance": [0.0] * 3}})
    with pytest.raises(ValueError, match=r"field data is an octet: expected an integer in \[0, 255\], got 256"):
        set_message_fields(Byte(), {"data": 256})


# --- param ----------------------------------------------------------------------------------------------------

@pytest.fixture
def talker_name(talker) -> str:
    return talker.node.get_fully_qualified_name()


def test_param_list(talker_name, hexa):
    code, out, _ = hexa("param", "list", talker_name, "--timeout", str(DISCOVERY))
    assert code == 0 and {"gain", "pid.kp", "use_sim_time"} <= set(out.split())


def test_param_get_with_and_without_slash(talker_name, hexa):
    assert hexa("param", "get", talker_name, "gain", "--timeout", str(DISCOVERY))[:2] == (0, "Double value is: 2.5\n")
    assert hexa("param", "get", talker_name.lstrip("/"), "gain")[:2] == (0, "Double value is: 2.5\n")


def test_param_set_valid_takes_effect(talker, talker_name, hexa):
    code, out, _ = hexa("param", "set", talker_name, "gain", "4.0", "--timeout", str(DISCOVERY))
    assert (code, out) == (0, "Set parameter successful\n")
    assert talker.node.get_parameter("gain").value == 4.0
    talker.node.set_parameters([Parameter("gain", Parameter.Type.DOUBLE, 2.5)])


def test_param_set_out_of_range_fails_with_the_reason(talker, talker_name, hexa):
    code, out, err = hexa("param", "set", talker_name, "gain", "20.0", "--timeout", str(DISCOVERY))
    assert code == 1 and out == ""
    assert err.startswith("Set parameter failed: ") and "gain" in err and "10.0" in err
    assert talker.node.get_parameter("gain").value == 2.5


def test_param_set_wrong_type_fails_like_ros2(talker_name, hexa):
    code, _, err = hexa("param", "set", talker_name, "gain", "fast", "--timeout", str(DISCOVERY))
    assert code == 1 and "Set parameter failed: " in err and "Type.STRING" in err


def test_param_dump_is_a_params_file(talker_name, hexa):
    code, out, _ = hexa("param", "dump", talker_name, "--timeout", str(DISCOVERY))
    dump = yaml.safe_load(out)
    assert code == 0 and list(dump) == [talker_name]
    params = dump[talker_name]["ros__parameters"]
    assert params["gain"] == 2.5 and params["pid"] == {"kp": 1.0} and params["use_sim_time"] is False


def test_param_namespaced_node(namespaced, hexa):
    assert hexa("param", "get", "hexa_test/tuned", "k", "--timeout", str(DISCOVERY))[:2] == (0, "Integer value is: 7\n")


def test_param_unknown_node_and_parameter(talker_name, hexa):
    code, _, err = hexa("param", "get", "/no_such_node", "gain", "--timeout", "1")
    assert code == 1 and "node /no_such_node not found within 1 s: no such node (known nodes: " in err
    code, _, err = hexa("param", "get", talker_name, "no_such_param", "--timeout", str(DISCOVERY))
    assert code == 1 and f"{talker_name} has no parameter no_such_param" in err


@pytest.mark.parametrize("text, field, value", [
    ("true", "bool_value", True), ("3", "integer_value", 3), ("2.5", "double_value", 2.5),
    ("hello", "string_value", "hello"), ("[1.0, 2.0]", "double_array_value", [1.0, 2.0]),
    ("[a, b]", "string_array_value", ["a", "b"]), ("[1, a]", "string_value", "[1, a]"),
    ("a: b: c", "string_value", "a: b: c"),
])
def test_parse_parameter_value_like_ros2_param_set(text, field, value):
    got = getattr(parse_parameter_value(text), field)
    assert (list(got) if isinstance(value, list) else got) == value

