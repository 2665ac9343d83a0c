"""The paper's position-control experiment (Section V.A, Figs. 14 and 16-21, Table 3), in-process on the PyBullet
plant with backlash, gravity and the arms' coupling on.

The six motors run :class:`~.position_loop.PositionLoop` (the code of the motor PID nodes) at the graph's control
rate on the encoders, against joint references that come as the sim graph's do: IK of the helix at the trajectory
rate, with the backward-difference velocity of the kinematics node, extrapolated to each control instant. Errors
are judged as the paper's figures show them, on the motor angles the encoders measure (degrees); the true rotor
and arm angles are kept too.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from hexa_description import load_motors
from hexa_kinematics import HexaKinematics
from hexa_sim.plant import HexaPlant, PlantConfig

from .pid import PidParams
from .position_loop import MODES, LoopParams, PositionLoop, encoder_defaults, extrapolate
from .trajectory import Helix, HelixParams

__all__ = ["ErrorTable", "HelixRun", "PositionExperiment", "error_table", "run_helix"]

PHASES = ("tracking", "driving", "stopped")


@dataclass(frozen=True)
class PositionExperiment:
    """What the helix experiment runs: the helix (larger than the sim graph's demo helix, to use the arms' range
    as the paper's Fig. 14 does), the graph's rates, the plant (disturbances on; F/T noise off: no force here) and
    the time held at home before the helix starts [s] (a stopped settle_stop motor slides under gravity meanwhile:
    the gearbox friction is below an arm's static load).
    """

    helix: HelixParams = field(default_factory=lambda: HelixParams(radius=0.04, rise=0.03, period=8.0, turns=1.0))
    control_rate_hz: float = 200.0
    reference_rate_hz: float = 50.0
    hold: float = 0.5
    plant: PlantConfig = field(default_factory=lambda: PlantConfig(ft_noise_scale=0.0))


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
    """One helix: per control instant (N,) [s] the desired joint angles and the encoder, true rotor and arm angles
    (N, 6) [rad], the voltages [V] and each loop's phase (index into PHASES); ``start``/``end`` bound the helix.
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


def _references(helix: Helix, start: float, rate: float, end: float, kin: HexaKinematics):
    """Reference stamps [s], joint references (M, 6) [rad] and their backward-difference rates, as the trajectory
    and kinematics nodes publish them (at home before ``start``).
    """
    stamps = np.arange(0.0, end, 1.0 / rate)
    poses, _ = helix.sample(stamps - start)
    refs = kin.inverse(poses)
    rates = np.vstack([np.zeros((1, 6)), np.diff(refs, axis=0) * rate])
    return stamps, refs, rates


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
    loop = replace(loop or LoopParams(**encoder_defaults(motors.encoder_resolution)), mode=mode)
    loops = [PositionLoop(g, loop) for g in gains]
    with HexaPlant(exp.plant) as plant:
        substeps = round(1.0 / (exp.control_rate_hz * plant.config.dt))
        period = substeps * plant.config.dt
        helix = Helix(plant.geometry.home_pose, exp.helix)
        end = exp.hold + helix.duration + 0.5
        r_stamps, refs, r_rates = _references(helix, exp.hold, exp.reference_rate_hz, end, kin)
        t = np.arange(0.0, end, period)
        desired = kin.inverse(helix.sample(t - exp.hold)[0])
        n = len(t)
        enc, rotor, arm, volt = (np.empty((n, 6)) for _ in range(4))
        phase = np.empty((n, 6), dtype=np.int8)
        j = 0
        for k in range(n):
            while j + 1 < len(r_stamps) and r_stamps[j + 1] <= t[k] + 1e-9:
                j += 1
            enc[k], rotor[k], arm[k] = plant.encoder(), plant.rotor_angle, plant.arm_angle
            for i, lp in enumerate(loops):
                ref = extrapolate(refs[j, i], r_rates[j, i], r_stamps[j], t[k], gains[i].reference_timeout)
                volt[k, i] = lp.update(t[k], ref, enc[k, i], period, r_rates[j, i])
                phase[k, i] = PHASES.index(lp.phase)
            plant.step(volt[k], substeps)
    return HelixRun(mode=mode, time=t, desired=desired, encoder=enc, rotor=rotor, arm=arm, voltage=volt,
                    phase=phase, start=exp.hold, end=exp.hold + helix.duration,
                    loops=tuple(lp.loops for lp in loops), corrections=tuple(lp.corrections for lp in loops))
