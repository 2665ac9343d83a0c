"""Per-motor PID position loop (Section III.A, Fig. 6), in the form a controls engineer expects.

u = kp e + I + kd (theta_r_dot - theta_dot_f) + kff theta_r_dot, with e = theta_r - theta [rad], u the
armature voltage [V]:
* the derivative term uses the reference's own velocity theta_r_dot (given, never differentiated: no
  derivative kick on reference steps) and the measured velocity through a first-order low-pass of cut-off
  ``derivative_cutoff_hz``; with theta_r_dot = 0 it is the usual derivative on the measurement. (A pure
  derivative on the measurement would brake every move by kd theta_dot, a lag of kd theta_dot / kp.);
* the output is clamped to +- ``voltage_limit``; anti-windup by conditional integration (the integral does not
  grow while the output saturates in the direction of the error) and an integral clamp;
* optional velocity feedforward ``kff`` [V s/rad]: for the model of eq. (24) the steady speed is c/a V, so
  kff = a/c cancels the lag that a type-1 loop has on a ramp;
* gain changes are bumpless: the integral is re-seeded so the output is continuous at the change.

The paper's "normal" (settle-and-stop) and double-loop modes are built on this in :mod:`.position_loop`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hexa_msgs_py.spec import spec

__all__ = ["PidParams", "Pid"]


@dataclass(frozen=True)
class PidParams:
    """Parameters of one motor's PID. Gains default to 0: nodes take Table 2 from motors.yaml."""

    kp: float = spec(0.0, "proportional gain [V/rad]", low=0.0, high=1000.0)
    ki: float = spec(0.0, "integral gain [V/(rad s)]", low=0.0, high=1000.0)
    kd: float = spec(0.0, "derivative gain [V s/rad], on the filtered measurement", low=0.0, high=50.0)
    kff: float = spec(0.0, "velocity feedforward [V s/rad] on the reference velocity", low=0.0, high=10.0)
    voltage_limit: float = spec(12.0, "output clamp [V] (the plant also clamps at the supply voltage)",
                                low=0.0, high=24.0)
    integral_limit: float = spec(6.0, "clamp of the integral term [V]", low=0.0, high=24.0)
    derivative_cutoff_hz: float = spec(10.0, "cut-off of the measured velocity's low-pass [Hz]", low=0.1,
                                       high=1000.0)
    rate_hz: float = spec(200.0, "control rate [Hz]: at most one command per 1/rate_hz of measurement time",
                          low=1.0, high=2000.0)
    input_timeout: float = spec(0.5, "hold the angle measured when the reference is older than this [s]",
                                    low=0.001, high=60.0)
    engage_speed: float = spec(0.5, "leaving a hold (at start, or after a reference timeout), the target goes from "
                                    "the held angle to the reference at most this fast [rad/s]: an arm that sank "
                                    "unpowered meets its first reference by a ramp, not a step; 0: at once",
                               low=0.0, high=100.0)

    def __post_init__(self) -> None:
        if self.voltage_limit <= 0.0:
            raise ValueError(f"voltage_limit must be > 0 V, got {self.voltage_limit}")

    @classmethod
    def from_gains(cls, gains, **overrides) -> "PidParams":
        """Parameters with kp, ki, kd of ``gains`` (a hexa_description PidGains: Table 2's, or tuned) and the rest
        from ``overrides`` or the defaults.
        """
        return cls(kp=gains.kp, ki=gains.ki, kd=gains.kd, **overrides)


class Pid:
    """State of one PID loop. ``update`` is called once per control period with the measured angle."""

    def __init__(self, params: PidParams) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0       # [V]
        self._dmeas = 0.0         # filtered d(theta)/dt [rad/s]
        self._prev_meas: float | None = None
        self._last: tuple[float, float, float] | None = None  # (error, reference velocity, unclamped output)

    def update(self, reference: float, measurement: float, dt: float, reference_velocity: float = 0.0,
               integrate: bool = True) -> float:
        """Armature voltage [V] for a reference and a measured angle [rad], dt [s] since the last update;
        ``integrate`` False holds the integral (a force path owns an axis of this motor's load).
        """
        if not (math.isfinite(reference) and math.isfinite(measurement) and math.isfinite(reference_velocity)):
            raise ValueError(f"PID inputs must be finite: reference {reference}, measurement {measurement}, "
                             f"reference velocity {reference_velocity}")
        if not dt > 0.0:
            raise ValueError(f"require dt > 0 s, got {dt}")
        p = self.params
        self._filter(measurement, dt)
        error = reference - measurement
        raw = p.kp * error + self.integral + p.kd * (reference_velocity - self._dmeas) + p.kff * reference_velocity
        out = min(max(raw, -p.voltage_limit), p.voltage_limit)
        saturated_with_error = (raw > p.voltage_limit and error > 0) or (raw < -p.voltage_limit and error < 0)
        if integrate and not saturated_with_error:
            self.integral = min(max(self.integral + p.ki * error * dt, -p.integral_limit), p.integral_limit)
        self._last = (error, reference_velocity, raw)
        return out

    def _filter(self, measurement: float, dt: float) -> None:
        if self._prev_meas is not None:
            tau = 1.0 / (2.0 * math.pi * self.params.derivative_cutoff_hz)
            self._dmeas += dt / (dt + tau) * ((measurement - self._prev_meas) / dt - self._dmeas)
        self._prev_meas = measurement

    def observe(self, measurement: float, dt: float) -> None:
        """Track the measured velocity [rad/s] without commanding (a loop that is stopped keeps its derivative
        filter current, so it restarts without a derivative transient).
        """
        if not (math.isfinite(measurement) and dt > 0.0):
            raise ValueError(f"need a finite measurement and dt > 0 s, got {measurement}, {dt}")
        self._filter(measurement, dt)

    def reset_integral(self, value: float = 0.0) -> None:
        """Set the integral [V] (clamped), forgetting the last output (no bumpless re-seed from it)."""
        self.integral = min(max(value, -self.params.integral_limit), self.params.integral_limit)
        self._last = None

    def set_params(self, params: PidParams) -> None:
        """Change parameters without a bump: the integral is re-seeded so the last output is unchanged."""
        if self._last is not None:
            error, ref_vel, raw = self._last
            seeded = raw - params.kp * error - params.kd * (ref_vel - self._dmeas) - params.kff * ref_vel
            self.integral = min(max(seeded, -params.integral_limit), params.integral_limit)
        self.params = params
