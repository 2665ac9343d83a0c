"""The touch task (``hexa experiment touch``): the impedance learning of z on one obstacle the controller is not
told of (it has only the F/T sensor and the encoders), judged per iteration as a user judges a touch: how hard
the first contact knocks, the force held at the end, and whether the plate stays on the surface.

Each trial is the contact experiment's touch (:class:`~.contact_experiment.TouchTrial`: 14 mm down in 2 s, a 2 s
dwell) run by the lockstep sim graph in one process; the simulator's true contact force tells contact apart
(the judging only: the controller never sees it).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

from ..ilc import IlcParams, IterationLog
from .contact_experiment import ContactSetup, IlcRun, TrialRun, run_ilc

__all__ = ["FINAL_WINDOW", "SHARE_WINDOW", "TouchTask", "TouchRecord", "TouchResult", "touch_record", "run_touch"]

FINAL_WINDOW = 0.5   # [s] at the end of a trial: the final force is F_z's mean over it (as the learning's)
SHARE_WINDOW = 1.0   # [s] at the end of a trial: the contact share is judged over it


@dataclass(frozen=True)
class TouchTask:
    """The obstacle, f_d [N] (up on the plate), the learning law, the iterations and B_d^1 = K_d^1 in the paper's
    units (N s/mm, N/mm).
    """

    environment: Environment = field(default_factory=lambda: Environment(kind="flat", height=-0.337))
    force_desired: float = 0.3
    law: str = "normalised"
    iterations: int = 15
    initial: float = 1.0


@dataclass(frozen=True)
class TouchRecord:
    """One iteration, z only, SI: the B_d [N s/m] and K_d [N/m] it ran with; the largest |F_z| during the first
    contact [N]; F_z's mean over the last FINAL_WINDOW [N]; the share of the last SHARE_WINDOW in contact; how many
    times contact was lost after the first touch. F_z is the F/T reading in {O}.
    """

    iteration: int
    damping: float
    stiffness: float
    peak_force: float
    final_force: float
    contact_share_final: float
    contact_losses: int


def touch_record(log: IterationLog, run: TrialRun) -> TouchRecord:
    """The record of one trial: its learning ``log`` and its trace ``run``."""
    contact = np.linalg.norm(run.true_force, axis=1) > 0.0
    fz = run.force[:, 2]
    period = float(run.time[1] - run.time[0])
    end = float(run.time[-1]) + period
    peak, losses = 0.0, 0
    if contact.any():
        first = int(np.argmax(contact))
        left = np.flatnonzero(~contact[first:])   # samples after the first touch out of contact
        first_end = first + (int(left[0]) if left.size else len(contact) - first)
        peak = float(np.abs(fz[first:first_end]).max())
        losses = int(np.count_nonzero(contact[first:-1] & ~contact[first + 1:]))
    return TouchRecord(iteration=log.iteration, damping=float(log.damping[2]), stiffness=float(log.stiffness[2]),
                       peak_force=peak, final_force=float(fz[run.time >= end - FINAL_WINDOW - 1e-9].mean()),
                       contact_share_final=float(contact[run.time >= end - SHARE_WINDOW - 1e-9].mean()),
                       contact_losses=losses)


@dataclass(frozen=True)
class TouchResult:
    records: list[TouchRecord]
    ilc: IlcRun

    def as_dicts(self) -> list[dict]:
        return [asdict(r) for r in self.records]


def run_touch(task: TouchTask, progress=None, kinematics: HexaKinematics | None = None) -> TouchResult:
    """The task's learning, in-process; ``progress(k)`` after each iteration."""
    run = run_ilc(task.initial, IlcParams(law=task.law), task.iterations, ContactSetup(environment=task.environment),
                  keep=range(1, task.iterations + 1), kinematics=kinematics, progress=progress,
                  force_desired=task.force_desired)
    return TouchResult([touch_record(log, run.traces[log.iteration]) for log in run.logs], run)
