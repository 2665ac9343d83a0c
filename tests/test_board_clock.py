"""The board's clock on the host's (hexa_hw_bridge.board_clock): stamps as regular as the board's period
whatever the link's delays, wrap-around, drift, and a reboot.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexa_hw_bridge.board_clock import WRAP, BoardClock

PERIOD_US = 5000


def feed(clock: BoardClock, board_us: np.ndarray, received: np.ndarray) -> tuple[np.ndarray, list[bool]]:
    out = [clock.observe(int(b) % WRAP, float(r)) for b, r in zip(board_us, received, strict=True)]
    return np.array([s for s, _ in out]), [r for _, r in out]


@settings(deadline=None, max_examples=50)
@given(offset=st.floats(-2e9, 2e9), seed=st.integers(0, 2 ** 32 - 1), start_us=st.integers(0, WRAP - 1))
def test_stamps_follow_the_board_not_the_delays(offset, seed, start_us):
    """Delays of 1 ms plus an exponential 4 ms (a loaded host's scheduling), over a wrap of the board time: every stamp
    lies between the board instant plus the least delay and its receive time, and 95 % of the steps are the
    board's period to the microsecond (the others are a new least delay: a step shorter, never longer).
    """
    rng = np.random.default_rng(seed)
    n = 2000
    board = start_us + PERIOD_US * np.arange(n)
    least = 0.001
    received = offset + board * 1e-6 + least + rng.exponential(0.004, n)
    stamps, rebooted = feed(BoardClock(), board, received)
    truth = offset + board * 1e-6 + least
    assert not any(rebooted)
    tolerance = 2e-15 * (abs(offset) + 1e4)   # float64 at this offset (ROS wall time is 1.8e9 s: 0.4 us)
    assert np.all(stamps >= truth - tolerance) and np.all(stamps <= received + tolerance)
    steps = np.diff(stamps) - PERIOD_US * 1e-6
    assert np.mean(np.abs(steps) < 1e-6 + tolerance) >= 0.95
    assert np.all(steps <= 1e-4 * PERIOD_US * 1e-6 + tolerance)   # longer only by the drift allowance


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2 ** 32 - 1), slow=st.floats(1e-4, 3e-3))
def test_a_faster_frame_is_slewed_into_the_stamps(seed, slow):
    """The bridge's case: a Feedback's 3.8 ms on the wire taken off. The first 400 frames (2 s, past the clock's
    settling second) are read ``slow`` later than the 1000 after them, as on a host loaded while the graph starts,
    each with an exponential 0.5 ms on top. From the last slow frame on the stamps' steps stay within the period
    +- the slew (25 us), never after their read, never before the truth, and they reach the new least offset
    within ``slow`` / slew plus its spread.
    """
    rng = np.random.default_rng(seed)
    n, late = 1400, 400
    board = PERIOD_US * np.arange(n)
    transmission, least = 0.0038, 0.0042
    received = board * 1e-6 + least + np.where(np.arange(n) < late, slow, 0.0) + rng.exponential(0.0005, n)
    clock = BoardClock(transmission=transmission, drift=0.0)   # the least offset is then the running minimum
    stamps, _ = feed(clock, board, received)
    truth = board * 1e-6 + least - transmission
    assert np.all(stamps >= truth - 1e-12) and np.all(stamps <= received + 1e-12)
    steps = np.diff(stamps[late - 1:]) - PERIOD_US * 1e-6   # from the last slow frame on
    assert np.all(np.abs(steps) <= clock.slew * PERIOD_US * 1e-6 + 1e-9), np.abs(steps).max()
    settled = late + int(np.ceil(slow / (clock.slew * PERIOD_US * 1e-6))) + 100
    best = np.minimum.accumulate(received - transmission - board * 1e-6)
    assert np.all(np.abs(stamps[settled:] - board[settled:] * 1e-6 - best[settled:]) <= 1e-9)


@pytest.mark.parametrize("drift", [1e-4, 0.0])
def test_a_drifting_board_clock_is_followed(drift):
    """The board's crystal 50 ppm slow, for an hour: with the 100 ppm allowance the stamps stay within 1 ms of the
    truth; without it they fall behind by the drift (0.18 s), which shows the allowance is what follows it.
    """
    rng = np.random.default_rng(0)
    host = np.arange(3600 * 20) * 0.05   # 20 Hz for an hour
    board = np.round(host * (1 - 50e-6) * 1e6).astype(np.int64)
    received = host + 0.002 + rng.exponential(0.002, len(host))
    stamps, _ = feed(BoardClock(drift=drift), board, received)
    error = np.max(np.abs(stamps - (host + 0.002))[-1000:])
    assert (error < 1e-3) if drift else (error > 0.1), error


def test_the_board_time_going_back_is_a_reboot():
    clock = BoardClock()
    for k in range(10):
        clock.observe(1_000_000 + k * PERIOD_US, 10.0 + k * 0.005)
    stamp, rebooted = clock.observe(0, 10.2)
    assert rebooted and stamp == pytest.approx(10.2)
    assert not clock.observe(PERIOD_US, 10.205)[1]


def test_the_transmission_time_is_taken_off():
    clock = BoardClock(transmission=0.0038)
    assert clock.observe(0, 1.0)[0] == pytest.approx(1.0 - 0.0038)


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="transmission"):
        BoardClock(transmission=-1.0)
    with pytest.raises(ValueError, match="slew"):
        BoardClock(slew=0.0)
    with pytest.raises(ValueError, match="settle"):
        BoardClock(settle=-1.0)
