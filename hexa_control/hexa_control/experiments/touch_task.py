"""The touch task (``hexa experiment touch``): the impedance learning of z on one obstacle the controller is not
told of (it has only the F/T sensor and the encoders), judged per iteration as a user judges a touch: how hard
the first contact knocks, the force held at the end, and whether the plate stays on the surface.

Each trial is the contact experiment's touch (:class:`~.contact_experiment.TouchTrial`: 14 mm down in 2 s, a 2 s
dwell) run by the lockstep sim graph in one process. The force axis approaches as ``approach`` says
(hexa_control.approach: 'guarded', the default, learns where the surface is and how fast to meet it; 'follow' is
the paper's impedance from the start). The simulator's true contact force tells contact apart and measures the
knock (the judging only: the controller never sees it); the F/T sensor's noise (0.15 N RMS on F_z) would add about
0.5 N to any peak of its reading over a dwell, so its peak is reported beside the true one.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from functools import lru_cache

import numpy as np

from hexa_description import load_geometry
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

from ..approach import ApproachParams
from ..force_loop import ForceLoopParams
from ..ilc import IlcParams
from .closed_loop import ClosedLoop
from .contact_experiment import (
    SETTLE,
    ContactConfig,
    IlcRun,
    RobotVariant,
    TouchTrial,
    TrialRun,
    contact_parameters,
    run_ilc,
    z_impedance,
)

__all__ = ["FINAL_WINDOW", "REST_WINDOW", "SHARE_WINDOW", "TASK_OPTIONS", "TouchTask", "TouchRecord", "TouchGoals",
           "TouchResult", "below_tool", "tool_at_rest", "touch_record", "touch_config", "touch_task", "run_touch"]

FINAL_WINDOW = 0.5   # [s] at the end of a trial: the final force is F_z's mean over it (as the learning's)
REST_WINDOW = TouchTrial().hold   # [s] at the start of a trial, at rest at home after the last touch
SHARE_WINDOW = 1.0   # [s] at the end of a trial: the contact share is judged over it


@dataclass(frozen=True)
class TouchTask:
    """The obstacle, f_d [N] (up on the plate), the learning law, the iterations, B_d^1 = K_d^1 in the paper's
    units (N s/mm, N/mm), the force axis's approach (hexa_control.approach.APPROACH_MODES), its force path
    (hexa_control.force_loop.FORCE_PATHS: 'motor', below the position loops, by default) and the robot it runs on.
    """

    environment: Environment = field(default_factory=lambda: Environment(kind="flat", height=-0.337))
    force_desired: float = 0.3
    law: str = "normalised"
    iterations: int = 15
    initial: float = 1.0
    approach: str = "guarded"
    force_path: str = "motor"
    robot: RobotVariant = field(default_factory=RobotVariant)

    def __post_init__(self) -> None:
        if self.force_path == "motor" and self.approach != "guarded":
            raise ValueError(f"force path 'motor' needs the guarded approach, got {self.approach!r} (use "
                             "--force-path impedance for the paper's)")


@dataclass(frozen=True)
class TouchRecord:
    """One iteration, z only, SI: the B_d [N s/m] and K_d [N/m] it ran with; the largest |F_z| of the true contact
    force during the first contact [N] (and of the F/T reading, ``peak_force_ft``); the F/T F_z's mean over the
    last FINAL_WINDOW [N]; the share of the last SHARE_WINDOW in contact; how many times contact was lost after the
    first touch; ``rest_error`` the largest |z of x_c - x_d| [m] over the first REST_WINDOW of the trial, at rest at
    home after the last touch (free space: the plate back at x_d). F_z of the F/T reading is in {O}.
    """

    iteration: int
    damping: float
    stiffness: float
    peak_force: float
    final_force: float
    contact_share_final: float
    contact_losses: int
    peak_force_ft: float
    rest_error: float


def tool_at_rest(kinematics: HexaKinematics | None = None, robot: RobotVariant | None = None) -> float:
    """The height [m] in {O} of the tool's lowest point with ``robot`` (default: the nominal one) resting at home,
    measured on the plant (free space, SETTLE s and as long again): the plate hangs below its reference by the
    gearboxes' play and the loops' static error under gravity (about 1 mm).
    """
    kin = kinematics or HexaKinematics()
    setup = ContactConfig(environment=Environment(kind="free"), robot=robot or RobotVariant())
    loop = ClosedLoop.of(contact_parameters(setup, z_impedance(kin, 1000.0, 1000.0), IlcParams(), 1))
    loop.run(2 * SETTLE)
    inertia = load_geometry().inertia
    return float(loop.plant.plate_pose()[2] + inertia.tool_offset[2] - inertia.tool_radius)


@lru_cache(maxsize=64)
def _resting(robot: RobotVariant) -> float:
    return tool_at_rest(robot=robot)


def below_tool(depth: float, resting: float | None = None, robot: RobotVariant | None = None,
               **environment) -> Environment:
    """An obstacle whose surface (at x = y = 0) is ``depth`` [m] below the tool at rest (``resting``, default
    :func:`tool_at_rest` of ``robot``, measured once per variant); ``environment``: the Environment's other fields
    (kind flat by default).
    """
    top = _resting(robot or RobotVariant()) if resting is None else resting
    return Environment(**{"kind": "flat", **environment, "height": top - depth})


# the task's options, as ``hexa experiment touch`` and ``hexa sweep touch`` name them (underscored), with their
# defaults: TouchTask's, its obstacle's and the nominal robot's; height and depth None (one of them places the
# obstacle; neither: TouchTask's default height). The command's parser repeats them (it loads no simulator to
# build its help): tests/test_sweep.py checks that it does.
TASK_OPTIONS = ({"environment": TouchTask().environment.kind, "height": None, "depth": None}
                | {k: getattr(Environment(), k) for k in ("stiffness", "damping", "slope", "direction")}
                | {k: getattr(TouchTask(), k) for k in ("force_desired", "law", "iterations", "initial", "approach",
                                                        "force_path")}
                | RobotVariant().values())


def touch_task(**options) -> TouchTask:
    """The task of ``options`` (TASK_OPTIONS' names; the others at their defaults). ValueError for an unknown
    name, both a height and a depth, or a value its class refuses (naming the command line's option where one
    applies).
    """
    unknown = sorted(set(options) - set(TASK_OPTIONS))
    if unknown:
        raise ValueError(f"unknown touch task options {unknown}; allowed: {sorted(TASK_OPTIONS)}")
    o = TASK_OPTIONS | options
    if o["height"] is not None and o["depth"] is not None:
        raise ValueError(f"give the obstacle's height or its depth, not both (got {o['height']} and {o['depth']} m)")
    if o["iterations"] < 1:
        raise ValueError(f"--iterations must be >= 1, got {o['iterations']}")
    robot = RobotVariant(**{k: o[k] for k in ("motor_spread", "friction_torque", "backlash", "ft_noise_scale",
                                              "seed")})
    obstacle = {k: o[k] for k in ("slope", "direction", "stiffness", "damping")} | {"kind": o["environment"]}
    if o["depth"] is not None:
        env = below_tool(o["depth"], robot=robot, **obstacle)
    else:
        env = Environment(height=TouchTask().environment.height if o["height"] is None else o["height"], **obstacle)
    return TouchTask(environment=env, force_desired=o["force_desired"], law=o["law"], iterations=o["iterations"],
                     initial=o["initial"], approach=o["approach"], force_path=o["force_path"], robot=robot)


def touch_record(iteration: int, damping: float, stiffness: float, run: TrialRun) -> TouchRecord:
    """The record of one trial: the iteration, the B_d [N s/m] and K_d [N/m] of z it ran with, its trace ``run``."""
    contact = np.linalg.norm(run.true_force, axis=1) > 0.0
    fz = run.force[:, 2]
    rest = run.time < REST_WINDOW - 1e-9
    period = float(run.time[1] - run.time[0])
    end = float(run.time[-1]) + period
    peak, peak_ft, losses = 0.0, 0.0, 0
    if contact.any():
        first = int(np.argmax(contact))
        left = np.flatnonzero(~contact[first:])   # samples after the first touch out of contact
        first_end = first + (int(left[0]) if left.size else len(contact) - first)
        peak = float(np.abs(run.true_force[first:first_end, 2]).max())
        peak_ft = float(np.abs(fz[first:first_end]).max())
        losses = int(np.count_nonzero(contact[first:-1] & ~contact[first + 1:]))
    return TouchRecord(iteration=iteration, damping=damping, stiffness=stiffness, peak_force=peak,
                       final_force=float(fz[run.time >= end - FINAL_WINDOW - 1e-9].mean()),
                       contact_share_final=float(contact[run.time >= end - SHARE_WINDOW - 1e-9].mean()),
                       contact_losses=losses, peak_force_ft=peak_ft,
                       rest_error=float(np.abs(run.current[rest, 2] - run.desired[rest, 2]).max()))


@dataclass(frozen=True)
class TouchGoals:
    """The touch's four goals (issue 29's): the final force within ``final_tolerance`` [N] of f_d (or within
    ``final_share`` of f_d, whichever is larger), the first contact's true peak at most ``peak`` [N], in contact at
    least ``contact_share`` of the last second, and no contact lost after the first touch.
    """

    final_tolerance: float = 0.1
    final_share: float = 0.05
    peak: float = 1.0
    contact_share: float = 0.95

    NAMES = ("final", "peak", "contact", "losses")

    def met(self, record: TouchRecord, force_desired: float) -> dict[str, bool]:
        """{goal: met} of one iteration's ``record`` toward f_d = ``force_desired`` [N]."""
        tolerance = max(self.final_tolerance, self.final_share * abs(force_desired))
        return {"final": abs(record.final_force - force_desired) <= tolerance,
                "peak": record.peak_force <= self.peak,
                "contact": record.contact_share_final >= self.contact_share,
                "losses": record.contact_losses == 0}


@dataclass(frozen=True)
class TouchResult:
    task: TouchTask
    records: list[TouchRecord]
    ilc: IlcRun

    def as_dicts(self) -> list[dict]:
        return [asdict(r) for r in self.records]


def touch_config(task: TouchTask) -> ContactConfig:
    """The contact setup of the task: the touch trial, its obstacle, its approach, its force path and its robot."""
    return ContactConfig(environment=task.environment, approach=ApproachParams(approach=task.approach),
                         force_loop=ForceLoopParams(force_path=task.force_path), robot=task.robot)


def run_touch(task: TouchTask, progress=None, kinematics: HexaKinematics | None = None) -> TouchResult:
    """The task's learning, in-process; ``progress(k)`` after each iteration."""
    run = run_ilc(task.initial, IlcParams(law=task.law), task.iterations, touch_config(task),
                  keep=range(1, task.iterations + 1), kinematics=kinematics, progress=progress,
                  force_desired=task.force_desired)
    records = [touch_record(log.iteration, float(log.damping[2]), float(log.stiffness[2]), run.traces[log.iteration])
               for log in run.logs]
    return TouchResult(task, records, run)
