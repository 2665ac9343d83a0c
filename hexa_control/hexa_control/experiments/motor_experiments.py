"""Experiments on single motors of the PyBullet plant, in-process (Sections III.A-B and IV.A): the sine sweeps of
system identification, the step responses that compare tuning rules and the drift of a motor the normal PID
stopped. Both drive the plant through
:class:`PlantIO`, the :class:`~.sysid.MotorIO` a real robot's bridge also offers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from hexa_description.motors import PidGains
from hexa_kinematics import HexaKinematics
from hexa_sim.plant import HexaPlant, PlantConfig

from ..motor_controller import MotorController
from ..pid import PidParams
from ..position_loop import LoopParams, PositionLoop
from ..sysid import ChirpParams, Identification, Sweep, fit_motor_model, record_sweep

__all__ = ["DriftTrace", "PlantIO", "StepResponse", "identify", "settle_stop_drift", "step_response"]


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
    """Step ``motor`` (0-based) by ``step`` [rad] from home under a continuous PID of ``gains`` at ``period`` (the
    motor PID node's controller, on a constant reference); the other motors hold with ``hold`` (default: the same
    gains).
    """
    params = PidParams.from_gains(gains, rate_hz=1.0 / period)
    controllers = [MotorController(params if hold is None or i == motor else hold, LoopParams()) for i in range(6)]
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
            t = k * period
            for ctrl, angle_r in zip(controllers, target, strict=True):   # a reference each period, as the node's
                ctrl.set_reference(float(angle_r), 0.0, t, t)
            io.apply(np.array([ctrl.step(t, float(enc[i]), t) for i, ctrl in enumerate(controllers)]))
    t = np.arange(n) * period
    info = control.step_info(angle, t, yfinal=step, SettlingTimeThreshold=band)
    settled = info["SettlingTime"]
    tail = t >= seconds - 0.3
    return StepResponse(time=t, angle=angle, step=step, overshoot=float(info["Overshoot"]),
                        settling_time=float(settled) if np.isfinite(settled) else float("inf"),
                        steady_state_error=float(step - angle[tail].mean()), band=band)


@dataclass(frozen=True)
class DriftTrace:
    time: np.ndarray        # [s]
    error: np.ndarray       # motor 3's true angle minus its target [rad]
    stop_time: float        # when the settle loop stopped driving [s]
    resolution: float       # one encoder count [rad]

    @property
    def max_drift_counts(self) -> float:
        """Largest motion after the stop, |theta(t) - theta(stop)|, in encoder counts (the settle loop stops
        within a count of its target; that residual is not drift).
        """
        after = self.time >= self.stop_time
        if not after.any():
            return 0.0
        moved = self.error[after] - self.error[after][0]
        return float(np.abs(moved).max() / self.resolution)


def settle_stop_drift(config: PlantConfig, seconds: float = 3.0, kinematics: HexaKinematics | None = None
                      ) -> DriftTrace:
    """The paper's normal PID on motor 3 (Section III.B): :class:`~.position_loop.PositionLoop` in mode settle_stop
    (kp 20 V/rad, ki 100 V/(rad s), kd 0.5 V s/rad, not Table 2's: those stick in the gearbox friction a few counts
    short) drives it to its home angle until within one encoder count for 50 ms, then stops (0 V). The other five
    hold their arms (PD with velocity feedforward) while the plate sways 20 mm in x (period 4 s), so the arms'
    coupling, gravity and backlash act on the stopped motor.
    """
    kin = kinematics or HexaKinematics()
    with HexaPlant(config) as p:
        dt, res, target = p.config.dt, p.encoder_resolution, p.home_angles[2]
        loop = PositionLoop(PidParams(kp=20.0, ki=100.0, kd=0.5, rate_hz=1.0 / dt),
                            LoopParams(mode="settle_stop", tolerance=1.01 * res, settle_time=0.05))
        t = np.arange(0.0, seconds, dt)
        poses = np.tile(np.asarray(p.geometry.home_pose, dtype=float), (len(t), 1))
        poses[:, 0] = 0.02 * np.sin(2 * math.pi * t / 4.0)
        refs = kin.inverse(poses)
        refs[:, 2] = target
        rates = np.gradient(refs, dt, axis=0)
        stop_time, error = math.inf, np.empty(len(t))
        for k in range(len(t)):
            enc = p.encoder()
            v = 14.5 * (refs[k] - enc) + 0.5 * (rates[k] - p.rotor_velocity) + 0.93 * rates[k]
            v[2] = loop.update(t[k], target, enc[2], dt)
            if stop_time == math.inf and loop.phase == "stopped":
                stop_time = t[k]
            p.step(v)
            error[k] = p.rotor_angle[2] - target
        return DriftTrace(time=t, error=error, stop_time=stop_time, resolution=res)
