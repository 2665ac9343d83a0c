"""The lockstep plant's wait for its consumers (no ROS here): which motors answered the open tick."""
from __future__ import annotations

from collections.abc import Sequence

__all__ = ["CommandBarrier"]


class CommandBarrier:
    """The commands [V] of one tick, one per joint, matched by the tick's stamp [ns]; ``opened`` and ``sent`` are
    when the tick was published and last (re)sent [s, wall].
    """

    def __init__(self, joints: Sequence[str]) -> None:
        self.joints = tuple(joints)
        self.stamp: int | None = None
        self.voltage: list[float | None] = [None] * len(self.joints)
        self.opened = self.sent = 0.0
        self.stale = 0   # commands for another tick than the open one (ignored)

    def open(self, stamp: int, now: float) -> None:
        self.stamp, self.opened, self.sent = stamp, now, now
        self.voltage = [None] * len(self.joints)

    def put(self, index: int, stamp: int, voltage: float) -> bool:
        """Take motor ``index``'s command for ``stamp``; True when it completed the tick."""
        if stamp != self.stamp:
            self.stale += 1
            return False
        was = self.complete
        self.voltage[index] = voltage
        return self.complete and not was

    @property
    def complete(self) -> bool:
        return self.stamp is not None and all(v is not None for v in self.voltage)

    def missing(self) -> list[int]:
        """Indices of the motors that have not answered the open tick."""
        return [i for i, v in enumerate(self.voltage) if v is None]
