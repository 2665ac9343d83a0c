"""``hexa launch GRAPH|PKG FILE.launch.py [--composed] [--duration S] [name:=value ...]``: start a node graph, as
ros2 launch does (options anywhere among the arguments).

Each node runs as its own process with standard --ros-args, or in the container its graph entry names (the nodes
of one container share a process and its executor: hexa_cli.container), or, with --composed, all in one process on
one executor. Output is prefixed per node or container. Ctrl-C, SIGTERM or the duration end every process: SIGINT, then
SIGTERM after ``sigint_timeout``, then SIGKILL, by PID. A node that dies is reported, and restarted when its
graph entry says ``respawn: true``.
"""
from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from hexa_cli.graph import Graph, GraphError, NodeEntry, dump_graph, find_graph, load_graph

__all__ = ["Launcher", "parse_overrides", "register"]


def parse_overrides(items: list[str]) -> dict[str, str]:
    out = {}
    for item in items:
        if ":=" not in item:
            raise GraphError(f"graph arguments are name:=value, got {item!r}")
        key, value = item.split(":=", 1)
        out[key] = value
    return out


@dataclass
class _Proc:
    label: str
    cmd: list[str]
    entry: NodeEntry | None
    popen: subprocess.Popen | None = None


class Launcher:
    """Starts and supervises the processes of a graph. ``processes`` maps node names to their Popen."""

    def __init__(self, graph: Graph, composed: bool = False, sigint_timeout: float = 5.0,
                 env: dict[str, str] | None = None, echo=print) -> None:
        self.graph = graph
        self.sigint_timeout = sigint_timeout
        self.env = dict(os.environ if env is None else env, PYTHONUNBUFFERED="1")
        self.echo = echo
        self._stopping = False
        self._lock = threading.Lock()
        py = sys.executable
        self._tmp: tempfile.TemporaryDirectory | None = None
        # a container gets its part of the graph as it is here (arguments substituted, parameters overridden), at
        # the place of its first node
        groups: dict[str, list[NodeEntry]] = {}
        for e in graph.nodes:
            groups.setdefault("container" if composed else e.container or e.name, []).append(e)
        self._procs = []
        for label, entries in groups.items():
            if not composed and entries[0].container is None:
                e = entries[0]
                self._procs.append(_Proc(label, [py, "-m", "hexa_cli.entry", e.package, e.executable,
                                                 *e.ros_args(graph.params_file)], e))
                continue
            if self._tmp is None:
                self._tmp = tempfile.TemporaryDirectory(prefix="hexa_graph_")
            part = dataclasses.replace(graph, nodes=tuple(entries))
            path = dump_graph(part, Path(self._tmp.name) / f"{label}_{graph.path.name}")
            self._procs.append(_Proc(label, [py, "-m", "hexa_cli.container", str(path)], None))
        self.exits: list[tuple[str, int]] = []

    @property
    def processes(self) -> dict[str, subprocess.Popen]:
        return {p.label: p.popen for p in self._procs if p.popen is not None}

    def _spawn(self, proc: _Proc) -> None:
        proc.popen = subprocess.Popen(proc.cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                      bufsize=1, env=self.env, start_new_session=True)
        self.echo(f"[launch] started {proc.label} (pid {proc.popen.pid})")
        threading.Thread(target=self._pump, args=(proc, proc.popen), daemon=True).start()

    def _pump(self, proc: _Proc, popen: subprocess.Popen) -> None:
        for line in popen.stdout:
            self.echo(f"[{proc.label}] {line.rstrip()}")
        code = popen.wait()
        with self._lock:
            if self._stopping:
                return
            self.exits.append((proc.label, code))
            self.echo(f"[launch] {proc.label} died (exit code {code})")
            respawn = proc.entry is not None and proc.entry.respawn
        if respawn:
            time.sleep(proc.entry.respawn_delay)
            with self._lock:  # stop() takes the lock before it collects the processes to signal
                if not self._stopping:
                    self._spawn(proc)

    def start(self) -> "Launcher":
        for proc in self._procs:
            self._spawn(proc)
        return self

    def stop(self) -> dict[str, int]:
        """End every process (SIGINT, then SIGTERM, then SIGKILL); return their exit codes."""
        with self._lock:
            self._stopping = True
            live = [p.popen for p in self._procs if p.popen is not None and p.popen.poll() is None]
        for sig, wait in ((signal.SIGINT, self.sigint_timeout), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
            for popen in live:
                if popen.poll() is None:
                    try:
                        os.kill(popen.pid, sig)
                    except ProcessLookupError:
                        pass
            deadline = time.monotonic() + wait
            while time.monotonic() < deadline and any(p.poll() is None for p in live):
                time.sleep(0.02)
            if all(p.poll() is not None for p in live):
                break
        if self._tmp is not None:
            self._tmp.cleanup()
        return {p.label: p.popen.returncode for p in self._procs if p.popen is not None}

    def __enter__(self) -> "Launcher":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def launch_file_graph(package: str, launch_file: str) -> str:
    """The graph a package's ``NAME.launch.py`` starts: each project launch file reads the graph file of its
    name (``hexa_sim sim.launch.py`` -> ``sim``), so ``hexa launch PKG FILE.launch.py`` runs that graph. Other
    launch files cannot run here (no ros2 launch): GraphError says so.
    """
    name = launch_file.removesuffix(".launch.py")
    try:
        path = find_graph(name)
    except GraphError:
        path = None
    if path is None or path.parent.parent.name != package:
        raise GraphError(f"{package} {launch_file}: hexa launch runs graph files; {package} has no graph "
                         f"{name!r} for this launch file (run it with ros2 launch on a full ROS install)")
    return name


def _launch(args) -> int:
    try:
        arguments = list(args.arguments)
        if arguments and arguments[0].endswith(".launch.py"):   # ros2's form: hexa launch PKG FILE.launch.py
            args.graph = launch_file_graph(args.graph, arguments.pop(0))
        graph = load_graph(args.graph, parse_overrides(arguments))
    except GraphError as err:
        print(f"hexa launch: {err}", file=sys.stderr)
        return 2
    launcher = Launcher(graph, composed=args.composed)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    launcher.start()
    stop.wait(args.duration)
    codes = launcher.stop()
    print(f"[launch] stopped: {codes}")
    return 0 if not launcher.exits else 1


def register(sub) -> None:
    parser = sub.add_parser("launch", help="start a node graph (like `ros2 launch`)")
    parser.add_argument("graph", help="graph name (e.g. sim) or path to a graph YAML, or a package followed by its "
                                      "NAME.launch.py")
    parser.add_argument("arguments", nargs="*", help="graph arguments, name:=value")
    parser.add_argument("--composed", action="store_true", help="all nodes in one process on one executor")
    parser.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    parser.set_defaults(func=_launch)
