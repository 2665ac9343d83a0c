"""One motor's control policy: what the motor PID node runs on each measurement, and the in-process runner too.

Around :class:`~.position_loop.PositionLoop` (the PID in its mode), for a measurement of angle theta at time t:

* **hold at start**: until the first reference, the loop holds the first measured angle (``hold_at_start``), as
  a controller holds its position on activation: unpowered, the arms sink, the gearbox friction being below
  their load;
* **rate gate**: at most one new command per 1/rate_hz of measurement time (20 % margin for stamp jitter); in
  between, the last command holds;
* **reference timeout**: when the reference was received more than ``input_timeout`` ago (its publisher died,
  or the network to it did), the loop holds the angle measured at that moment (``hold_on_timeout``), as it holds
  at start: unpowered, the arms would sink. Without it, no command (the plant's or bridge's command timeout then
  applies 0 V). A fresh reference takes over again;
* **extrapolation**: the reference, which may come slower than the measurements, is carried to t with its
  velocity (at most ``input_timeout`` ahead);
* **engagement**: leaving a hold (or a timeout without one) for a fresh reference, the target goes from the held
  (last measured) angle to the reference at ``engage_speed`` (with that speed as its feedforward velocity) until
  it meets it, then follows it. Unpowered before the graph runs, the hw robot's arms sink below home; taken as a
  step at the link's gains, the first reference would swing them at full voltage (docs/graph.md). A reference
  within one period's ramp of the hold is taken at once, so a start at the reference (the sim graph's) computes
  what it would without the ramp;
* dt is the difference of the measurement stamps; a stamp that goes back (a restarted plant, a bag replay)
  starts the loop afresh;
* **following error** (:mod:`.following_error`): the loop's target (after the extrapolation and the engagement, what
  the loop gets) more than ``following_error_limit`` from the measured angle for ``following_error_time``: the
  motor gets 0 V from then on, latched until :meth:`MotorController.reset_fault` or until the motors' power comes
  back after having been off. An encoder that stopped, a reversed motor, a stuck arm, an unstable loop;
* **joint effort** (``effort_input``, the motor force path: hexa_control.force_loop): the torque tau [N m] the
  supervisor asks of this arm is added to the loop's output as R tau / K volts (motors.yaml's DC model at
  standstill), within ``effort_voltage_limit`` and the loop's voltage limit; an effort older than the PID's
  ``input_timeout`` counts as 0 (never a stale push), and none acts but while the loop tracks a fresh reference
  (not holding, timed out, engaging, stopped; not while the output is 0 V: unpowered, tripped).
  While one acts, the PID's integral holds (OUR CHOICE: the force path owns the force axis, whose reference follows
  the encoders with a lag that an integral would turn into a spring against it);
* **motors powered** (:meth:`MotorController.set_powered`, default powered: a graph that does not say): while the
  motors are off (the board disabled, e-stopped, its watchdog tripped) nothing is judged and the command is 0 V;
  when they come back, the loop starts again from the integral it had when they went (frozen meanwhile: nothing
  wound up, and the voltage that held the arm against gravity is there at once; reset, it let the PyBullet robot's
  arms sag after each 5-20 ms watchdog trip until they were caught at up to 9 V) and the target engages from the
  measured angle, as after a reference timeout without hold: the arm sank while unpowered.

Times: ``t`` and the reference stamp are message stamps [s]; ``now`` is the receiving node's clock [s] (wall time,
or simulated time in lockstep, where it equals the tick's stamp).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hexa_description import Motors
from hexa_msgs_py.spec import from_values, spec

from .following_error import FollowingErrorMonitor, FollowingErrorParams
from .pid import PidParams
from .position_loop import LoopParams, PositionLoop, encoder_defaults, extrapolate

__all__ = ["HOLDING", "TIMED_OUT", "UNPOWERED", "MotorSelection", "Reference", "MotorController"]

HOLDING = "holding the start angle (no reference yet)"
TIMED_OUT = "reference timed out: holding the angle it had then"
UNPOWERED = "motors not powered: 0 V, the target engages from the measured angle when they are"


@dataclass(frozen=True)
class MotorSelection:
    motor_index: int = spec(1, "which motor this node controls (1..6)", low=1, high=6, read_only=True)
    hold_at_start: bool = spec(True, "before the first reference, hold the first measured angle", read_only=True)
    hold_on_timeout: bool = spec(True, "when the reference times out, hold the angle measured then (false: stop "
                                       "commanding; the plant's or bridge's command timeout then gives 0 V)",
                                 read_only=True)
    publish_state: bool = spec(False, "publish ~/state after each command (stamp of the measurement used, "
                                      "position = reference [rad], velocity = its rate, effort = command [V])",
                               read_only=True)
    estop_service: str = spec("", "on a following-error trip, call this std_srvs/Trigger service once (the bridge's "
                                  "~/estop in the hw graph); empty: none", read_only=True)
    effort_input: bool = spec(False, "add the supervisor's joint effort (/joint_effort, N m) to the output as "
                                     "R tau / K volts (the motor force path); lockstep: wait for it each tick",
                              read_only=True)
    effort_voltage_limit: float = spec(3.0, "the joint effort's voltage at most [V]", low=0.0, high=24.0,
                                       read_only=True)


@dataclass(frozen=True)
class Reference:
    """theta_r [rad], theta_r' [rad/s], its stamp [s] and when it was received [s, node clock]."""

    position: float
    velocity: float
    stamp: float
    received: float


class MotorController:
    """``set_reference`` on each reference, ``step`` on each measurement; ``status`` says what it does."""

    def __init__(self, pid: PidParams, loop: LoopParams, hold_at_start: bool = True,
                 hold_on_timeout: bool = True, following: FollowingErrorParams | None = None,
                 volts_per_torque: float = 0.0, effort_voltage_limit: float = 0.0) -> None:
        self.loop = PositionLoop(pid, loop)
        self.volts_per_torque, self.effort_voltage_limit = volts_per_torque, effort_voltage_limit
        self.effort: tuple[float, float] | None = None   # the joint effort [N m] and when it was received [s]
        self.effort_voltage = 0.0   # what the effort added to the last command [V]
        self.following = FollowingErrorMonitor(following or FollowingErrorParams())
        self.hold_at_start, self.hold_on_timeout = hold_at_start, hold_on_timeout
        self.powered = True
        self.reference: Reference | None = None
        self.command = 0.0                        # the last command [V]
        self.commanded_at: float | None = None    # when it was computed [s, node clock]
        self.status = "waiting for a reference"
        self._start_angle: float | None = None
        self._held: float | None = None           # the angle held since the reference timed out [rad]
        self._engaging: float | None = None       # the ramp's angle, from the last hold to the reference [rad]
        self._engage_from_measurement = False     # not driving the arm since (timeout, power off, trip): ramp from it
        self._last_time: float | None = None      # stamp of the last measurement used [s]
        self._resume_integral: float | None = None   # the integral [V] when the power went, to resume from

    @staticmethod
    def pid_defaults(motors: Motors, index: int) -> dict:
        """The PID's defaults for motor ``index`` (1-based): Table 2's gains, kff = a/c of Table 1, the supply's
        voltage limit.
        """
        motor = motors.motors[index - 1]
        return {"kp": motor.pid.kp, "ki": motor.pid.ki, "kd": motor.pid.kd, "kff": motor.model.a / motor.model.c,
                "voltage_limit": motors.rated.voltage}

    @staticmethod
    def loop_defaults(motors: Motors) -> dict:
        """The settle thresholds' defaults: half an encoder count."""
        return encoder_defaults(motors.encoder_resolution)

    @classmethod
    def from_values(cls, values: dict, motors: Motors) -> "MotorController":
        """The controller a motor PID node builds from its parameter ``values`` (a graph's params file entry)."""
        selection = from_values(MotorSelection, values)
        return cls(from_values(PidParams, values, cls.pid_defaults(motors, selection.motor_index)),
                   from_values(LoopParams, values, cls.loop_defaults(motors)), selection.hold_at_start,
                   selection.hold_on_timeout, from_values(FollowingErrorParams, values),
                   *cls.effort_gain(motors, selection))

    @staticmethod
    def effort_gain(motors: Motors, selection: MotorSelection) -> tuple[float, float]:
        """(volts per N m of joint effort, their limit [V]) of the selected motor: R / K of its DC model, 0 without
        ``effort_input``.
        """
        dc = motors.dc_constants()[selection.motor_index - 1]
        return (dc.resistance / dc.torque_constant if selection.effort_input else 0.0,
                selection.effort_voltage_limit)

    def set_effort(self, torque: float, now: float) -> None:
        """The joint effort tau [N m] (finite) received at ``now`` [s, node clock]."""
        if not math.isfinite(torque):
            raise ValueError(f"the joint effort must be finite, got {torque}")
        self.effort = (torque, now)

    def set_reference(self, position: float, velocity: float, stamp: float, now: float) -> None:
        self.reference = Reference(position, velocity, stamp, now)

    def set_powered(self, powered: bool) -> None:
        """Whether the motors apply the commands (the board enabled); coming back after having been off releases a
        following-error trip.
        """
        if not powered and self.powered:
            # the integral held the arm (against gravity): the loop resumes from it, frozen while unpowered; not the
            # one a tripped loop left behind, which its fault wound up
            self._resume_integral = self.loop.pid.integral if self.following.tripped is None else None
            self._disengage()
        elif powered and not self.powered:
            self.following.release()
        self.powered = powered

    def reset_fault(self) -> bool:
        """Release a following-error trip (the target then engages from the measured angle); True if one held."""
        return self.following.release()

    def step(self, t: float, measurement: float, now: float) -> float | None:
        """The voltage [V] to command for the measured angle [rad] stamped ``t``, or None: do not command (no
        reference yet and no hold at start, or the reference timed out and no hold on timeout). 0 V while the motors
        are not powered or a following-error trip holds.
        """
        if self.following.tripped is not None or not self.powered:
            return self._off(now)
        reference = self.reference
        if reference is None:
            if not self.hold_at_start:
                return None
            if self._start_angle is None:
                self._start_angle = measurement
            reference = Reference(self._start_angle, 0.0, t, now)
        params = self.loop.pid.params
        prev = self._last_time
        if prev is not None and t <= prev:
            prev = None
        if prev is not None and t - prev < 0.8 / params.rate_hz:
            return self.command
        timed_out = now - reference.received > params.input_timeout
        if timed_out and not self.hold_on_timeout:
            self.status = "reference timed out: not commanding"
            self._disengage()
            return None
        if timed_out:
            if self._held is None:
                self._held = measurement
            reference = Reference(self._held, 0.0, t, now)
        else:
            self._held = None
        self._last_time = t
        if prev is None:
            self.loop.reset()
            if self._resume_integral is not None:   # back from a power loss: what held the arm before it
                self.loop.pid.reset_integral(self._resume_integral)
                self._resume_integral = None
            dt = 1.0 / params.rate_hz
        else:
            dt = t - prev
        target = extrapolate(reference.position, reference.velocity, reference.stamp, t, params.input_timeout)
        velocity = reference.velocity
        if timed_out or self.reference is None:
            self._engaging = target   # holding: a fresh reference is met from here
        else:
            if self._engage_from_measurement:
                self._engaging, self._engage_from_measurement = measurement, False
            self._engaging, target, velocity = self._engage(target, velocity, dt, params.engage_speed)
        if self.following.update(t, target, measurement) is not None:
            return self._off(now)
        effort = 0.0
        tracking = not timed_out and self.reference is not None and self._engaging is None
        if tracking and self.effort is not None and now - self.effort[1] <= params.input_timeout:
            lim = self.effort_voltage_limit
            effort = min(max(self.volts_per_torque * self.effort[0], -lim), lim)
        # while an effort acts the integral holds: on the force axis the reference follows the encoders with a lag,
        # and an integral of that lag would build a spring against the force path
        command = self.loop.update(t, target, measurement, dt, velocity, integrate=effort == 0.0)
        if self.loop.phase == "stopped":   # a settled loop (settle_stop, double_loop) gives 0 V: no push either
            effort = 0.0
        vmax = params.voltage_limit
        self.command = min(max(command + effort, -vmax), vmax)
        self.effort_voltage = self.command - command
        self.status = TIMED_OUT if timed_out else "tracking" if self.reference is not None else HOLDING
        self.commanded_at = now
        return self.command

    def _off(self, now: float) -> float:
        """0 V: the motors are off or a trip holds; the loop starts afresh when it runs again."""
        trip = self.following.tripped
        self.status = UNPOWERED if trip is None else trip.describe(self.following.params.following_error_limit)
        self._disengage()
        self.command, self.commanded_at, self.effort_voltage = 0.0, now, 0.0
        return 0.0

    def _disengage(self) -> None:
        """Not driving the arm (no command, 0 V, or no power): it moves meanwhile, so the next command starts the
        loop afresh and its target engages from the angle measured then (a hold takes its angle afresh).
        """
        self._last_time = None
        self._start_angle = self._held = None
        self._engage_from_measurement = True
        self.following.reset()

    def _engage(self, target: float, velocity: float, dt: float, speed: float) -> tuple[float | None, float, float]:
        """(the ramp's next angle or None once it met the reference, the loop's target, its velocity): the ramp
        moves ``speed * dt`` [rad] toward ``target``; within that of it, or at speed 0, it is done.
        """
        if self._engaging is None:
            return None, target, velocity
        gap = target - self._engaging
        if abs(gap) <= speed * dt or speed == 0.0:
            return None, target, velocity
        ramp = self._engaging + math.copysign(speed * dt, gap)
        return ramp, ramp, math.copysign(speed, gap)

    def silent_for(self, now: float) -> float:
        """Seconds since the last command was computed (inf before the first)."""
        return float("inf") if self.commanded_at is None else now - self.commanded_at
