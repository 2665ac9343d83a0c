"""The paper's contact experiments in-process on the PyBullet plant (Sections IV-V, Table 4, Figs. 22-25).

The control stack is the sim graph's, without DDS: every ``period`` the hybrid supervisor (hexa_control.hybrid)
turns x_d, FK of the encoders and the F/T reading into x_r; IK gives theta_r (rate by backward difference, as
the kinematics node); the six motors run :class:`~.position_loop.PositionLoop` in ``continuous`` mode with the
sim graph's gains (sim_params.yaml). The plant has backlash, friction, gravity and the F/T sensor's noise on.

A touch trial (Fig. 10): the plant is reset to home, held 0.3 s, the F/T sensor tared ("SET ZERO POINT"); then
x_d holds home ``hold`` s, moves ``depth`` down in ``descent`` s (minimum jerk) and dwells ``dwell`` s. The
obstacle is ``environment``: its height and stiffness are the simulator's secret.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from hexa_kinematics import HexaKinematics
from hexa_msgs_py.graph import load_graph
from hexa_sim.environment import Environment
from hexa_sim.plant import HexaPlant, PlantConfig

from .hybrid import HybridSupervisor, SupervisorParams
from .ilc import IlcParams, IterationLog
from .impedance import impedance_defaults
from .pid import PidParams
from .position_loop import LoopParams, PositionLoop
from .safety import SafetyParams
from .trajectory import PointToPoint

__all__ = ["TouchTrial", "ContactSetup", "TrialRun", "IlcRun", "SlopeRun", "graph_gains", "run_ilc", "run_slope",
           "run_trial"]

SETTLE = 0.3  # [s] at home before the tare
Z_FORCE = (0.0, 0.0, 1.0, 0.0, 0.0, 0.0)  # the touch and the slope: z force-controlled, the rest position


def graph_gains() -> list[PidParams]:
    """The six motor PIDs' parameters of the sim graph (its sim_params.yaml): the same numbers as the nodes."""
    params = yaml.safe_load(load_graph("sim").params_file.read_text())
    return [PidParams(**params[f"motor_{i}_pid"]["ros__parameters"]) for i in range(1, 7)]


@dataclass(frozen=True)
class TouchTrial:
    """x_d of one trial: ``hold`` [s] at home, then minimum-jerk moves of ``segment`` [s] each through ``moves``
    (offsets [m, rad] from home, one per move), then ``dwell`` [s]. The default is the touch of Fig. 10: 14 mm
    down along -z of {O} in 2 s. The trajectory node's point_to_point mode plays the same path.
    """

    moves: tuple[tuple[float, ...], ...] = ((0.0, 0.0, -0.014, 0.0, 0.0, 0.0),)
    hold: float = 0.5
    segment: float = 2.0
    dwell: float = 2.5

    @property
    def duration(self) -> float:
        return self.hold + self.segment * len(self.moves) + self.dwell

    def waypoints(self, home: np.ndarray) -> np.ndarray:
        """The poses the moves go through (K, 6) [m, rad]."""
        return np.asarray(home, dtype=float) + np.asarray(self.moves, dtype=float)

    def desired(self, home: np.ndarray, t: np.ndarray) -> np.ndarray:
        return PointToPoint(home, self.waypoints(home), self.segment).sample(np.asarray(t) - self.hold)[0]


@dataclass(frozen=True)
class ContactSetup:
    """Everything a contact run needs but the impedance: the trial, the obstacle, the rates and the plant."""

    trial: TouchTrial = field(default_factory=TouchTrial)
    environment: Environment = field(default_factory=lambda: Environment(kind="flat", height=-0.337))
    control_rate_hz: float = 200.0
    # the first trials press hard, as the paper's did (~15 N, more from B_d = K_d = 5): the collision threshold sits
    # at half the HEX-E's 200 N range, not at the supervisor's default
    safety: SafetyParams = field(default_factory=lambda: SafetyParams(collision_force=100.0))
    supervisor: SupervisorParams = field(default_factory=SupervisorParams)
    ft_noise_scale: float = 1.0


@dataclass(frozen=True)
class TrialRun:
    """One trial, per control instant: time [s], x_d, x_c (FK), x_r, the true plate pose (N, 6); the F/T force on
    the plate in {O} and the true contact force (N, 3) [N]; the F/T torque (N, 3) [N m]; B_d and K_d of z.
    """

    time: np.ndarray
    desired: np.ndarray
    current: np.ndarray
    reference: np.ndarray
    true_pose: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    true_force: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray


def run_trial(plant: HexaPlant, supervisor: HybridSupervisor, kinematics: HexaKinematics, setup: ContactSetup,
              desired: np.ndarray, gains: list[PidParams]) -> TrialRun:
    """Reset the plant, tare, and run the supervisor on x_d (N, 6), one row per control period."""
    plant.reset()
    period = 1.0 / setup.control_rate_hz
    substeps = round(period / plant.config.dt)
    loops = [PositionLoop(replace(g, rate_hz=setup.control_rate_hz), LoopParams(mode="continuous")) for g in gains]
    home = np.asarray(plant.geometry.home_pose, dtype=float)
    theta_home = kinematics.inverse(home)
    t_sim = 0.0
    for _ in range(round(SETTLE / period)):
        enc = plant.encoder()
        plant.step([lp.update(t_sim, theta_home[i], enc[i], period, 0.0) for i, lp in enumerate(loops)], substeps)
        t_sim += period
    plant.tare()
    n = len(desired)
    cur, ref, true_pose = (np.empty((n, 6)) for _ in range(3))
    force, torque, true_force = (np.empty((n, 3)) for _ in range(3))
    damping, stiffness = np.empty(n), np.empty(n)
    x_c, theta_prev = home.copy(), theta_home
    supervisor.trial_duration = n * period
    for k in range(n):
        enc = plant.encoder()
        x_c = kinematics.forward(enc, guess=x_c)
        wrench = plant.ft_reading()
        x_r = supervisor.step(desired[k], x_c, wrench, period)
        theta_r = kinematics.inverse(x_r)
        rate = (theta_r - theta_prev) / period
        theta_prev = theta_r
        volt = [lp.update(t_sim, theta_r[i], enc[i], period, rate[i]) for i, lp in enumerate(loops)]
        cur[k], ref[k], true_pose[k] = x_c, x_r, plant.plate_pose()
        rot = Rotation.from_euler("ZYX", x_c[3:]).as_matrix()  # the F/T wrench in {O}, as the supervisor sees it
        force[k], torque[k] = rot @ wrench[:3], rot @ wrench[3:]
        true_force[k] = plant.contact_force()
        damping[k], stiffness[k] = supervisor.admittance.damping[2], supervisor.admittance.stiffness[2]
        plant.step(volt, substeps)
        t_sim += period
    return TrialRun(time=np.arange(n) * period, desired=np.asarray(desired), current=cur, reference=ref,
                    true_pose=true_pose, force=force, torque=torque, true_force=true_force, damping=damping,
                    stiffness=stiffness)


@dataclass(frozen=True)
class IlcRun:
    """The learning: one log per iteration and the traces of the iterations in ``traces`` ({iteration: run})."""

    logs: list[IterationLog]
    traces: dict[int, TrialRun]
    wall_time: float


def _plant_config(setup: ContactSetup) -> PlantConfig:
    return PlantConfig(environment=setup.environment, ft_noise_scale=setup.ft_noise_scale)


def run_ilc(initial: float, ilc: IlcParams | None = None, iterations: int = 40, setup: ContactSetup | None = None,
            keep=(1, 10, 20, 40), kinematics: HexaKinematics | None = None, progress=None) -> IlcRun:
    """``iterations`` touch trials learning B_d and K_d of z from B_d^1 = K_d^1 = ``initial`` in the paper's units
    (N s/mm, N/mm; x 1000 in SI). ``progress(k)`` is called after each iteration.
    """
    setup = setup or ContactSetup()
    kin = kinematics or HexaKinematics()
    gains = graph_gains()
    b0 = 1000.0 * initial
    imp = impedance_defaults(kin, damping=(1000.0, 1000.0, b0, 1.0, 1.0, 1.0),
                             stiffness=(1000.0, 1000.0, b0, 1.0, 1.0, 1.0), selection=Z_FORCE)
    sup = HybridSupervisor(imp, setup.safety, ilc or IlcParams(), lambda pose: kin.inverse(pose, valid_mask=True)[1],
                           setup.supervisor)
    t = np.arange(0.0, setup.trial.duration, 1.0 / setup.control_rate_hz)
    logs, traces = [], {}
    start = time.perf_counter()
    with HexaPlant(_plant_config(setup)) as plant:
        desired = setup.trial.desired(plant.geometry.home_pose, t)
        for k in range(1, iterations + 1):
            run = run_trial(plant, sup, kin, setup, desired, gains)
            logs.append(sup.end_trial())
            if k in keep:
                traces[k] = run
            if progress is not None:
                progress(k)
    return IlcRun(logs=logs, traces=traces, wall_time=time.perf_counter() - start)


@dataclass(frozen=True)
class SlopeRun:
    """The slope run and, while the plate slides (after the touch), the largest F/T force and torque components
    [N, N m], the share of the time in contact (ground truth), and the RMS of x_c - x_d along x and y (the
    unconstrained axes) [m]; ``touch_force`` is the largest force component during the touch before the slide.
    """

    run: TrialRun
    max_force: float
    max_torque: float
    contact_share: float
    rms_error: np.ndarray
    touch_force: float


SLOPE_TRIAL = TouchTrial(moves=((0.0, 0.0, -0.014, 0.0, 0.0, 0.0), (0.03, 0.0, -0.014, 0.0, 0.0, 0.0),
                                (0.0, 0.0, -0.014, 0.0, 0.0, 0.0)), segment=2.5, dwell=1.0)
SLOPE = Environment(kind="slope", height=-0.337, slope=0.1)


def run_slope(damping: float, stiffness: float, force_desired: float = 0.3, setup: ContactSetup | None = None,
              kinematics: HexaKinematics | None = None) -> SlopeRun:
    """Fig. 25: touch the slope (z force-controlled with B_d, K_d [SI] toward f_d = ``force_desired`` [N] up on the
    plate), slide 30 mm along +x and back with x, y and the orientation position-controlled; learning off.
    """
    setup = setup or ContactSetup(trial=SLOPE_TRIAL, environment=SLOPE)
    kin = kinematics or HexaKinematics()
    imp = impedance_defaults(kin, damping=(1000.0, 1000.0, damping, 1.0, 1.0, 1.0),
                             stiffness=(1000.0, 1000.0, stiffness, 1.0, 1.0, 1.0), selection=Z_FORCE,
                             force_desired=(0.0, 0.0, force_desired, 0.0, 0.0, 0.0))
    sup = HybridSupervisor(imp, setup.safety, IlcParams(), lambda pose: kin.inverse(pose, valid_mask=True)[1],
                           replace(setup.supervisor, learning=False))
    trial = setup.trial
    t = np.arange(0.0, trial.duration, 1.0 / setup.control_rate_hz)
    with HexaPlant(_plant_config(setup)) as plant:
        desired = trial.desired(plant.geometry.home_pose, t)
        run = run_trial(plant, sup, kin, setup, desired, graph_gains())
    sliding = (t >= trial.hold + trial.segment) & (t <= trial.duration - trial.dwell)
    err = run.current[sliding, :2] - run.desired[sliding, :2]
    return SlopeRun(run=run, max_force=float(np.abs(run.force[sliding]).max()),
                    max_torque=float(np.abs(run.torque[sliding]).max()),
                    contact_share=float(np.mean(np.linalg.norm(run.true_force[sliding], axis=1) > 0.0)),
                    rms_error=np.sqrt(np.mean(err ** 2, axis=0)), touch_force=float(np.abs(run.force[~sliding]).max()))
