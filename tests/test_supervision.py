"""The bridge's link supervision (hexa_hw_bridge.supervision.LinkSupervisor) against the emulator's firmware
(hexa_hw_emulators.board.Board) on a simulated clock: the frames go through the codec, not through a tty, so every
time is exact. Batching, keepalive, the watchdog's re-enable, reboot, silence of the board and of the F/T sensor,
the board clock's stamps, the tare, a lost port, the motors' enabled state the PIDs are told.
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_description import load_motors
from hexa_hw_bridge import protocol as p
from hexa_hw_bridge.link import BoardLink, LinkLost, LinkQuality
from hexa_hw_bridge.supervision import BATCH_WINDOW, BridgeParams, LinkSupervisor
from hexa_hw_emulators.board import Board, BoardConfig
from hexa_hw_emulators.emulator import plant_params
from hexa_sim.motor_model import MotorBank

MOTORS = load_motors()
HOME = np.full(6, 0.56)


class SimLink:
    """BoardLink's methods over a Board, on the test's clock: what the host sends reaches the board at once, what the
    board sends is read at the next poll. ``fail``: the port fails at the next call; ``frozen``: the board's firmware
    stands still (it takes nothing, sends nothing and its clock does not run for it), as the emulator's SIGUSR1.
    """

    def __init__(self, board: Board, clock) -> None:
        self.firmware, self.clock = board, clock   # (BoardLink.accept sets .board to the HelloAck)
        self.port_name = "sim"
        self.decoder = p.Decoder()
        self.pending = bytearray()
        self.sent: list = []
        self.fail = self.frozen = False
        self._seq = 0

    def open(self, timeout: float) -> p.HelloAck:
        self.send(p.Hello(p.PROTOCOL_VERSION, p.SCHEMA_HASH))
        ack = next(m for m in self.poll() if isinstance(m, p.HelloAck))
        return self.accept(ack)

    def accept(self, ack):
        return BoardLink.accept(self, ack)   # the real check of version and schema

    def send(self, message) -> int:
        if self.fail:
            raise LinkLost("sim: write failed")
        self.sent.append((self.clock.now, message))
        seq, self._seq = self._seq, (self._seq + 1) & 0xFFFF
        if not self.frozen:
            self.pending += self.firmware.receive(p.encode(message, seq), self.clock.now)
        return seq

    def poll(self, timeout: float = 0.0) -> list:
        if self.fail:
            raise LinkLost("sim: read failed")
        if self.frozen:
            return []
        data = bytes(self.pending) + self.firmware.tick(self.clock.now)
        self.pending.clear()
        return [m for _, m in self.decoder.feed(data)]

    def quality(self) -> LinkQuality:
        return LinkQuality(0.0, 0, 0, 0, float("nan"), float("nan"))

    def close(self) -> None:
        pass


class GoneLink(SimLink):
    def open(self, timeout: float) -> p.HelloAck:
        raise LinkLost("sim: no such port")


class Recorder:
    """The Outputs: what a node would publish, with the six PIDs answering each joint state with ``volts``; the
    changes of the motors' enabled state with the time on ``clock`` (its ``now``).
    """

    def __init__(self, clock) -> None:
        self.clock = clock
        self.joint_states: list[tuple[float, np.ndarray]] = []
        self.wrenches: list[tuple[float, np.ndarray]] = []
        self.frames: list[tuple[float, list]] = []
        self.offsets: list[tuple] = []
        self.enabled: list[tuple[float, bool]] = []   # (the clock then, the motors enabled) on each change
        self.lines: list[tuple[str, str]] = []
        self.answering = range(6)   # the PIDs that answer
        self.volts = 0.0

    def joints(self, angles, stamp):
        self.joint_states.append((stamp, angles))

    def wrench(self, wrench, stamp):
        self.wrenches.append((stamp, wrench))

    def voltages(self, volts, stamp):
        self.frames.append((stamp, volts))

    def tared(self, offset):
        self.offsets.append(offset)

    def motors_enabled(self, enabled):
        self.enabled.append((self.clock.now, enabled))

    def log(self, level, text, throttle=0.0):
        self.lines.append((level, text))


class Rig:
    """A supervisor and a board on one clock, stepped in 1 ms."""

    def __init__(self, plant=None, config: BoardConfig | None = None, **params) -> None:
        self.now = 0.0
        config = config or BoardConfig()
        self.board = Board(config, plant or MotorBank(MOTORS, config.physics_dt, HOME), self.now)
        self.out = Recorder(self)
        self.links: list[SimLink] = []
        self.answers: list[float] = []   # when the PIDs answered a joint state
        self.sup = LinkSupervisor(BridgeParams(**params), self.out, MOTORS.encoder_resolution, MOTORS.rated.voltage,
                                  open_link=self._open)
        assert self.sup.connect(self.now) and self.sup.activate(self.now)

    def _open(self, port, baud):
        self.links.append(SimLink(self.board, self))
        return self.links[-1]

    def run(self, seconds: float, board_runs: bool = True, answer: bool = True) -> None:
        end = self.now + seconds
        while self.now < end - 1e-12:
            self.now += 0.001
            before = len(self.out.joint_states)
            if board_runs:
                try:
                    self.sup.handle(self.links[-1].poll(), self.now)
                except LinkLost as err:
                    self.sup.lost(err, self.now)
            if answer and len(self.out.joint_states) > before:
                self.answers.append(self.now)
                for i in self.out.answering:
                    self.sup.command(i, self.out.volts, self.now)

    def frames_sent(self, kind, since: float = 0.0) -> list:
        return [m for t, m in self.links[-1].sent if isinstance(m, kind) and t >= since]


def test_one_command_frame_per_joint_state_when_all_six_answer():
    rig = Rig()
    rig.out.volts = 1.0
    rig.run(0.5)
    commands = rig.frames_sent(p.Command)
    states = len(rig.out.joint_states)
    assert states == pytest.approx(100, abs=1)             # 200 Hz
    assert len(commands) == pytest.approx(states, abs=1)   # neither more (no keepalive needed) nor fewer
    assert commands[-1].millivolts == (1000,) * 6
    assert rig.board.state == p.BoardState.ENABLED and rig.board.voltage.tolist() == [1.0] * 6


def test_a_missing_pid_delays_the_frame_by_the_batch_window_and_its_motor_goes_to_zero():
    rig = Rig(input_timeout=0.05)
    rig.out.volts = 2.0
    rig.run(0.1)
    rig.out.answering = range(5)   # motor 6's PID stopped
    start = rig.now
    rig.run(0.2)
    late = rig.frames_sent(p.Command, since=start)
    assert late and all(m.millivolts[:5] == (2000,) * 5 for m in late)
    assert late[-1].millivolts[5] == 0             # older than input_timeout: 0 V
    # every frame waited the batch window for the sixth answer, and not longer (the 1 ms steps of this clock)
    answers = np.array(rig.answers)
    for sent in (t for t, m in rig.links[-1].sent if isinstance(m, p.Command) and t > start + 0.006):
        waited = sent - answers[answers <= sent][-1]
        assert BATCH_WINDOW - 1e-9 <= waited <= BATCH_WINDOW + 0.001 + 1e-9


def test_the_keepalive_feeds_the_watchdog_without_commands_and_a_trip_is_reenabled():
    rig = Rig()
    rig.run(0.3, answer=False)   # no PID at all: the keepalive alone
    assert not rig.board.watchdog_trips and rig.board.state == p.BoardState.ENABLED
    keepalive = [t for t, m in rig.links[-1].sent if isinstance(m, p.Command)]
    assert np.diff(keepalive).max() <= 0.011 + 1e-9   # KEEPALIVE, on this clock's 1 ms steps
    rig.run(0.1, board_runs=False)   # this process stalls for 100 ms: the board's 50 ms watchdog trips
    rig.board.tick(rig.now)
    assert rig.board.watchdog_trips and rig.board.state == p.BoardState.DISABLED
    rig.run(0.1)
    assert rig.sup.watchdog_trips == 1 and rig.board.state == p.BoardState.ENABLED   # enabled again


def trip(rig, board_freezes: bool = False) -> None:
    """This process stalls for 100 ms (the board's 50 ms watchdog trips), or, ``board_freezes``, the board does
    while this process goes on sending; then both run 0.2 s.
    """
    if board_freezes:
        rig.links[-1].frozen = True
        rig.run(0.1)
        rig.links[-1].frozen = False
    else:
        rig.run(0.1, board_runs=False)
    rig.run(0.2)


def test_repeated_stalls_of_the_bridge_estop_the_board_until_reset():
    rig = Rig(host_stall_limit=3, host_stall_window=10.0)
    rig.out.volts = 1.0
    rig.run(0.2)
    for _ in range(4):   # stalls shorter than the board's 50 ms watchdog trip nothing and count for nothing
        rig.run(0.04, board_runs=False)
        rig.run(0.1)
    assert not rig.board.watchdog_trips and rig.board.state == p.BoardState.ENABLED and not rig.sup.stall_estop
    for _ in range(2):
        trip(rig)
        assert rig.board.state == p.BoardState.ENABLED and not rig.sup.stall_estop   # enabled again after each
    # the third within 10 s: e-stopped, said why, and no Enable after it, also through a reboot (which forgets the
    # board's e-stop) and a deactivate/activate
    trip(rig)
    assert rig.sup.watchdog_trips == 3 and rig.board.state == p.BoardState.ESTOP
    level, message, _ = rig.sup.diagnostics(rig.now)
    assert level == "error" and "3 stalls of this bridge within 10 s" in message, message
    assert any(lv == "error" and "~/estop_reset" in text for lv, text in rig.out.lines)
    latched = rig.now
    rig.board.reboot(rig.now)
    rig.run(0.3)
    rig.sup.deactivate()
    assert rig.sup.activate(rig.now)
    rig.run(0.3)
    assert not rig.frames_sent(p.Enable, since=latched)
    assert rig.board.state != p.BoardState.ENABLED and np.all(rig.board.voltage == 0.0)
    # the release enables the board; the count starts afresh: one trip is enabled again
    assert rig.sup.estop_reset(rig.now)[0]
    rig.run(0.1)
    assert rig.board.state == p.BoardState.ENABLED and "stalls" not in rig.sup.diagnostics(rig.now)[1]
    trip(rig)
    assert rig.board.state == p.BoardState.ENABLED and not rig.sup.stall_estop


@pytest.mark.parametrize("limit, window, board_freezes", [(3, 0.5, False), (0, 10.0, False), (3, 10.0, True)],
                         ids=["stalls-apart", "limit-0", "the-board-froze"])
def test_watchdog_trips_apart_without_a_limit_or_behind_a_frozen_board_are_enabled_again(limit, window, board_freezes):
    rig = Rig(host_stall_limit=limit, host_stall_window=window)
    for _ in range(4):
        # 0.6 s apart: more than 0.5 s; a frozen board's trip is not this host's, which sent throughout
        trip(rig, board_freezes)
        rig.run(0.3)
        assert rig.board.state == p.BoardState.ENABLED and not rig.sup.stall_estop
    assert rig.sup.watchdog_trips == 4


def test_a_reboot_is_seen_by_the_clock_going_back_and_the_board_is_greeted_and_enabled():
    """The motors are reported off at once (the rebooted board boots disabled and says so in its first Status, 1 ms
    after the reboot here) until its Status says it is enabled again.
    """
    rig = Rig(ft_rate_hz=0.0)
    rig.run(0.2)
    rebooted = rig.now
    rig.board.reboot(rebooted)
    rig.run(0.2)
    assert rig.sup.reboots == 1
    assert rig.board.handshaken and rig.board.state == p.BoardState.ENABLED
    changes = [(t - rebooted, enabled) for t, enabled in rig.out.enabled if t >= rebooted]
    assert [enabled for _, enabled in changes] == [False, True], changes
    assert changes[0][0] <= 0.006, changes   # within a control period (5 ms) and the wire


def test_each_command_the_board_applied_is_reported_at_its_arrival():
    """Outputs.voltages: a Command is reported once a Feedback names it (the seq of the last Command applied), in
    order, stamped at its send plus a Command's time on the wire (here the board takes it at once: at 1 Mbaud that
    stays within the period the stamps give it); three sent in one instant arrive one after another. An e-stopped
    board applies none, and none of those is reported, then or later.
    """
    rig = Rig(baud=1_000_000)
    wire = p.frame_size(p.Command) * 10 / 1_000_000
    rig.out.volts = 1.0
    rig.run(0.1)
    for volts in (2.0, 2.5, 3.0):   # a burst: three Command frames at one instant
        rig.out.volts = volts
        for i in range(6):
            rig.sup.command(i, volts, rig.now)
    rig.run(0.1)
    sent = [(t, m) for t, m in rig.links[-1].sent if isinstance(m, p.Command)]
    reported = rig.out.frames
    assert 0 < len(sent) - len(reported) <= 1   # the last one sent not named yet
    free = -np.inf   # the line toward the board: a frame starts when it is sent or when the one before arrived
    for k, ((stamp, volts), (t, m)) in enumerate(zip(reported, sent, strict=False)):
        free = max(t, free) + wire
        assert volts == [1e-3 * mv for mv in m.millivolts] and stamp == pytest.approx(free, abs=1e-9), k
    burst = next(k for k, (_, m) in enumerate(sent) if m.millivolts[0] == 2000)
    assert [v[0] for _, v in reported[burst:burst + 3]] == [2.0, 2.5, 3.0]
    assert np.diff([t for t, _ in reported[burst - 1:burst + 3]]) == pytest.approx([wire] * 3, abs=1e-9)
    # e-stopped: the Commands go on (the PIDs answer), the board applies none
    rig.sup.estop()
    rig.run(0.2)
    during = len(rig.out.frames)
    assert during <= len(reported) + 1
    reset = rig.now
    rig.sup.estop_reset(reset)
    rig.run(0.1)
    after = rig.out.frames[during:]
    assert after and min(t for t, _ in after) > reset   # the first one reported was sent after the reset


def test_stamps_are_the_board_latches_on_the_host_clock():
    """The board latches every 5 ms of its clock: the stamps are 5 ms apart exactly, whatever the read times."""
    rig = Rig()
    rig.run(0.5)
    stamps = np.array([t for t, _ in rig.out.joint_states])
    assert np.allclose(np.diff(stamps)[5:], 0.005, atol=1e-9)


def test_silence_is_reported_and_nothing_is_invented():
    rig = Rig()
    rig.run(0.1)
    n = len(rig.out.joint_states)
    now = rig.now
    for _ in range(30):   # the board says nothing for 30 ms (its output is lost), the supervisor runs on
        rig.now += 0.001
        rig.board.tick(rig.now)
        rig.sup.handle([], rig.now)
    assert rig.sup.silent and len(rig.out.joint_states) == n
    assert rig.sup.diagnostics(rig.now)[:2] == ("error", "board silent: no Feedback")
    assert any("board silent" in text for _, text in rig.out.lines)
    assert rig.now - now > 3 / 200
    # each silence is counted (the report is throttled): back, then silent again
    rig.run(0.05)
    assert not rig.sup.silent
    for _ in range(30):
        rig.now += 0.001
        rig.board.tick(rig.now)
        rig.sup.handle([], rig.now)
    assert rig.sup.diagnostics(rig.now)[2]["silences"] == 2


def test_the_robot_in_the_loop_publishes_its_ft_sensor_and_tares_it():
    config = BoardConfig()
    plant = plant_params(config, {"backend": "pybullet"}).make_plant(MOTORS)
    rig = Rig(plant, config)
    rig.run(0.5)
    stamps = np.array([t for t, _ in rig.out.wrenches])
    assert len(stamps) == pytest.approx(50, abs=1)        # 100 Hz
    assert np.allclose(np.diff(stamps), 0.010, atol=1e-9)  # on the board's latches
    joint_stamps = {round(t, 9) for t, _ in rig.out.joint_states}
    assert all(round(t, 9) in joint_stamps for t in stamps)   # the F/T latched with the encoders
    assert rig.sup.tare()
    rig.run(0.01)
    assert len(rig.out.offsets) == 1 and rig.out.offsets[0][2] < -0.3   # the tool's weight, taken out
    rig.run(0.5)
    tared = np.array([w for t, w in rig.out.wrenches if t > rig.now - 0.3])
    assert abs(tared[:, 2].mean()) < 0.1
    assert rig.sup.diagnostics(rig.now)[0] == "ok"


def test_a_board_without_ft_sensor_is_reported_and_no_wrench_is_invented():
    rig = Rig()   # the motor models: no sensor, while ft_rate_hz expects 100 Hz
    rig.run(0.1)
    assert rig.sup.ft_silent and not rig.out.wrenches
    level, message, _ = rig.sup.diagnostics(rig.now)
    assert level == "error" and "F/T sensor silent" in message
    quiet = Rig(ft_rate_hz=0.0)   # declared without a sensor: nothing to report
    quiet.run(0.1)
    assert not quiet.sup.ft_silent and quiet.sup.diagnostics(quiet.now)[0] == "ok"


def test_a_lost_port_is_reopened_with_backoff_and_the_board_enabled():
    rig = Rig()
    rig.run(0.1)
    rig.links[-1].fail = True
    rig.run(0.01)
    assert rig.sup.link is None and rig.sup.level == "error"
    attempts = []

    def reopen(port, baud):   # the port is gone until t = 1 s: each attempt before fails
        attempts.append(rig.now)
        return rig._open(port, baud) if rig.now >= 1.0 else GoneLink(rig.board, rig)

    rig.sup._open_link = reopen
    while rig.now < 2.0:
        rig.now += 0.001
        if rig.sup.reconnect_due(rig.now):
            rig.sup.reconnect(rig.now)
        if rig.sup.link is not None:
            rig.sup.handle(rig.sup.link.poll(), rig.now)
    gaps = np.diff(attempts)
    assert len(attempts) >= 3 and np.all(gaps[1:] >= 1.9 * gaps[:-1] - 0.002)   # the backoff doubles
    assert rig.sup.link is not None and rig.sup.reconnects == 1
    assert rig.board.state == p.BoardState.ENABLED


def test_the_motors_are_reported_enabled_only_while_the_board_applies_the_commands():
    """Outputs.motors_enabled, on each change: false from the connection until the board's Status says it is
    enabled; false through a watchdog trip until the board is enabled again; an e-stop (the operator's, or a PID's
    on a following error) false at once and latched here, also through a reboot, which forgets the board's own
    latch; ~/estop_reset true again once the board says so (the PIDs are released on that rising edge); the same
    for this bridge's stall e-stop, a deactivation, a lost port and a command conflict.
    """
    rig = Rig(host_stall_limit=3, host_stall_window=10.0, ft_rate_hz=0.0)   # (the motor models have no F/T sensor)

    def changes(since: float) -> list[bool]:
        return [enabled for t, enabled in rig.out.enabled if t >= since]

    rig.run(0.05)
    assert changes(0.0) == [False, True]   # connected (the board's state unknown), then its Status: enabled
    assert rig.out.enabled[1][0] <= 0.002   # the Status answering the Enable, read at the next poll
    start = rig.now
    trip(rig)   # this process stalls 100 ms: the board's watchdog trips
    assert changes(start) == [False, True] and rig.sup.watchdog_trips == 1
    # e-stop: false at once (before the board's answer), and no Enable until the reset, also after a reboot
    estop = rig.now
    assert rig.sup.estop()[0] and rig.out.enabled[-1] == (estop, False)
    rig.run(0.1)
    rig.board.reboot(rig.now)
    rig.run(0.3)
    assert changes(estop) == [False] and rig.board.state == p.BoardState.DISABLED
    assert not rig.frames_sent(p.Enable, since=estop)
    level, message, values = rig.sup.diagnostics(rig.now)
    assert "latched until ~/estop_reset" in message and values["motors_enabled"] is False, message
    reset = rig.now
    assert rig.sup.estop_reset(reset)[0]
    assert changes(reset) == []   # not before the board says so
    rig.run(0.01)
    assert changes(reset) == [True] and rig.board.state == p.BoardState.ENABLED
    # this bridge's stalls: the third e-stops the board
    stalls = rig.now
    for _ in range(3):
        trip(rig)
    assert rig.sup.stall_estop and changes(stalls)[-1] is False
    released = rig.now
    rig.sup.estop_reset(released)
    rig.run(0.01)
    assert changes(released) == [True]
    # deactivated, activated; the port lost and reopened
    off = rig.now
    rig.sup.deactivate()
    rig.run(0.05)
    assert rig.sup.activate(rig.now)
    rig.run(0.05)
    assert changes(off) == [False, True]
    lost = rig.now
    rig.links[-1].fail = True
    rig.run(0.01)
    assert changes(lost) == [False]
    rig.sup.reconnect(rig.now)
    rig.run(0.05)
    assert changes(lost) == [False, True] and rig.sup.reconnects == 1
    # a command conflict (the node's ownership latch holds every motor at 0 V): off until it is released
    conflict = rig.now
    rig.sup.set_commands_refused(True)
    rig.run(0.05)
    rig.sup.set_commands_refused(False)
    assert changes(conflict) == [False, True]
