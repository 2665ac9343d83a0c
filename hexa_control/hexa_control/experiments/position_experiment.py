"""The paper's position-control experiment (Section V.A, Figs. 14 and 16-21, Table 3) on the PyBullet plant with
backlash, gravity and the arms' coupling on.

It runs the lockstep sim graph in process (:class:`~.experiments.closed_loop.ClosedLoop`): the trajectory's helix,
the supervisor (no force axis: x_r = x_d within its speed limits), the kinematics' IK and the six motor controllers
in one PID mode, every tick. Errors are judged as the paper's figures show them, on the motor angles the encoders
measure (degrees), against IK of x_d; the true rotor and arm angles are kept too.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from hexa_description import load_motors
from hexa_kinematics import HexaKinematics
from hexa_msgs_py.spec import to_values

from ..pid import PidParams
from ..position_loop import MODES, LoopParams, encoder_defaults
from ..trajectory import Helix, HelixParams
from .closed_loop import ClosedLoop

__all__ = ["ErrorTable", "HelixRun", "PositionExperiment", "error_table", "helix_parameters", "run_helix"]


@dataclass(frozen=True)
class PositionExperiment:
    """What the helix experiment runs: the helix (larger than the sim graph's demo helix, to use the arms' range
    as the paper's Fig. 14 does), the time held at home before it starts [s] (a stopped settle_stop motor slides
    under gravity meanwhile: the gearbox friction is below an arm's static load) and the plant node's parameters
    (disturbances on; F/T noise off: no force here). The rates are the sim graph's: 200 Hz control, 1 kHz physics.
    """

    helix: HelixParams = field(default_factory=lambda: HelixParams(radius=0.04, rise=0.03, period=8.0, turns=1.0))
    hold: float = 0.5
    plant: dict = field(default_factory=lambda: {"ft_noise_scale": 0.0})

@dataclass(frozen=True)
class ErrorTable:
    """Table 3's figures per motor: MSE [deg^2], MAE [deg], NRMSE = RMSE / (max - min of the desired angle); and
    the median absolute error [deg], which a few bad moments do not move (the graph's comparison uses it).
    """

    mse: np.ndarray
    mae: np.ndarray
    nrmse: np.ndarray
    median: np.ndarray


def error_table(desired: np.ndarray, actual: np.ndarray) -> ErrorTable:
    """Table 3 of joint angles (N, 6) [rad]: desired vs actual."""
    err = np.degrees(np.asarray(actual) - np.asarray(desired))
    span = np.degrees(np.ptp(desired, axis=0))
    mse = np.mean(err ** 2, axis=0)
    return ErrorTable(mse=mse, mae=np.mean(np.abs(err), axis=0), nrmse=np.sqrt(mse) / span,
                      median=np.median(np.abs(err), axis=0))


@dataclass(frozen=True)
class HelixRun:
    """One helix: per control tick (N,) [s] the desired joint angles (IK of x_d) and the encoder, true rotor and arm
    angles (N, 6) [rad], the commands [V] and each loop's phase (index into position_loop.PHASES); ``start``/``end``
    bound the helix.
    A run through the node graph has only what crosses DDS (rotor, arm, voltage, phase None).
    """

    mode: str
    time: np.ndarray
    desired: np.ndarray
    encoder: np.ndarray
    rotor: np.ndarray | None
    arm: np.ndarray | None
    voltage: np.ndarray | None
    phase: np.ndarray | None
    start: float
    end: float
    loops: tuple[int, ...]
    corrections: tuple[int, ...]

    def table(self, signal: str = "encoder") -> ErrorTable:
        """Table 3 over the helix of ``signal``: 'encoder', 'rotor' or 'arm'."""
        on = (self.time >= self.start) & (self.time <= self.end)
        return error_table(self.desired[on], getattr(self, signal)[on])


def helix_parameters(mode: str, gains: list[PidParams], loop: LoopParams,
                     experiment: PositionExperiment) -> dict[str, dict]:
    """The sim graph's parameters ({node: {name: value}}) of the helix with all six motors in ``mode``."""
    exp = experiment
    params = {"hexa_plant": dict(exp.plant),
              "hexa_trajectory": {"mode": "helix", "start_delay": exp.hold, **to_values(exp.helix)}}
    for i, gain in enumerate(gains):
        params[f"motor_{i + 1}_pid"] = to_values(gain) | to_values(replace(loop, mode=mode))
    return params


def run_helix(mode: str, gains: list[PidParams] | None = None, loop: LoopParams | None = None,
              experiment: PositionExperiment | None = None, kinematics: HexaKinematics | None = None) -> HelixRun:
    """Track the helix with all six motors in ``mode`` (one of MODES); ``gains`` per motor (default: Table 2 with
    kff = a/c), ``loop`` the thresholds (default: half an encoder count; its mode is replaced by ``mode``).
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {list(MODES)}, got {mode!r}")
    exp = experiment or PositionExperiment()
    kin = kinematics or HexaKinematics()
    motors = load_motors()
    if gains is None:
        gains = [PidParams.from_gains(m.pid, kff=m.model.a / m.model.c) for m in motors.motors]
    loop = loop or LoopParams(**encoder_defaults(motors.encoder_resolution))
    closed = ClosedLoop.of(helix_parameters(mode, gains, loop, exp))
    duration = Helix(np.zeros(6), exp.helix).duration
    tr = closed.run(exp.hold + duration + 0.5).arrays()
    return HelixRun(mode=mode, time=tr["time"], desired=kin.inverse(tr["desired"]), encoder=tr["position"],
                    rotor=tr["rotor"], arm=tr["arm"], voltage=tr["command"], phase=tr["phase"], start=exp.hold,
                    end=exp.hold + duration, loops=tuple(c.loop.loops for c in closed.motors),
                    corrections=tuple(c.loop.corrections for c in closed.motors))
