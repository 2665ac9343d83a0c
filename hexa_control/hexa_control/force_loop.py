"""The force loop below the position loops (beyond the paper; OUR CHOICE, docs/control.md "The force path").

The paper's impedance (eq. 25) is position based: its compliance offset x_i moves the position loops' reference,
so the force can change only where an encoder count flips (about 0.75 mm of plate z) and the gearbox friction
(about +-8 N at the plate) holds whatever force that left. With ``force_path`` ``motor`` the guarded force axes
(translational, f_d != 0: hexa_control.approach) are force controlled at the motors' voltage instead, from the
moment the reference comes within ``engage_margin`` of the surface the guarded approach learnt (further when it
comes fast: its stopping distance, :meth:`ForceLoop.engage_height`), or touches, while x_d asks for a move toward
the surface:

* out of contact (before the touch, or after the low-passed force fell below LIFT_OFF ``touch_force``: a lift-off),
  the reference of the axis moves from x_c toward the learnt surface, decelerating at ``engage_deceleration`` to
  ``engage_speed`` at ``creep_height`` above it (heights of x_c: the surface of these axes is learnt where the
  encoders were at the touch), carried by the position loops (their integrals held, below) and the friction
  compensation toward the surface: a slow last approach, where the loops' integrals would charge through the
  friction band and slip a count; w is 0. A trial that engaged and never touched hands on x_c's furthest reach
  (:attr:`GainLog.reach`) as the surface: it lies beyond;
* in contact (the low-passed force above ``touch_force``: the approach's touch), the force error f_e = f_d - f_a
  (task frame, eq. 25's) drives a PI law on the wrench the motors add to the plate, w = -(k_p f_e + k_i int f_e
  dt), clamped to ``force_limit`` (the integral stops there: anti-windup) and rate limited to ``force_rate``;
* the wrench becomes a torque per arm through the Jacobian's transpose, tau = J^T w with J the plate twist per
  arm rate (J_x^-1 diag(J_theta), hexa_kinematics), plus a Coulomb friction compensation
  tau_c,i tanh(f_e / ``friction_band``) sign((J^T u)_i) in the direction the error asks the arm to move (f_e
  low-passed at ``friction_cutoff_hz``: the raw F/T noise flipped it, shaking a stiff contact off)
  (``friction_compensation`` x motors.yaml's gearbox friction: the sysid's Coulomb voltage is 0.31-0.35 V of the
  0.36 V it models); before the touch ``approach_compensation`` toward the surface;
* the position loops must not fight it: on the touched axes the reference follows x_c (FK of the encoders)
  through a low-pass of ``reference_cutoff_hz``, so the position error has no steady component along them (the
  lag acts as damping), and while a joint effort acts the PIDs hold their integrals (hexa_control.motor_controller);
* disengaged (released, a collision, a hold), the wrench goes to 0 at the rate limit and the integral restarts.

The motor PID node turns tau into volts (V = R tau / K of motors.yaml's DC model at standstill) and adds it to
its PID's output within the voltage limit. Units: N, N m, s; the task frame of the impedance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hexa_msgs_py.spec import spec

__all__ = ["FORCE_PATHS", "SETTLE_TIME", "ForceLoopParams", "GainLog", "ForceLoop"]

FORCE_PATHS = ("impedance", "motor")
SETTLE_TIME = 0.5   # [s] the settled force error: f_e in contact low-passed with this time constant
LIFT_OFF = 0.25     # contact is left below this share of the touch force (the noise of a light contact held at
                    # 0.14 N, 3 Hz low-passed: 0.033 N RMS, would cross half of 0.2 N within seconds)
_FULL = 20.0   # tanh(20) = 1: the whole compensation


@dataclass(frozen=True)
class ForceLoopParams:
    force_path: str = spec("impedance", "force axes: 'impedance' (eq. 25 through the position loops, the paper's) "
                                        "or 'motor' (a force loop on the motors' voltage; needs approach guarded "
                                        "and the PIDs' effort_input)",
                           choices=FORCE_PATHS, read_only=True)
    force_kp: float = spec(0.5, "motor path: proportional gain of the wrench on the force error [N/N]", low=0.0,
                           high=20.0)
    force_ki: float = spec(15.0, "motor path: integral gain of the wrench on the force error [1/s] (the learning's "
                                 "start; within force_ki_range)", low=0.0,
                           high=1000.0)
    force_limit: float = spec(10.0, "motor path: |w| per axis at most [N] (the integral stops there)", low=0.0,
                              high=200.0)
    force_rate: float = spec(200.0, "motor path: |dw/dt| per axis at most [N/s]", low=0.1, high=1e5)
    friction_compensation: float = spec(0.95, "motor path: Coulomb compensation in contact, share of motors.yaml's "
                                              "gearbox friction torque", low=0.0, high=2.0)
    approach_compensation: float = spec(0.8, "motor path: ... out of contact, toward the surface", low=0.0,
                                        high=2.0)
    friction_cutoff_hz: float = spec(50.0, "motor path: in contact the compensation's direction follows f_e "
                                           "low-passed at this [Hz] (0: unfiltered; the F/T noise flipped it)",
                                     low=0.0, high=1000.0)
    friction_band: float = spec(0.2, "motor path: the compensation's tanh width in the force error [N]", low=1e-3,
                                high=50.0)
    engage_margin: float = spec(3e-3, "motor path: engage when the reference comes this far above the learnt "
                                         "surface [m] (the plate leads the reference by 1-2 mm while it comes "
                                         "down: the gearboxes' play under gravity)", low=0.0, high=0.05)
    engage_speed: float = spec(3e-4, "motor path: engaged before the touch, the reference moves toward the surface "
                                     "at least this fast [m/s] ...", low=1e-6, high=0.05)
    engage_deceleration: float = spec(0.02, "... decelerating at this [m/s^2] to engage_speed ...", low=1e-4,
                                      high=10.0)
    creep_height: float = spec(4e-4, "... at this height above the learnt surface [m]", low=0.0, high=0.02)
    learn_gain: bool = spec(True, "motor path: learn force_ki per surface over the trials (halved after a lift-off, "
                                  "doubled when the force settled off f_d)")
    learn_tolerance: float = spec(0.05, "motor path: a force settled further than this from f_d [N] doubles force_ki",
                                  low=1e-3, high=10.0)
    force_ki_range: tuple = spec((2.0, 240.0), "motor path: the learnt force_ki stays within [low, high] [1/s]")
    reference_cutoff_hz: float = spec(2.0, "motor path: on the engaged axes the reference follows x_c through this "
                                           "low-pass [Hz]", low=0.01, high=100.0)

    def __post_init__(self) -> None:
        rng = tuple(self.force_ki_range)
        if len(rng) != 2 or not (0.0 <= rng[0] <= rng[1] < 1e4):
            raise ValueError(f"force_ki_range must be [low, high] with 0 <= low <= high < 1e4 [1/s], got {list(rng)}")
        if not rng[0] <= self.force_ki <= rng[1]:
            raise ValueError(f"force_ki must lie in force_ki_range {list(rng)} [1/s], got {self.force_ki}")


@dataclass(frozen=True)
class GainLog:
    """What a trial taught the force loop (task frame, 6): k_i it ran with and the next [1/s], the lift-offs, the
    force error settled at the trial's end [N] (NaN: no contact), and ``reach``: x_c furthest toward the surface
    while engaged out of contact [m] (NaN: never engaged out of contact).
    """

    gain: np.ndarray
    next_gain: np.ndarray
    lift_offs: np.ndarray
    settled_error: np.ndarray
    reach: np.ndarray


class ForceLoop:
    """The wrench of the force axes the motors add (task frame), for the axes ``engaged`` each step; its integral
    gain per axis, learnt over trials (:meth:`end_trial`).

    The learning (OUR CHOICE; the paper's ILC learns B_d and K_d, which this path does not use): a surface whose
    force loop lifted off (contact left after the touch, so the loop rang) halves k_i; one where the force stayed
    further than ``learn_tolerance`` from f_d at the end (the loop too slow for the friction band: the soft
    surfaces need a motion the integral charges slowly) doubles it. The settled error is f_e low-passed over
    SETTLE_TIME in contact.
    """

    def __init__(self, params: ForceLoopParams) -> None:
        self.params = params
        self.gain = np.full(6, params.force_ki)
        self._last_reference: np.ndarray | None = None
        self.begin_trial()
        self.wrench = np.zeros(6)      # w [N, N m] in the task frame
        self.integral = np.zeros(6)    # the integral part of w [N]
        self.follow: np.ndarray | None = None   # the engaged axes' reference: x_c low-passed [m]
        self.engaged = np.zeros(6, dtype=bool)
        self.contact = np.zeros(6, dtype=bool)
        self._drive = np.zeros(6)   # the error the compensation's direction follows, in bands
        self._error = np.zeros(6)   # f_e, low-passed at friction_cutoff_hz [N]
        self._compensation = np.zeros(6)

    @property
    def motor(self) -> bool:
        return self.params.force_path == "motor"

    def engage_height(self, reference: np.ndarray | None, direction: np.ndarray, dt: float) -> np.ndarray:
        """How far above the learnt surface [m] (task frame, 6) an axis whose approach reference is ``reference``
        engages: ``engage_margin``, or further where the reference moves toward the surface too fast to decelerate
        from at ``engage_deceleration`` to ``creep_height`` (the stopping distance of its speed).
        """
        p = self.params
        speed = np.zeros(6)
        if reference is not None and self._last_reference is not None:
            speed = np.maximum(-direction * (reference - self._last_reference) / dt, 0.0)
        self._last_reference = None if reference is None else reference.copy()
        return np.maximum(p.engage_margin, p.creep_height + speed ** 2 / (2.0 * p.engage_deceleration))

    def set_params(self, params: ForceLoopParams) -> None:
        """New parameters; a new force_ki is the gain of every axis from now on (what was learnt is forgotten)."""
        if params.force_ki != self.params.force_ki:
            self.gain = np.full(6, params.force_ki)
        self.params = params

    def begin_trial(self) -> None:
        self._lift_offs = np.zeros(6, dtype=int)
        self._settled = np.full(6, np.nan)
        self._reach = np.full(6, np.nan)   # x_c furthest toward the surface, engaged out of contact [m]

    def end_trial(self) -> GainLog:
        """Learn k_i from the trial (axes without contact keep theirs) and start the next."""
        p = self.params
        low, high = p.force_ki_range
        factor = np.where(self._lift_offs > 0, 0.5, np.where(np.abs(self._settled) > p.learn_tolerance, 2.0, 1.0))
        seen = ~np.isnan(self._settled)
        nxt = np.where(seen & p.learn_gain, np.clip(self.gain * factor, low, high), self.gain)
        log = GainLog(gain=self.gain.copy(), next_gain=nxt, lift_offs=self._lift_offs.copy(),
                      settled_error=self._settled.copy(), reach=self._reach.copy())
        self.gain = nxt
        self.begin_trial()
        return log

    def reset(self) -> None:
        self._last_reference = None
        self.wrench[:] = 0.0
        self.integral[:] = 0.0
        self.follow = None
        self.engaged[:] = False
        self.contact[:] = False
        self._drive = np.zeros(6)
        self._compensation = np.zeros(6)

    def step(self, engaged: np.ndarray, pressed: np.ndarray, touch_force: float, direction: np.ndarray,
             surface: np.ndarray, force_error: np.ndarray, current: np.ndarray, dt: float,
             start: np.ndarray | None = None, desired: np.ndarray | None = None) -> np.ndarray:
        """The wrench w of this step (task frame, 6) on the ``engaged`` axes (6 bools) for the force error f_e and x_c
        (task frame); u = ``direction`` is the way the surface pushes the plate and ``pressed`` the low-passed force
        along u [N]. An engaged axis is in contact (:attr:`contact`) from ``pressed`` > ``touch_force`` until it falls
        below LIFT_OFF of it. Out of contact its reference (:attr:`follow`) moves from x_c toward the learnt
        ``surface`` at sqrt(2 ``engage_deceleration`` (h - ``creep_height``)) at height h above it, and at
        ``engage_speed`` at the least, and w is 0 (the position loops, their integrals held, and the friction
        compensation carry the plate): the approach, and after a lift-off the way back; in contact, the force loop,
        and the reference follows x_c through the low-pass. Axes not engaged decay to 0 at the rate limit.
        """
        p = self.params
        engaged = np.asarray(engaged, dtype=bool)
        was = self.contact
        self.contact = engaged & np.where(self.contact, pressed >= touch_force * LIFT_OFF, pressed > touch_force)
        touched = self.contact
        self._lift_offs += was & engaged & ~touched
        beta = 1.0 - math.exp(-dt / SETTLE_TIME)
        settled = np.where(np.isnan(self._settled), force_error, self._settled + beta * (force_error - self._settled))
        self._settled = np.where(touched, settled, self._settled)
        started = engaged & ~self.engaged
        if self.follow is None:
            self.follow = current.copy()
        self.follow[started] = (current if start is None else start)[started]
        alpha = 1.0 - math.exp(-2.0 * math.pi * p.reference_cutoff_hz * dt)
        height = np.nan_to_num(direction * (current - surface), nan=0.0)   # x_c's: the surface is learnt in x_c
        speed = np.sqrt(2.0 * p.engage_deceleration * np.maximum(height - p.creep_height, 0.0))
        ramp = self.follow - direction * np.maximum(speed, p.engage_speed) * dt
        if desired is not None:   # no further toward the surface than the task asks
            ramp = np.where(direction * (ramp - desired) < 0.0, desired, ramp)
        self.follow = np.where(touched, self.follow + alpha * (current - self.follow), np.where(engaged, ramp, current))
        creeping = engaged & ~touched
        further = creeping & ~(direction * (current - self._reach) >= 0.0)   # NaN: the first
        self._reach[further] = current[further]
        # the compensation's direction: in contact the error's, out of it toward the surface
        gamma = 1.0 - math.exp(-2.0 * math.pi * p.friction_cutoff_hz * dt) if p.friction_cutoff_hz else 1.0
        self._error = np.where(was, self._error + gamma * (force_error - self._error), force_error)
        self._drive = np.where(touched, self._error / p.friction_band, _FULL * direction)
        self._compensation = np.where(touched, p.friction_compensation, p.approach_compensation)
        self.integral = np.where(touched, np.clip(self.integral + self.gain * force_error * dt, -p.force_limit,
                                                  p.force_limit), 0.0)
        target = np.where(touched, -np.clip(p.force_kp * force_error + self.integral, -p.force_limit, p.force_limit),
                          0.0)
        step = p.force_rate * dt
        self.wrench = self.wrench + np.clip(target - self.wrench, -step, step)
        self.engaged = engaged
        return self.wrench.copy()

    def friction(self) -> np.ndarray:
        """The Coulomb compensation of the last step per axis (task frame, 6), in gearbox friction torques, where
        engaged: in contact -``friction_compensation`` tanh(f_e / ``friction_band``) (a force too small presses
        further), before the touch ``approach_compensation`` toward the surface.
        """
        return np.where(self.engaged, -self._compensation * np.tanh(self._drive), 0.0)
