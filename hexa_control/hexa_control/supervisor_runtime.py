"""The hybrid supervisor as a node runs it, and the in-process runner too (no ROS here): around
:class:`~.hybrid.HybridSupervisor`, the latest inputs, their staleness, the hold, and the framing of learning trials.

* A step needs x_d and x_c. With a force axis selected it also needs an F/T reading: without one yet it does not
  command (never a made-up zero force). With no force axis an F/T reading is optional: the wrench is taken for
  the collision monitor when there is one, else the step runs without force (none enters position control).
* x_c or the reading older than ``input_timeout`` (received on the node's clock), or a step the core refuses,
  starts a hold: the last x_r is what the robot should keep (before the first, x_c in lockstep; :meth:`held_reference`).
* dt is the difference of the step stamps; a stamp that does not advance restarts the reference shaping.
* A learning trial runs from :meth:`start_trial` to :meth:`stop_trial`, which learns from it (eq. 31) when the
  ``learning`` parameter is on; the services call them, or the step itself at the scheduled stamps
  (``trial_start``, ``trial_duration``, ``trial_period``: the ended trials wait in :attr:`ended`), counted from
  stamp 0 (``trial_origin`` stamps: the lockstep clock) or from the stamp of the first x_d (``first_desired``: on
  wall time, where the trajectory starts when the graph is up).

Levels are those of diagnostic_msgs/DiagnosticStatus: 0 OK, 1 WARN, 2 ERROR.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hexa_description import load_motors
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names
from hexa_msgs_py.spec import from_values, spec

from .approach import ApproachLog, ApproachParams
from .force_loop import ForceLoopParams, GainLog
from .hybrid import HybridSupervisor, SupervisorParams
from .ilc import IlcParams, IterationLog
from .impedance import ImpedanceParams, impedance_defaults
from .safety import SafetyParams

__all__ = ["OK", "WARN", "ERROR", "DEFAULT_DT", "SupervisorNodeParams", "TrialResult", "SupervisorRuntime",
           "approach_values", "force_loop_values", "impedance_overrides", "iteration_values"]

OK, WARN, ERROR = 0, 1, 2
DEFAULT_DT = 0.005   # [s] dt of the first step after a (re)start: the sim graph's control period


@dataclass(frozen=True)
class SupervisorNodeParams:
    input_timeout: float = spec(0.2, "x_c or an F/T reading older than this [s]: hold the last reference",
                                low=0.01, high=10.0)
    ft_service: str = spec(names.ZERO_FT_SERVICE, "the tare service of the plant, the bridge or the F/T driver: "
                                                   "whoever reads the sensor (std_srvs/Trigger)", read_only=True)
    trial_start: float = spec(-1.0, "start a learning trial at this time of the step stamps [s] (-1: only by "
                                    "~/start_learning; in lockstep a simulated time, so trials are reproducible)",
                              low=-1.0, high=1e6, read_only=True)
    trial_duration: float = spec(5.0, "... and end it (learn) this much later [s]", low=0.01, high=1e6,
                                 read_only=True)
    trial_period: float = spec(0.0, "... and start the next one this much after the last started [s] (0: one trial)",
                               low=0.0, high=1e6, read_only=True)
    trial_origin: str = spec("stamps", "what trial_start counts from: stamp 0, or the first x_d's stamp (wall time)",
                             choices=("stamps", "first_desired"), read_only=True)


def impedance_overrides(kinematics: HexaKinematics) -> dict:
    """The impedance parameters' defaults that come from the robot: M_d, the plate's apparent mass."""
    return {"mass": impedance_defaults(kinematics).mass}


def iteration_values(log: IterationLog) -> dict:
    """What the node reports of an iteration (~/iteration, the ~/stop_learning answer): the z axis's figures."""
    return {"iteration": log.iteration, "damping": log.damping[2], "stiffness": log.stiffness[2],
            "next_damping": log.next_damping[2], "next_stiffness": log.next_stiffness[2],
            "peak_force": log.peak_force[2], "final_force": log.final_force[2],
            "position_error": log.position_error[2], "contact_samples": log.contact, "notes": "; ".join(log.notes)}


def force_loop_values(log: GainLog) -> dict:
    """What the node reports of the motor force path's trial (z): its k_i and the next [1/s], the lift-offs, the
    settled force error [N] (NaN: no contact).
    """
    return {"force_ki": log.gain[2], "next_force_ki": log.next_gain[2], "lift_offs": int(log.lift_offs[2]),
            "settled_error": log.settled_error[2]}


def approach_values(log: ApproachLog) -> dict:
    """What the node reports of a guarded approach's trial (z): the reference at the touch [m] and the speed then
    [m/s], the low-passed peak [N], and what the next trial approaches with: the surface [m] and the speed [m/s].
    NaN where z saw no touch.
    """
    return {"touch_reference": log.touch_reference[2], "touch_speed": log.touch_speed[2],
            "touch_peak": log.touch_peak[2], "surface": log.surface[2], "approach_speed": log.speed[2],
            "lifted": bool(log.lifted[2])}


@dataclass(frozen=True)
class TrialResult:
    """What ending a trial gave: ``values`` of the iteration ``log`` (the z axis; None when nothing was learnt),
    and the step stamps [s] it ran from and to.
    """

    success: bool
    message: str
    values: dict | None = None
    log: IterationLog | None = None
    start: float | None = None
    end: float | None = None


class SupervisorRuntime:
    def __init__(self, core: HybridSupervisor, input_timeout: float, learning: bool,
                 schedule: SupervisorNodeParams | None = None) -> None:
        self.core = core
        self.input_timeout = input_timeout
        self.learning_wanted = learning
        core.params = replace(core.params, learning=False)   # the core learns only inside a trial
        self.desired: np.ndarray | None = None
        self.current: tuple[np.ndarray, float] | None = None          # x_c and its receive time [s]
        self.wrench: tuple[np.ndarray, float] | None = None           # reading and its receive time [s]
        self.last_reference: np.ndarray | None = None
        self.holding = False
        self.status, self.level = "waiting for x_d and x_c", WARN
        self.trial_started: float | None = None
        self._last_step: float | None = None
        self._schedule = schedule if schedule is not None and schedule.trial_start >= 0.0 else None
        self._next_trial = None if self._schedule is None or self._schedule.trial_origin != "stamps" else \
            self._schedule.trial_start
        self.ended: list[TrialResult] = []   # trials ended by the schedule, for the caller to report

    @classmethod
    def build(cls, impedance: ImpedanceParams, ilc: IlcParams, safety: SafetyParams, supervisor: SupervisorParams,
              node: SupervisorNodeParams, kinematics: HexaKinematics,
              approach: ApproachParams | None = None,
              force_loop: ForceLoopParams | None = None) -> "SupervisorRuntime":
        """The supervisor of these parameter sets, with the workspace check and the Jacobian of ``kinematics`` and
        the gearbox friction of motors.yaml.
        """
        friction = np.full(6, load_motors().gearbox.friction_torque)
        core = HybridSupervisor(impedance, safety, ilc, lambda pose: kinematics.inverse(pose, valid_mask=True)[1],
                                supervisor, approach, force_loop, kinematics.twist_jacobian, friction)
        return cls(core, node.input_timeout, supervisor.learning, node)

    @classmethod
    def from_values(cls, values: dict, kinematics: HexaKinematics) -> "SupervisorRuntime":
        """The supervisor the node builds from its parameter ``values`` (a graph's params file entry)."""
        return cls.build(from_values(ImpedanceParams, values, impedance_overrides(kinematics)),
                         from_values(IlcParams, values), from_values(SafetyParams, values),
                         from_values(SupervisorParams, values), from_values(SupervisorNodeParams, values),
                         kinematics, from_values(ApproachParams, values), from_values(ForceLoopParams, values))

    @property
    def effort(self) -> np.ndarray:
        """The torque per arm [N m] the motor PIDs add with the last x_r (the motor force path's); 0 while holding:
        the F/T reading or x_c stale, a refused step.
        """
        return np.zeros(6) if self.holding else self.core.joint_effort.copy()

    @property
    def force_axes(self) -> bool:
        return bool(self.core.admittance.selection.any())

    def set_desired(self, pose: np.ndarray, stamp: float) -> None:
        """x_d stamped ``stamp`` [s] (the first one sets the schedule's origin with ``trial_origin`` first_desired)."""
        if self.desired is None and self._schedule is not None and self._schedule.trial_origin == "first_desired":
            self._next_trial = stamp + self._schedule.trial_start
        self.desired = pose

    def set_current(self, pose: np.ndarray, now: float) -> None:
        self.current = (pose, now)

    def set_wrench(self, wrench: np.ndarray, now: float) -> None:
        self.wrench = (wrench, now)

    def set_supervisor_params(self, params: SupervisorParams) -> None:
        self.learning_wanted = params.learning
        self.core.params = replace(params, learning=params.learning and self.trial_started is not None)

    def _hold(self, status: str, level: int) -> None:
        self.status, self.level, self.holding = status, level, True

    def stale(self, now: float) -> bool:
        """Whether x_c, or with a force axis the F/T reading, is older than ``input_timeout`` at ``now`` [s]; if so,
        the hold starts. The node also asks between steps: with a force axis the steps come with the readings, so a
        silent sensor stops them, and only this check notices.
        """
        if self.current is None:
            return False
        timeout = self.input_timeout
        wrench_age = now - self.wrench[1] if self.force_axes and self.wrench is not None else 0.0
        if now - self.current[1] > timeout or wrench_age > timeout:
            self._hold(f"x_c or the F/T reading is older than {timeout} s: holding", ERROR)
            return True
        return False

    def step(self, stamp: float, now: float) -> np.ndarray | None:
        """x_r for the step stamped ``stamp`` [s], or None: no step (missing or stale inputs, refused: see
        ``status``; :meth:`held_reference` is then what to keep).
        """
        if self.desired is None or self.current is None:
            return None
        if self._schedule is not None:
            self._scheduled_trials(stamp)
        prev, self._last_step = self._last_step, stamp
        if prev is None or stamp <= prev:
            self.core.shaper.reset()
            dt = DEFAULT_DT
        else:
            dt = stamp - prev
        x_c = self.current[0]
        force = self.force_axes
        if self.stale(now):
            return None   # (the hold: no joint effort, :attr:`effort`)
        if self.wrench is None:
            if force:
                self.status, self.level = "no F/T reading yet: not commanding the force axes", WARN
                return None
            wrench = np.zeros(6)   # no axis is force-controlled: no force enters
        else:
            wrench = self.wrench[0]
        if self.holding:   # back from a hold: the force loop starts afresh (dt spans the hold: no rate limit in it)
            self.core.force_loop.reset()
        try:
            x_r = self.core.step(self.desired, x_c, wrench, dt)
        except ValueError as err:
            self._hold(f"refused: {err}", ERROR)
            return None
        st = self.core.state
        if st.safety == "collision":
            self.status, self.level = st.message, ERROR
        else:
            self.status, self.level = st.safety + (f"; reference clipped ({st.clipped})" if st.clipped else ""), OK
        self.last_reference, self.holding = x_r, False
        return x_r

    def held_reference(self, answer_every_tick: bool = True) -> np.ndarray | None:
        """What the robot keeps while no step runs: the last x_r. Before the first, x_c where every tick must be
        answered (lockstep: the graph waits for an x_r each tick), else nothing (None, also without x_c): the PIDs
        then hold their own start angle and meet the first x_r through their engagement ramp. (Republished on the
        wall clock, x_c at a hw graph's start was the sunk arms' pose, from which the first x_r came as a 0.2 rad step:
        12 V for 20 ms.)
        """
        if self.last_reference is not None:
            return self.last_reference
        return None if self.current is None or not answer_every_tick else self.current[0]

    # --- learning trials ----------------------------------------------------------------------------------
    def _scheduled_trials(self, stamp: float) -> None:
        """End the running trial and start the next one at their stamps (half a step early at most: stamps are
        whole nanoseconds).
        """
        sched, eps = self._schedule, DEFAULT_DT / 2
        if self.trial_started is not None and stamp >= self.trial_started + sched.trial_duration - eps:
            self.ended.append(self.stop_trial(stamp))
        if self._next_trial is not None and self.trial_started is None and stamp >= self._next_trial - eps:
            self.start_trial(stamp)
            self._next_trial = stamp + sched.trial_period if sched.trial_period > 0 else None

    def start_trial(self, now: float) -> str:
        self.trial_started = now
        self.core.params = replace(self.core.params, learning=self.learning_wanted)
        cleared = self.core.begin_trial()
        return (f"trial of iteration {self.core.learning.iteration} started"
                + ("" if cleared else " (in contact: the compliance offset is kept)")
                + ("" if self.learning_wanted else " (parameter learning is false: it will not learn)"))

    def stop_trial(self, now: float) -> TrialResult:
        if self.trial_started is None:
            return TrialResult(False, "no trial running: call ~/start_learning first")
        start, self.core.trial_duration = self.trial_started, now - self.trial_started
        log = self.core.end_trial(restart=False)   # the robot goes on from where it is
        self.trial_started = None
        self.core.params = replace(self.core.params, learning=False)
        if log is None:
            return TrialResult(True, "trial ended; learning is off: nothing learnt", start=start, end=now)
        values = iteration_values(log)
        if self.core.approach.active and self.core.approach_log is not None:
            values |= approach_values(self.core.approach_log)
        if self.core.force_loop.motor and self.core.gain_log is not None:
            values |= force_loop_values(self.core.gain_log)
        message = ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in values.items())
        return TrialResult(True, message, values, log, start, now)
