"""The touch task (hexa experiment touch): the per-iteration judging of a touch on synthetic traces, and the
command's records.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from hexa_control.experiments.contact_experiment import TrialRun
from hexa_control.experiments.touch_task import TouchTask, run_touch, touch_record
from hexa_control.ilc import IterationLog
from hexa_msgs_py.cli.main import main as hexa_main
from hexa_sim.environment import Environment

RATE = 200.0


def synthetic(contact: np.ndarray, fz: np.ndarray) -> TrialRun:
    """A trial trace of ``len(contact)`` ticks: true contact where ``contact`` (1 N along z), F/T F_z ``fz``."""
    n = len(contact)
    zeros = np.zeros((n, 6))
    force = np.column_stack([np.zeros(n), np.zeros(n), fz])
    return TrialRun(time=np.arange(n) / RATE, desired=zeros, current=zeros, reference=zeros, true_pose=zeros,
                    force=force, torque=np.zeros((n, 3)), true_force=force * 0 + contact[:, None] * [0, 0, 1.0],
                    damping=np.full(n, 100.0), stiffness=np.full(n, 0.1))


def log(iteration: int = 3) -> IterationLog:
    six = np.array([0.0, 0.0, 250.0, 0.0, 0.0, 0.0])
    return IterationLog(iteration=iteration, damping=six, stiffness=six / 2, next_damping=six, next_stiffness=six,
                        peak_force=six, final_force=six, position_error=six, beta=(1.0, 1.0),
                        check=(six, six), contact=10)


def test_a_bouncing_touch_is_judged_by_its_first_contact_losses_and_the_last_second():
    # 4 s: free 1 s, a first contact of 0.5 s peaking at 2.5 N, free 0.2 s, contact to 3.5 s, free 0.1 s, contact
    t = np.arange(int(4 * RATE)) / RATE
    contact = ((t >= 1.0) & (t < 1.5)) | ((t >= 1.7) & (t < 3.5)) | (t >= 3.6)
    fz = np.where(contact, 0.3, 0.0)
    fz[int(1.2 * RATE)] = -2.5   # the knock, in the first contact (|F_z| counts)
    fz[int(2.0 * RATE)] = 4.0    # a larger one later: not the first contact's
    rec = touch_record(log(), synthetic(contact, fz))
    assert rec.iteration == 3 and rec.damping == 250.0 and rec.stiffness == 125.0
    assert rec.peak_force == 2.5
    assert rec.contact_losses == 2
    assert rec.contact_share_final == pytest.approx(0.9)            # 0.1 s of the last second free
    assert rec.final_force == pytest.approx(0.8 * 0.3)              # the last 0.5 s: 0.4 s of it at 0.3 N


def test_no_contact_is_no_peak_and_no_share():
    rec = touch_record(log(), synthetic(np.zeros(400, dtype=bool), np.zeros(400)))
    assert (rec.peak_force, rec.contact_losses, rec.contact_share_final, rec.final_force) == (0.0, 0, 0.0, 0.0)


@pytest.mark.slow
def test_the_touch_command_writes_a_record_per_iteration(tmp_path):
    out = tmp_path / "touch.json"
    assert hexa_main(["experiment", "touch", "--iterations", "2", "--stiffness", "20000", "--height", "-0.339",
                      "--json", str(out)]) == 0
    records = json.loads(out.read_text())
    assert [r["iteration"] for r in records] == [1, 2]
    assert set(records[0]) >= {"iteration", "damping", "stiffness", "peak_force", "final_force",
                                "contact_share_final", "contact_losses"}
    # the first trial presses the stiff obstacle with B_d = K_d = 1000: in contact at the end, well above f_d
    assert records[0]["contact_share_final"] == 1.0 and records[0]["final_force"] > 1.0
    # the same task from Python gives the same records
    python = run_touch(TouchTask(environment=Environment(kind="flat", height=-0.339, stiffness=20000.0), iterations=2))
    assert python.as_dicts() == records


def test_the_touch_command_refuses_a_bad_obstacle_and_iterations(capsys):
    assert hexa_main(["experiment", "touch", "--slope", "0.1"]) == 2
    assert "has no slope" in capsys.readouterr().err
    assert hexa_main(["experiment", "touch", "--iterations", "0"]) == 2
    assert "--iterations must be >= 1" in capsys.readouterr().err
