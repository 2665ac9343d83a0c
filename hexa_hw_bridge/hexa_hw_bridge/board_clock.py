"""The board's clock on the host's: Feedback carries the board time of its encoder latch (uint32 microseconds,
wrapping every 71.6 min), and the bridge stamps /joint_states with that instant in host time, so the stamps
are as regular as the board's control period (the PIDs take dt from them) instead of carrying the jitter of
the serial link and of this process's scheduling. No rclpy here.

The offset host - board is estimated as the least one seen, ``receive - board_time - transmission``: every
other frame arrived later than the fastest one, so the minimum is the best bound on the true offset (the
host's least read latency stays in it). The minimum may only rise by ``drift`` (a crystal's 100 ppm) per
second of board time, so a drifting clock is followed. The board time going back means the board rebooted:
:meth:`BoardClock.observe` says so and starts again.

A frame read faster than any before lowers the minimum at once. In the first ``settle`` seconds of board time (since
the first frame, or a reboot) the stamps follow it at once too; after that at ``slew`` (0.5 %: a 5 ms step shortened
by at most 25 us), as long as no stamp comes later than its frame was read; past that they step.
OUR CHOICE: with the step taken at once, a loaded host's late first frames put 4872-4938 us steps into
/joint_states minutes later (the QEMU board's test, 5000 +- 100 us; the PIDs take dt from the stamps).
"""
from __future__ import annotations

__all__ = ["BoardClock"]

WRAP = 1 << 32   # board time wraps [us]


class BoardClock:
    """Map board microseconds to host seconds. ``transmission`` [s]: a frame's time on the wire."""

    def __init__(self, transmission: float = 0.0, drift: float = 1e-4, slew: float = 5e-3,
                 settle: float = 1.0) -> None:
        if not (transmission >= 0.0 and 0.0 <= drift < 0.01 and 0.0 < slew <= 1.0 and settle >= 0.0):
            raise ValueError(f"need transmission >= 0 s, 0 <= drift < 0.01, 0 < slew <= 1 and settle >= 0 s, got "
                             f"{transmission}, {drift}, {slew}, {settle}")
        self.transmission, self.drift, self.slew, self.settle = transmission, drift, slew, settle
        self.reset()

    def reset(self) -> None:
        self._best: float | None = None     # the least offset host - board seen [s] (rising by the drift)
        self._offset: float | None = None   # the one the stamps use [s]: slewed down to the best
        self._last_raw: int | None = None
        self._epoch = 0                      # wraps so far [us]
        self._last_board = 0.0               # [s], unwrapped
        self._first_board = 0.0              # [s], unwrapped: the first frame's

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
        if self._best is None or self._offset is None:
            self._best = self._offset = sample
            self._first_board = board
        else:
            elapsed = board - self._last_board
            self._best = min(sample, self._best + self.drift * elapsed)
            if board - self._first_board <= self.settle:
                self._offset = self._best
            else:   # slewed down to the best, never a stamp after the frame was read
                self._offset = min(max(self._best, self._offset - self.slew * elapsed), received - board)
        self._last_raw, self._last_board = board_us, board
        return board + self._offset, rebooted
