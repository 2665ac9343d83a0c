"""The hw graph (hexa launch hw) on the board emulator's pseudo-terminal, over real DDS and a real tty: the
closed-loop helix against the motor-model plant, with and without bit errors, and the faults.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from graph_tools import (
    HELIX,
    PERIOD,
    EmulatorProcess,
    assert_clean_exit,
    bridge_values,
    ft_connection,
    helix_rms,
    hw_graph,
    kill_and_wait_for_zero_volts,
    poses,
    sim_graph,
    start,
    wait_until,
)
from sensor_msgs.msg import JointState

from hexa_cli.graph import load_graph
from hexa_cli.probe import Probe, call_trigger
from hexa_control.experiments.contact_experiment import ContactConfig, contact_parameters, z_impedance
from hexa_control.experiments.contact_graph import (
    HW_TARE,
    emulator_arguments,
    hw_config,
    hw_contact_graph,
    tare_at_rest,
    trajectory_start,
)
from hexa_control.ilc import IlcParams
from hexa_description import load_motors
from hexa_hw_bridge import protocol as p
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names
from hexa_msgs_py.convert import stamp_to_seconds

pytestmark = [pytest.mark.slow, pytest.mark.graph]


@pytest.fixture
def probe():
    obs = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.JOINT_STATES: JointState,
                 names.DIAGNOSTICS: DiagnosticArray, names.BRIDGE_VOLTAGE: JointState})
    yield obs
    obs.close()


@pytest.fixture
def emulators():
    """Start emulators with ``emulators(link, *args)``; all are stopped after the test, and one that exited by
    itself during it is an error of the test, with its reason (the PyBullet robot's MechanismBrokenError ended an
    emulator in a run whose test then failed on "39" F/T readings).
    """
    started: list[EmulatorProcess] = []

    def make(link: Path, *args: str, realtime: bool = False) -> EmulatorProcess:
        started.append(EmulatorProcess(link, *args, realtime=realtime))
        return started[-1]

    yield make
    died = [f"{emulator.link.name}: {emulator.failure}" for emulator in started if emulator.failure]
    for emulator in started:
        emulator.stop()
    assert not died, f"the board emulator exited during the test: {died}"


def silent_reports(launcher, since: float) -> list[str]:
    """The bridge's "board silent" log lines stamped (ROS time = wall clock here) after ``since``."""
    out = []
    for line in launcher.lines:
        if "board silent" in line:
            stamp = float(re.search(r"\[(\d+\.\d+)\]", line).group(1))
            if stamp >= since:
                out.append(line)
    return out


def test_helix_on_the_emulator_within_twice_the_motor_model(tmp_path, emulators):
    """The same control graph and gains (the hw graph's, tuned for the link) at the same 200 Hz: on the motor-model
    plant, then through the bridge and the emulator's tty at 115200 baud, then again with a bit error rate of 1e-4
    both ways. The clean link within 2x of the motor model; with bit errors it keeps tracking (3 mm).

    Both graphs run composed (``hexa launch G --composed``: one process, the bridge's SCHED_FIFO for all of it), the
    way to deploy the stack on a 2-core PC. With eleven processes on 2 cores the same comparison measured
    0.65-1.2 mm against 0.5-0.65 mm: the VM's stalls of the bridge (its watchdog tripped 2-15 times a run) decide
    the ratio, not the link. Composed, one stall still weighs: the 12 s RMS measured 0.41-1.0 mm on the emulator
    and 0.40-0.91 mm on the motor model (the plant pauses through a stall of its process, the emulator runs on
    like a board). So the 2x is judged on the median of the four 3 s quarters' RMS, which one stall cannot move;
    the whole window's RMS is printed beside it. The emulator runs at SCHED_FIFO, below the graph's priority, as the
    board's MCU runs alone: at normal priority, a clean-clone run on a slow host measured 5.7 / 0.93 mm on the clean
    link against 0.45 / 0.45 mm with bit errors just after it (its bridge's report was not kept; of the loop's
    processes the emulator was the one that the FIFO graph preempts).
    """
    hw_params = yaml.safe_load(load_graph("hw").params_file.read_text())
    gains = {f"motor_{i}_pid": hw_params[f"motor_{i}_pid"]["ros__parameters"] for i in range(1, 7)}   # the same PIDs
    trajectory = {"hexa_trajectory": HELIX}
    probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.DIAGNOSTICS: DiagnosticArray})
    try:
        (tmp_path / "mm").mkdir()
        reference = helix_rms(start(sim_graph(tmp_path / "mm", **trajectory, **gains), composed=True), probe)
        rms = {}
        for case, args in (("clean", ()), ("bit errors", ("--bit-error-rate", "1e-4", "--seed", "7"))):
            probe.clear()
            emulator = emulators(tmp_path / case.replace(" ", "_"), *args, realtime=True)
            graph = hw_graph(tmp_path / f"hw_{case[0]}", emulator.link, **trajectory)
            rms[case] = helix_rms(start(graph, composed=True), probe)
            values = bridge_values(probe)
            print(f"{case}: bridge {values[-1:]}")
            # the link stayed up and the board enabled to the end (judged by the last report's message before: a
            # slow CI host's emulator had just been silent for a few latches, as in the F/T link test below)
            assert values and (values[-1]["reconnects"], values[-1]["reboots"], values[-1]["board_state"]) == (
                "0", "0", "enabled"), values[-1:]
            if args:   # the errors were there, and were caught
                assert int(values[-1]["crc_errors"]) + int(values[-1]["frames_dropped"]) > 0, values[-1]
    finally:
        probe.close()
    def mm(pair: tuple[float, float]) -> str:
        return f"{1e3 * pair[0]:.3f} / {1e3 * pair[1]:.3f} mm"

    print(f"helix RMS (12 s / median quarter): motor model {mm(reference)}, emulator {mm(rms['clean'])}, with bit "
          f"errors {mm(rms['bit errors'])}; bridge: {values[-1]}")
    assert rms["clean"][1] <= 2.0 * reference[1], (reference, rms)
    # keeps tracking: measured 0.41-1.4 mm (a link that lost the board measured 30-80 mm before the Enable retry)
    assert rms["bit errors"][0] <= 3e-3, (reference, rms)


def test_the_helix_on_the_pybullet_robot_in_processes(tmp_path, emulators):
    """The hw graph in processes, as ``hexa launch hw`` starts it, on the emulated PyBullet robot (hardware in the
    loop: its closed chains, backlash, friction and gravity) with the F/T sensor over UDP, as on the rig: the helix's
    RMS plate error over 12 s. Measured 0.89-0.91 mm (three runs idle, one each with both cores 30 % and 50 % busy
    beside it; composed: 0.89 mm), against the issue's goal of 2 mm: judged at 1.35 mm (1.5x the measured), so a
    regression of the loop through the link shows before the goal is lost.
    """
    ft = ft_connection("udp", tmp_path)
    emulator = emulators(tmp_path / "tty", "--plant", "pybullet", *ft.emulator_args)
    probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped, names.DIAGNOSTICS: DiagnosticArray})
    try:
        rms, quarter = helix_rms(start(hw_graph(tmp_path / "hw", emulator.link, ft=ft, hexa_trajectory=HELIX)),
                                 probe)
        values = bridge_values(probe)
    finally:
        probe.close()
    print(f"the hw helix on the PyBullet robot, in processes: {1e3 * rms:.3f} mm RMS (median quarter "
          f"{1e3 * quarter:.3f} mm); bridge: {values[-1:]}")
    assert rms <= 1.35e-3, (rms, quarter)
    assert values and values[-1]["board_state"] == "enabled", values[-1:]


FREEZE = 0.2   # [s] test_faults_on_the_emulator's frozen board


def test_faults_on_the_emulator(tmp_path, probe, emulators):
    """E-stop latches until reset; a frozen board is reported within 3 frames; unplugged and replugged, the bridge
    reconnects and the joint states resume; a killed bridge: the board's watchdog switches the motors off.
    """
    # A frozen board's PWM runs on at the voltages it held, and its motors with it: after a 1 s freeze, on a host at
    # 20.6-22 ms (2026-12-25), arms had moved 0.34-0.56 rad and a PID's following-error trip e-stopped the board (6
    # runs of 7), which the reboot below then found latched. 0.2 s shows the silence report as well (3 frames)
    emulator = emulators(tmp_path / "tty", "--freeze-seconds", str(FREEZE), "--unplug-seconds", "1.0", realtime=True)
    graph = hw_graph(tmp_path / "hw", emulator.link, pid_processes=True)   # (a PID is killed)
    launcher = start(graph)
    try:
        assert probe.wait_for(names.JOINT_STATES, 100, timeout=40), "\n".join(launcher.lines[-30:])
        # e-stop
        assert call_trigger(probe, "/hexa_bridge/estop").success
        assert wait_until(lambda: any(v.get("board_state") == "estop" for v in bridge_values(probe)), 5.0)
        assert call_trigger(probe, "/hexa_bridge/estop_reset").success
        assert wait_until(lambda: bridge_values(probe)[-1].get("board_state") == "enabled", 5.0)
        # freeze, twice: the bridge's log says so within 3 frames (15 ms at 200 Hz) plus its scheduling. A stall of
        # a host stall during a freeze delays the report (74 ms once), so the better of two freezes is judged; a stall
        # of the bridge alone also reads as a silent board: only reports after the freeze count.
        gaps_ms = []
        for _ in range(2):
            t_freeze = time.time()
            emulator.signal(signal.SIGUSR1)
            assert wait_until(lambda t=t_freeze: silent_reports(launcher, t), 5.0)
            report = silent_reports(launcher, t_freeze)[0]
            gaps_ms.append(float(report.split("no Feedback for ")[1].split(" ms")[0]))
            time.sleep(1.5)   # the board thaws, and the bridge's report of a silence may come again (SILENCE_LOG)
        gap_ms = min(gaps_ms)
        assert gap_ms <= 3 * 5.0 + 5.0, gaps_ms
        # unplug and replug
        probe.clear()
        emulator.signal(signal.SIGHUP)
        assert wait_until(lambda: any("port lost" in line for line in launcher.lines), 5.0)
        probe.clear()
        assert probe.wait_for(names.JOINT_STATES, 50, timeout=15), "the bridge did not reconnect"
        assert wait_until(lambda: int(bridge_values(probe)[-1].get("reconnects", 0)) >= 1 if bridge_values(probe)
                          else False, 5.0)
        # reboot: the bridge sees the board time go back, handshakes again and enables the board
        emulator.signal(signal.SIGUSR2)
        assert wait_until(lambda: any("board rebooted" in line for line in launcher.lines), 5.0)
        assert wait_until(lambda: (v := bridge_values(probe)) and int(v[-1].get("reboots", 0)) == 1
                          and v[-1].get("board_state") == "enabled", 5.0), \
            ([{k: v.get(k) for k in ("reboots", "board_state", "reconnects", "message")}
              for v in bridge_values(probe)[-5:]],
             [line for line in launcher.lines if any(w in line for w in ("e-stop", "following error", "stalled"))])
        probe.clear()
        assert probe.wait_for(names.JOINT_STATES, 50, timeout=5), "no joint states after the reboot"
        # a dead PID (the helix is moving by now): the bridge sends its motor 0 V within input_timeout
        timeout = 0.1   # BridgeParams.input_timeout, hw_params.yaml
        zero, _ = kill_and_wait_for_zero_volts(launcher, probe, names.BRIDGE_VOLTAGE, "motor_3_pid", 2)
        zero_ms = 1e3 * zero
        # its last command came before the kill; 0 V within the timeout of it, plus the 10 ms keepalive and
        # scheduling
        assert zero_ms <= 1e3 * timeout + 20.0, f"motor 3 got 0 V {zero_ms:.0f} ms after the kill"
        # kill the bridge: the board's watchdog
        bridge_pid = launcher.processes["hexa_bridge"].pid
        n_trips = len([line for _, line in emulator.lines if line.startswith("watchdog")])
        os.kill(bridge_pid, signal.SIGKILL)
        assert wait_until(lambda: len([line for _, line in emulator.lines if line.startswith("watchdog")]) > n_trips,
                          5.0)
    finally:
        launcher.stop()
    trip = [line for _, line in emulator.lines if line.startswith("watchdog")][-1]
    delay_ms = float(trip.split(", ")[1].split(" ms")[0])
    assert delay_ms <= 50.0 + 5.0, trip   # the 50 ms watchdog plus the emulator's loop
    print(f"frozen board reported after {gaps_ms} ms; a killed PID's motor at 0 V {zero_ms:.0f} ms after "
          f"the kill; killed bridge: {trip}")


def test_mismatched_firmware_is_refused_with_both_schemas(tmp_path, probe, emulators):
    """A board reporting another schema hash: the bridge refuses it at configure, says which schemas differ (log
    and /diagnostics at ERROR), keeps retrying with backoff, and publishes no joint state.
    """
    emulator = emulators(tmp_path / "tty", "--schema", "0xdeadbeef")
    others = tuple(n.name for n in load_graph("hw").nodes if n.name != "hexa_bridge")
    launcher = start(hw_graph(tmp_path / "hw", emulator.link, drop=others))
    try:
        assert wait_until(lambda: bridge_values(probe) and bridge_values(probe)[-1]["level"] == b"\x02", 20.0)
        time.sleep(2.0)   # a few more attempts
        refusals = [line for line in launcher.lines if "refusing it" in line]
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)
    message = bridge_values(probe)[-1]["message"]
    assert "0xdeadbeef" in message and f"{p.SCHEMA_HASH:#010x}" in message, message
    assert refusals, launcher.lines[-10:]
    assert probe.take(names.JOINT_STATES) == []


def test_the_ft_sensor_through_the_board(tmp_path, emulators):
    """Hardware in the loop (``hexa_board_emulator --plant pybullet``) with a DAQ wired to the board (``ft:=board``):
    the hw graph publishes /ft_sensor/wrench from the board's FeedbackFt frames at 100 Hz on the board's latches
    (frame ft_sensor), at 115200 baud beside the 200 Hz Feedback; the supervisor's tare (its ft_service, which the
    graph sets from ``ft``) reaches the sensor through the bridge, and the reading's F_z goes from the tool's weight
    (-0.49 N) to zero.
    """
    ft = ft_connection("board", tmp_path)
    emulator = emulators(tmp_path / "tty", "--plant", "pybullet", *ft.emulator_args)
    probe = Probe({names.FT_WRENCH: WrenchStamped, names.DIAGNOSTICS: DiagnosticArray})
    # the robot holds home throughout (the helix would start after 2.5 s: the tool's inertia moved the tare by
    # 0.035 N once)
    launcher = start(hw_graph(tmp_path / "hw", emulator.link, ft=ft, hexa_trajectory={"start_delay": 30.0}))
    try:
        assert probe.wait_for(names.FT_WRENCH, 50, timeout=40), "\n".join(launcher.lines[-30:])
        # the board clock's offset first learnt over 2 s of readings (the graph's start-up load passed): the steps
        # down judged below are the estimator's in operation. Judged from the 50th reading on, a clean-clone run on
        # a slow host had 7 steps down in 300 readings (idle runs 0-1)
        assert probe.wait_for(names.FT_WRENCH, 250, timeout=30), len(probe.take(names.FT_WRENCH))
        probe.clear()
        # a fixed number of readings (3 s at 100 Hz), however long a loaded host takes to deliver them
        assert probe.wait_for(names.FT_WRENCH, 300, timeout=30), len(probe.take(names.FT_WRENCH))
        got = [m for _, m in probe.take(names.FT_WRENCH)][:300]
        stamps = np.array([stamp_to_seconds(m.header.stamp) for m in got])
        untared = np.mean([m.wrench.force.z for m in got])
        answer = call_trigger(probe, "/hexa_supervisor/zero_ft_sensor")
        probe.clear()
        assert probe.wait_for(names.FT_WRENCH, 100, timeout=30), len(probe.take(names.FT_WRENCH))
        tared = np.mean([m.wrench.force.z for _, m in probe.take(names.FT_WRENCH)][:100])
        values = bridge_values(probe)
    finally:
        codes = launcher.stop()
        probe.close()   # its executor thread alive at exit aborts the interpreter
    assert_clean_exit(launcher, codes)
    latches = int(round((stamps[-1] - stamps[0]) / 0.010)) + 1
    print(f"F/T through the link: {len(got)} readings over {latches} latches, stamps {np.diff(stamps).min() * 1e3:.2f}-"
          f"{np.diff(stamps).max() * 1e3:.2f} ms apart; F_z {untared:.3f} N, after the tare {tared:.3f} N; "
          f"{answer.message}; bridge: {values[-1]}")
    assert {m.header.frame_id for m in got} == {names.FT_FRAME}
    # the board's latches, 10 ms apart (a reading lost on the wire or to DDS leaves a 20 ms gap, never less), mapped
    # to the host clock by the least delay seen (BoardClock): that offset never rises but by the drift (100 ppm), and
    # it falls when a frame arrives faster than any before: in one step in the clock's first second, then slewed at
    # 0.5 % (0.05 ms a reading here, under the 0.5 ms a step down below counts from; a correction steps only where a
    # stamp would come after its frame's read). So no gap is longer than the grid's, and the few steps down are
    # judged as such: the test asked for every gap within 0.5 ms of the grid before, and
    # idle runs on a slow hour had one step of 0.54-1.78 ms in 300 readings (with the line 87 % busy, the emulator
    # late 16-70 times in 5 s)
    off = np.diff(stamps) / 0.010 - np.round(np.diff(stamps) / 0.010)
    steps = [round(float(v) * 10, 3) for v in off if v < -0.05]
    print(f"the clock offset's steps down [ms]: {steps}")
    assert np.all(off < 0.05) and len(steps) <= 3, (off.max(), steps)
    # every frame the board sent reached the bridge whole
    assert int(values[-1]["sequence_gaps"]) == 0 and int(values[-1]["crc_errors"]) == 0, values[-1]
    # and reached this subscriber: the readings against the latches of the board's 10 ms grid their stamps span (a
    # gap check on the board's clock, not against the wall clock, which a loaded host stretches: a loaded CI host
    # delivered 69-97 a second). Measured idle: 300 readings over 300-307 latches; at least 90 % of the latches
    assert len(got) >= 0.9 * latches, (len(got), latches)
    assert abs(untared + 0.05 * 9.81) < 0.1, untared   # the tool (50 g) hangs from the sensor
    assert answer.success and "forwarded to /hexa_bridge/zero_ft_sensor" in answer.message, answer.message
    # at rest: the mean of 100 readings of 0.15 N noise (0.015 N sigma) less the tare's zero, itself a mean over
    # 0.5 s of the 50 Hz filtered reading (about 50 independent samples: 0.021 N); 4 sigma of the difference
    assert abs(tared) < 0.1, tared
    # the link stayed up and the board enabled to the end: no reconnect, no reboot. (The last report's message was
    # judged "connected" before; a loaded CI host's emulator, at normal priority beside the graph, was silent for a
    # few latches just then, 159-194 times in these 15 s, and at FIFO it starves the closed loop instead)
    assert (values[-1]["reconnects"], values[-1]["reboots"], values[-1]["board_state"]) == ("0", "0", "enabled"), \
        values[-1]


def test_in_contact_a_silent_or_overloaded_ft_sensor_holds_and_an_estop_leaves_the_plate_on_the_obstacle(tmp_path,
                                                                                                        emulators):
    """Hardware in the loop, pressing on the contact experiment's obstacle (z force-controlled, the touch's dwell),
    the F/T sensor on its Compute Box (UDP): the sensor silent for 2 s, then overloaded on F_z for 2 s: each time the
    F/T driver reports it (stale; the overload with its axis), the supervisor holds its last x_r (republished,
    unchanged) and says so, and no wrench is published; the sensor back, readings resume. Then an e-stop, still
    pressing: the board's motors are off within a control period (5 ms) of the frame's send, no voltage is applied
    after it, and the plate settles on the obstacle without pressing through it (the true contact force stays below
    the supervisor's collision threshold).
    """
    touch = ContactConfig().trial
    setup = hw_config(replace(ContactConfig(), trial=replace(touch, segment=7.0)))   # a 7 s dwell
    params = contact_parameters(setup, z_impedance(HexaKinematics(), 1000.0, 1000.0), IlcParams(law="normalised"), 1)
    ft = ft_connection("udp", tmp_path)
    emulator = emulators(tmp_path / "tty", "--ft-off-seconds", "2.0", *ft.emulator_args, *emulator_arguments(setup))
    probe = Probe({names.FT_WRENCH: WrenchStamped, names.DIAGNOSTICS: DiagnosticArray,
                   names.POSE_DESIRED: PoseStamped, names.POSE_REFERENCE: PoseStamped, names.PLATE_POSE: PoseStamped})
    launcher = start(hw_contact_graph(tmp_path / "hw", emulator.link, params, ft))
    sleep_until = lambda t: time.sleep(max(0.0, t - time.time()))   # noqa: E731
    dwell = setup.trial.start_delay + setup.trial.segment   # [s] from the first x_d: the first dwell starts
    faults = {"silent": (signal.SIGRTMIN, "F/T sensor stale"), "overloaded": (signal.SIGRTMIN + 1, "overload Fz")}
    seen = {}
    try:
        origin = trajectory_start(probe, 40.0)
        tare_at_rest(probe, origin + setup.trial.start(0) - HW_TARE, origin + setup.trial.start(0) - 0.1)
        for k, (what, (sig, _)) in enumerate(faults.items()):
            sleep_until(origin + dwell + 0.3 + 3.0 * k)   # each 3 s after the one before: 1 s after it ended
            pressing = [m.wrench.force.z for _, m in probe.take(names.FT_WRENCH)[-20:]]
            off, off_received = time.time(), time.monotonic()   # the stamps' clock (wall), the probe's (monotonic)
            emulator.signal(sig)
            time.sleep(1.5)
            received = [t - off_received for t, _ in probe.take(names.FT_WRENCH) if t > off_received]
            held = [m for _, m in probe.take(names.POSE_REFERENCE) if stamp_to_seconds(m.header.stamp) > off + 0.5]
            reports = [s for _, d in probe.take(names.DIAGNOSTICS) for s in d.status if s.name in
                       ("/hexa_supervisor", "/hexa_ft_sensor") and stamp_to_seconds(d.header.stamp) > off + 0.3]
            time.sleep(1.0)
            assert probe.take(names.FT_WRENCH)[-1][0] > off_received + 2.0, f"{what}: the readings did not resume"
            seen[what] = (pressing, received, held, {s.name: s.message for s in reports})
        sleep_until(origin + dwell + 6.3)   # the same dwell, 1 s after the readings came back
        before_estop = [m.wrench.force.z for _, m in probe.take(names.FT_WRENCH)[-20:]]
        called, wall_minus_monotonic = time.monotonic(), time.time() - time.monotonic()
        assert call_trigger(probe, "/hexa_bridge/estop").success
        assert wait_until(lambda: any(line.startswith("estop:") for _, line in emulator.lines), 10.0)
    finally:
        codes = launcher.stop()
        probe.close()   # its executor thread alive at exit aborts the interpreter
    assert_clean_exit(launcher, codes)
    line = next(line for _, line in emulator.lines if line.startswith("estop:"))
    for what, (pressing, received, held, messages) in seen.items():
        print(f"{what}: pressing {np.mean(pressing):.2f} N before; {len(held)} held references, the last reading "
              f"received {1e3 * max(received, default=0.0):.0f} ms after the fault ({len(received)} after it); "
              f"reports {messages}")
        assert np.mean(pressing) > 0.5, (what, np.mean(pressing))   # in contact
        # nothing published in the sensor's place: no reading arrives from 0.3 s after the fault to 1.5 s, where a
        # reading published in its place (a zero, the last one held) would arrive at the sensor's rate. (Was: the
        # last reading received within 100 ms of the fault, a delivery time: loaded clean clones received the last
        # readings sent before the fault 123 and 152 ms after it)
        assert not [t for t in received if t > 0.3], (what, received)
        held_poses = poses([(0.0, m) for m in held])[1]
        assert len(held) >= 10 and np.ptp(held_poses, axis=0).max() == 0.0, what   # every 50 ms: the same x_r
        assert "holding" in messages.get("/hexa_supervisor", ""), (what, messages)
        assert faults[what][1] in messages.get("/hexa_ft_sensor", ""), (what, messages)
    print(f"e-stop called at {called:.4f} s, pressing {np.mean(before_estop):.2f} N; {line}")
    assert np.mean(before_estop) > 0.5   # in contact
    # the bridge's log line when it sent the EStop frame, stamped on the wall clock: on the emulator's monotonic one
    sent_line = next(entry for entry in launcher.lines if "e-stop sent" in entry)
    sent = float(re.search(r"\[(\d+\.\d+)\]", sent_line).group(1)) - wall_minus_monotonic
    motors_off = float(line.split("motors off at ")[1].split(" s")[0])
    print(f"e-stop: sent {1e3 * (sent - called):.1f} ms after the service call, motors off "
          f"{1e3 * (motors_off - sent):.1f} ms after the send")
    assert motors_off - sent <= PERIOD, line   # within one control period of the frame's send (12 bytes: 1 ms)
    assert float(line.split("largest voltage after it ")[1].split(" V")[0]) == 0.0, line
    peak = float(line.split("peak ")[1].split(" N")[0])
    assert peak < setup.safety.collision_force, line


def test_sysid_through_the_bridge_finds_the_emulated_motors(tmp_path, emulators):
    """``hexa sysid --source ros`` through the bridge and the emulator's tty (the motor models, Table 1's truth): it
    fits the voltages the board applied, each from its arrival there (/hexa_bridge/applied_voltage), so a and c of
    eq. (24) come within 5 % of the emulator's.
    """
    # the emulator at SCHED_FIFO, as the board's MCU runs alone: at normal priority its stalls on a loaded host put
    # a Command's application there before the host sent it (the board takes bytes read late as on the wire since
    # its last read), and motor 4's a came out -10.8 % (+5.6 % in another CI run); at FIFO +1.1 % and +1.5 % (motors
    # 1 and 4) with both cores 30 % busy. Only the bridge runs beside it here: no closed loop for it to preempt
    emulator = emulators(tmp_path / "tty", realtime=True)
    others = tuple(n.name for n in load_graph("hw").nodes if n.name != "hexa_bridge")
    launcher = start(hw_graph(tmp_path / "hw", emulator.link, drop=others))
    out = tmp_path / "identified.yaml"
    try:
        run = subprocess.run([sys.executable, "-m", "hexa_cli.main", "sysid", "--source", "ros", "--motors",
                              "1", "4", "--out", str(out)], capture_output=True, text=True, timeout=120)
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)
    print(run.stdout[-1500:], [line for _, line in emulator.lines])
    assert run.returncode == 0, run.stderr[-2000:]
    assert "voltages applied (plant or bridge)" in run.stdout
    truth = load_motors().motors
    fitted = {int(line.split()[0]): [float(v) for v in line.split()[1:4]] for line in run.stdout.splitlines()
              if line.strip()[:1].isdigit() and len(line.split()) == 8}
    assert set(fitted) == {1, 4}, run.stdout
    for motor, (a, _, c) in fitted.items():
        model = truth[motor - 1].model
        assert abs(a / model.a - 1) <= 0.05 and abs(c / model.c - 1) <= 0.05, (motor, a, c, model)


def test_force_control_through_a_noisy_link_presses_as_through_a_clean_one(tmp_path, emulators):
    """The first touch of the contact experiment (B_d = K_d = 1 N/mm, z force-controlled) through a clean link and
    through one with a bit error rate of 1e-4 both ways (about 1.9 % of the Commands and 3.5 % of the Feedback frames
    lost; the F/T readings come from the Compute Box over UDP): the plate stays on the obstacle through the dwell,
    and the mean force over its middle second is within 20 % of the clean link's (measured with the readings through
    the board: 9.50 / 8.57 N and 9.33 / 9.27 N in two runs).
    """
    setup = hw_config(ContactConfig())
    params = contact_parameters(setup, z_impedance(HexaKinematics(), 1000.0, 1000.0), IlcParams(law="normalised"), 1)
    dwell = setup.trial.start_delay + setup.trial.segment   # [s] from the first x_d
    pressed, errors = {}, {}
    for case, faults in (("clean", ()), ("bit errors", ("--bit-error-rate", "1e-4", "--seed", "3"))):
        ft = ft_connection("udp", tmp_path)
        emulator = emulators(tmp_path / case.replace(" ", "_"), *faults, *ft.emulator_args, *emulator_arguments(setup))
        probe = Probe({names.FT_WRENCH: WrenchStamped, names.DIAGNOSTICS: DiagnosticArray,
                       names.POSE_DESIRED: PoseStamped, names.PLATE_POSE: PoseStamped})
        launcher = start(hw_contact_graph(tmp_path / f"hw_{case[0]}", emulator.link, params, ft))
        try:
            origin = trajectory_start(probe, 40.0)
            tare_at_rest(probe, origin + setup.trial.start(0) - HW_TARE, origin + setup.trial.start(0) - 0.1)
            time.sleep(max(0.0, origin + dwell + 1.6 - time.time()))
            readings = [(stamp_to_seconds(m.header.stamp), m.wrench.force.z) for _, m in probe.take(names.FT_WRENCH)]
            values = bridge_values(probe)
        finally:
            codes = launcher.stop()
            probe.close()
        assert_clean_exit(launcher, codes)
        middle = [(t, f) for t, f in readings if origin + dwell + 0.5 <= t < origin + dwell + 1.5]
        # enough readings over the whole second for its mean: 100 at 100 Hz; through the board an idle run received
        # 94 (clean) and 82 (bit errors), a loaded CI host 44 over DDS (the test asked for 50): judged by 25 at least,
        # in each quarter of the second (the noise, 0.15 N, is 1.6 % of the 9 N pressed)
        quarters = {int((t - origin - dwell - 0.5) // 0.25) for t, _ in middle}
        print(f"{case}: {len(middle)} readings in the dwell's middle second")
        assert len(middle) >= 25 and quarters == {0, 1, 2, 3}, (len(middle), quarters)
        middle = [f for _, f in middle]
        pressed[case], errors[case] = float(np.mean(middle)), int(values[-1]["crc_errors"])
        assert min(middle) > 0.5, (case, min(middle))   # in contact throughout
    print(f"the first touch's dwell: mean F_z {pressed} N; CRC errors {errors}")
    assert errors["bit errors"] > 0 and errors["clean"] == 0
    assert abs(pressed["bit errors"] / pressed["clean"] - 1.0) <= 0.2, pressed


def test_the_bridge_lifecycle_by_hand_at_one_megabaud(tmp_path, emulators, hexa):
    """``autostart: false`` at 1 Mbaud: the bridge waits unconfigured with the port closed; driven through its
    lifecycle with ``hexa lifecycle set`` (each transition's state read back with ``hexa lifecycle get``): configure
    opens the link, activate enables the board and the states flow at the feedback rate, deactivate disables it,
    cleanup closes the port (the states stop), and configure opens it again.
    """
    emulator = emulators(tmp_path / "tty", "--baud", "1000000")
    graph = hw_graph(tmp_path / "hw", emulator.link, drop=("hexa_trajectory", "hexa_supervisor", "hexa_kinematics")
                     + tuple(f"motor_{i}_pid" for i in range(1, 7)),
                     hexa_bridge={"autostart": False, "baud": 1_000_000})
    probe = Probe({names.JOINT_STATES: JointState, names.DIAGNOSTICS: DiagnosticArray})
    launcher = start(graph)
    states = []
    try:
        def rate_over(seconds: float) -> float:
            since = time.monotonic()
            time.sleep(seconds)
            return len([t for t, _ in probe.take(names.JOINT_STATES) if t >= since]) / seconds

        def transition(label: str) -> tuple[int, str]:
            code, out, err = hexa("lifecycle", "set", "/hexa_bridge", label, "--timeout", "20")
            return code, out + err

        def state() -> str:
            return hexa("lifecycle", "get", "/hexa_bridge", "--timeout", "20")[1].strip()

        states.append(state())
        time.sleep(1.0)
        idle = rate_over(1.0)
        for label in ("configure", "activate"):
            states.append((label, transition(label), state()))
        active = rate_over(2.0)
        board = [v.get("board_state") for v in bridge_values(probe)][-1:]
        for label in ("deactivate", "cleanup"):
            states.append((label, transition(label), state()))
        time.sleep(0.5)
        closed = rate_over(1.0)
        states.append(("configure", transition("configure"), state()))
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
    assert states[0] == "unconfigured [1]" and idle == 0.0, (states[0], idle)
    goals = {"configure": "inactive [2]", "activate": "active [3]", "deactivate": "inactive [2]",
             "cleanup": "unconfigured [1]"}
    for label, (code, out), now in states[1:]:
        assert code == 0 and "Transitioning successful" in out and now == goals[label], (label, code, out, now)
    assert active >= 150.0 and board == ["enabled"], (active, board)   # the 200 Hz feedback, at 1 Mbaud
    assert closed == 0.0, closed
