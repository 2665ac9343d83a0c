"""The host's end of the serial link (PROTOCOL.md), with pyserial and no rclpy: open and handshake, send frames,
poll what arrived (waiting for it with select), and measure the link (frames/s, CRC errors, sequence gaps,
round-trip time). One thread may poll while others send: sends are serialised by a lock.
"""
from __future__ import annotations

import select
import threading
import time
from collections import deque
from dataclasses import dataclass

import numpy as np
import serial

from . import protocol as p

__all__ = ["HandshakeError", "LinkLost", "LinkQuality", "BoardLink"]


class HandshakeError(RuntimeError):
    """The board did not answer the Hello, or answered with another protocol version or schema."""


class LinkLost(RuntimeError):
    """The port failed (unplugged, closed by the other side)."""


@dataclass(frozen=True)
class LinkQuality:
    frames_per_second: float    # accepted frames from the board over the last second
    crc_errors: int
    dropped: int                # frames dropped for any reason (COBS, length, CRC, id)
    sequence_gaps: int
    rtt_median: float           # [s] Command sent -> Feedback echoing its seq; nan before any
    rtt_p99: float


class BoardLink:
    """One open link to a board. ``open`` raises LinkLost (no port) or HandshakeError (wrong firmware)."""

    def __init__(self, port: str, baud: int) -> None:
        self.port_name, self.baud = port, baud
        self.port: serial.Serial | None = None
        self.decoder = p.Decoder()
        self.board: p.HelloAck | None = None
        self._seq = 0
        self._sent: dict[int, float] = {}        # Command seq -> send time
        self._rtt: deque[float] = deque(maxlen=1000)
        self._arrivals: deque[float] = deque(maxlen=5000)
        self._last_echo: int | None = None
        self._lock = threading.Lock()   # frames written whole, one at a time; seq and the send times

    def open(self, timeout: float = 1.0) -> p.HelloAck:
        try:
            self.port = serial.Serial(self.port_name, self.baud, timeout=0, write_timeout=0.1)
        except (serial.SerialException, OSError) as err:
            raise LinkLost(f"cannot open {self.port_name}: {err}") from err
        self.port.reset_input_buffer()
        self.decoder = p.Decoder()
        deadline = time.monotonic() + timeout
        next_hello = 0.0
        while time.monotonic() < deadline:
            if time.monotonic() >= next_hello:
                self.send(p.Hello(p.PROTOCOL_VERSION, p.SCHEMA_HASH))
                next_hello = time.monotonic() + 0.1
            for message in self.poll():
                if isinstance(message, p.HelloAck):
                    try:
                        return self.accept(message)
                    except HandshakeError:
                        self.close()
                        raise
            time.sleep(0.005)
        self.close()
        raise HandshakeError(f"{self.port_name}: no HelloAck within {timeout} s (is a Hexa board there?)")

    def accept(self, ack: p.HelloAck) -> p.HelloAck:
        """Take the board's HelloAck, or raise HandshakeError if it speaks another protocol version or schema."""
        if (ack.version, ack.schema) != (p.PROTOCOL_VERSION, p.SCHEMA_HASH):
            raise HandshakeError(
                f"{self.port_name}: the board speaks protocol {ack.version} schema {ack.schema:#010x}, this bridge "
                f"{p.PROTOCOL_VERSION} schema {p.SCHEMA_HASH:#010x}: refusing it (update the firmware or the bridge)")
        self.board = ack
        return ack

    def close(self) -> None:
        with self._lock:
            if self.port is not None:
                try:
                    self.port.close()
                except (serial.SerialException, OSError):
                    pass
            self.port = None

    def send(self, message) -> int:
        """Send a message; returns its seq. LinkLost when the port failed."""
        with self._lock:
            if self.port is None:
                raise LinkLost(f"{self.port_name} is not open")
            seq = self._seq
            self._seq = (self._seq + 1) & 0xFFFF
            try:
                self.port.write(p.encode(message, seq))
            except serial.SerialTimeoutException:
                pass   # the UART is saturated: this frame is lost, like any other lost frame
            except (serial.SerialException, OSError) as err:
                self.port.close()
                self.port = None
                raise LinkLost(f"{self.port_name}: write failed: {err}") from err
            if isinstance(message, p.Command):
                self._sent[seq] = time.monotonic()
                if len(self._sent) > 2000:   # the oldest half (insertion order; seq wraps at 65536)
                    for old in list(self._sent)[:1000]:
                        del self._sent[old]
            return seq

    def poll(self, timeout: float = 0.0) -> list:
        """The messages that arrived since the last poll (decoded, counted), waiting up to ``timeout`` [s] for the
        first bytes. LinkLost when the port failed.
        """
        port = self.port
        if port is None:
            raise LinkLost(f"{self.port_name} is not open")
        try:
            if timeout > 0.0:
                select.select([port.fileno()], [], [], timeout)
            data = port.read(port.in_waiting or 1)
        except (serial.SerialException, OSError, TypeError, ValueError) as err:
            self.close()
            raise LinkLost(f"{self.port_name}: read failed: {err}") from err
        now = time.monotonic()
        out = [message for _, message in self.decoder.feed(data)]
        with self._lock:
            for message in out:
                self._arrivals.append(now)
                if isinstance(message, p.Feedback) and message.command_seq != self._last_echo:
                    self._last_echo = message.command_seq
                    sent = self._sent.pop(message.command_seq, None)
                    if sent is not None:
                        self._rtt.append(now - sent)
        return out

    def quality(self) -> LinkQuality:
        now = time.monotonic()
        with self._lock:
            recent = sum(1 for t in self._arrivals if t > now - 1.0)
            rtt = np.array(self._rtt) if self._rtt else np.array([np.nan])
        s = self.decoder.stats
        return LinkQuality(frames_per_second=float(recent), crc_errors=s.crc_errors, dropped=s.dropped,
                           sequence_gaps=s.sequence_gaps, rtt_median=float(np.median(rtt)),
                           rtt_p99=float(np.percentile(rtt, 99)))
