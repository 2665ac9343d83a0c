"""The board's clock on the host's: Feedback carries the board time of its encoder latch (uint32 microseconds,
wrapping every 71.6 min), and the bridge stamps /joint_states with that instant in host time, so the stamps
are as regular as the board's control period (the PIDs take dt from them) instead of carrying the jitter of
the serial link and of this process's scheduling. No rclpy here.

The offset host - board is estimated as the least one seen, ``receive - board_time - transmission``: every
other frame arrived later than the fastest one, so the minimum is the best bound on the true offset (the
host's least read latency stays in it). The minimum may only rise by ``drift`` (a crystal's 100 ppm) per
second of board time, so a drifting clock is followed. The board time going back means the board rebooted:
:meth:`BoardClock.observe` says so and starts again.
"""
from __future__ import annotations

__all__ = ["BoardClock"]

WRAP = 1 << 32   # board time wraps [us]


class BoardClock:
    """Map board microseconds to host seconds. ``transmission`` [s]: a frame's time on the wire."""

    def __init__(self, transmission: float = 0.0, drift: float = 1e-4) -> None:
        if not (transmission >= 0.0 and 0.0 <= drift < 0.01):
            raise ValueError(f"need transmission >= 0 s and 0 <= drift < 0.01, got {transmission}, {drift}")
        self.transmission, self.drift = transmission, drift
        self.reset()

    def reset(self) -> None:
        self._offset: float | None = None   # host - board [s]
        self._last_raw: int | None = None
        self._epoch = 0                      # wraps so far [us]
        self._last_board = 0.0               # [s], unwrapped

    def observe(self, board_us: int, received: float) -> tuple[float, bool]:
        """The host time [s] of the board instant ``board_us``, given that its frame was read at ``received``
        [s, host clock]; and whether the board rebooted since the last frame (the clock then starts again).
        """
        rebooted = False
        if self._last_raw is not None:
            step = (board_us - self._last_raw) % WRAP
            if step > WRAP // 2:   # more than half a wrap forward is a jump back: a reboot
                self.reset()
                rebooted = True
            elif board_us < self._last_raw:
                self._epoch += WRAP
        board = (self._epoch + board_us) * 1e-6
        sample = received - self.transmission - board
        if self._offset is None:
            self._offset = sample
        else:
            self._offset = min(sample, self._offset + self.drift * (board - self._last_board))
        self._last_raw, self._last_board = board_us, board
        return board + self._offset, rebooted
