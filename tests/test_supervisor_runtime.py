"""The supervisor's trial schedule (hexa_control.supervisor_runtime): on the stamps' clock (lockstep), or counted
from the first x_d (wall time: the hw graph, where the trajectory starts once the graph is up).
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_control.supervisor_runtime import SupervisorRuntime
from hexa_kinematics import HexaKinematics

DT = 0.005


def trials(origin: str, first: float) -> list[tuple[float, float]]:
    """(start, end) of the trials scheduled at 0.5 s, 1 s long, every 2 s, with x_d from stamp ``first`` on."""
    kin = HexaKinematics()
    runtime = SupervisorRuntime.from_values({"trial_start": 0.5, "trial_duration": 1.0, "trial_period": 2.0,
                                             "trial_origin": origin}, kin)
    home = kin.geometry.home_pose
    for k in range(1200):
        t = first + k * DT
        runtime.set_desired(home, t)
        runtime.set_current(home, t)
        runtime.step(t, t)
    return [(r.start, r.end) for r in runtime.ended]


def test_trials_count_from_the_first_desired_pose_on_wall_time():
    got = trials("first_desired", 1.8e9)   # an epoch stamp
    assert [s - 1.8e9 for s, _ in got] == pytest.approx([0.5, 2.5, 4.5], abs=DT)
    assert all(e - s == pytest.approx(1.0, abs=DT) for s, e in got)


def test_trials_on_the_stamps_clock_start_at_their_stamps():
    assert [s for s, _ in trials("stamps", 0.0)] == pytest.approx([0.5, 2.5, 4.5], abs=DT)
    late = trials("stamps", 100.0)   # the stamps began long after trial_start: the first trial starts at once
    assert late[0][0] == pytest.approx(100.0)


def test_an_unknown_origin_is_refused():
    with pytest.raises(ValueError, match="trial_origin"):
        SupervisorRuntime.from_values({"trial_origin": "boot"}, HexaKinematics())


def test_a_silent_ft_sensor_is_noticed_between_steps_and_the_last_reference_held():
    """With a force axis the node steps on each F/T reading: when the sensor falls silent no step comes, and the
    check between steps starts the hold on the last x_r instead (never a step on an invented reading).
    """
    kin = HexaKinematics()
    runtime = SupervisorRuntime.from_values({"selection": [0, 0, 1, 0, 0, 0], "input_timeout": 0.2}, kin)
    home = kin.geometry.home_pose
    for k in range(100):
        t = k * DT
        runtime.set_desired(home, t)
        runtime.set_current(home, t)
        runtime.set_wrench(np.zeros(6), t)
        assert runtime.step(t, t) is not None
    last = runtime.last_reference.copy()
    t_last = 99 * DT
    assert not runtime.stale(t_last + 0.15) and not runtime.holding
    runtime.set_current(home, t_last + 0.25)   # the encoders go on; the F/T reading does not
    assert runtime.stale(t_last + 0.25) and runtime.holding and runtime.level == 2
    assert "F/T reading is older than 0.2 s" in runtime.status
    assert np.array_equal(runtime.held_reference(), last)
