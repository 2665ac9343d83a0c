"""Exclusive ownership of the motor command topics, as ros2_control claims a command interface for one controller.

Any process on the DDS domain can publish on ``/motor_<i>/command``, and a message does not say who sent it (rclpy's
message info carries no publisher id), so ownership is judged from the graph: each command topic must have at most
one publisher. The plant and the bridge ask :meth:`CommandOwnership.accept` on every command they receive, with the
topic's matched publisher count.

The safe policy: when a second publisher appears on any command topic, every motor is refused its commands and
held at 0 V (the command path has a writer nobody launched, so none of its commands is trusted), with an ERROR in
/diagnostics naming the publishers. The conflict latches: :meth:`release` (a ``~/release_commands`` service) lifts
it only once every command topic has at most one publisher again.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

__all__ = ["CommandOwnership"]


class CommandOwnership:
    """The latch of a command conflict; ``conflict`` is its description ("" while each topic has one writer)."""

    def __init__(self, topics: Sequence[str]) -> None:
        self.topics = tuple(topics)
        self.conflict = ""
        self.refused = 0   # commands refused since the conflict latched

    def accept(self, index: int, publishers: int, who: Callable[[int], list[str]]) -> bool:
        """True when a command on topic ``index`` may be applied: no conflict latched and the topic has at most
        one publisher (``publishers``); otherwise the conflict latches, described with ``who(index)`` (the node
        names of the topic's publishers).
        """
        if not self.conflict and publishers > 1:
            self.conflict = (f"{self.topics[index]} has {publishers} publishers ({', '.join(who(index))}): every "
                             f"motor held at 0 V until ~/release_commands")
        if self.conflict:
            self.refused += 1
            return False
        return True

    def release(self, counts: Sequence[int]) -> tuple[bool, str]:
        """Lift the latch when each topic has at most one publisher now (``counts``, per topic); (done, why)."""
        if not self.conflict:
            return True, "no command conflict latched"
        crowded = [f"{t} ({n} publishers)" for t, n in zip(self.topics, counts, strict=True) if n > 1]
        if crowded:
            return False, f"still more than one publisher on {', '.join(crowded)}: the conflict stays latched"
        was, self.conflict, self.refused = self.conflict, "", 0
        return True, f"command conflict released (it was: {was})"
