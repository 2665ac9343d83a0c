"""The touch task (hexa experiment touch): the per-iteration judging of a touch on synthetic traces, and the
command's records.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from measured import assert_measured

from hexa_cli.main import main as hexa_main
from hexa_control.experiments.contact_experiment import TrialRun
from hexa_control.experiments.touch_task import TouchTask, run_touch, touch_record
from hexa_sim.environment import Environment

RATE = 200.0


def synthetic(contact: np.ndarray, fz: np.ndarray, true_fz: np.ndarray | None = None) -> TrialRun:
    """A trial trace of ``len(contact)`` ticks: F/T F_z ``fz``, the true contact force's z ``true_fz`` (default
    1 N where ``contact``).
    """
    n = len(contact)
    zeros = np.zeros((n, 6))
    column = lambda z: np.column_stack([np.zeros(n), np.zeros(n), z])  # noqa: E731
    true = column(contact * 1.0 if true_fz is None else true_fz)
    return TrialRun(time=np.arange(n) / RATE, desired=zeros, current=zeros, reference=zeros, true_pose=zeros,
                    force=column(fz), torque=np.zeros((n, 3)), true_force=true, damping=np.full(n, 100.0),
                    stiffness=np.full(n, 0.1))


def test_a_bouncing_touch_is_judged_by_its_first_contact_losses_and_the_last_second():
    # 4 s: free 1 s, a first contact of 0.5 s peaking at 2.5 N, free 0.2 s, contact to 3.5 s, free 0.1 s, contact
    t = np.arange(int(4 * RATE)) / RATE
    contact = ((t >= 1.0) & (t < 1.5)) | ((t >= 1.7) & (t < 3.5)) | (t >= 3.6)
    fz = np.where(contact, 0.3, 0.0)
    true_fz = fz.copy()
    fz[int(1.2 * RATE)] = -2.5      # the knock, in the first contact, as the F/T reads it (|F_z| counts) ...
    true_fz[int(1.2 * RATE)] = 1.8  # ... and as the surface felt it
    fz[int(2.0 * RATE)] = true_fz[int(2.0 * RATE)] = 4.0    # a larger one later: not the first contact's
    rec = touch_record(3, 250.0, 125.0, synthetic(contact, fz, true_fz))
    assert rec.iteration == 3 and rec.damping == 250.0 and rec.stiffness == 125.0
    assert (rec.peak_force, rec.peak_force_ft) == (1.8, 2.5)
    assert rec.contact_losses == 2
    assert rec.contact_share_final == pytest.approx(0.9)            # 0.1 s of the last second free
    assert rec.final_force == pytest.approx(0.8 * 0.3)              # the last 0.5 s: 0.4 s of it at 0.3 N


def test_no_contact_is_no_peak_and_no_share():
    rec = touch_record(3, 250.0, 125.0, synthetic(np.zeros(400, dtype=bool), np.zeros(400)))
    assert (rec.peak_force, rec.peak_force_ft, rec.contact_losses, rec.contact_share_final, rec.final_force) == (
        0.0, 0.0, 0, 0.0, 0.0)


@pytest.mark.slow
def test_a_trial_missing_a_tick_in_the_bag_is_refused_naming_each_topics_count():
    """bag_trial judges a trial only on all its ticks: one topic without its first tick (a recorder that subscribed
    late) is an error that names the counts; complete, the trial has every tick of [start, end).
    """
    from hexa_control.experiments.touch_graph import TOPICS, bag_trial

    t = np.arange(0, 200) / RATE
    series = {topic: (t, np.zeros((len(t), 3 if "contact_force" in topic else 6))) for topic in TOPICS}
    assert len(bag_trial(series, 0.25, 0.75, 100.0, 1.0).time) == 100
    late = TOPICS[-1]
    series[late] = (t[1:], series[late][1][1:])
    assert len(bag_trial(series, 0.25, 0.75, 100.0, 1.0).time) == 100   # the trial does not need the first tick
    with pytest.raises(RuntimeError, match=f"the bag holds 99 of the 100 ticks .*'{late}': 99"):
        bag_trial(series, 0.0, 0.5, 100.0, 1.0)


def test_the_touch_command_writes_a_record_per_iteration(tmp_path):
    out = tmp_path / "touch.json"
    assert hexa_main(["experiment", "touch", "--iterations", "2", "--stiffness", "20000", "--height", "-0.339",
                      "--json", str(out)]) == 0
    records = json.loads(out.read_text())
    assert [r["iteration"] for r in records] == [1, 2]
    assert set(records[0]) >= {"iteration", "damping", "stiffness", "peak_force", "final_force",
                                "contact_share_final", "contact_losses", "peak_force_ft"}
    # the first trial knows no surface: it meets the stiff obstacle at x_d's speed and knocks well above f_d; the
    # second creeps to the surface it learnt (where x_c was at that fast touch: 0.45 mm above where x_c is at a
    # creeping one) at 0.3 mm/s, touches at 3.6 s of 4.5 and is still pressing toward f_d at the end. Measured
    # (2026-12-25; before, at 0.6 mm/s and the surface learnt in the reference: peaks 2.767 and 0.669 N, finals
    # 0.285 and 0.288 N, in contact 100 % of both last seconds)
    assert_measured("peaks [N]", [r["peak_force"] for r in records], [2.767, 0.609])
    assert_measured("finals [N]", [r["final_force"] for r in records], [0.269, 0.190])
    assert_measured("contact shares", [r["contact_share_final"] for r in records], [1.0, 0.905], rel=0.01)
    assert [r["contact_losses"] for r in records] == [0, 0]
    # the same task from Python gives the same records
    python = run_touch(TouchTask(environment=Environment(kind="flat", height=-0.339, stiffness=20000.0), iterations=2))
    assert python.as_dicts() == records


@pytest.mark.slow
@pytest.mark.graph
@pytest.mark.lockstep
def test_the_touch_through_the_graph_is_the_in_process_touch(capsys):
    assert hexa_main(["experiment", "touch", "--iterations", "2", "--graph"]) == 0
    out = capsys.readouterr().out
    assert "the graph's records are identical to the in-process ones" in out


def test_the_touch_command_refuses_a_bad_obstacle_and_iterations(capsys):
    assert hexa_main(["experiment", "touch", "--slope", "0.1"]) == 2
    assert "has no slope" in capsys.readouterr().err
    assert hexa_main(["experiment", "touch", "--iterations", "0"]) == 2
    assert "--iterations must be >= 1" in capsys.readouterr().err
    assert hexa_main(["experiment", "touch", "--bag", "somewhere"]) == 2
    assert "--bag needs --graph" in capsys.readouterr().err
