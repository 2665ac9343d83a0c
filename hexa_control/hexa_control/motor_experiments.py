"""Experiments on single motors of the PyBullet plant, in-process (Sections III.A and IV.A): the sine sweeps of
system identification and the step responses that compare tuning rules. Both drive the plant through
:class:`PlantIO`, the :class:`~.sysid.MotorIO` a real robot's bridge also offers.
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from hexa_description.motors import PidGains
from hexa_sim.plant import HexaPlant, PlantConfig

from .pid import PidParams
from .position_loop import LoopParams, PositionLoop
from .sysid import ChirpParams, Identification, Sweep, fit_motor_model, record_sweep

__all__ = ["PlantIO", "StepResponse", "identify", "step_response"]


class PlantIO:
    """The simulator as the motor loops see a robot: voltages held for ``period`` [s], encoder angles [rad]."""

    def __init__(self, plant: HexaPlant, period: float) -> None:
        self.plant = plant
        self.steps = round(period / plant.config.dt)
        if self.steps < 1 or abs(self.steps * plant.config.dt - period) > 1e-9:
            raise ValueError(f"period {period} s must be a multiple of the plant's step {plant.config.dt} s")
        self.period = period

    def read(self) -> tuple[float, np.ndarray]:
        return self.plant.time, self.plant.encoder()

    def apply(self, voltage: np.ndarray) -> None:
        self.plant.step(voltage, self.steps)


def identify(config: PlantConfig, chirp: ChirpParams, hold: PidParams, period: float = 0.005,
             motors=range(6)) -> list[tuple[Sweep, Identification]]:
    """Sweep and fit each of ``motors`` (0-based) in turn on one plant (the others hold with ``hold`` gains)."""
    out = []
    with HexaPlant(config) as plant:
        io = PlantIO(plant, period)
        for i in motors:
            sweep = record_sweep(io, i, chirp, hold)
            out.append((sweep, fit_motor_model(sweep)))
    return out


@dataclass(frozen=True)
class StepResponse:
    """A step of ``step`` [rad] on one motor: times [s] from the step, the encoder angle minus the start [rad],
    overshoot [%], settling time into +-``band`` of the step [s] (inf if never), steady-state error [rad] (mean
    over the last 0.3 s).
    """

    time: np.ndarray
    angle: np.ndarray
    step: float
    overshoot: float
    settling_time: float
    steady_state_error: float
    band: float


def step_response(config: PlantConfig, motor: int, gains: PidGains, step: float = 0.1, seconds: float = 1.5,
                  period: float = 0.005, band: float = 0.05, hold: PidParams | None = None) -> StepResponse:
    """Step ``motor`` (0-based) by ``step`` [rad] from home under a continuous PID of ``gains`` at ``period``; the
    other motors hold with ``hold`` (default: the same gains).
    """
    params = PidParams.from_gains(gains, rate_hz=1.0 / period)
    loops = [PositionLoop(params if hold is None or i == motor else hold, LoopParams()) for i in range(6)]
    with HexaPlant(config) as plant:
        io = PlantIO(plant, period)
        target = plant.home_angles.copy()
        start = io.read()[1][motor]
        target[motor] = start + step
        n = int(round(seconds / period))
        angle = np.empty(n)
        for k in range(n):
            _, enc = io.read()
            angle[k] = enc[motor] - start
            io.apply(np.array([lp.update(k * period, target[i], enc[i], period) for i, lp in enumerate(loops)]))
    t = np.arange(n) * period
    info = control.step_info(angle, t, yfinal=step, SettlingTimeThreshold=band)
    settled = info["SettlingTime"]
    tail = t >= seconds - 0.3
    return StepResponse(time=t, angle=angle, step=step, overshoot=float(info["Overshoot"]),
                        settling_time=float(settled) if np.isfinite(settled) else float("inf"),
                        steady_state_error=float(step - angle[tail].mean()), band=band)
