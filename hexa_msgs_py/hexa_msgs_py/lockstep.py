"""Lockstep simulated time: how the nodes of the sim graph agree on a tick (no rclpy here).

In ``clock: lockstep`` the plant publishes tick k (/clock, /joint_states, the F/T wrench, all stamped t_k) and
steps to tick k+1 only when all six motor commands stamped t_k have arrived. Every node answers each tick once,
from inputs carrying that tick's stamp, never from whatever arrived last:

    plant --t_k--> trajectory (x_d) ------------------.
      |----------> kinematics (FK: x_c) --> supervisor (x_r) --> kinematics (IK: theta_r) --> PIDs (V) --> plant
      '--------------------------------------------------------------------------------------'  (theta_k)

The chain is synchronous: a command for tick k uses the measurement of tick k and the reference computed from
it, with no delay of a tick anywhere (the in-process runner, hexa_control.experiments.closed_loop, does the same
in one loop). Until a node is discovered, its inputs may be lost: the plant re-sends a tick nobody answered, and
a node that already answered a stamp sends the same answer again (:class:`LastAnswer`), never a second one.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .spec import spec

__all__ = ["CLOCK_MODES", "ClockParams", "StampSync", "LastAnswer"]

CLOCK_MODES = ("wall", "lockstep")


@dataclass(frozen=True)
class ClockParams:
    clock: str = spec("wall", "wall: act on each message as it arrives (hardware); lockstep: simulated time, "
                              "answer each tick from the inputs stamped with it (the sim graph's default)",
                      choices=CLOCK_MODES, read_only=True)


class StampSync:
    """Pairs the inputs of one tick by their stamps [ns]. Each input stream comes in stamp order (reliable QoS);
    :meth:`put` returns ``{input: value}`` once every one of ``required`` holds the same stamp, and forgets that
    stamp and all older ones. Stamps older than the last completed one are ignored (a re-sent tick).
    """

    def __init__(self, names: tuple[str, ...]) -> None:
        self.names = tuple(names)
        self.required = self.names
        self._pending: dict[int, dict[str, Any]] = {}
        self.done: int | None = None   # the stamp of the last completed set

    def put(self, name: str, stamp: int, value: Any) -> dict[str, Any] | None:
        if name not in self.names:
            raise ValueError(f"{name!r} is not an input; the inputs are {list(self.names)}")
        if self.done is not None and stamp <= self.done:
            return None
        entry = self._pending.setdefault(stamp, {})
        entry[name] = value
        if not all(n in entry for n in self.required):
            return None
        self.done = stamp
        self._pending = {s: e for s, e in self._pending.items() if s > stamp}
        return entry

    def reset(self) -> None:
        self._pending.clear()
        self.done = None


class LastAnswer:
    """What a node sent for its last input stamp [ns], to be sent again when that stamp comes again."""

    def __init__(self) -> None:
        self.stamp: int | None = None
        self.messages: tuple = ()

    def repeat(self, stamp: int) -> tuple | None:
        """The messages sent for ``stamp``, or None when it is not the stamp last answered."""
        return self.messages if stamp == self.stamp else None

    def store(self, stamp: int, *messages) -> None:
        self.stamp, self.messages = stamp, messages
