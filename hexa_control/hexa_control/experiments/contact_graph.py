"""Impedance learning through the node graph, with the contact experiment's parameters
(:func:`~.contact_experiment.contact_parameters`: the flat obstacle, z force-controlled, the touch repeated, a
learning trial scheduled on every touch), launched and recorded in a rosbag2 bag:

- ``sim``: the lockstep sim graph on the PyBullet plant. It computes what :func:`~.contact_experiment.run_ilc`
  computes in process, value for value.
- ``hw``: the hardware path on wall time. The board emulator runs the PyBullet robot with the same obstacle
  (hardware in the loop: ``hexa_board_emulator --plant pybullet``) on a pseudo-terminal, and the hw graph (the
  bridge in place of the plant) talks to it at ``baud``; the F/T sensor's readings come over ``ft``: the emulated
  Compute Box's UDP stream (the default, as on the rig), the emulated DAQ's pty, or the board's FeedbackFt. The
  trials count from the trajectory's start (``trial_origin`` first_desired), which holds home for HW_START_DELAY
  while the bridge connects and the PIDs take home; the F/T sensor is tared through the supervisor's service at rest
  before the first touch, as the paper's operator pressed "SET ZERO POINT".
"""
from __future__ import annotations

import contextlib
import math
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped

from hexa_cli.bag import BagRecorder
from hexa_cli.graph import Graph
from hexa_cli.launch import Launcher
from hexa_cli.probe import Probe, call_trigger, set_parameter
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names
from hexa_sim.plant_params import PlantParams

from ..ilc import IlcParams
from ..impedance import ImpedanceParams
from .bag_report import IMPEDANCE_TOPIC, read_bag
from .closed_loop import experiment_graph
from .contact_experiment import ContactConfig, TrialRun, contact_parameters, z_impedance
from .report import pose_series, resample

if TYPE_CHECKING:   # the hardware path's emulators are imported when it runs
    from hexa_hw_emulators.emulator_process import FtConnection

__all__ = ["BAG_TOPICS", "ITERATION_TOPIC", "TARGETS", "HW_START_DELAY", "HW_TARE", "run_contact_graph", "resume_plant",
           "tare_at_rest",
           "trajectory_start",
           "emulator_arguments",
           "hw_contact_graph", "hw_config", "bag_trial_on_ft", "run_hw_trial"]

TARGETS = ("sim", "hw")
# [s] the trajectory holds home this long on the hw path (bridge connected, PIDs at home, the sensor tared at rest).
# The sunk plate is lifted off the obstacle 0.4 s after the trajectory's start when the graph starts smoothly, and
# 2.2 s after it in 2 starts of 5 (a start-up stall delays the supervisor's first x_r): with 3 s here, and the tare
# 1 s before the first trial, those two found no rest to tare at.
HW_START_DELAY = 5.0
# [s] before the first trial starts: the tare, at rest, from then on (after the slowest lift measured, 2.2 s after the
# trajectory's start; with 1 s, a loaded clean clone's noisy-link run found no 0.3 s at rest in the 0.9 s left)
HW_TARE = 2.0
# At rest for the tare: x_c within AT_REST_DISTANCE of x_d, and moving less than AT_REST_MOTION, over AT_REST_TIME.
# Unpowered before the graph runs, the hw robot's arms sink and the plate rests on the contact experiment's obstacle,
# x_c 1.3 mm below x_d; the PIDs lift it about 0.4 s after the first x_d, to 0.3 mm above it. A start-up stall
# delays that: one run in two over UDP tared a plate still pressing (+1.57 N removed where the tool's weight is
# -0.49 N), and its learning ended at 0.40 N instead of 0.01 N.
AT_REST_DISTANCE = 0.7e-3   # [m]
AT_REST_MOTION = 0.05e-3    # [m]
AT_REST_TIME = 0.3          # [s]
AT_REST_SAMPLES = 120       # the newest x_c judged: 0.6 s of them at 200 Hz

ITERATION_TOPIC = "/hexa_supervisor/iteration"
TRAJECTORY = "/hexa_trajectory"
# what the contact figures need (not /joint_states at 200 Hz: the recorder is one more Python process beside the
# graph, and each message it takes costs CPU the graph's loops share)
BAG_TOPICS = (names.FT_WRENCH, names.POSE_DESIRED, names.POSE_REFERENCE, names.PLATE_POSE,
              names.TRUE_CONTACT_FORCE, "/hexa_supervisor/impedance", ITERATION_TOPIC)


def emulator_arguments(setup: ContactConfig) -> list[str]:
    """hexa_board_emulator's options for the robot of ``setup``: the PyBullet plant, its obstacle and robot variant
    (ValueError for a seed other than 0: the emulator's --seed is its link faults').
    """
    robot = setup.robot.values()
    if robot.pop("seed") != 0:
        raise ValueError(f"the board emulator's plant has no seed option, got the robot variant's seed "
                         f"{setup.robot.seed} (allowed: 0)")
    values = PlantParams.environment_values(setup.environment) | robot
    return ["--plant", "pybullet"] + [a for k, v in values.items() for a in ("--" + k.replace("_", "-"), str(v))]


def hw_contact_graph(directory: Path, link: Path, params: dict, ft: FtConnection, baud: int = 115200) -> Graph:
    """The hw graph on the tty ``link`` and the F/T sensor of ``ft`` with a contact experiment's parameters (the
    plant's belong to the emulator: :func:`emulator_arguments`), the trials counted from the trajectory's start.
    """
    from hexa_hw_emulators.emulator_process import hw_graph  # the hardware path only when asked

    params = {node: dict(values) for node, values in params.items() if node != "hexa_plant"}
    params["hexa_supervisor"]["trial_origin"] = "first_desired"
    params["hexa_bridge"] = {"baud": baud}
    return hw_graph(directory, link, ft, params)


def hw_config(setup: ContactConfig) -> ContactConfig:
    """``setup`` on the hardware path: the trajectory holds home HW_START_DELAY first."""
    return replace(setup, trial=replace(setup.trial, start_delay=HW_START_DELAY))


@contextlib.contextmanager
def _hardware(directory: Path, setup: ContactConfig, params: dict, baud: int, node_log, link_faults=(),
              ft: str = "udp"):
    """The emulated robot of ``setup`` (and ``link_faults``, the emulator's fault options), its F/T sensor on ``ft``
    and the hw graph on its tty; yields the graph and when to tare [s from the first x_d]. RuntimeError, with its
    reason, when the emulator exited during the run.
    """
    from hexa_hw_emulators.emulator_process import EmulatorProcess, ft_connection  # the hw path only when asked

    sensor = ft_connection(ft, directory)
    with EmulatorProcess(directory / "tty", "--baud", str(baud), *link_faults, *sensor.emulator_args,
                         *emulator_arguments(setup)) as emulator:
        tare_at = params["hexa_supervisor"]["trial_start"] - HW_TARE
        try:
            yield hw_contact_graph(directory, emulator.link, params, sensor, baud), tare_at
        finally:   # also after a trial that timed out: the emulator's exit is then the cause to tell
            for _, line in emulator.lines:
                node_log(f"[emulator] {line}")
            if emulator.failure:
                raise RuntimeError(f"the board emulator exited during the run: {emulator.failure}")


def tare_at_rest(probe: Probe, not_before: float, latest: float) -> str:
    """Tare the F/T sensor through the supervisor once the wall clock is past ``not_before`` [s] and the plate is at
    rest at its reference (AT_REST_*; ``probe`` records x_c and x_d); its answer. RuntimeError when the plate was not
    at rest by ``latest`` [s], or that was past already (no zero is better than a wrong one), or the tare failed.
    """
    if time.time() > latest:   # a tare now would take a trial's contact force as the zero
        raise RuntimeError(f"too late to tare at rest: {time.time() - latest:.2f} s past the last moment (the "
                           f"trajectory's start was known too late)")
    time.sleep(max(0.0, not_before - time.time()))
    while not (rest := _rest(probe))[0]:
        if time.time() > latest:   # a tare now would take the plate's contact, or its motion, as the zero
            raise RuntimeError(f"the plate did not come to rest at its reference before the first trial: not tared "
                               f"(its last {AT_REST_TIME} s: x_c up to {1e3 * rest[1]:.2f} mm from x_d, moving "
                               f"{1e3 * rest[2]:.3f} mm; at rest is within {1e3 * AT_REST_DISTANCE} mm and "
                               f"{1e3 * AT_REST_MOTION} mm)")
        time.sleep(0.02)
    answer = call_trigger(probe, "/hexa_supervisor/zero_ft_sensor")
    if not answer.success:
        raise RuntimeError(f"the tare failed: {answer.message}")
    return answer.message


def _rest(probe: Probe) -> tuple[bool, float, float]:
    """(at rest, the largest |x_c - x_d| [m], x_c's largest span on an axis [m]) over the last AT_REST_TIME of x_c
    (by its stamps) against the latest x_d: at rest within AT_REST_DISTANCE and AT_REST_MOTION (NaN: not yet that
    long a record).
    """
    current, desired = probe.take(names.PLATE_POSE)[-AT_REST_SAMPLES:], probe.take(names.POSE_DESIRED)
    if not current or not desired:
        return False, math.nan, math.nan
    t, poses = pose_series(current)
    recent = poses[t >= t[-1] - AT_REST_TIME, :3]
    x_d = pose_series(desired[-1:])[1][0, :3]
    distance = float(np.linalg.norm(recent - x_d, axis=1).max())
    motion = float(np.ptp(recent, axis=0).max())
    return (t[-1] - t[0] >= AT_REST_TIME and distance < AT_REST_DISTANCE and motion < AT_REST_MOTION, distance,
            motion)


def trajectory_start(probe: Probe, timeout: float) -> float:
    """The stamp [s] the trajectory's path started at, its first x_d's: what the supervisor counts the trials from
    (``trial_origin`` first_desired), from the trajectory's /diagnostics (``probe`` records them). The first x_d the
    probe received is no such origin: a probe that discovered the trajectory node after the start missed the first,
    and a test judging "the dwell's middle second" on it judged a second of the descent (2 runs of 3 once).
    RuntimeError when it did not start within ``timeout`` [s].
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for _, msg in reversed(probe.take(names.DIAGNOSTICS)):
            for status in msg.status:
                values = {v.key: v.value for v in status.values}
                if status.name == TRAJECTORY and values.get("started"):
                    return float(values["started"])
        time.sleep(0.05)
    raise RuntimeError(f"the trajectory did not start within {timeout} s")


def _tare_before_trials(probe: Probe, tare_at: float, timeout: float, echo) -> float:
    """Tare the F/T sensor through the supervisor ``tare_at`` [s] after the trajectory's start, once the plate is at
    rest (by HW_TARE later at the latest, the first trial's start); returns that start [s], the trials' origin.
    """
    origin = trajectory_start(probe, timeout)
    echo(f"the trajectory started at {origin:.3f} s, known {time.time() - origin:.2f} s after")
    echo(f"tare: {tare_at_rest(probe, origin + tare_at, origin + tare_at + HW_TARE - 0.1)}")
    return origin


def resume_plant(probe: Probe) -> None:
    """Resume the launched lockstep plant, started ``paused`` so that what records the run subscribed first;
    RuntimeError when it does not.
    """
    result = set_parameter(probe, "/hexa_plant", "paused", False)
    if not result.successful:
        raise RuntimeError(f"the plant did not resume: {result.reason}")


def _start_recorded(probe: Probe, recorder: BagRecorder, timeout: float) -> None:
    """Resume the paused lockstep plant once ``recorder`` subscribes to every one of BAG_TOPICS (matched to its
    publisher); RuntimeError naming those it did not within ``timeout`` [s].
    """
    if not recorder.wait_for_topics(BAG_TOPICS, timeout):
        missing = sorted(set(BAG_TOPICS) - set(recorder.counts))
        raise RuntimeError(f"the recorder did not subscribe to all of {', '.join(BAG_TOPICS)} within {timeout} s "
                           f"(not to: {', '.join(missing) or 'none; some not yet matched to their publisher'})")
    resume_plant(probe)


def run_contact_graph(bag: Path, initial: float = 1.0, ilc: IlcParams | None = None, trials: int = 3,
                      setup: ContactConfig | None = None, timeout: float = 120.0, echo=print,
                      node_log=lambda line: None, force_desired: float = 0.0, target: str = "sim",
                      baud: int = 115200, bit_error_rate: float = 0.0, ft: str = "udp") -> list[dict[str, str]]:
    """Launch the graph of ``target`` (TARGETS), run ``trials`` learning trials from B_d^1 = K_d^1 = ``initial``
    (paper units) toward f_d = ``force_desired`` [N] up on the plate, record ``bag`` (a new directory); returns the
    supervisor's iteration logs ({key: value} of its ~/iteration messages). ``node_log`` hears the nodes' output.
    RuntimeError when a trial takes longer than ``timeout`` [s]. On ``hw``: the link at ``baud`` with
    ``bit_error_rate`` both ways, the F/T sensor over ``ft`` (hexa_hw_emulators.emulator_process.FT_TRANSPORTS).
    """
    if target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")
    setup = setup or ContactConfig()
    if target == "hw":
        setup = hw_config(setup)
    imp = z_impedance(HexaKinematics(), 1000.0 * initial, 1000.0 * initial, force_desired)
    params = contact_parameters(setup, imp, ilc or IlcParams(), trials)
    hw_topics = {names.POSE_DESIRED: PoseStamped, names.PLATE_POSE: PoseStamped, names.DIAGNOSTICS: DiagnosticArray}
    probe = Probe({ITERATION_TOPIC: DiagnosticArray} | (hw_topics if target == "hw" else {}))
    logs = lambda: [{v.key: v.value for v in d.status[0].values} for _, d in probe.take(ITERATION_TOPIC)]  # noqa
    try:
        with tempfile.TemporaryDirectory() as tmp, contextlib.ExitStack() as stack:
            if target == "hw":
                faults = ("--bit-error-rate", str(bit_error_rate)) if bit_error_rate else ()
                graph, tare_at = stack.enter_context(_hardware(Path(tmp), setup, params, baud, node_log, faults, ft))
                echo(f"launching the hw graph on the emulated robot (hardware in the loop, {baud} baud, the F/T "
                     f"sensor over {ft}; {setup.environment.kind} obstacle, z force-controlled) ...")
            else:   # the plant starts paused: the recorder subscribes first (else it misses the first trial's start)
                params["hexa_plant"] = params.get("hexa_plant", {}) | {"paused": True}
                graph, tare_at = experiment_graph(Path(tmp), params), None
                echo("launching the lockstep sim graph with the hybrid supervisor (flat obstacle, z force-controlled) "
                     "...")
            with Launcher(graph, echo=node_log), BagRecorder(bag, BAG_TOPICS) as recorder:
                if tare_at is not None:
                    _tare_before_trials(probe, tare_at, timeout, echo)
                else:
                    _start_recorded(probe, recorder, timeout)
                while len(logs()) < trials:
                    done, deadline = len(logs()), time.monotonic() + timeout
                    while len(logs()) == done:
                        if time.monotonic() > deadline:
                            raise RuntimeError(f"graph trial {done + 1} did not end within {timeout} s")
                        time.sleep(0.1)
                    for log in logs()[done:]:
                        echo(f"graph trial {log['iteration']}: peak {float(log['peak_force']):.2f} N, final "
                             f"{float(log['final_force']):.3f} N, next B_d {float(log['next_damping']):.1f} N s/m, "
                             f"K_d {float(log['next_stiffness']):.2f} N/m")
                counts = dict(recorder.counts)
    finally:
        probe.close()
    echo(f"bag {bag}: " + ", ".join(f"{t} {n}" for t, n in counts.items()))
    return logs()[:trials]


def bag_trial_on_ft(series: dict, start: float, end: float) -> TrialRun:
    """The trial stamped [start, end) [s] of a wall-time bag's ``series`` (bag_report.BagRun.series), on the F/T
    readings' stamps: x_c, x_d and x_r are interpolated there (through the board, FeedbackFt's reading was latched
    with the encoders, and x_c has its very stamps; the sensor's own interface stamps a reading at its arrival). No
    ground truth on the hardware path: true pose and force are NaN, and B_d, K_d are the impedance topic's z at the
    stamps.
    """
    t_ft, wrench = series[names.FT_WRENCH]
    t_pose = series[names.PLATE_POSE][0]
    keep = (t_ft >= start) & (t_ft < end) & (t_ft >= t_pose[0]) & (t_ft <= t_pose[-1])
    t = t_ft[keep]
    impedance = resample(t, *series[IMPEDANCE_TOPIC])   # rows B_d, K_d, zeta of x..gamma: z at 2 and 8
    n = len(t)
    return TrialRun.of(wrench[keep], resample(t, *series[names.PLATE_POSE]), time=t - start,
                       desired=resample(t, *series[names.POSE_DESIRED]),
                       reference=resample(t, *series[names.POSE_REFERENCE]), true_pose=np.full((n, 6), np.nan),
                       true_force=np.full((n, 3), np.nan), damping=impedance[:, 2], stiffness=impedance[:, 8])


def run_hw_trial(bag: Path, setup: ContactConfig, impedance: ImpedanceParams, echo=print, node_log=lambda line: None,
                 baud: int = 115200, timeout: float = 60.0, ft: str = "udp") -> TrialRun:
    """One trial of ``setup`` (HW_START_DELAY first, learning as set) with ``impedance`` through the hardware path
    (the F/T sensor over ``ft``), recorded in ``bag`` (a new directory), judged from the bag.
    """
    setup = hw_config(setup)
    params = contact_parameters(setup, impedance, IlcParams(), 1)
    probe = Probe({names.POSE_DESIRED: PoseStamped, names.PLATE_POSE: PoseStamped, names.DIAGNOSTICS: DiagnosticArray})
    try:
        with tempfile.TemporaryDirectory() as tmp, _hardware(Path(tmp), setup, params, baud, node_log, ft=ft) as \
                (graph, tare):
            echo(f"launching the hw graph on the emulated robot (hardware in the loop, {baud} baud, the F/T sensor "
                 f"over {ft}) ...")
            with Launcher(graph, echo=node_log), BagRecorder(bag, BAG_TOPICS):
                origin = _tare_before_trials(probe, tare, timeout, echo)
                time.sleep(max(0.0, origin + setup.trial.start(0) + setup.trial.duration + 0.5 - time.time()))
    finally:
        probe.close()
    start = origin + setup.trial.start(0)
    return bag_trial_on_ft(read_bag(bag).series, start, start + setup.trial.duration)
