"""The force/position hybrid supervisor of Fig. 5 (Section III): impedance + learning + safety, no ROS.

Each control period it takes x_d (the task), x_c (FK of the measured joint angles, eq. 17) and the F/T
reading, and returns x_r = x_d + S x_i (eq. 15's input), shaped by the safety limits:

* the F/T wrench (sensor frame, after the tare: the wrench on the plate) is rotated to {O} with x_c's
  orientation; f_e = f_d - f_a (eq. 25) in the task frame;
* the admittance (hexa_control.impedance) turns it into the compliance offset x_i;
* the learning (hexa_control.ilc) is fed x_e = x_d - x_c (eq. 18), x_e' (x_d' by backward difference, x_c' by
  backward difference through a first-order low-pass of ``velocity_cutoff_hz``: FK of the encoders is
  quantised, a count of one motor moves x_c by a fraction of a millimetre) and f_e, from the trial's first
  contact to its end;
* a collision retracts and holds (hexa_control.safety); every reference passes the speed limit and the
  workspace check;
* with ``force_path`` ``motor`` (hexa_control.force_loop) the guarded axes are force controlled at the motors once
  the approach is near the surface: their reference follows x_c, and :attr:`HybridSupervisor.joint_effort` is the
  torque per arm [N m] the motor PIDs add (0 elsewhere and on the paper's path).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_msgs_py.spec import spec

from .approach import ApproachLog, ApproachParams, GuardedApproach
from .force_loop import ForceLoop, ForceLoopParams, GainLog
from .ilc import IlcParams, ImpedanceLearning, IterationLog
from .impedance import Admittance, ImpedanceParams
from .safety import ForceSafety, ReferenceShaper, SafetyParams

__all__ = ["SupervisorParams", "SupervisorState", "HybridSupervisor"]


@dataclass(frozen=True)
class SupervisorParams:
    learning: bool = spec(True, "learn B_d and K_d over trials (ILC); off: the impedance stays as set")
    velocity_cutoff_hz: float = spec(5.0, "low-pass of the measured plate velocity x_c' [Hz]", low=0.1,
                                     high=500.0)


@dataclass(frozen=True)
class SupervisorState:
    """What the supervisor publishes: the effective B_d, K_d, zeta, f_e (task frame), x_i, the learning iteration,
    the safety state and its message, and why the reference was clipped ('' if not).
    """

    damping: np.ndarray
    stiffness: np.ndarray
    zeta: np.ndarray
    force_error: np.ndarray
    offset: np.ndarray
    iteration: int
    safety: str
    message: str
    clipped: str


class HybridSupervisor:
    """One supervisor. ``reachable(pose) -> bool`` is the workspace check (HexaKinematics.inverse's mask);
    ``jacobian(pose) -> (6, 6)`` the plate twist per arm rate (needed by the motor force path) and
    ``friction_torque`` (6,) the gearboxes' Coulomb torque [N m] its compensation scales.
    """

    def __init__(self, impedance: ImpedanceParams, safety: SafetyParams, ilc: IlcParams,
                 reachable: Callable[[np.ndarray], bool], params: SupervisorParams | None = None,
                 approach: ApproachParams | None = None, force_loop: ForceLoopParams | None = None,
                 jacobian: Callable[[np.ndarray], np.ndarray] | None = None,
                 friction_torque: np.ndarray | None = None) -> None:
        self.params = params or SupervisorParams()
        self.jacobian = jacobian
        self.friction_torque = np.zeros(6) if friction_torque is None else np.asarray(friction_torque, dtype=float)
        self.joint_effort = np.zeros(6)
        self.force_loop = ForceLoop(ForceLoopParams())
        self.admittance = Admittance(impedance)
        self.approach_log: ApproachLog | None = None
        self.gain_log: GainLog | None = None   # the force loop's learning of the last trial (the motor path)
        self.set_approach_params(approach or ApproachParams())
        self.learning = ImpedanceLearning(ilc, impedance.damping, impedance.stiffness, impedance.selection)
        self.admittance.set_impedance(self.learning.damping, self.learning.stiffness)
        self.safety = ForceSafety(safety)
        self.shaper = ReferenceShaper(safety, reachable)
        self.trial_duration: float | None = None
        self.set_force_loop_params(force_loop or ForceLoopParams())
        self._reset_motion()

    def _reset_motion(self) -> None:
        self.force_loop.reset()
        self.joint_effort = np.zeros(6)
        self._prev_desired: np.ndarray | None = None
        self._prev_current: np.ndarray | None = None
        self._velocity = np.zeros(6)
        self._touched = False
        self._hold: np.ndarray | None = None
        self.force_error = np.zeros(6)

    # --- parameters ---------------------------------------------------------------------------------------
    def set_impedance_params(self, impedance: ImpedanceParams) -> np.ndarray:
        """New impedance parameters (B_d, K_d replace the learnt ones); returns the axes whose K_d was projected."""
        projected = self.admittance.set_params(impedance)
        self.learning.reset(impedance.damping, impedance.stiffness)
        self.admittance.set_impedance(self.learning.damping, self.learning.stiffness)
        self.set_approach_params(self.approach.params)
        return projected

    def retune_impedance(self, impedance: ImpedanceParams) -> np.ndarray:
        """New impedance parameters with the same B_d, K_d and selection (the learnt ones are kept); a new f_d also
        re-guards the approach (what it learnt is forgotten). Returns the axes whose K_d was projected.
        """
        old_force = self.admittance.params.force_desired
        projected = self.admittance.set_params(impedance)
        self.admittance.set_impedance(self.learning.damping, self.learning.stiffness)
        if impedance.force_desired != old_force:
            self.set_approach_params(self.approach.params)
        return projected

    def set_learning_params(self, ilc: IlcParams) -> None:
        """New learning gains and options; B_d, K_d and the iteration count are kept."""
        damping, stiffness, iteration = self.learning.damping, self.learning.stiffness, self.learning.iteration
        self.learning = ImpedanceLearning(ilc, damping, stiffness, self.admittance.selection)
        self.learning.iteration = iteration

    def set_approach_params(self, approach: ApproachParams) -> None:
        """A new approach (what it learnt is forgotten): it guards the translational force axes with f_d != 0.
        ValueError for 'follow' under the motor force path.
        """
        if self.force_loop.motor and approach.approach != "guarded":
            raise ValueError(f"approach {approach.approach!r} cannot serve force_path 'motor': it needs 'guarded'")
        f_d = np.asarray(self.admittance.params.force_desired, dtype=float)
        translational = np.arange(6) < 3
        self.approach = GuardedApproach(approach, self.admittance.selection.astype(bool) & translational & (f_d != 0),
                                        np.sign(f_d))

    def set_force_loop_params(self, force_loop: ForceLoopParams) -> None:
        """New force loop parameters (the loop's state is kept); ValueError for the motor path without a guarded
        approach (it engages where the approach nears the surface) or without a Jacobian.
        """
        if force_loop.force_path == "motor":
            if self.approach.params.approach != "guarded":
                raise ValueError("force_path 'motor' needs approach 'guarded' (it engages near the learnt surface), "
                                 f"got approach {self.approach.params.approach!r}")
            if self.jacobian is None:
                raise ValueError("force_path 'motor' needs the kinematics' Jacobian; this supervisor has none")
        self.force_loop.set_params(force_loop)

    def set_safety_params(self, safety: SafetyParams) -> None:
        self.safety.params = safety
        self.shaper.params = safety

    def reset_learning(self) -> None:
        """Back to the impedance parameters as set (iteration 1)."""
        p = self.admittance.params
        self.learning.reset(p.damping, p.stiffness)
        self.admittance.set_impedance(self.learning.damping, self.learning.stiffness)

    def reset_collision(self) -> None:
        self.safety.reset()
        self._hold = None
        self.admittance.reset()
        self.approach.reset()
        self.force_loop.reset()

    # --- the control step --------------------------------------------------------------------------------
    def step(self, desired, current, wrench, dt: float) -> np.ndarray:
        """x_r [m, rad] for x_d, x_c (poses in {O}) and the tared F/T ``wrench`` (sensor frame, N and N m)."""
        x_d, x_c, w = (np.asarray(v, dtype=float) for v in (desired, current, wrench))
        for name, v in (("x_d", x_d), ("x_c", x_c), ("wrench", w)):
            if v.shape != (6,) or not np.all(np.isfinite(v)):
                raise ValueError(f"{name} must be 6 finite values, got {v.tolist()}")
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be > 0 s, got {dt}")
        rot = Rotation.from_euler("ZYX", x_c[3:]).as_matrix()
        f_a = np.concatenate([rot @ w[:3], rot @ w[3:]])
        state = self.safety.update(f_a[:3])
        self.force_error = self.admittance.force_error(f_a)
        if state == "collision":
            self.force_loop.reset()
            self.joint_effort = np.zeros(6)
            if self._hold is None:
                self._hold = (self.shaper.last if self.shaper.last is not None else x_c) + self.safety.retraction
            return self.shaper.shape(self._hold, dt)
        adm, approach, loop = self.admittance, self.approach, self.force_loop
        engaged = np.zeros(6, dtype=bool)
        if approach.active:   # x_d of the guarded axes replaced by the approach's reference
            task = adm.to_task(x_d)
            current = adm.to_task(x_c)
            hold = None
            if loop.motor:    # the force loop holds the axes near the surface; the position loops follow x_c
                # near: within engage_margin of the learnt surface (the approach's state of the last step); not
                # while x_d retreats (the held force would count as a new touch and keep the plate down)
                near = approach.height <= loop.engage_height(approach.reference, approach.direction, dt)
                # engaged, an axis stays so while x_d holds still: on the wall clock x_d comes at 50 Hz to a 200 Hz
                # supervisor, and the creep's reference can catch up with it between two x_d messages
                pressing = approach.pressing | (loop.engaged & ~approach.retreating)
                engaged = approach.guarded & (approach.touched | near) & pressing
                wrench = loop.step(engaged, approach.pressed, approach.params.touch_force, approach.direction,
                                   approach.surface, self.force_error, current, dt, approach.reference, task)
                hold = np.where(engaged, loop.follow, np.nan)
                self.joint_effort = self._effort(wrench, self.shaper.last if self.shaper.last is not None else x_c)
            ref = approach.step(task, current, adm.to_task(f_a), dt, hold)
            x_d = x_d + adm.to_base(ref - task)
            offset = adm.step(f_a, dt, engaged=(~approach.guarded | approach.touched) & ~engaged)
        else:
            offset = adm.step(f_a, dt)
        if not (approach.active and loop.motor) and (self.joint_effort.any() or loop.engaged.any()):
            loop.reset()   # no guarded axis left (f_d or the selection changed): no push stays behind
            self.joint_effort = np.zeros(6)
        reference = self.shaper.shape(x_d + offset, dt)
        self._learn(x_d, x_c, state, dt)
        return reference

    def _effort(self, wrench: np.ndarray, pose: np.ndarray) -> np.ndarray:
        """The torque per arm [N m]: tau = J^T w (w in the task frame, taken to {O}) plus the Coulomb compensation,
        at ``pose`` (the last reference: where the arms are told to be).
        """
        loop, adm = self.force_loop, self.admittance
        if not loop.engaged.any() and not wrench.any():
            return np.zeros(6)
        jac = self.jacobian(pose)
        tau = jac.T @ adm.to_base(wrench)
        share = loop.friction()
        push = jac.T @ adm.to_base(share)   # the arms' way for the error's push
        return tau + self.friction_torque * np.sign(push) * float(np.max(np.abs(share)))

    def _learn(self, x_d: np.ndarray, x_c: np.ndarray, state: str, dt: float) -> None:
        if self._prev_desired is None:
            desired_rate = np.zeros(6)
        else:
            desired_rate = (x_d - self._prev_desired) / dt
            alpha = 1.0 - math.exp(-2.0 * math.pi * self.params.velocity_cutoff_hz * dt)
            self._velocity += alpha * ((x_c - self._prev_current) / dt - self._velocity)
        self._prev_desired, self._prev_current = x_d.copy(), x_c.copy()
        self._touched |= state != "free"
        if not self.params.learning:
            return
        adm = self.admittance
        self.learning.observe(adm.to_task(x_d - x_c), adm.to_task(desired_rate - self._velocity), self.force_error,
                              self._touched, dt, self.trial_duration)
        if self.learning.params.quantity == "within":
            adm.set_impedance(self.learning.damping, self.learning.stiffness)

    def begin_trial(self) -> bool:
        """A trial starts now: the learning samples from its first contact on. Out of contact the compliance
        offset starts from 0, as in a trial from rest (with K_d near its floor an offset left from the last trial
        would not decay and keep the plate off the surface); the reference then moves there at the speed limit.
        Returns whether the offset was cleared.
        """
        self.learning.begin_trial()
        self.approach.begin_trial()
        self.force_loop.begin_trial()
        self._touched = False
        free = self.safety.state == "free"
        if free:
            self.admittance.reset()
            self.approach.reset()
        return free

    def end_trial(self, restart: bool = True) -> IterationLog | None:
        """The trial is over: learn (when learning is on); the new B_d, K_d act from the next step. ``restart``:
        the next trial starts from rest (the compliance offset and the reference history are cleared; for a plant
        that was reset). Without it the motion goes on where it is (a robot still pressing keeps its offset).
        """
        log = self.learning.end_trial() if self.params.learning else None
        if self.params.learning and self.approach.active:
            self.approach_log = self.approach.end_trial()
            if self.force_loop.motor:
                # no touch in the trial: the surface lies beyond the furthest the creep reached (OUR CHOICE: a creep
                # that ran out of time keeps what it learnt, measured in docs/control.md); never engaged, it is
                # learnt afresh
                missed = self.approach.guarded & np.isnan(self.approach_log.touch_reference)
                self.gain_log = self.force_loop.end_trial()
                self.approach.surface[missed] = self.gain_log.reach[missed]
            lifted = self.approach_log.lifted
            if lifted.any():   # the held force lifted the plate off: a stiffer impedance (zeta kept) next time
                self.learning.stiffen(lifted, 2.0)
        self.admittance.set_impedance(self.learning.damping, self.learning.stiffness)
        if restart:
            self.approach.reset()
            self.admittance.reset()
            self.shaper.reset()
            self._reset_motion()
        return log

    @property
    def state(self) -> SupervisorState:
        adm = self.admittance
        return SupervisorState(damping=adm.damping.copy(), stiffness=adm.stiffness.copy(), zeta=adm.zeta,
                               force_error=self.force_error.copy(), offset=adm.offset.copy(),
                               iteration=self.learning.iteration, safety=self.safety.state,
                               message=self.safety.message, clipped=self.shaper.clipped)
