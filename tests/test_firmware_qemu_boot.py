"""The firmware (hexa_firmware's core on its QEMU port, ports/qemu) booted in qemu-system-arm's lm3s6965evb and driven
over its UART, a pty, with the host's codec (hexa_hw_bridge.protocol): the handshake, Feedback at 200 Hz of board
time, a Command turning a simulated motor, the watchdog, the e-stop latch; and the bench image (under
``-icount shift=0``) measuring the instruction budget and checking that a warm reset keeps the encoders.

The image's test hooks are its semihosting lines (hexa_firmware.qemu.QemuBoard parses them): ``pwm ...``, what the
PWM, DIR and EN pins show, and ``boot cold|warm``. Needs arm-none-eabi-gcc and qemu-system-arm (``make setup``).
"""
from __future__ import annotations

import time

import pytest
import serial
from firmware_tools import build_images

from hexa_description import load_motors
from hexa_firmware import qemu
from hexa_hw_bridge import protocol as p
from hexa_hw_emulators.board import BoardConfig, firmware_config
from hexa_kinematics import HexaKinematics

# QEMU runs the image in real time and the host codec waits for it on the wall clock (0.3-1 s): a wall-clock test
# (it failed twice beside the parallel pass's load, and passed alone), run in make test's serial pass
pytestmark = pytest.mark.wallclock

CONFIG = firmware_config(BoardConfig(), False)   # the QEMU image's numbers: board.yaml, without the DAQ
PERIOD_US, WATCHDOG_US = CONFIG.period_us, CONFIG.watchdog_us
PWM_TOP, SUPPLY_MV = CONFIG.pwm_top, CONFIG.supply_mv


@pytest.fixture(scope="module")
def images():
    return build_images()


class Host:
    """The PC's end of the pty: frames out (seq counted), and every accepted frame back, with its arrival time
    [s, time.monotonic()].
    """

    def __init__(self, port: serial.Serial) -> None:
        self.port = port
        self.decoder = p.Decoder()
        self.seq = 0
        self.received: list[tuple[float, int, object]] = []
        self.last_sent = 0.0

    def send(self, *messages) -> None:
        for m in messages:
            self.port.write(p.encode(m, self.seq))
            self.seq = (self.seq + 1) & 0xFFFF
        self.last_sent = time.monotonic()

    def read(self) -> None:
        data = self.port.read(4096)
        now = time.monotonic()
        self.received += [(now, seq, m) for seq, m in self.decoder.feed(data)]

    def run(self, seconds: float, message=None, every: float = 0.005) -> None:
        """Read for ``seconds`` [s], sending ``message`` every ``every`` [s] (None: nothing)."""
        end = time.monotonic() + seconds
        next_send = time.monotonic()
        while (now := time.monotonic()) < end:
            if message is not None and now >= next_send:
                self.send(message)
                next_send += every
            self.read()
            time.sleep(0.001)

    def wait(self, predicate, timeout: float, start: int, message=None, every: float = 0.005):
        """The first (arrival, seq, message) from index ``start`` with ``predicate(message)`` within ``timeout``
        [s], sending ``message`` every ``every`` [s] meanwhile (a Heartbeat feeds the watchdog); None if none came.
        """
        end = time.monotonic() + timeout
        next_send = time.monotonic()
        while True:
            for item in self.received[start:]:
                if predicate(item[2]):
                    return item
            start = len(self.received)
            now = time.monotonic()
            if now >= end:
                return None
            if message is not None and now >= next_send:
                self.send(message)
                next_send += every
            self.read()
            time.sleep(0.001)

    def messages(self, kind, start: int = 0) -> list:
        return [m for _, _, m in self.received[start:] if isinstance(m, kind)]


@pytest.fixture(scope="module")
def board(images, tmp_path_factory):
    link = tmp_path_factory.mktemp("qemu") / "hexa_board"
    with qemu.QemuBoard(images[0], link) as b:
        port = serial.Serial(str(link), 115200, timeout=0)
        host = Host(port)
        host.send(p.Hello(p.PROTOCOL_VERSION, p.SCHEMA_HASH))
        yield b, host
        port.close()


def is_status(state: int | None = None, fault: int = 0):
    return lambda m: isinstance(m, p.Status) and (state is None or m.state == state) and (m.faults & fault) == fault


def test_boots_cold_and_answers_the_handshake(board):
    qemu_board, host = board
    got = host.wait(lambda m: isinstance(m, p.HelloAck), 2.0, 0)
    assert got is not None, "no HelloAck: " + "\n".join(qemu_board.lines[-10:])
    ack = got[2]
    assert (ack.version, ack.schema) == (p.PROTOCOL_VERSION, p.SCHEMA_HASH)
    assert (ack.firmware, ack.board) == (0x00010000, 0x4858)
    assert qemu_board.boots == ["cold"]
    first = qemu_board.wait_pwm(lambda s: True, 1.0)   # the outputs at boot: all off
    assert first is not None and first.off and first.enable == 0


def test_feedback_at_200_hz_of_board_time(board):
    _, host = board
    start = len(host.received)
    host.run(1.0)
    stamped = [(t, m) for t, _, m in host.received[start:] if isinstance(m, p.Feedback)]
    steps = [b.time_us - a.time_us for (_, a), (_, b) in zip(stamped, stamped[1:], strict=False)]
    # one per control period, at k periods of board time; a Feedback is lost only when the host starves QEMU so
    # long that the next latch replaces one not yet sent (an idle host loses none)
    assert all(d > 0 and d % PERIOD_US == 0 for d in steps), sorted(set(steps))
    assert sum(d != PERIOD_US for d in steps) <= 0.02 * len(steps), sorted(set(steps))
    # QEMU's clock without -icount is the host's: ~200 a wall second. Not exactly: a host that starves QEMU's
    # threads for more than a period makes QEMU merge SysTick interrupts, and the board's time falls behind
    wall = stamped[-1][0] - stamped[0][0]
    rate = (len(stamped) - 1) / wall
    assert 150.0 < rate < 250.0, f"{rate:.1f} Feedback per wall second"
    assert host.decoder.stats.dropped == 0 and host.decoder.stats.sequence_gaps == 0


def test_a_command_drives_motor_3(board):
    qemu_board, host = board
    pwm_start = len(qemu_board.pwm)
    host.send(p.Enable())
    assert host.wait(is_status(p.BoardState.ENABLED), 0.5, 0, message=p.Heartbeat(0)) is not None
    command = p.Command((0, 0, 6000, 0, 0, 0))
    start = len(host.received)
    host.run(0.8, command)
    sample = qemu_board.wait_pwm(lambda s: s.duty[2] != 0, 0.3, pwm_start)
    assert sample is not None, "\n".join(qemu_board.lines[-10:])
    assert sample.enable == 1 and sample.duty == (0, 0, 1800, 0, 0, 0) and sample.reverse == (0,) * 6
    assert sample.duty[2] == round(6000 / SUPPLY_MV * PWM_TOP)
    feedback = host.messages(p.Feedback, start)
    applied = [f for f in feedback if f.command_seq != 0 and f.counts[2] > 0]
    assert len(applied) > 100
    home = feedback[0].counts   # the arms start at the home pose: its angles in counts from the homed zero
    kin = HexaKinematics()
    assert list(home) == [round(t / load_motors().encoder_resolution) for t in kin.inverse(kin.geometry.home_pose)]
    assert all(f.counts[i] == home[i] for f in feedback for i in (0, 1, 3, 4, 5))   # the others stand still
    # eq. (24) at 6 V once up to speed (1/a = 26 ms): c/a * 6 V [rad/s], in counts per second of board time
    motor = load_motors().motors[2].model
    expected = motor.c / motor.a * 6.0 / load_motors().encoder_resolution
    late = [f for f in applied if f.time_us >= applied[0].time_us + 150_000]
    speed = (late[-1].counts[2] - late[0].counts[2]) / ((late[-1].time_us - late[0].time_us) * 1e-6)
    assert speed == pytest.approx(expected, rel=0.02), f"{speed:.0f} counts/s, the model's {expected:.0f}"


def test_the_watchdog_stops_the_motors(board):
    qemu_board, host = board
    command = p.Command((0, 0, 6000, 0, 0, 0))
    for _ in range(3):   # enabled and driving (again, if a host starving QEMU tripped the watchdog meanwhile)
        host.send(p.Enable())
        start = len(host.received)
        host.run(0.1, command)
        driving = host.messages(p.Feedback, start)[-1]
        if not driving.faults & p.FaultFlags.WATCHDOG and (host.seq - driving.command_seq) & 0xFFFF < 5:
            break
    last_seq = (host.seq - 1) & 0xFFFF
    stopped = host.last_sent
    pwm_start, start = len(qemu_board.pwm), len(host.received)
    got = host.wait(is_status(p.BoardState.DISABLED, p.FaultFlags.WATCHDOG), 1.0, start)
    assert got is not None, "no WATCHDOG Status"
    wall_ms = (got[0] - stopped) * 1e3
    host.run(0.02)
    feedback = host.messages(p.Feedback, 0)
    t_last = next((f.time_us for f in feedback if f.command_seq == last_seq), None)   # the last Command applied
    assert t_last is not None, "the last Command was never applied"
    t_trip = next(f.time_us for f in host.messages(p.Feedback, start) if f.faults & p.FaultFlags.WATCHDOG)
    # the last Command arrived within the period before t_last; the trip 50 ms after it, seen in the next Feedback
    # (one more period each way for a host that delays QEMU)
    assert WATCHDOG_US - 2 * PERIOD_US <= t_trip - t_last <= WATCHDOG_US + 2 * PERIOD_US + 1000, t_trip - t_last
    assert wall_ms < 250, f"Status with WATCHDOG {wall_ms:.0f} ms after the last frame"
    off = qemu_board.wait_pwm(lambda s: s.off, 0.5, pwm_start)
    assert off is not None and off.enable == 0 and off.duty == (0,) * 6
    assert abs(off.time_us - t_trip) <= 2 * PERIOD_US   # the outputs went off with the trip
    # the motor coasts to rest: eq. (24) from c/a * 6 V with 0 V, ~c * 6 V / a^2 further; then only Table 1's weak
    # spring b moves it, back toward 0 at b theta / a (3 counts/s at 6 rad): at most a count in the last 50 ms
    host.run(0.2)
    rest = [f.counts[2] for f in host.messages(p.Feedback, start)[-10:]]
    assert max(rest) - min(rest) <= 1, rest
    motor, resolution = load_motors().motors[2].model, load_motors().encoder_resolution
    coast = motor.c * 6.0 / motor.a ** 2 / resolution
    at_trip = next(f.counts[2] for f in feedback if f.time_us == t_trip)
    assert -2 <= rest[-1] - at_trip <= coast + 2, (rest[-1] - at_trip, coast)


def test_estop_latches_until_reset(board):
    qemu_board, host = board
    heartbeat = p.Heartbeat(0)
    pwm_start = len(qemu_board.pwm)
    host.send(p.Enable())
    start = len(host.received)
    assert host.wait(is_status(p.BoardState.ENABLED), 0.5, start, message=heartbeat) is not None
    assert qemu_board.wait_pwm(lambda s: s.enable == 1, 0.5, pwm_start) is not None
    pwm_start = len(qemu_board.pwm)
    host.send(p.EStop())
    start = len(host.received)
    got = host.wait(is_status(p.BoardState.ESTOP, p.FaultFlags.ESTOP), 0.5, start)
    assert got is not None
    off = qemu_board.wait_pwm(lambda s: s.enable == 0, 0.5, pwm_start)
    assert off is not None and off.off
    pwm_start = qemu_board.pwm.index(off)
    # Enable and Command refused while latched: Status keeps state 2 (10 Hz), EN stays low
    host.send(p.Enable(), p.Command((0, 0, 6000, 0, 0, 0)))
    start = len(host.received)
    third = host.wait(lambda m: len(host.messages(p.Status, start)) >= 3, 1.0, start, message=heartbeat, every=0.02)
    statuses = host.messages(p.Status, start)
    assert third is not None and all(s.state == p.BoardState.ESTOP for s in statuses), statuses
    assert all(s.enable == 0 and s.off for s in qemu_board.pwm[pwm_start:])
    # released: disabled, and an explicit Enable works again
    host.send(p.EStopReset())
    start = len(host.received)
    got = host.wait(is_status(p.BoardState.DISABLED), 0.5, start, message=heartbeat, every=0.02)
    assert got is not None and not got[2].faults & p.FaultFlags.ESTOP
    host.send(p.Enable())
    assert host.wait(is_status(p.BoardState.ENABLED), 0.5, start, message=heartbeat) is not None
    host.send(p.Disable())
    assert host.wait(is_status(p.BoardState.DISABLED), 0.5, len(host.received)) is not None


def test_bench_budget_and_warm_reset(images, tmp_path):
    """The bench image under one instruction per virtual ns: its figures, and the warm reset it ends with."""
    with qemu.QemuBoard(images[1], tmp_path / "bench_tty", icount=True) as b:
        code = b.wait_exit(20.0)
        lines = list(b.lines)
    assert code == 0, "\n".join(lines[-20:])
    assert b.boots == ["cold", "warm"]
    clock = {w[1]: float(w[-2]) for w in (line.split() for line in lines) if w[0] == "clock" and "MHz" in w}
    assert clock == {"reset-untouched": 12.5, "reset-rcc": 12.5, "port": 50.0, "bench": 200.0}
    bench = {w[1]: float(w[3]) for w in (line.split() for line in lines) if w[0] == "bench" and "mean" in w}
    # instruction counts under -icount are deterministic: bound at 1.25x what they measure (arm-none-eabi-gcc 12.2,
    # -Os, 2026-12-24: the timer's interrupt 63, a received byte's 22, a Command in and a Feedback out 4337, the
    # 200 Hz period's whole work 4935 and 5869 with the 10 Hz Status), so that a 25 % regression of the firmware's
    # cost fails here; a change that costs more on purpose measures anew and says so (docs/firmware.md)
    measured = {"timer_isr": 63, "uart_rx_isr_per_byte": 22, "poll_command_feedback": 4337, "loop_200hz_period": 4935,
                "loop_200hz_period_with_status": 5869}
    assert all(0.5 * n <= bench[k] <= 1.25 * n for k, n in measured.items()), bench
    # the budget: the 200 Hz loop's firmware work far below the 5 ms period at 72 MHz (1.5 cycles an
    # instruction, no flash wait states counted): under 5 %
    assert bench["loop_200hz_period_with_status"] < 0.05 * 72e6 * 0.005 / 1.5
    reset = next(line for line in lines if line.startswith("reset counts")).split()[2:]
    warm = next(line for line in lines if line.startswith("warm counts")).split()[2:]
    assert warm == reset + ["ok"] and any(int(c) != 0 for c in reset)
