"""The guarded approach of the force axes, learnt over trials (beyond the paper; OUR CHOICE: docs/control.md).

The paper's impedance (eq. 25) acts from the trial's start: the plate follows x_d into the surface and the
compliance offset x_i pushes it back as the force grows, so every touch knocks (the impact is set by the approach
speed, which nothing learns) and a reference that keeps moving after the touch keeps pressing (x_i' ~ B_d x_d').
In ``guarded`` mode each translational force axis of the task frame with f_d != 0 runs three phases instead:

1. approach: the axis's reference a follows x_d (position control), but no closer to the learnt surface s than
   ``margin`` at full speed; from there on it moves toward the surface at the learnt approach speed v;
2. the touch: the force along f_d, low-passed at ``touch_cutoff_hz``, exceeds ``touch_force``: a stops where the
   encoders say the plate is (x_c: the motors hold their counts; it still follows x_d away from the surface, when
   the task retreats), and the impedance starts, from x_i = 0, to hold f_d (:class:`~.hybrid.HybridSupervisor`);
3. x_d retreats more than ``margin`` + the touch's lag correction above where the touch was: the axis is free
   again (approach).

u = sign(f_d) is the direction the surface pushes the plate. The surface is unknown: it is learnt from the
touches (the obstacle's only trace the controller sees is the F/T reading and the encoders). After a trial with a
touch at reference a_t, moving at v_t toward the surface:

    s^{k+1} = a_t + u v_t lag            (the reference leads the plate by the position loop's lag)
    margin^{k+1} = margin + v_t lag      (the lag correction is trusted to 100 %)
    v^{k+1} = min(speed, max(min_speed, v_t clip(f_peak / max(peak^k, f_touch), 1/2, 2)))

with peak^k the low-passed force's peak after the touch (a touch's peak grows with the speed it is met at). An
axis another loop holds (the motor force path: ``hold`` in :meth:`GuardedApproach.step`) keeps that loop's
reference through the touch, and learns s^{k+1} = a_t, without the lag term (the plate falls ahead of that
reference through the gearboxes' play: docs/control.md, the force path's knock); its margin, speed and release
keep the formulas above. The
trial also reports whether the plate lifted off while held (the low-passed force below half ``touch_force``): the
supervisor then stiffens the impedance. Without a learnt surface (the first trial) the axis approaches as x_d
does. Units: m, m/s, N, s; the task frame of the impedance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hexa_msgs_py.spec import spec

__all__ = ["APPROACH_MODES", "ApproachParams", "ApproachLog", "GuardedApproach"]

APPROACH_MODES = ("follow", "guarded")


@dataclass(frozen=True)
class ApproachParams:
    approach: str = spec("follow", "force axes: 'follow' x_d with the impedance throughout (the paper), or "
                                   "'guarded': approach, touch, then hold f_d (beyond the paper)",
                         choices=APPROACH_MODES)
    touch_force: float = spec(0.2, "guarded: the low-passed force along f_d above this [N] is the touch",
                              low=0.01, high=50.0)
    touch_cutoff_hz: float = spec(3.0, "guarded: low-pass of the force the touch is detected on [Hz]", low=0.1,
                                  high=500.0)
    touch_peak: float = spec(0.6, "guarded: the touch's low-passed peak the learnt approach speed aims at [N]",
                             low=0.02, high=100.0)
    approach_speed: float = spec(0.002, "guarded: the learnt approach speed's ceiling [m/s]", low=1e-6, high=0.1)
    approach_min_speed: float = spec(2e-4, "guarded: the learnt approach speed's floor [m/s]", low=1e-7, high=0.1)
    approach_margin: float = spec(2e-4, "guarded: the approach slows this far above the learnt surface [m] (plus "
                                        "the lag correction's uncertainty)", low=0.0, high=0.05)
    approach_lag: float = spec(0.03, "guarded: the position loop's lag [s]: at a touch the plate is this far "
                                     "behind the reference", low=0.0, high=1.0)

    def __post_init__(self) -> None:
        if not self.approach_min_speed <= self.approach_speed:
            raise ValueError(f"need approach_min_speed <= approach_speed, got {self.approach_min_speed}, "
                             f"{self.approach_speed} m/s")
        if not self.touch_force < self.touch_peak:
            raise ValueError(f"need touch_force < touch_peak, got {self.touch_force}, {self.touch_peak} N")


@dataclass(frozen=True)
class ApproachLog:
    """What a trial taught the approach (task frame, 6-vectors, NaN where unknown): the reference a_t at the touch
    [m] (under the motor force path x_c then), its speed toward the surface then [m/s], the low-passed peak after
    it [N]; the surface, margin and approach speed for the next trial [m, m, m/s].
    """

    touch_reference: np.ndarray
    touch_speed: np.ndarray
    touch_peak: np.ndarray
    surface: np.ndarray
    margin: np.ndarray
    speed: np.ndarray
    lifted: np.ndarray


class GuardedApproach:
    """The approach reference of the force axes (task frame). ``guarded`` (6,) marks the axes it acts on: force
    controlled, translational, with f_d != 0 of sign ``direction`` (6,).
    """

    def __init__(self, params: ApproachParams, guarded: np.ndarray, direction: np.ndarray) -> None:
        self.params = params
        self.guarded = np.asarray(guarded, dtype=bool) & (params.approach == "guarded")
        self.direction = np.asarray(direction, dtype=float)
        self.surface = np.full(6, np.nan)
        self.margin = np.full(6, params.approach_margin)
        self.speed = np.full(6, params.approach_speed)
        self.reference: np.ndarray | None = None
        self.touched = np.zeros(6, dtype=bool)
        self.height = np.full(6, np.nan)   # the last reference above the learnt surface [m] (NaN: none learnt)
        self.pressing = np.zeros(6, dtype=bool)   # x_d asks for a move toward the surface from the last reference
        self.retreating = np.zeros(6, dtype=bool)   # ... away from it
        self._held = np.full(6, np.nan)   # the reference at the touch that holds the axis, and the lag correction
        self._force = np.zeros(6)
        self.begin_trial()

    def begin_trial(self) -> None:
        """A trial starts: its first touch per axis is the one learnt from."""
        self._touch_reference = np.full(6, np.nan)
        self._touch_speed = np.full(6, np.nan)
        self._lag_speed = np.full(6, np.nan)
        self._peak = np.full(6, np.nan)
        self._lifted = np.zeros(6, dtype=bool)

    @property
    def pressed(self) -> np.ndarray:
        """The force along u, low-passed at ``touch_cutoff_hz`` [N] (task frame, 6)."""
        return self.direction * self._force

    @property
    def active(self) -> bool:
        return bool(self.guarded.any())

    def reset(self) -> None:
        """Forget the motion (not what was learnt): the next step starts from x_d."""
        self.reference = None
        self.touched[:] = False
        self.height[:] = np.nan
        self.pressing[:] = False
        self.retreating[:] = False
        self._force[:] = 0.0

    def step(self, desired: np.ndarray, current: np.ndarray, force: np.ndarray, dt: float,
             hold: np.ndarray | None = None) -> np.ndarray:
        """The reference of this step (task frame) for x_d, x_c and the force on the plate ``force`` (task frame, 6).
        ``hold`` (6, NaN elsewhere): the reference of the axes another loop holds (the motor force path): it is the
        approach's reference there, a touch included. Given, every touch is learnt where x_c was (the plate falls
        through the gearboxes' play ahead of the reference, by 0.6-1.3 mm from trial to trial, and the force loop
        plans its creep on x_c's height: OUR CHOICE, measured in docs/control.md).
        """
        if self.reference is None:
            self.reference = desired.copy()
        g, u, p = self.guarded, self.direction, self.params
        alpha = 1.0 - math.exp(-2.0 * math.pi * p.touch_cutoff_hz * dt)
        self._force += alpha * (force - self._force)
        previous = self.reference
        ref = desired.copy()
        # toward the surface (>0) the step x_d asks for, and how far the last reference is above the surface
        toward = -u * (desired - previous)
        height = u * (previous - self.surface)
        allowed = np.where(np.isnan(height), np.inf, np.maximum(height - self.margin, 0.0) + self.speed * dt)
        free = g & ~self.touched
        self.height, self.pressing, self.retreating = height, toward > 0.0, toward < 0.0
        limited = free & (toward > allowed)
        ref[limited] = previous[limited] - u[limited] * allowed[limited]
        held = g & self.touched
        ref[held] = np.where(toward[held] > 0.0, previous[held], desired[held])   # only away from the surface
        other = np.zeros(6, dtype=bool) if hold is None else ~np.isnan(hold)
        if hold is not None:
            ref[other] = hold[other]
        self.touched &= ~(held & (u * (desired - self._held) > self.margin))   # released by the retreat
        touch = free & (u * self._force > p.touch_force)
        if touch.any():
            closing = -u * (ref - previous) / dt   # the speed toward the surface at the touch [m/s]
            first = touch & np.isnan(self._touch_reference)
            # under the other loop (``hold`` given) the surface is learnt where the encoders were (x_c): the plate
            # under gravity sits within a count of each motor's reference, so the reference at the touch spreads by
            # 0.6 mm over trials and x_c by one count (OUR CHOICE, measured in docs/control.md)
            at_current = hold is not None
            self._touch_reference[first] = (current if at_current else ref)[first]
            self._touch_speed[first] = closing[first]
            # the lag of the position loops behind a moving reference puts the surface above the reference at the
            # touch; x_c is where the plate was
            self._lag_speed[first] = 0.0 if at_current else np.abs(closing)[first]
            self._held[touch] = ref[touch] + u[touch] * np.abs(closing[touch]) * p.approach_lag
            stop = touch & ~other
            ref[stop] = current[stop]   # stop where the plate is: the motors hold their encoder counts
            self.touched |= touch
        seen = g & ~np.isnan(self._touch_reference)
        self._peak[seen] = np.fmax(self._peak[seen], u[seen] * self._force[seen])
        # held, the low-passed force fell below half the touch's: the plate lifted off
        self._lifted |= g & self.touched & (u * self._force < p.touch_force / 2)
        self.reference = ref
        return ref

    def end_trial(self) -> ApproachLog:
        """Learn from the trial's first touch per axis (none: nothing changes) and start the next trial."""
        p, u = self.params, self.direction
        seen = self.guarded & ~np.isnan(self._touch_reference)
        v = np.abs(self._touch_speed)
        self.surface[seen] = self._touch_reference[seen] + u[seen] * self._lag_speed[seen] * p.approach_lag
        self.margin[seen] = p.approach_margin + v[seen] * p.approach_lag
        ratio = np.clip(p.touch_peak / np.fmax(self._peak, p.touch_force), 0.5, 2.0)
        self.speed[seen] = np.clip(v[seen] * ratio[seen], p.approach_min_speed, p.approach_speed)
        log = ApproachLog(touch_reference=self._touch_reference.copy(), touch_speed=self._touch_speed.copy(),
                          touch_peak=self._peak.copy(), surface=self.surface.copy(), margin=self.margin.copy(),
                          speed=self.speed.copy(), lifted=self._lifted.copy())
        self.begin_trial()
        return log
