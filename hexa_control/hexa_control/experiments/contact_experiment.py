"""The paper's contact experiments on the PyBullet plant (Sections IV-V, Table 4, Figs. 22-25), run as the lockstep
sim graph in process (:class:`~.experiments.closed_loop.ClosedLoop`).

The control stack is the sim graph's: the trajectory plays the touch, the hybrid supervisor (hexa_control.hybrid)
turns x_d, FK of the encoders and the F/T reading into x_r, the kinematics' IK gives theta_r and the six motor
controllers run the sim graph's gains (sim_params.yaml). The plant has backlash, friction, gravity and the F/T
sensor's noise on; it is tared at rest at SETTLE s (the paper's "SET ZERO POINT").

A touch trial (Fig. 10): x_d holds home, moves ``depth`` down in one segment (minimum jerk) and dwells one segment;
the supervisor frames it as a learning trial on the step stamps (``trial_start``, ``trial_duration``,
``trial_period``). Repeated, the trajectory goes back home and rests before the next: the robot is not reset
between trials, as the real one is not. The obstacle is ``environment``: its height and stiffness are the
simulator's secret.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_description import load_geometry
from hexa_kinematics import HexaKinematics
from hexa_msgs_py.spec import from_values, to_values
from hexa_sim.environment import Environment
from hexa_sim.plant_params import PlantParams

from ..approach import ApproachParams
from ..force_loop import ForceLoopParams
from ..hybrid import SupervisorParams
from ..ilc import IlcParams, IterationLog
from ..impedance import ImpedanceParams, impedance_defaults
from ..safety import SafetyParams
from .closed_loop import ClosedLoop

__all__ = ["TouchTrial", "RobotVariant", "ContactConfig", "TrialRun", "IlcRun", "SlopeRun", "contact_parameters",
           "run_ilc", "run_slope", "config_parameters", "slope_figures", "slope_config", "trial_run"]

SETTLE = 0.3  # [s] at home before the tare
Z_FORCE = (0.0, 0.0, 1.0, 0.0, 0.0, 0.0)  # the touch and the slope: z force-controlled, the rest position


@dataclass(frozen=True)
class TouchTrial:
    """x_d of a trial, as the trajectory node plays it (point_to_point from home, ``segment`` [s] per move): the
    ``moves`` (offsets [m, rad] from home), then one segment dwelling at the last. A trial runs from ``hold`` [s]
    before the first move to the end of the dwell; the first move starts at ``start_delay`` [s]. Repeated, the path
    goes back home in one segment and rests there one segment: a trial every :attr:`period`. The default is the
    touch of Fig. 10: 14 mm down along -z of {O} in 2 s.
    """

    moves: tuple[tuple[float, ...], ...] = ((0.0, 0.0, -0.014, 0.0, 0.0, 0.0),)
    hold: float = 0.5
    segment: float = 2.0
    start_delay: float = 1.0

    @property
    def duration(self) -> float:
        return self.hold + self.segment * (len(self.moves) + 1)

    @property
    def period(self) -> float:
        """[s] from one trial to the next when repeated: the moves, the dwell, back home, the rest."""
        return self.segment * (len(self.moves) + 3)

    def start(self, k: int) -> float:
        """When trial ``k`` (0-based) starts [s]."""
        return self.start_delay - self.hold + k * self.period

    def waypoints(self, home: np.ndarray, repeat: bool = False) -> np.ndarray:
        """The poses the trajectory goes through (K, 6) [m, rad]: the moves and the dwell (and, repeated, home and
        the rest there).
        """
        home = np.asarray(home, dtype=float)
        points = home + np.asarray(self.moves, dtype=float)
        return np.vstack([points, points[-1:]] + ([home, home] if repeat else []))

    def parameters(self, home: np.ndarray, trials: int) -> dict[str, dict]:
        """The trajectory's, the supervisor's schedule and the plant's tare for ``trials`` trials."""
        repeat = trials > 1
        return {"hexa_trajectory": {"mode": "point_to_point", "segment_time": self.segment, "loop": repeat,
                                    "start_delay": self.start_delay,
                                    "waypoints": self.waypoints(home, repeat).ravel().tolist()},
                "hexa_supervisor": {"trial_start": self.start(0), "trial_duration": self.duration,
                                    "trial_period": self.period if repeat else 0.0},
                "hexa_plant": {"tare_time": SETTLE}}


@dataclass(frozen=True)
class RobotVariant:
    """How the simulated robot departs from hexa_description's, as the plant's parameters of these names say:
    ``motor_spread`` the relative 1-sigma spread of the motors' a and c (Table 1's), the gearboxes'
    ``friction_torque`` [N m] and ``backlash`` [rad] (-1: motors.yaml's), ``ft_noise_scale`` times the F/T data
    sheet's noise, and ``seed`` (of the spread and the noise). The controller is not told: its gains are the
    nominal robot's.
    """

    motor_spread: float = 0.0
    friction_torque: float = -1.0
    backlash: float = -1.0
    ft_noise_scale: float = 1.0
    seed: int = 0

    def __post_init__(self) -> None:
        from_values(PlantParams, self.values())   # the plant's ranges, at construction (ValueError)

    def values(self) -> dict:
        """The plant node's parameters of this variant."""
        return {"motor_spread": float(self.motor_spread), "friction_torque": float(self.friction_torque),
                "backlash": float(self.backlash), "ft_noise_scale": float(self.ft_noise_scale),
                "seed": int(self.seed)}


@dataclass(frozen=True)
class ContactConfig:
    """Everything a contact run needs but the impedance: the trial, the obstacle and the supervisor's settings."""

    trial: TouchTrial = field(default_factory=TouchTrial)
    environment: Environment = field(default_factory=lambda: Environment(kind="flat", height=-0.337))
    # the first trials press hard, as the paper's did (~15 N, more from B_d = K_d = 5): the collision threshold sits
    # at half the HEX-E's 200 N range, not at the supervisor's default
    safety: SafetyParams = field(default_factory=lambda: SafetyParams(collision_force=100.0))
    supervisor: SupervisorParams = field(default_factory=SupervisorParams)
    approach: ApproachParams = field(default_factory=ApproachParams)
    force_loop: ForceLoopParams = field(default_factory=ForceLoopParams)
    robot: RobotVariant = field(default_factory=RobotVariant)


def config_parameters(setup: ContactConfig, impedance: ImpedanceParams, ilc: IlcParams) -> dict[str, dict]:
    """The sim graph's parameters ({node: {name: value}}) of ``setup`` but its trials: the plant's obstacle and robot
    variant, the supervisor's impedance, learning, safety, approach and force loop (the motor path: the PIDs take its
    joint effort).
    """
    plant = PlantParams.environment_values(setup.environment) | setup.robot.values()
    params = {"hexa_plant": plant,
              "hexa_supervisor": (to_values(impedance) | to_values(ilc) | to_values(setup.safety)
                                  | to_values(setup.supervisor) | to_values(setup.approach)
                                  | to_values(setup.force_loop))}
    if setup.force_loop.force_path == "motor":
        params |= {f"motor_{i}_pid": {"effort_input": True} for i in range(1, 7)}
    return params


def contact_parameters(setup: ContactConfig, impedance: ImpedanceParams, ilc: IlcParams,
                       trials: int) -> dict[str, dict]:
    """The sim graph's parameters ({node: {name: value}}) of ``trials`` trials of ``setup``."""
    params = setup.trial.parameters(load_geometry().home_pose, trials)
    for node, values in config_parameters(setup, impedance, ilc).items():
        params[node] = params.get(node, {}) | values
    return params


@dataclass(frozen=True)
class TrialRun:
    """One trial, per control tick: time [s] from its start, x_d, x_c (FK), x_r, the true plate pose (N, 6); the F/T
    force on the plate in {O} and the true contact force (N, 3) [N]; the F/T torque (N, 3) [N m]; B_d and K_d of z.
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

    @classmethod
    def of(cls, wrench: np.ndarray, current: np.ndarray, **fields) -> "TrialRun":
        """A trial from the F/T readings (N, 6) in the sensor frame, rotated into {O} with x_c as the supervisor
        does, and the other ``fields``.
        """
        rot = Rotation.from_euler("ZYX", current[:, 3:]).as_matrix()
        return cls(current=current, force=np.einsum("nij,nj->ni", rot, wrench[:, :3]),
                   torque=np.einsum("nij,nj->ni", rot, wrench[:, 3:]), **fields)


def trial_run(loop: ClosedLoop, start: float, end: float) -> TrialRun:
    """The ticks of ``loop`` stamped in [start, end) [s] as a trial."""
    tr = loop.trace.arrays(start, end)
    return TrialRun.of(tr["wrench"], tr["current"], time=tr["time"] - start, desired=tr["desired"],
                       reference=tr["reference"], true_pose=tr["true_pose"], true_force=tr["true_force"],
                       damping=tr["damping"][:, 2], stiffness=tr["stiffness"][:, 2])


@dataclass(frozen=True)
class IlcRun:
    """The learning: one log per iteration and the traces of the iterations in ``traces`` ({iteration: run})."""

    logs: list[IterationLog]
    traces: dict[int, TrialRun]
    wall_time: float


def z_impedance(kinematics: HexaKinematics, damping: float, stiffness: float, force: float = 0.0) -> ImpedanceParams:
    """The impedance of the touch: z force-controlled with B_d, K_d [SI] toward f_d = ``force`` [N] up on the plate;
    the other axes' defaults.
    """
    return impedance_defaults(kinematics, damping=(1000.0, 1000.0, damping, 1.0, 1.0, 1.0),
                              stiffness=(1000.0, 1000.0, stiffness, 1.0, 1.0, 1.0), selection=Z_FORCE,
                              force_desired=(0.0, 0.0, force, 0.0, 0.0, 0.0))


def run_ilc(initial: float, ilc: IlcParams | None = None, iterations: int = 40, setup: ContactConfig | None = None,
            keep=(1, 10, 20, 40), kinematics: HexaKinematics | None = None, progress=None,
            force_desired: float = 0.0) -> IlcRun:
    """``iterations`` touch trials learning B_d and K_d of z from B_d^1 = K_d^1 = ``initial`` in the paper's units
    (N s/mm, N/mm; x 1000 in SI) toward f_d = ``force_desired`` [N] up on the plate (the paper's: 0).
    ``progress(k)`` is called after each iteration.
    """
    setup = setup or ContactConfig()
    kin = kinematics or HexaKinematics()
    imp = z_impedance(kin, 1000.0 * initial, 1000.0 * initial, force_desired)
    start = time.perf_counter()
    loop = ClosedLoop.of(contact_parameters(setup, imp, ilc or IlcParams(), iterations))
    while len(loop.trials) < iterations:
        done = len(loop.trials)
        loop.step()
        if progress is not None and len(loop.trials) > done:
            progress(len(loop.trials))
    trials = loop.trials[:iterations]
    traces = {k: trial_run(loop, trials[k - 1].start, trials[k - 1].end) for k in keep if k <= iterations}
    return IlcRun(logs=[t.log for t in trials], traces=traces, wall_time=time.perf_counter() - start)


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
                                (0.0, 0.0, -0.014, 0.0, 0.0, 0.0)), segment=2.5)
SLOPE = Environment(kind="slope", height=-0.337, slope=0.1)


def run_slope(damping: float, stiffness: float, force_desired: float = 0.3, setup: ContactConfig | None = None,
              kinematics: HexaKinematics | None = None, force_path: str = "impedance") -> SlopeRun:
    """Fig. 25: touch the slope (z force-controlled with B_d, K_d [SI] toward f_d = ``force_desired`` [N] up on the
    plate), slide 30 mm along +x and back with x, y and the orientation position-controlled; learning off. With
    ``force_path`` 'motor' (and no ``setup``) z is held by the force loop at the motors after a guarded touch (B_d
    and K_d then unused).
    """
    if setup is None and force_path == "motor":
        setup = ContactConfig(trial=SLOPE_TRIAL, environment=SLOPE, approach=ApproachParams(approach="guarded"),
                              force_loop=ForceLoopParams(force_path="motor"))
    setup = slope_config(setup)
    kin = kinematics or HexaKinematics()
    imp = z_impedance(kin, damping, stiffness, force_desired)
    trial = setup.trial
    loop = ClosedLoop.of(contact_parameters(setup, imp, IlcParams(), 1))
    loop.run(trial.start(0) + trial.duration)
    return slope_figures(trial_run(loop, trial.start(0), trial.start(0) + trial.duration), trial)


def slope_config(setup: ContactConfig | None = None) -> ContactConfig:
    """The slope's setup (Fig. 25's trial on SLOPE unless given), learning off."""
    setup = setup or ContactConfig(trial=SLOPE_TRIAL, environment=SLOPE)
    return replace(setup, supervisor=replace(setup.supervisor, learning=False))


def slope_figures(run: TrialRun, trial: TouchTrial) -> SlopeRun:
    """The slope's figures of ``run`` (a trial of ``trial``): sliding is the time after the touch's move and before
    the last segment; the contact share is NaN without the simulator's true contact force.
    """
    sliding = (run.time >= trial.hold + trial.segment) & (run.time <= trial.duration - trial.segment)
    err = run.current[sliding, :2] - run.desired[sliding, :2]
    return SlopeRun(run=run, max_force=float(np.abs(run.force[sliding]).max()),
                    max_torque=float(np.abs(run.torque[sliding]).max()),
                    contact_share=float(np.mean(np.linalg.norm(run.true_force[sliding], axis=1) > 0.0))
                    if np.isfinite(run.true_force).all() else float("nan"),
                    rms_error=np.sqrt(np.mean(err ** 2, axis=0)), touch_force=float(np.abs(run.force[~sliding]).max()))
