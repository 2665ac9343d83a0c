"""System identification of the motors (Sections III.A and IV.A): a sine sweep per motor, then a fit of eq. (24),
theta(s)/V(s) = c / (s^2 + a s + b), to the voltage in and the encoder angle out.

The paper feeds the sweep and fits with MATLAB's System Identification Toolbox. Here:
* :func:`record_sweep` drives one motor of any :class:`MotorIO` (the simulator in-process, or the robot's topics)
  with a logarithmic chirp (scipy.signal.chirp), optionally on a bias (an unloaded motor then turns one way) or
  on a proportional hold that keeps the arm near where it started (an open-loop sweep would walk the arm out of
  its workspace: eq. (24) is nearly an integrator); the other five motors hold their angles. The voltage recorded
  is the total applied, so the hold does not matter to the fit.
* :func:`fit_motor_model` is an output-error fit: the model's response to the recorded voltage, discretised
  exactly for each sample's zero-order hold (scipy.signal.cont2discrete; a given input delay by the modified
  z-transform), is matched to the measured angle by scipy.optimize.least_squares. OUR ADDITION: the gearbox's
  Coulomb friction enters as a voltage f sgn(theta') opposing the motion (smoothed by tanh over
  ``friction_velocity``) and a constant load as a voltage d; without them the fit lumps the friction into the
  damping (on scipy's lsim of eq. (24) with 0.45 V of friction: a 15-25 % high, tests/test_sysid.py).
  ``friction=False`` fits the paper's model alone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numba import njit
from scipy import signal
from scipy.optimize import least_squares

from hexa_description.motors import MotorModel
from hexa_msgs_py.spec import spec

from .pid import Pid, PidParams

__all__ = ["ChirpParams", "Identification", "MotorIO", "Sweep", "chirp_voltage", "fit_motor_model", "record_sweep",
           "sweep_from_log"]


class MotorIO(Protocol):
    """A robot seen as the motor loops see it: ``read()`` waits for the next measurement and gives its time [s]
    and the six encoder angles [rad]; ``apply(voltages)`` commands six voltages [V], held until the next command;
    measurements come every ``period`` [s] (nominally: a real robot's may be late).
    """

    period: float

    def read(self) -> tuple[float, np.ndarray]: ...

    def apply(self, voltage: np.ndarray) -> None: ...


@dataclass(frozen=True)
class ChirpParams:
    """The sine sweep of one motor: a logarithmic chirp of ``amplitude`` [V] from ``f_start`` to ``f_end`` [Hz]
    over ``duration`` [s], added to a hold of ``hold_gain`` [V/rad] towards the start angle; ``settle`` [s] at
    0 V plus the hold before and after.
    """

    amplitude: float = spec(2.0, "chirp amplitude [V]", low=0.1, high=12.0)
    f_start: float = spec(0.5, "start frequency [Hz]", low=0.01, high=100.0)
    f_end: float = spec(8.0, "end frequency [Hz]", low=0.02, high=200.0)
    duration: float = spec(6.0, "sweep duration [s]", low=0.5, high=600.0)
    hold_gain: float = spec(20.0, "proportional hold towards the start angle [V/rad]", low=0.0, high=200.0)
    bias: float = spec(0.0, "constant voltage under the chirp [V]: with bias > amplitude + friction an unloaded motor "
                            "turns one way throughout, so its friction is a constant", low=-12.0, high=12.0)
    settle: float = spec(0.3, "hold before and after the sweep [s]", low=0.0, high=10.0)

    def __post_init__(self) -> None:
        if not self.f_end > self.f_start:
            raise ValueError(f"the sweep must rise: f_start {self.f_start} Hz, f_end {self.f_end} Hz")
        if self.bias != 0.0 and self.hold_gain != 0.0:
            raise ValueError(f"a biased sweep ({self.bias} V) turns the motor continuously (an unloaded motor only): "
                             f"it needs hold_gain = 0, got {self.hold_gain}")


def chirp_voltage(params: ChirpParams, t: np.ndarray) -> np.ndarray:
    """The sweep's voltage [V] at times t [s] from the sweep's start: bias + chirp (0 outside it)."""
    t = np.asarray(t, dtype=float)
    v = params.amplitude * signal.chirp(t, params.f_start, params.duration, params.f_end, method="logarithmic",
                                        phi=-90.0)  # a sine: starts at 0 V
    return np.where((t >= 0.0) & (t <= params.duration), params.bias + v, 0.0)


@dataclass(frozen=True)
class Sweep:
    """What a sweep recorded for ``motor`` (0-based): times (N,) [s], the voltage applied from each sample to the
    next (N,) [V] and the encoder angle at each sample (N,) [rad].
    """

    motor: int
    time: np.ndarray
    voltage: np.ndarray
    angle: np.ndarray


def record_sweep(io: MotorIO, motor: int, params: ChirpParams, hold: PidParams) -> Sweep:
    """Sweep ``motor`` (0-based) while the others hold their start angles with a PID of ``hold`` gains."""
    if not 0 <= motor < 6:
        raise ValueError(f"motor index must be 0..5, got {motor}")
    t0, start = io.read()
    holds = [Pid(hold) for _ in range(6)]
    n = int(round((params.duration + 2 * params.settle) / io.period))
    t, volt, angle = np.empty(n), np.empty(n), np.empty(n)
    last = t0 - io.period
    for k in range(n):
        now, enc = io.read()
        dt = max(now - last, 1e-6)
        v = np.array([holds[i].update(start[i], enc[i], dt) for i in range(6)])
        v[motor] = chirp_voltage(params, now - t0 - params.settle) + params.hold_gain * (start[motor] - enc[motor])
        io.apply(v)
        t[k], volt[k], angle[k], last = now - t0, v[motor], enc[motor], now
    return Sweep(motor=motor, time=t, voltage=volt, angle=angle)


def sweep_from_log(motor: int, state_times: np.ndarray, angles: np.ndarray, command_times: np.ndarray,
                   commands: np.ndarray) -> Sweep:
    """A sweep from any log of one motor: encoder angles (N,) [rad] at ``state_times`` (N,) [s] and the voltage
    commands (M,) [V] at ``command_times`` (M,) [s] (a bag of /joint_states and /motor_<i>/command).

    A loop answers each measurement with a command a moment later, which the motor then holds until the next one:
    the voltage from sample k to k+1 is the last command before sample k+1. Samples before the first command, and
    the last sample, are dropped.
    """
    state_times, angles = np.asarray(state_times, dtype=float), np.asarray(angles, dtype=float)
    command_times, commands = np.asarray(command_times, dtype=float), np.asarray(commands, dtype=float)
    if state_times.shape != angles.shape or command_times.shape != commands.shape or len(commands) == 0:
        raise ValueError(f"need matching state times/angles and at least one command, got {state_times.shape}, "
                         f"{angles.shape}, {command_times.shape}, {commands.shape}")
    if np.any(np.diff(state_times) <= 0) or np.any(np.diff(command_times) < 0):
        raise ValueError("state times must increase and command times must not go back")
    index = np.searchsorted(command_times, state_times[1:], side="left") - 1
    keep = np.flatnonzero(index >= 0)
    return Sweep(motor=motor, time=state_times[keep] - state_times[keep[0]], voltage=commands[index[keep]],
                 angle=angles[keep])


@dataclass(frozen=True)
class Identification:
    """A fit of eq. (24): the model; the constant load [V] and the Coulomb friction [V] (0 when not fitted) as
    voltages at the motor; the input delay [s] assumed from a sample to its command taking effect; the fit [%]
    (100 (1 - |y - y_hat| / |y - mean y|), the System Identification Toolbox's figure); the residual's RMS [rad];
    the simulated response (N,) [rad].
    """

    model: MotorModel
    load: float
    friction: float
    delay: float
    fit_percent: float
    residual_rms: float
    response: np.ndarray


@njit(cache=True)
def _respond(phi: np.ndarray, gamma_new: np.ndarray, gamma_old: np.ndarray, which: np.ndarray, f: float, d: float,
             friction_velocity: float, voltage: np.ndarray) -> np.ndarray:
    out = np.empty(len(voltage))
    x1 = x2 = 0.0
    u_old = 0.0
    for k in range(len(voltage)):
        out[k] = x1
        u = voltage[k] - d - f * math.tanh(x2 / friction_velocity)
        a, g, h = phi[which[k]], gamma_new[which[k]], gamma_old[which[k]]
        x1, x2 = (a[0, 0] * x1 + a[0, 1] * x2 + g[0] * u + h[0] * u_old,
                  a[1, 0] * x1 + a[1, 1] * x2 + g[1] * u + h[1] * u_old)
        u_old = u
    return out


def _holds(time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How long each sample's voltage is held [s] (the step to the next sample; the last repeats the median),
    rounded to 0.1 ms so that few distinct holds need a discretisation: (distinct holds, index of each sample's).
    """
    steps = np.diff(time)
    steps = np.append(steps, np.median(steps))
    return np.unique(np.round(steps, 4), return_inverse=True)


def _zoh(system, dt: float) -> tuple[np.ndarray, np.ndarray]:
    if dt <= 1e-9:
        return np.eye(2), np.zeros(2)
    ad, bd, *_ = signal.cont2discrete(system, dt, method="zoh")
    return ad, bd.ravel()


def _simulate(theta: np.ndarray, holds: tuple[np.ndarray, np.ndarray], voltage: np.ndarray,
              friction_velocity: float) -> np.ndarray:
    """Response [rad] of eq. (24) to ``voltage``, from rest at 0, less a constant load d [V] and a Coulomb voltage
    f sgn(theta') (smoothed by tanh over ``friction_velocity`` [rad/s]). Sample k's voltage takes effect a delay
    tau after the sample and holds until tau after the next (the modified z-transform of a delayed zero-order
    hold), each sample for its own ``holds``; numba, as the fit calls it a few hundred times.
    """
    a, b, c, f, d, tau = theta
    distinct, which = holds
    system = (np.array([[0.0, 1.0], [-b, -a]]), np.array([[0.0], [c]]), np.eye(2), np.zeros((2, 1)))
    phi, new, old = [], [], []
    for h in distinct:
        delay = min(tau, h)
        phi_rest, gamma_rest = _zoh(system, h - delay)  # from tau to the next sample: the new voltage
        phi_delay, gamma_delay = _zoh(system, delay)     # from the sample to tau: still the old one
        phi.append(phi_rest @ phi_delay)
        new.append(gamma_rest)
        old.append(phi_rest @ gamma_delay)
    return _respond(np.array(phi), np.array(new), np.array(old), which, f, d, friction_velocity,
                    np.ascontiguousarray(voltage, dtype=float))


def fit_motor_model(sweep: Sweep, friction: bool = True, input_delay: float = 0.0,
                    friction_velocity: float = 0.02) -> Identification:
    """Fit (a, b, c) of eq. (24) to a sweep and, with ``friction`` (OUR ADDITION), a Coulomb voltage f and a
    constant load d [V] (gravity, the pull of the held arms); ``friction=False`` fits the paper's model alone.
    ``input_delay`` [s] is how long after a sample its command takes effect (transport and computation, MATLAB's
    InputDelay): given, not fitted, because it trades off against a and c (fitted, it wandered by a quarter period
    on exact data). Starts from three guesses (a = 10, 30, 100 /s with c = a: about one rad/s per volt) and keeps
    the best. Raises ValueError for a sweep that cannot be fitted.
    """
    y = sweep.angle - sweep.angle[0]
    if len(y) < 20 or not np.all(np.isfinite(sweep.voltage)) or not np.all(np.isfinite(y)):
        raise ValueError(f"a sweep needs at least 20 finite samples, got {len(y)}")
    if np.any(np.diff(sweep.time) <= 0):
        raise ValueError("sweep times must increase")
    if np.ptp(y) == 0.0:
        raise ValueError("the motor did not move during the sweep: nothing to identify")
    holds = _holds(sweep.time)
    if not 0.0 <= input_delay <= holds[0].min():
        raise ValueError(f"input_delay must be in [0, {holds[0].min()}] s (the shortest hold), got {input_delay}")
    free = [0, 1, 2, 3, 4] if friction else [0, 1, 2]
    lower = np.array([1e-3, 0.0, 1e-3, 0.0, -12.0])[free]
    upper = np.array([1e4, 1e3, 1e4, 12.0, 12.0])[free]

    def full(p) -> np.ndarray:
        theta = np.array([0.0, 0.0, 0.0, 0.0, 0.0, input_delay])
        theta[free] = p
        return theta

    def residual(p) -> np.ndarray:
        return _simulate(full(p), holds, sweep.voltage, friction_velocity) - y

    best = min((least_squares(residual, np.array([a, 0.0, a, 0.3, 0.0])[free], bounds=(lower, upper),
                              x_scale="jac") for a in (10.0, 30.0, 100.0)), key=lambda sol: sol.cost)
    theta = full(best.x)
    response = _simulate(theta, holds, sweep.voltage, friction_velocity)
    err = y - response
    fit = 100.0 * (1.0 - np.linalg.norm(err) / np.linalg.norm(y - y.mean()))
    return Identification(model=MotorModel(a=float(theta[0]), b=float(theta[1]), c=float(theta[2])),
                          load=float(theta[4]), friction=float(theta[3]), delay=float(theta[5]), fit_percent=float(fit),
                          residual_rms=float(np.sqrt(np.mean(err ** 2))), response=response + sweep.angle[0])
