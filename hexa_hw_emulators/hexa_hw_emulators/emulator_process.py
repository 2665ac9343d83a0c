"""``hexa_board_emulator`` as a child process (for the experiments through the hardware path, the tests and the
benchmarks): started on a link path, its stdout lines kept with their receive times, its stderr passed on and its
last lines kept, stopped on exit; an exit before :meth:`EmulatorProcess.stop` is told by ``failure``. And how the hw
graph reaches the emulated robot's F/T sensor (:func:`ft_connection`), and the hw graph on them (:func:`hw_graph`).
"""
from __future__ import annotations

import os
import random
import subprocess
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

from hexa_cli.graph import Graph, load_graph, override
from hexa_msgs_py.ports import free_port

__all__ = ["EmulatorProcess", "FT_TRANSPORTS", "FtConnection", "ft_connection", "hw_graph"]

FT_TRANSPORTS = ("udp", "serial", "board", "none")   # the hw graph's ``ft`` argument, the emulator's ``--ft``


@dataclass(frozen=True)
class FtConnection:
    """The emulated F/T sensor on ``transport``: the emulator's options for it, and the hw graph's arguments and
    parameters ({node: {name: value}}) that reach it.
    """

    transport: str
    emulator_args: tuple[str, ...] = ()
    graph_args: dict[str, str] = field(default_factory=dict)
    parameters: dict[str, dict] = field(default_factory=dict)


def ft_connection(transport: str, directory: Path) -> FtConnection:
    """How to serve and reach the F/T sensor over ``transport`` (FT_TRANSPORTS): the Compute Box on a loopback
    address of its own (127.0.0.x) with free UDP and HTTP ports, the DAQ on a pty linked in ``directory``, the board's
    FeedbackFt, or none.
    """
    if transport not in FT_TRANSPORTS:
        raise ValueError(f"the F/T transport is one of {FT_TRANSPORTS}, got {transport!r}")
    args = ("--ft", transport)
    if transport == "udp":
        address = f"127.0.0.{random.randint(2, 254)}"
        port, http_port = free_port(address, udp=True), free_port(address)
        return FtConnection(transport, (*args, "--ft-address", address, "--ft-port", str(port), "--ft-http-port",
                                        str(http_port)),
                            {"ft": "udp", "ft_address": address, "ft_port": str(port)},
                            {"hexa_ft_sensor": {"http_port": http_port}})
    if transport == "serial":
        link = Path(directory) / "daq"
        return FtConnection(transport, (*args, "--ft-link", str(link)), {"ft": "serial", "ft_device": str(link)})
    return FtConnection(transport, args, {"ft": transport})

ERROR_LINES = 20   # the emulator's stderr lines kept: a Python traceback's end


class EmulatorProcess:
    """hexa_board_emulator on ``link`` with ``args``; its stdout lines, as (monotonic receive time, text), and the
    last lines of its stderr (``errors``, also written to this process's stderr as they come).
    ``realtime``: at SCHED_FIFO, for runs that time the board itself (a real board's MCU runs alone; at normal priority
    a loaded host delays the emulator's loop, and its watchdog with it); not for the closed loop, where its 2000
    wake-ups a second at that priority preempt the graph's processes. RuntimeError when the tty does not appear within
    ``timeout`` [s].
    """

    def __init__(self, link: Path, *args: str, realtime: bool = False, timeout: float = 20.0) -> None:
        self.link = Path(link)
        self.proc = subprocess.Popen([sys.executable, "-m", "hexa_hw_emulators.emulator", "--link", str(self.link),
                                      *(["--realtime"] if realtime else []), *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.lines: list[tuple[float, str]] = []
        self.errors: deque[str] = deque(maxlen=ERROR_LINES)
        self._stopped = False
        threading.Thread(target=self._read, daemon=True).start()
        self._error_reader = threading.Thread(target=self._read_errors, daemon=True)
        self._error_reader.start()
        deadline = time.monotonic() + timeout
        while not self.link.exists():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.stop()
                self._error_reader.join(timeout=1.0)
                raise RuntimeError(f"the board emulator did not publish its tty at {self.link} (exit code "
                                   f"{self.proc.returncode}): {[line for _, line in self.lines[-5:]]} "
                                   f"{list(self.errors)[-3:]}")
            time.sleep(0.05)

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append((time.monotonic(), line.strip()))

    def _read_errors(self) -> None:
        for line in self.proc.stderr:   # drained to the end: a full pipe would block the emulator
            self.errors.append(line.rstrip())
            try:
                sys.stderr.write(line)
            except (OSError, ValueError):   # this process's stderr closed (a test's capture ended)
                pass

    @property
    def failure(self) -> str | None:
        """None while the emulator runs or once :meth:`stop` ended it; else its exit code and the last lines of its
        stderr (a Python exception's last line names it, e.g. the PyBullet robot's ``MechanismBrokenError``).
        """
        if self._stopped or self.proc.poll() is None:
            return None
        self._error_reader.join(timeout=1.0)   # the last lines come with the pipe's end
        return f"exit code {self.proc.returncode}: " + " | ".join(list(self.errors)[-3:])

    def signal(self, sig: int) -> float:
        """Send ``sig``; returns when [s, monotonic]."""
        t = time.monotonic()
        os.kill(self.proc.pid, sig)
        return t

    def stop(self) -> None:
        if self.proc.poll() is None:
            self._stopped = True
            self.proc.terminate()
            self.proc.wait(timeout=10)

    def __enter__(self) -> "EmulatorProcess":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def hw_graph(directory: Path, link: Path, ft: FtConnection, parameters: dict | None = None, panel: bool = False,
             drop: tuple[str, ...] = (), arguments: dict[str, str] | None = None) -> Graph:
    """The shipped hw graph on the emulator's tty ``link`` and its F/T sensor on ``ft``, with ``parameters`` ({node:
    {name: value}}) on top of the graph's params file and of ``ft``'s, merged node by node, without the nodes of
    ``drop``; the operator panel only if ``panel`` (its port is one per machine); the graph's other ``arguments``.
    Its params file is written into ``directory``.
    """
    Path(directory).mkdir(parents=True, exist_ok=True)
    merged = {node: dict(values) for node, values in ft.parameters.items()}
    for node, values in (parameters or {}).items():
        merged.setdefault(node, {}).update(values)
    graph = load_graph("hw", {"port": str(link), "panel": str(panel).lower(), **ft.graph_args, **(arguments or {})})
    return override(graph, Path(directory), merged, drop)
