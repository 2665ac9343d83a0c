"""What the panel shows: the latest of each live value, as the JSON ``state`` message the page receives.

Units as on the topics (REP-103): angles [rad], positions [m], forces [N], torques [N m]. Poses are
[x, y, z, alpha, beta, gamma] of {P} in {O} (eq. 1's ZYX angles). A value not received yet is ``null``.
"""
from __future__ import annotations

import math
import time

from hexa_msgs_py.convert import MessageError, msg_to_joints, msg_to_pose, msg_to_wrench

__all__ = ["LiveState", "MAX_ITERATIONS"]

MAX_ITERATIONS = 200   # learning iterations kept for the table (Figs. 22-24 have 20)
_PID_KEYS = ("mode", "phase", "loop", "settled", "command_V")


def _converted(convert, msg):
    """``convert(msg)``, or None (shown as not known) for a message it refuses."""
    try:
        return convert(msg)
    except MessageError:
        return None


def _rounded(values, digits: int = 6) -> list[float] | None:
    return None if values is None else [round(float(v), digits) for v in values]


class LiveState:
    """The latest joint states, references, poses, wrench, diagnostics and learning iterations."""

    def __init__(self) -> None:
        self.joints = self.reference = self.pose = self.desired = self.wrench = None
        self.status: dict[str, dict] = {}         # node -> {"level", "message", "values"}
        self.iterations: list[dict] = []
        self.received = 0

    def on_joints(self, msg) -> None:
        self.joints = _converted(lambda m: msg_to_joints(m)[0], msg)

    def on_reference(self, msg) -> None:
        self.reference = _converted(lambda m: msg_to_joints(m)[0], msg)

    def on_pose(self, msg) -> None:
        self.pose = _converted(msg_to_pose, msg)

    def on_desired(self, msg) -> None:
        self.desired = _converted(msg_to_pose, msg)

    def on_wrench(self, msg) -> None:
        self.wrench = _converted(msg_to_wrench, msg)

    def on_diagnostics(self, msg) -> None:
        for s in msg.status:
            values = {v.key: v.value for v in s.values}
            if s.name.endswith("_pid"):
                values = {k: values[k] for k in _PID_KEYS if k in values}
            level = s.level[0] if isinstance(s.level, bytes) else int(s.level)
            self.status[s.name] = {"level": level, "message": s.message, "values": values}

    def on_iteration(self, msg) -> None:
        for s in msg.status:
            row = {}
            for v in s.values:
                try:
                    number = float(v.value)
                    row[v.key] = number if math.isfinite(number) else None
                except ValueError:
                    row[v.key] = v.value
            self.iterations.append(row)
        del self.iterations[:-MAX_ITERATIONS]

    def snapshot(self) -> dict:
        """The ``state`` message: every value as JSON numbers and strings."""
        return {"type": "state", "time": time.time(), "joints": _rounded(self.joints),
                "reference": _rounded(self.reference), "pose": _rounded(self.pose),
                "desired": _rounded(self.desired), "wrench": _rounded(self.wrench, 4), "status": self.status,
                "iterations": self.iterations}
