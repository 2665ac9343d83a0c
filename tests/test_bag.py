"""``hexa bag`` record / play / info with real rclpy nodes; bags checked with rosbags' reader.

A source node publishes a known number of messages on two reliable topics; the bag must hold every one
byte for byte, with the publishers' offered QoS in its metadata; playing it into a fresh subscriber must
deliver every message, in order, with the recorded spacing (scaled by the rate).
"""
from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest
import yaml
from graph_tools import wait_until
from rclpy.duration import Duration
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosbags.interfaces import QosDurability, QosHistory, QosReliability
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from hexa_cli._ros import RosSession, ros_session
from hexa_cli.bag import PLAY_DEPTH, BagRecorder, bag_info, play_bag, playback_qos
from hexa_cli.main import main as hexa_main
from hexa_msgs_py.qos import CLOCK_QOS, STATE_QOS

# DDS sessions, a recorder and a player: 3-13 s a test on the 2-core AMD EPYC VM, and their timing judged beside
# the fast set's other worker failed there in 4 of 7 runs (a play timing, a loop's stop, an MCAP record; 2026-12-21)
pytestmark = pytest.mark.slow

N = 100          # messages per topic
RATE = 100.0     # [Hz] of the source
TOPICS = ["/bag/x", "/bag/joint_states"]
HEXA = [sys.executable, "-m", "hexa_cli.main"]  # the hexa command
DISCOVERY = 10.0  # [s] generous: on a loaded 2-core box a new participant can take seconds to be discovered
TAP_QOS = QoSProfile(depth=1000)  # reliable; deep enough that a starved test thread (a loaded box) drops nothing


class Source(NamedTuple):
    """The publishing side: a session spinning in a thread, its reliable publishers of TOPICS, and a raw tap.

    The tap subscribes to TOPICS with ``raw=True`` and keeps the bytes as they went over DDS: those are what a
    bag must hold (``serialize_message`` of the same message can differ in its alignment padding).
    """

    session: RosSession
    publishers: dict[str, Publisher]
    tap: dict[str, list[bytes]]


@contextmanager
def open_source() -> Iterator[Source]:
    """A :class:`Source`, its tap matched to its publishers."""
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    with ros_session("test_source") as session:
        node = session.node
        tap: dict[str, list[bytes]] = {t: [] for t in TOPICS}
        publishers = {}
        for topic, msg_type in zip(TOPICS, (Float64, JointState), strict=True):
            publishers[topic] = node.create_publisher(msg_type, topic, STATE_QOS)
            node.create_subscription(msg_type, topic, tap[topic].append, TAP_QOS, raw=True)
        session.start_thread()
        matched = lambda: all(p.get_subscription_count() > 0 for p in publishers.values())
        assert wait_until(matched, DISCOVERY) is not None
        yield Source(session, publishers, tap)


@pytest.fixture
def source() -> Iterator[Source]:
    with open_source() as src:
        yield src


def send(source: Source, n: int = N, rate: float = RATE, topics: list[str] = TOPICS) -> dict[str, list[bytes]]:
    """Publish ``n`` messages on each topic at ``rate`` [Hz], wait until all are acknowledged; return the bytes
    that went over DDS (as the tap received them).
    """
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    before = {t: len(source.tap[t]) for t in topics}
    start = time.monotonic()
    for k in range(n):
        time.sleep(max(0.0, start + k / rate - time.monotonic()))
        msgs = {TOPICS[0]: Float64(data=0.25 * k),
                TOPICS[1]: JointState(name=["motor_1"], position=[0.001 * k], velocity=[float(k)])}
        for topic in topics:
            source.publishers[topic].publish(msgs[topic])
    for topic in topics:
        assert source.publishers[topic].wait_for_all_acked(Duration(seconds=5))
    assert wait_until(lambda: all(len(source.tap[t]) == before[t] + n for t in topics), 5.0) is not None
    return {t: source.tap[t][before[t]:] for t in topics}


def record(path: Path, source: Source, storage: str = "sqlite3") -> dict[str, list[bytes]]:
    """Record TOPICS while the source sends N messages on each; return what was sent."""
    with BagRecorder(path, TOPICS, storage=storage) as recorder:
        assert recorder.wait_for_topics(timeout=DISCOVERY)
        sent = send(source)
        assert wait_until(lambda: recorder.counts == {t: N for t in TOPICS}, 5.0) is not None, recorder.counts
    return sent


def sigint_after(proc: subprocess.Popen, wait: Callable[[], None]) -> tuple[int, str, str]:
    """Run ``wait()`` (and its asserts), then Ctrl-C ``proc``, a command run as from a shell: (exit code, stdout,
    stderr). ``proc`` is killed if ``wait`` fails or it does not exit within 10 s.
    """
    try:
        wait()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, out, err


def read_bag(path: Path) -> dict[str, list[tuple[int, bytes]]]:
    """(timestamp [ns], raw bytes) per topic, in bag order."""
    with Reader(path) as reader:
        out: dict[str, list[tuple[int, bytes]]] = {c.topic: [] for c in reader.connections}
        for connection, stamp, raw in reader.messages():
            out[connection.topic].append((stamp, bytes(raw)))
    return out


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> tuple[Path, dict[str, list[bytes]]]:
    """A sqlite3 bag of N messages on each of TOPICS, and the bytes that were sent.

    Its source is gone by the time a test plays the bag: the player's subscriber is then the test's only one.
    """
    path = tmp_path_factory.mktemp("bags") / "recorded"
    with open_source() as src:
        return path, record(path, src)


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_record_keeps_every_message_byte_identical(tmp_path, storage, recorded):
    if storage == "sqlite3":
        path, sent = recorded
    else:
        path = tmp_path / "bag"
        with open_source() as src:
            sent = record(path, src, storage)
    got = read_bag(path)
    assert {t: [raw for _, raw in got[t]] for t in TOPICS} == sent
    for topic in TOPICS:
        stamps = [s for s, _ in got[topic]]
        assert stamps == sorted(stamps)
        assert (stamps[-1] - stamps[0]) * 1e-9 == pytest.approx((N - 1) / RATE, abs=0.2)
    info = bag_info(path)
    assert info.storage == storage and info.message_count == 2 * N
    assert {t.name: (t.type, t.count) for t in info.topics} == {
        TOPICS[0]: ("std_msgs/msg/Float64", N), TOPICS[1]: ("sensor_msgs/msg/JointState", N)}


def test_metadata_has_the_offered_qos_profiles(recorded):
    meta = yaml.safe_load((recorded[0] / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "sqlite3"
    for entry in meta["topics_with_message_count"]:
        (offer,) = entry["topic_metadata"]["offered_qos_profiles"]
        assert offer["reliability"] == "reliable" and offer["durability"] == "volatile"
        assert offer["deadline"] == {"sec": 9223372036, "nsec": 854775807}  # infinite, as rmw writes it
        assert entry["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    with Reader(recorded[0]) as reader:
        for connection in reader.connections:
            assert [q.reliability for q in connection.ext.offered_qos_profiles] == [QosReliability.RELIABLE]


def test_info_command(recorded, capsys):
    assert hexa_main(["bag", "info", str(recorded[0])]) == 0
    out = capsys.readouterr().out
    assert "Storage id:        sqlite3" in out and f"Messages:          {2 * N}" in out
    assert f"Topic: /bag/x | Type: std_msgs/msg/Float64 | Count: {N} | Serialization Format: cdr" in out
    assert hexa_main(["bag", "info", str(recorded[0] / "nope")]) == 1
    assert "is not a rosbag2 bag" in capsys.readouterr().err


@pytest.fixture
def sink() -> Iterator[tuple[RosSession, dict[str, list[tuple[int, bytes]]]]]:
    """A fresh session subscribed (raw, reliable) to TOPICS and /clock; (receive time [ns], bytes) per topic."""
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    got: dict[str, list[tuple[int, bytes]]] = {t: [] for t in [*TOPICS, "/clock"]}
    with ros_session("test_sink") as session:
        for topic, msg_type, qos in ((TOPICS[0], Float64, TAP_QOS), (TOPICS[1], JointState, TAP_QOS),
                                     ("/clock", Clock, CLOCK_QOS)):
            session.node.create_subscription(
                msg_type, topic, lambda raw, info, topic=topic: got[topic].append((info["received_timestamp"], raw)),
                qos, raw=True)
        session.start_thread()
        yield session, got


def assert_replayed(got: dict[str, list[tuple[int, bytes]]], bag: dict[str, list[tuple[int, bytes]]],
                    rate: float) -> None:
    """Every message, in order, at the recorded offsets / rate.

    Each message's lateness is its receive time minus its bag time / rate, less the median of those (a constant
    latency); the replay's time scale is the median of the slopes (receive time over bag time) across half the
    recording. Idle, lateness stays under a few ms; this 2-core box is often saturated by other test graphs, and
    then the scheduler delays the player (and the receiving thread) by tens of ms, after which it catches up. So
    the bounds hold robust statistics: median lateness under 20 ms, none over 500 ms, time scale within 10 %.
    """
    for topic in TOPICS:
        assert [raw for _, raw in got[topic]] == [raw for _, raw in bag[topic]]
        g = np.array([stamp for stamp, _ in got[topic]], dtype=float) * 1e-9
        b = np.array([stamp for stamp, _ in bag[topic]], dtype=float) * 1e-9
        late = np.abs(g - b / rate - np.median(g - b / rate))
        assert np.median(late) < 0.02 and late.max() < 0.5, (np.median(late), late.max())
        half = len(g) // 2
        assert np.median((g[half:] - g[:-half]) / (b[half:] - b[:-half])) == pytest.approx(1 / rate, rel=0.1)


@pytest.mark.parametrize("rate", [1.0, 2.0])
def test_play_command_delivers_every_message_with_the_recorded_timing(recorded, sink, rate):
    # the player in its own process, as from a shell: in this one it would share the GIL with the sink thread
    _, got = sink
    bag = read_bag(recorded[0])
    done = subprocess.run([*HEXA, "bag", "play", str(recorded[0]), "--rate", str(rate), "--wait-for-subscribers",
                           str(DISCOVERY)], capture_output=True, text=True, timeout=2 * DISCOVERY)
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"Published {2 * N} messages: /bag/joint_states: {N}, /bag/x: {N}\n"
    received = lambda: {t: len(v) for t, v in got.items() if t in TOPICS}
    assert wait_until(lambda: received() == {t: N for t in TOPICS}, 2.0) is not None, received()
    assert_replayed(got, bag, rate)
    assert got["/clock"] == []


def test_play_topics_and_clock(recorded, sink):
    from rosgraph_msgs.msg import Clock

    _, got = sink
    counts = play_bag(recorded[0], topics=["bag/x"], clock=100.0, rate=2.0, wait_for_subscribers=DISCOVERY)
    assert counts == {"/bag/x": N}
    assert wait_until(lambda: len(got["/bag/x"]) == N, 2.0) is not None and got["/bag/joint_states"] == []
    clock = [deserialize_message(raw, Clock).clock for _, raw in got["/clock"]]
    times = [c.sec * 1_000_000_000 + c.nanosec for c in clock]
    info = bag_info(recorded[0])
    assert len(times) >= 5 and times == sorted(times)  # ~50 in 0.5 s; best effort, depth 1: a slow sink loses some
    # bag time of the wall time each tick went out: a tick published late (a loaded box) shows a later time
    assert info.start <= times[0] < info.start + 200_000_000 and times[-1] <= info.end + 200_000_000


def test_play_loop_starts_again_until_stopped(recorded, sink):
    """--loop: the bag again from its start, each pass the same messages in the same order, until stopped (here
    once the sink has half of the third pass).
    """
    _, got = sink
    stop = threading.Event()
    watcher = threading.Thread(target=lambda: wait_until(lambda: len(got["/bag/x"]) >= 2 * N + N // 2, 60.0)
                               and stop.set(), daemon=True)
    watcher.start()
    counts = play_bag(recorded[0], topics=["bag/x"], rate=4.0, loop=True, stop=stop, wait_for_subscribers=DISCOVERY)
    watcher.join(1.0)
    sent = [raw for _, raw in read_bag(recorded[0])["/bag/x"]]
    assert 2 * N + N // 2 <= counts["/bag/x"] < 3 * N, counts
    assert wait_until(lambda: len(got["/bag/x"]) == counts["/bag/x"], 5.0) is not None
    received = [raw for _, raw in got["/bag/x"]]
    assert received[:2 * N] == sent + sent and received[2 * N:] == sent[:len(received) - 2 * N]


def test_play_command_loops_until_sigint(recorded, sink):
    """``hexa bag play --loop`` from a shell: the bag again and again, in order, until Ctrl-C, then exit 0 with
    the count of what it published.
    """
    _, got = sink
    proc = subprocess.Popen([*HEXA, "bag", "play", str(recorded[0]), "--loop", "--rate", "4", "--topics", "bag/x",
                             "--wait-for-subscribers", str(DISCOVERY)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    def third_pass() -> None:
        assert wait_until(lambda: len(got["/bag/x"]) >= 2 * N + N // 2, 60.0) is not None, len(got["/bag/x"])
    code, out, err = sigint_after(proc, third_pass)
    assert code == 0, err
    published = int(out.split("/bag/x: ")[1].split()[0])
    assert published >= 2 * N + N // 2, out
    assert wait_until(lambda: len(got["/bag/x"]) == published, 5.0) is not None, (len(got["/bag/x"]), published)
    sent = [raw for _, raw in read_bag(recorded[0])["/bag/x"]]
    received = [raw for _, raw in got["/bag/x"]]
    passes = len(received) // N
    assert received[:passes * N] == sent * passes and received[passes * N:] == sent[:len(received) - passes * N]


def test_play_errors(recorded):
    with pytest.raises(ValueError, match=r"topics /nope are not in .*; the bag has: /bag/joint_states, /bag/x"):
        play_bag(recorded[0], topics=["/nope"])
    with pytest.raises(ValueError, match="rate and clock must be > 0"):
        play_bag(recorded[0], rate=0)
    with pytest.raises(ValueError, match="is not a rosbag2 bag: no .*metadata.yaml"):
        play_bag(recorded[0].parent / "missing")


def test_playback_qos_follows_the_recorded_offers(recorded):
    with Reader(recorded[0]) as reader:
        offers = reader.connections[0].ext.offered_qos_profiles
    assert offers[0].history == QosHistory.UNKNOWN  # what Fast DDS reports for a remote publisher
    qos = playback_qos(offers)
    assert (qos.reliability, qos.durability, qos.history, qos.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE, HistoryPolicy.KEEP_LAST, PLAY_DEPTH)
    latched = offers[0]._replace(history=QosHistory.KEEP_LAST, depth=1, durability=QosDurability.TRANSIENT_LOCAL)
    qos = playback_qos([latched])
    assert (qos.durability, qos.depth) == (DurabilityPolicy.TRANSIENT_LOCAL, 1)
    mixed = playback_qos([latched, offers[0]._replace(reliability=QosReliability.BEST_EFFORT)])
    assert (mixed.reliability, mixed.durability) == (ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE)
    assert playback_qos([offers[0]._replace(history=QosHistory.KEEP_ALL)]).history == HistoryPolicy.KEEP_ALL
    assert playback_qos([]).reliability == ReliabilityPolicy.RELIABLE


def test_record_all_topics_adds_late_topics_and_unknown_types(source, tmp_path):
    from std_msgs.msg import String

    path = tmp_path / "all"
    with BagRecorder(path, all_topics=True, typestore=get_typestore(Stores.EMPTY)) as recorder:
        late = source.session.node.create_publisher(String, "/bag/late", QoSProfile(depth=10))
        assert recorder.wait_for_topics(["/bag/late"], timeout=DISCOVERY)
        # the writer must have matched the recorder's reader too (discovery is not symmetric in time), else the
        # volatile message goes to nobody and wait_for_all_acked returns at once
        assert wait_until(lambda: late.get_subscription_count() >= 1, DISCOVERY) is not None
        late.publish(String(data="hello"))
        assert late.wait_for_all_acked(Duration(seconds=5))
        assert wait_until(lambda: recorder.counts.get("/bag/late") == 1, 5.0) is not None
    source.session.node.destroy_publisher(late)
    with Reader(path) as reader:
        (connection,) = [c for c in reader.connections if c.topic == "/bag/late"]
        assert connection.msgtype == "std_msgs/msg/String" and connection.digest.startswith("RIHS01_")
        assert [deserialize_message(raw, String).data for _, _, raw in reader.messages([connection])] == ["hello"]
    assert {"/bag/x", "/bag/joint_states"} <= {t.name for t in bag_info(path).topics}


def test_recorder_refuses_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="exists already"):
        BagRecorder(tmp_path, ["/x"])
    with pytest.raises(ValueError, match="unknown storage 'db': allowed are sqlite3, mcap"):
        BagRecorder(tmp_path / "b", ["/x"], storage="db")
    with pytest.raises(ValueError, match="nothing to record"):
        BagRecorder(tmp_path / "b")


@pytest.mark.slow
def test_record_command_stops_on_sigint_and_closes_the_bag(source, tmp_path):
    path = tmp_path / "cli"
    proc = subprocess.Popen([*HEXA, "bag", "record", "-o", str(path), "/bag/x"],   # MCAP by default, as Jazzy
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    def fifty_sent() -> None:
        # the tap and the recorder; the recorder subscribed after discovering our writer, so it is matched too
        assert wait_until(lambda: source.publishers["/bag/x"].get_subscription_count() == 2, 2 * DISCOVERY) is not None
        send(source, n=50, topics=["/bag/x"])
        time.sleep(0.5)  # acknowledged is in the recorder's reader; let its executor write them
    code, out, err = sigint_after(proc, fifty_sent)
    assert code == 0, err
    assert "  /bag/x: 50" in out
    info = bag_info(path)
    assert info.storage == "mcap" and [(t.name, t.count) for t in info.topics] == [("/bag/x", 50)]
