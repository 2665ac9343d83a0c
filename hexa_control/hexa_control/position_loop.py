"""One motor's position loop in three modes (the paper's two and a continuous baseline), around :class:`~.pid.Pid`.

* ``continuous``: the engineer's baseline. The PID is always on (anti-windup, derivative filter, output clamp and
  velocity feedforward are the PID's own).
* ``settle_stop``: the paper's "normal PID" (Section III.B). A loop runs until the motor is within ``tolerance`` of
  its reference for ``settle_time``; then it stops driving (0 V, the driver's brake: the armature is shorted, so
  only back-EMF and the gearbox friction hold the arm) and latches the target it reached. The next loop starts
  when a new target comes: a reference more than ``tolerance`` from the latched one. Whatever moves the stopped
  motor meanwhile (the other arms' coupling, gravity, backlash) is not corrected.
* ``double_loop``: Fig. 7. As ``settle_stop``, but ``recheck_delay`` after a loop stops the angle is measured
  again, and if it is more than ``recheck_threshold`` from the latched target a second loop runs to bring it back;
  then again after each further delay (the paper's "adjustment process is carried out continuously").

OUR CHOICES where the paper is silent: the reached-test (tolerance held for ``settle_time``), the new-target test
(the reference moved beyond the tolerance), 0 V while stopped, and what a new loop starts from: by default
(``resume_integral``) the integral the last loop ended with, which holds the arm's static load (gravity, friction),
so a loop does not start by sliding back until its integral rebuilt; the derivative filter runs on while stopped. With
``resume_integral`` false each loop starts from 0 (on the helix the double loop then tracks worse: docs/control.md,
PID modes). A loop tracks the moving reference with its velocity feedforward, the same PID as ``continuous``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hexa_msgs_py.spec import spec

from .pid import Pid, PidParams

__all__ = ["MODES", "PHASES", "LoopParams", "LoopState", "PositionLoop", "encoder_defaults", "extrapolate"]

MODES = ("continuous", "settle_stop", "double_loop")
PHASES = ("tracking", "driving", "stopped")   # PositionLoop.phase


@dataclass(frozen=True)
class LoopParams:
    """The mode of a motor's position loop and its settle/recheck thresholds (angles in rad at the output)."""

    mode: str = spec("continuous", "continuous | settle_stop (the paper's normal PID) | double_loop (Fig. 7)",
                     choices=MODES)
    tolerance: float = spec(0.0032, "settle_stop/double_loop: a loop has reached its target within this [rad] "
                                    "(default half an encoder count: the count nearest the target)",
                            low=0.0, high=0.5)
    settle_time: float = spec(0.02, "... held for this long [s]", low=0.0, high=10.0)
    recheck_delay: float = spec(0.02, "double_loop: wait this long after a loop stops, then measure again [s]",
                                low=0.001, high=60.0)
    recheck_threshold: float = spec(0.0032, "double_loop: run a second loop when the error then exceeds this "
                                            "[rad]", low=0.0, high=0.5)
    resume_integral: bool = spec(True, "settle_stop/double_loop: a new loop starts from the integral the last one "
                                       "ended with (the arm's static load), not from 0")


@dataclass(frozen=True)
class LoopState:
    """What a position loop is doing: ``phase`` is 'tracking' (continuous), 'driving' or 'stopped'; ``loop`` is
    1 for the first loop towards a target and 2 for the double loop's corrections; ``loops`` counts the loops run
    and ``corrections`` the second loops.
    """

    mode: str
    phase: str
    loop: int
    target: float | None  # the latched target while stopped [rad]
    loops: int
    corrections: int

    @property
    def settled(self) -> bool:
        return self.phase == "stopped"


def encoder_defaults(resolution: float) -> dict[str, float]:
    """The settle thresholds for an encoder of ``resolution`` [rad]: half a count (reached = the count nearest the
    target), as nodes and experiments take them from motors.yaml.
    """
    return {"tolerance": resolution / 2, "recheck_threshold": resolution / 2}


def extrapolate(reference: float, velocity: float, stamp: float, t: float, limit: float) -> float:
    """The reference [rad] given at ``stamp`` [s] with its velocity [rad/s], carried to time ``t`` (at most
    ``limit`` s ahead; never back): references come at the trajectory's rate, slower than the loop's.
    """
    return reference + velocity * min(max(t - stamp, 0.0), limit)


class PositionLoop:
    """A motor's loop: ``update(t, reference, measurement, dt, reference_velocity)`` returns the voltage [V]."""

    def __init__(self, pid: PidParams, loop: LoopParams) -> None:
        self.pid = Pid(pid)
        self.params = loop
        self.loops = 0
        self.corrections = 0
        self.reset()

    def reset(self) -> None:
        """Forget the target: the next update starts a first loop (or tracking)."""
        self.pid.reset()
        self._phase = "tracking" if self.params.mode == "continuous" else "driving"
        self._loop = 1
        self._target: float | None = None
        self._within_since: float | None = None
        self._last_check = 0.0
        if self._phase == "driving":
            self.loops += 1

    @property
    def phase(self) -> str:
        """'tracking' (continuous), 'driving' or 'stopped'."""
        return self._phase

    @property
    def state(self) -> LoopState:
        return LoopState(self.params.mode, self._phase, self._loop, self._target, self.loops, self.corrections)

    def set_params(self, pid: PidParams | None = None, loop: LoopParams | None = None) -> None:
        """New gains (bumpless while driving, see :meth:`Pid.set_params`; while stopped the integral a next loop
        resumes is kept) and/or loop parameters; a new mode starts afresh.
        """
        if pid is not None:
            integral = self.pid.integral
            self.pid.set_params(pid)
            if self._phase == "stopped":
                self.pid.reset_integral(integral)
        if loop is not None:
            mode_changed = loop.mode != self.params.mode
            self.params = loop
            if mode_changed:
                self.reset()

    def _start_loop(self, loop: int) -> None:
        """A new loop: the derivative filter runs on (it is fed while stopped), the integral resumes or is 0."""
        self.pid.reset_integral(self.pid.integral if self.params.resume_integral else 0.0)
        self._phase, self._loop, self._within_since = "driving", loop, None
        self.loops += 1
        self.corrections += loop > 1

    def update(self, t: float, reference: float, measurement: float, dt: float,
               reference_velocity: float = 0.0, integrate: bool = True) -> float:
        """Voltage [V] at time t [s] for the reference [rad] and the measured angle [rad]; dt [s] since the last
        update; ``integrate`` False holds the PID's integral. Non-finite inputs or dt <= 0 raise ValueError and
        change nothing.
        """
        if not (math.isfinite(t) and math.isfinite(reference) and math.isfinite(measurement)
                and math.isfinite(reference_velocity) and dt > 0.0):
            raise ValueError(f"position loop inputs must be finite and dt > 0: t {t}, reference {reference}, "
                             f"measurement {measurement}, reference velocity {reference_velocity}, dt {dt}")
        p = self.params
        if self._phase == "stopped":
            if abs(reference - self._target) > p.tolerance:  # a new target: the first loop towards it
                self._start_loop(1)
            elif p.mode == "double_loop" and t - self._last_check >= p.recheck_delay:
                self._last_check = t
                if abs(self._target - measurement) > p.recheck_threshold:
                    self._start_loop(2)
            if self._phase == "stopped":
                self.pid.observe(measurement, dt)
                return 0.0
        out = self.pid.update(reference, measurement, dt, reference_velocity, integrate)
        if self._phase == "driving":
            if abs(reference - measurement) > p.tolerance:
                self._within_since = None
            elif self._within_since is None:
                self._within_since = t
            if self._within_since is not None and t - self._within_since >= p.settle_time:
                self._phase, self._target, self._last_check = "stopped", reference, t
                return 0.0
        return out
