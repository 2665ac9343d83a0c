"""The PC <-> Arminno board serial protocol (PROTOCOL.md is the contract; this is its reference codec, no rclpy).

A frame on the wire is ``0x00 COBS(body) 0x00``: COBS (the ``cobs`` package) removes every zero byte from the
body, so 0x00 delimits frames; the leading zero ends any garbage before the frame, so a receiver loses nothing
but the garbage (with a trailing zero only, garbage without a zero would swallow the next frame). The body is

    msg_id u8 | seq u16 | length u16 | payload (length bytes) | crc u32      (little-endian)

with the CRC-32C (Castagnoli, ``crcmod``'s 'crc-32c') of everything before it. A frame is accepted only if it
decodes, its length matches and its CRC does; everything else is counted and dropped, never raised.

Units on the wire: voltages in mV (int16), encoder positions in counts (int32), board time in microseconds
(uint32, wraps), F/T in counts of FT_FORCE_LSB [N] and FT_TORQUE_LSB [N m] (int16), a tare's offset in N and N m
(float32).
"""
from __future__ import annotations

import struct
from dataclasses import MISSING, dataclass, field, fields

import crcmod.predefined
from cobs import cobs

__all__ = ["PROTOCOL_VERSION", "SCHEMA_HASH", "MESSAGES", "Hello", "HelloAck", "Command", "Feedback", "Heartbeat",
           "Enable", "Disable", "EStop", "EStopReset", "Status", "FeedbackFt", "FtTare", "FtTareAck",
           "FaultFlags", "BoardState", "FT_FORCE_LSB", "FT_TORQUE_LSB", "DecoderStats", "Decoder", "encode",
           "frame_size", "max_frame_rate", "crc32c"]

PROTOCOL_VERSION = 2
FT_FORCE_LSB = 0.01     # [N] per count of FeedbackFt's forces: +-327 N, the HEX-E's +-200 N range covered
FT_TORQUE_LSB = 0.0005  # [N m] per count of its torques: +-16.4 N m, the HEX-E's +-10 N m covered
_HEADER = struct.Struct("<BHH")
_CRC = struct.Struct("<I")
MAX_PAYLOAD = 240   # bytes: a body stays below 254, so COBS adds exactly one byte
crc32c = crcmod.predefined.mkCrcFun("crc-32c")


class FaultFlags:
    """Bits of Feedback.faults and Status.faults."""

    OVER_CURRENT = 1 << 0     # a driver's current limit tripped
    ENCODER = 1 << 1          # an encoder signal is implausible (both Hall edges at once, or a jump)
    WATCHDOG = 1 << 2         # no valid frame from the host within the watchdog time: motors off
    ESTOP = 1 << 3            # e-stop latched (by the host or the board's button) until EStopReset
    RX_ERROR = 1 << 4         # the board dropped a corrupt frame since the last Status
    BROWNOUT = 1 << 5         # supply below the drivers' minimum


class BoardState:
    """Status.state."""

    DISABLED = 0
    ENABLED = 1
    ESTOP = 2


@dataclass(frozen=True)
class _Message:
    """A message type: ``ID`` and the struct ``LAYOUT`` of its fields, in order."""

    ID = 0
    LAYOUT = ""

    def pack(self) -> bytes:
        values = []
        for f in fields(self):
            v = getattr(self, f.name)
            values.extend(v if isinstance(v, tuple) else (v,))
        return struct.pack("<" + self.LAYOUT, *values)

    @classmethod
    def unpack(cls, payload: bytes):
        values = list(struct.unpack("<" + cls.LAYOUT, payload))
        args = []
        for f in fields(cls):
            n = f.metadata.get("count", 1)
            args.append(tuple(values[:n]) if "count" in f.metadata else values[0])
            del values[:n]
        return cls(*args)

    @classmethod
    def size(cls) -> int:
        return struct.calcsize("<" + cls.LAYOUT)


def _six(kind: str, default=MISSING):
    return field(default=default, metadata={"count": 6, "kind": kind})


@dataclass(frozen=True)
class Hello(_Message):
    """Host -> board at connect: the host's protocol version and schema hash."""

    ID, LAYOUT = 0x01, "HI"
    version: int
    schema: int


@dataclass(frozen=True)
class HelloAck(_Message):
    """Board -> host: the board's version and schema hash (the host refuses a mismatch), firmware and board ids."""

    ID, LAYOUT = 0x02, "HIII"
    version: int
    schema: int
    firmware: int
    board: int


@dataclass(frozen=True)
class Command(_Message):
    """Host -> board: the six armature voltages [mV], applied until the next Command or the watchdog."""

    ID, LAYOUT = 0x10, "6h"
    millivolts: tuple = _six("h")


@dataclass(frozen=True)
class Feedback(_Message):
    """Board -> host, once per control period: board time [us], the six encoder counts, the fault flags, and the
    seq of the last Command applied (the host's round-trip measure).
    """

    ID, LAYOUT = 0x11, "I6iHH"
    time_us: int
    counts: tuple = _six("i")
    faults: int = 0
    command_seq: int = 0


@dataclass(frozen=True)
class Heartbeat(_Message):
    """Both ways when there is nothing else to send: the sender's time [us]."""

    ID, LAYOUT = 0x20, "I"
    time_us: int


@dataclass(frozen=True)
class Enable(_Message):
    ID, LAYOUT = 0x21, ""


@dataclass(frozen=True)
class Disable(_Message):
    ID, LAYOUT = 0x22, ""


@dataclass(frozen=True)
class EStop(_Message):
    """Latch the e-stop: motors off until EStopReset (either side may send it)."""

    ID, LAYOUT = 0x23, ""


@dataclass(frozen=True)
class EStopReset(_Message):
    ID, LAYOUT = 0x24, ""


@dataclass(frozen=True)
class Status(_Message):
    """Board -> host, 10 Hz and on every change: state (BoardState), faults (FaultFlags), frames received and
    dropped as corrupt by the board since boot (wrap at 2^16).
    """

    ID, LAYOUT = 0x30, "BHHH"
    state: int
    faults: int
    rx_frames: int
    rx_errors: int


@dataclass(frozen=True)
class FeedbackFt(Feedback):
    """Board -> host, in place of every n-th Feedback (the F/T rate): Feedback's fields and the F/T sensor's reading
    latched at the same instant, [Fx, Fy, Fz] in counts of FT_FORCE_LSB and [Tx, Ty, Tz] of FT_TORQUE_LSB, in the
    sensor's frame, each clamped to the int16 range. A Feedback itself (isinstance), so the encoder path is one.
    """

    ID, LAYOUT = 0x12, "I6iHH6h"
    wrench: tuple = _six("h", (0,) * 6)

    @staticmethod
    def wrench_counts(wrench) -> tuple:
        """[N, N m] (6,) -> the int16 counts on the wire (rounded, clamped)."""
        lsb = (FT_FORCE_LSB,) * 3 + (FT_TORQUE_LSB,) * 3
        return tuple(max(-32767, min(32767, round(float(w) / q))) for w, q in zip(wrench, lsb, strict=True))

    def wrench_si(self) -> tuple:
        """The reading [N, N m]."""
        return tuple(c * FT_FORCE_LSB for c in self.wrench[:3]) + tuple(c * FT_TORQUE_LSB for c in self.wrench[3:])


@dataclass(frozen=True)
class FtTare(_Message):
    """Host -> board: tare the F/T sensor ("SET ZERO POINT"); the board answers FtTareAck."""

    ID, LAYOUT = 0x41, ""


@dataclass(frozen=True)
class FtTareAck(_Message):
    """Board -> host: the tare is done; the offset it removed [N, N m] (the sensor's frame)."""

    ID, LAYOUT = 0x42, "6f"
    offset: tuple = _six("f")


MESSAGES: dict[int, type[_Message]] = {m.ID: m for m in (Hello, HelloAck, Command, Feedback, Heartbeat, Enable,
                                                          Disable, EStop, EStopReset, Status, FeedbackFt, FtTare,
                                                          FtTareAck)}


def _schema_hash() -> int:
    """CRC-32C of the canonical message table ("id:name:layout;" in id order): any layout change changes it."""
    text = "".join(f"{i}:{m.__name__}:{m.LAYOUT};" for i, m in sorted(MESSAGES.items()))
    return crc32c(f"hexa-serial-v{PROTOCOL_VERSION};{text}".encode())


SCHEMA_HASH = _schema_hash()


def encode(message: _Message, seq: int) -> bytes:
    """The frame of ``message`` with sequence number ``seq`` (mod 2^16), both delimiters included."""
    payload = message.pack()
    body = _HEADER.pack(message.ID, seq & 0xFFFF, len(payload)) + payload
    return b"\x00" + cobs.encode(body + _CRC.pack(crc32c(body))) + b"\x00"


def frame_size(message_type: type[_Message]) -> int:
    """Bytes on the wire of one frame of this type (COBS adds one byte below 254, plus the two delimiters)."""
    return _HEADER.size + message_type.size() + _CRC.size + 3


def max_frame_rate(message_type: type[_Message], baud: int, bits_per_byte: int = 10) -> float:
    """Frames per second one direction of a UART at ``baud`` (8N1: 10 bits a byte) carries of this type."""
    return baud / bits_per_byte / frame_size(message_type)


@dataclass
class DecoderStats:
    """What the decoder saw: frames accepted, dropped for a bad COBS code, a wrong length, a CRC mismatch or an
    unknown id, sequence gaps, and the bytes thrown away (garbage and dropped frames).
    """

    frames: int = 0
    cobs_errors: int = 0
    length_errors: int = 0
    crc_errors: int = 0
    unknown_ids: int = 0
    sequence_gaps: int = 0
    discarded_bytes: int = 0

    @property
    def dropped(self) -> int:
        return self.cobs_errors + self.length_errors + self.crc_errors + self.unknown_ids


class Decoder:
    """Stream decoder: feed it bytes as they arrive; it returns the (seq, message) of every accepted frame. It never
    raises on input; a frame longer than ``max_frame`` bytes without a delimiter is discarded.
    """

    def __init__(self, max_frame: int = 2 * (MAX_PAYLOAD + 16)) -> None:
        self.stats = DecoderStats()
        self._buffer = bytearray()
        self._max = max_frame
        self._last_seq: int | None = None

    def feed(self, data: bytes) -> list[tuple[int, _Message]]:
        out = []
        self._buffer += data
        while True:
            end = self._buffer.find(0)
            if end < 0:
                if len(self._buffer) > self._max:
                    self.stats.discarded_bytes += len(self._buffer)
                    self._buffer.clear()
                return out
            chunk = bytes(self._buffer[:end])
            del self._buffer[:end + 1]
            if chunk:
                decoded = self._frame(chunk)
                if decoded is not None:
                    out.append(decoded)
                else:
                    self.stats.discarded_bytes += len(chunk)

    def _frame(self, chunk: bytes) -> tuple[int, _Message] | None:
        try:
            body = cobs.decode(chunk)
        except cobs.DecodeError:
            self.stats.cobs_errors += 1
            return None
        if len(body) < _HEADER.size + _CRC.size:
            self.stats.length_errors += 1
            return None
        msg_id, seq, length = _HEADER.unpack_from(body)
        if len(body) != _HEADER.size + length + _CRC.size:
            self.stats.length_errors += 1
            return None
        (crc,) = _CRC.unpack_from(body, len(body) - _CRC.size)
        if crc != crc32c(body[:-_CRC.size]):
            self.stats.crc_errors += 1
            return None
        kind = MESSAGES.get(msg_id)
        if kind is None or length != kind.size():
            self.stats.unknown_ids += 1
            return None
        message = kind.unpack(body[_HEADER.size:_HEADER.size + length])
        if self._last_seq is not None and seq != (self._last_seq + 1) & 0xFFFF:
            self.stats.sequence_gaps += 1
        self._last_seq = seq
        self.stats.frames += 1
        return seq, message
