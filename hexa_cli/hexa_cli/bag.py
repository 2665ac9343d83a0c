"""``hexa bag record|play|info``: rosbag2 bags (sqlite3 or mcap, metadata version 9 as ROS 2 Jazzy writes).

Recording subscribes with ``raw=True`` and writes the serialized CDR bytes as they arrived, stamped with
their DDS receive time [ns since the epoch]; each topic's metadata holds the QoS its publishers offered, so
``ros2 bag play`` of a full ROS 2 install can replay these bags. Playback publishes the same bytes with the
recorded spacing (scaled by the rate) and a QoS adapted to the recorded offers.

Use :class:`BagRecorder` and :func:`play_bag` from Python (tests, integration scripts); the command
handlers only parse arguments and print.
"""
from __future__ import annotations

import argparse
import itertools
import math
import sys
import threading
import time
from collections import defaultdict
from collections.abc import Iterator, Sequence
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import yaml
from builtin_interfaces.msg import Time
from rclpy.duration import Duration
from rclpy.qos import HistoryPolicy, QoSProfile
from rclpy.subscription import Subscription
from rclpy.topic_endpoint_info import TopicEndpointInfo
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore
from rosgraph_msgs.msg import Clock

from hexa_msgs_py.names import CLOCK
from hexa_msgs_py.qos import CLOCK_QOS

from ._ros import (
    RosSession,
    absolute_name,
    cli_errors,
    compatible_qos,
    import_message,
    ros_session,
    stop_on_signals,
    topic_types,
)

__all__ = ["STORAGES", "BagRecorder", "play_bag", "playback_qos", "TopicInfo", "BagInfo", "bag_info",
           "format_bag_info", "register"]

#: Storage plugins: name in metadata.yaml -> rosbags plugin.
STORAGES = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
RECORD_DEPTH = 1000   # reader history of the recorder: a slow write must not drop a message
PLAY_DEPTH = 100      # writer history on playback when the bag does not say (Fast DDS reports history UNKNOWN)
POLL_PERIOD = 0.2     # [s] how often the recorder looks for new topics in the graph
BAG_VERSION = 9       # rosbag2 metadata version of ROS 2 Jazzy (QoS profiles as a list, enums by name)
_NS = 1_000_000_000


def _qos_time(d: Duration) -> QosTime:
    return QosTime(*divmod(d.nanoseconds, _NS))


def _to_bag_qos(p: QoSProfile) -> Qos:
    """An rclpy profile (as the graph reports a publisher's) in rosbags' form; the enums share rmw's values."""
    return Qos(QosHistory(int(p.history)), p.depth, QosReliability(int(p.reliability)),
               QosDurability(int(p.durability)), _qos_time(p.deadline), _qos_time(p.lifespan),
               QosLiveliness(int(p.liveliness)), _qos_time(p.liveliness_lease_duration),
               p.avoid_ros_namespace_conventions)


def playback_qos(offers: Sequence[Qos]) -> QoSProfile:
    """The publisher QoS to replay a topic recorded with ``offers`` (what rosbag2 play adapts to).

    Reliability and durability as :func:`~._ros.compatible_qos` (reliable / transient local only if every
    recorded publisher was); keep all if every recorded publisher kept all, else keep last the largest
    recorded depth, or :data:`PLAY_DEPTH` when no publisher's history is known.
    """
    known = [q for q in offers if q.history in (QosHistory.KEEP_LAST, QosHistory.KEEP_ALL)]
    profile = compatible_qos(offers, depth=max((q.depth for q in known if q.depth > 0), default=PLAY_DEPTH))
    if known and all(q.history == QosHistory.KEEP_ALL for q in known):
        profile.history = HistoryPolicy.KEEP_ALL
    return profile


def _hidden(topic: str) -> bool:
    return any(part.startswith("_") for part in topic.split("/"))


class BagRecorder:
    """Record topics into a new rosbag2 bag, in a background thread with its own node.

    Parameters
    ----------
    path : str or Path
        The bag directory to create; it must not exist.
    topics : sequence of str
        Topics to record; each is subscribed as soon as a publisher of it is discovered.
    all_topics : bool
        Also record every other (non-hidden) topic that has a publisher, including topics appearing later.
    storage : str
        ``"mcap"`` (the default, as Jazzy's ros2 bag record) or ``"sqlite3"``.
    typestore : rosbags Typestore or None
        Where the message definitions written into the bag come from (default: ROS 2 Jazzy's standard types);
        a type it lacks is recorded with an empty definition and the type hash the graph reports.

    Examples
    --------
    >>> with BagRecorder("/tmp/run1", ["/joint_states"]) as rec:  # doctest: +SKIP
    ...     rec.wait_for_topics()
    ...     run_the_experiment()
    >>> rec.counts  # doctest: +SKIP
    {'/joint_states': 1000}
    """

    def __init__(self, path: str | Path, topics: Sequence[str] = (), *, all_topics: bool = False,
                 storage: str = "mcap", typestore: Typestore | None = None) -> None:
        if storage not in STORAGES:
            raise ValueError(f"unknown storage {storage!r}: allowed are {', '.join(STORAGES)}")
        if not topics and not all_topics:
            raise ValueError("nothing to record: give topics or all_topics=True (-a)")
        self.path = Path(path)
        if self.path.exists():
            raise ValueError(f"{self.path} exists already: the bag directory must be new")
        self.topics = [absolute_name(t) for t in topics]
        self.all_topics = all_topics
        self.storage = storage
        #: Messages written per subscribed topic.
        self.counts: dict[str, int] = {}
        self._typestore = typestore or get_typestore(Stores.ROS2_JAZZY)
        self._writer = Writer(self.path, version=BAG_VERSION, storage_plugin=STORAGES[storage])
        self._subscriptions: dict[str, Subscription] = {}
        self._skipped: set[str] = set()
        self._stack = ExitStack()
        self._session: RosSession | None = None

    def start(self) -> None:
        """Start recording: the bag is opened and the graph polled from the session's spinning thread."""
        if self._session is not None:
            raise RuntimeError("the recorder is already running")
        self._session = self._stack.enter_context(ros_session("hexa_bag_record"))
        self._session.node.create_timer(POLL_PERIOD, self._poll)
        self._session.start_thread(within=self._recording)

    @contextmanager
    def _recording(self) -> Iterator[None]:
        """The bag open (sqlite3 needs one thread for open, writes and close), the topics now there subscribed."""
        with self._writer:
            self._poll()
            yield

    def wait_for_topics(self, topics: Sequence[str] | None = None, timeout: float = 5.0) -> bool:
        """Wait up to ``timeout`` [s] until each of ``topics`` (default: the requested ones) is subscribed.

        Subscribed means matched to at least one publisher; return whether all of them are.
        """
        wanted = [absolute_name(t) for t in (self.topics if topics is None else topics)]
        end = time.monotonic() + timeout
        while not all(t in self._subscriptions and self._subscriptions[t].get_publisher_count() > 0 for t in wanted):
            if self._session is None or not self._session.spinning:
                self.stop()  # raises what stopped the recording thread
                raise RuntimeError("the recorder is not running")
            if time.monotonic() > end:
                return False
            time.sleep(0.02)
        return True

    def stop(self) -> dict[str, int]:
        """Stop recording, close the bag (writes metadata.yaml) and return the message counts per topic."""
        if self._session is None:
            raise RuntimeError("the recorder is not running")
        try:
            self._session.stop_thread()
        finally:
            self._stack.close()
            self._session = None
        return dict(self.counts)

    def __enter__(self) -> BagRecorder:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._session is not None:
            self.stop()

    def _poll(self) -> None:
        """Subscribe to the wanted topics that now have a publisher (runs on the executor thread)."""
        node = self._session.node
        for topic, types in topic_types(node).items():
            wanted = topic in self.topics or (self.all_topics and not _hidden(topic))
            if not wanted or topic in self._subscriptions or topic in self._skipped:
                continue
            publishers = node.get_publishers_info_by_topic(topic)
            if publishers:
                self._subscribe(topic, types, publishers)

    def _subscribe(self, topic: str, types: list[str], publishers: list[TopicEndpointInfo]) -> None:
        node = self._session.node
        type_name = types[0]
        if len(types) > 1:
            node.get_logger().warning(f"{topic} has several types {types}: recording {type_name}")
        try:
            msg_type = import_message(type_name)
        except ValueError as exc:
            node.get_logger().error(f"not recording {topic}: {exc}")
            self._skipped.add(topic)
            return
        offers = [p.qos_profile for p in publishers]
        if type_name in self._typestore.fielddefs:
            definition: dict[str, Any] = {"typestore": self._typestore}
        else:  # not a type rosbags knows: no definition text, the graph's type hash
            definition = {"msgdef": "", "rihs01": str(publishers[0].topic_type_hash)}
        connection = self._writer.add_connection(topic, type_name, **definition,
                                                 offered_qos_profiles=[_to_bag_qos(o) for o in offers])
        self.counts[topic] = 0

        def write(raw: bytes, info: dict[str, Any]) -> None:
            self._writer.write(connection, info["received_timestamp"], raw)
            self.counts[topic] += 1

        self._subscriptions[topic] = node.create_subscription(msg_type, topic, write,
                                                              compatible_qos(offers, depth=RECORD_DEPTH), raw=True)
        node.get_logger().info(f"Subscribed to {topic} [{type_name}]")


def _stamp(ns: int) -> Time:
    return Time(sec=ns // _NS, nanosec=ns % _NS)


def _wait_until(target: float, stop: threading.Event, tick: _ClockTicks | None) -> None:
    """Wait until monotonic time ``target`` [s] or ``stop``; call ``tick()`` whenever it is due meanwhile."""
    while not stop.is_set():
        now = time.monotonic()
        if now >= target:
            return
        stop.wait(min(target, tick.due) - now if tick else target - now)
        if tick:
            tick()


class _ClockTicks:
    """Publishes /clock at ``hz`` [Hz] with the bag time that corresponds to the wall time of each tick."""

    def __init__(self, session: RosSession, hz: float) -> None:
        self._publisher = session.node.create_publisher(Clock, CLOCK, CLOCK_QOS)
        self._period = 1.0 / hz
        self.due = math.inf  # [s, monotonic] of the next tick: none before restart()
        self._origin = (0.0, 0, 1.0)

    def restart(self, wall: float, bag_ns: int, rate: float) -> None:
        """Start ticking now: wall time ``wall`` [s, monotonic] shows bag time ``bag_ns``; bag time runs ``rate``x."""
        self._origin = (wall, bag_ns, rate)
        self.due = wall
        self()

    def __call__(self) -> None:
        now = time.monotonic()
        if now < self.due:
            return
        wall, bag_ns, rate = self._origin
        self._publisher.publish(Clock(clock=_stamp(bag_ns + int((now - wall) * rate * _NS))))
        self.due += self._period * max(1, int((now - self.due) / self._period) + 1)


def play_bag(path: str | Path, *, rate: float = 1.0, loop: bool = False, clock: float | None = None,
             topics: Sequence[str] | None = None, wait_for_subscribers: float = 1.0, delay: float = 0.2,
             stop: threading.Event | None = None) -> dict[str, int]:
    """Publish a bag's messages with their recorded timing; return the messages published per topic.

    Parameters
    ----------
    path : str or Path
        The bag directory.
    rate : float
        Playback speed factor: 2 plays twice as fast (half the duration).
    loop : bool
        Start again at the end, until ``stop`` is set.
    clock : float or None
        Publish /clock (rosgraph_msgs/Clock, bag time) at this rate [Hz]; None: no /clock.
    topics : sequence of str or None
        Only these topics (default: all in the bag).
    wait_for_subscribers : float
        Wait up to this long [s] for every topic to have a matching subscription before the first message.
    delay : float
        Then wait this long [s] more, when a subscription matched: the subscriber also has to match the player's
        writer, which can lag under load, and a best-effort subscriber loses what was sent before (a reliable
        one has it re-sent from the writer's history).
    stop : threading.Event or None
        Set it to stop playing (the command sets it on SIGINT / SIGTERM).

    Raises
    ------
    ValueError
        If ``rate`` is not positive or a requested topic is not in the bag.
    """
    if not rate > 0 or clock is not None and not clock > 0:
        raise ValueError(f"rate and clock must be > 0, got rate={rate}, clock={clock}")
    stop = stop or threading.Event()
    counts: dict[str, int] = defaultdict(int)
    with Reader(_bag_path(path)) as reader, ros_session("hexa_bag_play") as session:
        in_bag = sorted({c.topic for c in reader.connections})
        wanted = in_bag if topics is None else [absolute_name(t) for t in topics]
        missing = sorted(set(wanted) - set(in_bag))
        if missing:
            raise ValueError(f"topics {', '.join(missing)} are not in {path}; the bag has: {', '.join(in_bag)}")
        connections = [c for c in reader.connections if c.topic in wanted]
        publishers = {}
        for topic in wanted:
            conns = [c for c in connections if c.topic == topic]
            offers = [q for c in conns for q in c.ext.offered_qos_profiles]
            publishers[topic] = session.node.create_publisher(import_message(conns[0].msgtype), topic,
                                                              playback_qos(offers))
        session.spin_until(lambda: stop.is_set() or all(p.get_subscription_count() > 0 for p in publishers.values()),
                           wait_for_subscribers)
        if any(p.get_subscription_count() > 0 for p in publishers.values()):
            stop.wait(delay)
        ticks = _ClockTicks(session, clock) if clock else None
        while not stop.is_set():
            messages = reader.messages(connections=connections)
            first = next(messages, None)  # the storage query runs now, not in the timed loop
            start_wall, start_ns = time.monotonic(), reader.start_time
            if ticks:
                ticks.restart(start_wall, start_ns, rate)
            for connection, stamp, raw in itertools.chain([first] if first else [], messages):
                _wait_until(start_wall + (stamp - start_ns) / _NS / rate, stop, ticks)
                if stop.is_set():
                    break
                publishers[connection.topic].publish(raw)
                counts[connection.topic] += 1
            if not loop:
                break
        for publisher in publishers.values():
            publisher.wait_for_all_acked(Duration(seconds=1.0))
    return dict(counts)


def _bag_path(path: str | Path) -> Path:
    path = Path(path)
    if not (path / "metadata.yaml").is_file():
        raise ValueError(f"{path} is not a rosbag2 bag: no {path / 'metadata.yaml'}")
    return path


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag: name, type, message count, serialization format, offered QoS (as in metadata)."""

    name: str
    type: str
    count: int
    serialization_format: str
    offered_qos_profiles: list[dict[str, Any]] = field(default_factory=list)


@dataclass(frozen=True)
class BagInfo:
    """A bag's metadata. Times in ns since the epoch, durations in ns, sizes in bytes."""

    path: Path
    files: list[str]
    size: int
    storage: str
    ros_distro: str
    start: int
    duration: int
    message_count: int
    topics: list[TopicInfo]

    @property
    def end(self) -> int:
        """Time of the last message [ns since the epoch]."""
        return self.start + self.duration


def bag_info(path: str | Path) -> BagInfo:
    """Read a bag's metadata.yaml.

    Raises
    ------
    ValueError
        If ``path`` is not a rosbag2 bag directory.
    """
    path = _bag_path(path)
    meta = yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    topics = []
    for entry in meta["topics_with_message_count"]:
        topic = entry["topic_metadata"]
        qos = topic.get("offered_qos_profiles") or []
        topics.append(TopicInfo(topic["name"], topic["type"], entry["message_count"], topic["serialization_format"],
                                yaml.safe_load(qos) if isinstance(qos, str) else qos))
    files = meta["relative_file_paths"]
    return BagInfo(path=path, files=files, size=sum((path / f).stat().st_size for f in files),
                   storage=meta["storage_identifier"], ros_distro=meta.get("ros_distro", ""),
                   start=meta["starting_time"]["nanoseconds_since_epoch"], duration=meta["duration"]["nanoseconds"],
                   message_count=meta["message_count"], topics=topics)


def _format_time(ns: int) -> str:
    when = datetime.fromtimestamp(ns // _NS, tz=timezone.utc).astimezone()
    return f"{when:%b %e %Y %H:%M:%S}.{ns % _NS:09d} ({ns // _NS}.{ns % _NS:09d})"


def _format_size(size: float) -> str:
    for unit in ("B", "KiB", "MiB"):
        if size < 1024:
            return f"{size:.1f} {unit}"
        size /= 1024
    return f"{size:.1f} GiB"


def format_bag_info(info: BagInfo) -> str:
    """The text ``ros2 bag info`` prints (times in local time, as it does)."""
    label = lambda name: f"{name + ':':<19}"
    topics = [f"Topic: {t.name} | Type: {t.type} | Count: {t.count} | Serialization Format: {t.serialization_format}"
              for t in info.topics]
    empty = info.message_count == 0
    lines = [label("Files") + ("\n" + " " * 19).join(info.files), label("Bag size") + _format_size(info.size),
             label("Storage id") + info.storage, label("ROS Distro") + info.ros_distro,
             label("Duration") + f"{info.duration // _NS}.{info.duration % _NS:09d}s",
             label("Start") + ("(no messages)" if empty else _format_time(info.start)),
             label("End") + ("(no messages)" if empty else _format_time(info.end)),
             label("Messages") + str(info.message_count),
             label("Topic information") + ("\n" + " " * 19).join(topics)]
    return "\n".join(lines)


# --- commands -------------------------------------------------------------------------------------------------


@cli_errors("bag record")
def _record(args: argparse.Namespace) -> int:
    output = args.output or f"rosbag2_{datetime.now():%Y_%m_%d-%H_%M_%S}"
    recorder = BagRecorder(output, args.topics, all_topics=args.all, storage=args.storage)
    end = None if args.duration is None else time.monotonic() + args.duration
    with stop_on_signals() as stop:
        recorder.start()
        print(f"Recording to {output} ({args.storage}); Ctrl-C to stop", file=sys.stderr, flush=True)
        try:
            while not stop.wait(0.1) and (end is None or time.monotonic() < end):
                pass
        finally:
            counts = recorder.stop()
    print(f"Recorded {sum(counts.values())} messages to {output}:")
    for topic in sorted(set(counts) | set(recorder.topics)):
        print(f"  {topic}: {counts[topic]}" if topic in counts else f"  {topic}: not recorded (no publisher found)")
    return 0


@cli_errors("bag play")
def _play(args: argparse.Namespace) -> int:
    with stop_on_signals() as stop:
        counts = play_bag(args.bag, rate=args.rate, loop=args.loop, clock=args.clock, topics=args.topics,
                          wait_for_subscribers=args.wait_for_subscribers, delay=args.delay, stop=stop)
    print(f"Published {sum(counts.values())} messages: "
          + ", ".join(f"{topic}: {n}" for topic, n in sorted(counts.items())))
    return 0


@cli_errors("bag info")
def _info(args: argparse.Namespace) -> int:
    print(format_bag_info(bag_info(args.bag)))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``bag`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("bag", help="record, play or describe rosbag2 bags")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")

    p = verbs.add_parser("record", help="record topics into a new bag until Ctrl-C or --duration")
    p.add_argument("topics", nargs="*", help="topics to record")
    p.add_argument("-a", "--all", action="store_true", help="record all topics, also those appearing later")
    p.add_argument("-o", "--output", help="bag directory to create (default rosbag2_<date>-<time>)")
    p.add_argument("-s", "--storage", choices=sorted(STORAGES), default="mcap",
                   help="storage (default mcap, as ROS 2 Jazzy's rosbag2)")
    p.add_argument("--duration", type=float, help="stop after S seconds (default: on Ctrl-C / SIGTERM)")
    p.set_defaults(func=_record)

    p = verbs.add_parser("play", help="publish a bag's messages with their recorded timing")
    p.add_argument("bag", help="bag directory")
    p.add_argument("-r", "--rate", type=float, default=1.0, help="speed factor (default 1; 2 is twice as fast)")
    p.add_argument("-l", "--loop", action="store_true", help="play again and again until Ctrl-C")
    p.add_argument("--clock", type=float, nargs="?", const=40.0, default=None, metavar="HZ",
                   help="publish /clock with the bag time at HZ (default 40 when given)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("--wait-for-subscribers", type=float, default=1.0, metavar="S",
                   help="wait up to S seconds for every topic to have a subscriber first (default 1)")
    p.add_argument("--delay", type=float, default=0.2, metavar="S",
                   help="then wait S seconds more, for the subscribers to match the player (default 0.2)")
    p.set_defaults(func=_play)

    p = verbs.add_parser("info", help="print a bag's duration, start, end, topics and message counts")
    p.add_argument("bag", help="bag directory")
    p.set_defaults(func=_info)
