"""The position loop's modes (hexa_control.position_loop): what settle_stop, double_loop and continuous do with a
measurement that settles and then slides, driven step by step (no plant: the inputs are set by the test).
"""
from __future__ import annotations

import math

import pytest

from hexa_control.pid import Pid, PidParams
from hexa_control.position_loop import LoopParams, PositionLoop
from hexa_msgs_py.spec import check

GAINS = PidParams(kp=40.0, ki=100.0, kd=0.5, kff=0.9)
DT = 0.005
TOL = 0.0032


def loop(mode: str, **kw) -> PositionLoop:
    return PositionLoop(GAINS, LoopParams(mode=mode, tolerance=TOL, recheck_threshold=TOL, settle_time=0.02,
                                          recheck_delay=0.05, **kw))


def run(lp: PositionLoop, t0: float, seconds: float, reference: float, measurement: float) -> list[float]:
    """Updates every DT for ``seconds`` with fixed inputs; the voltages."""
    return [lp.update(t0 + k * DT, reference, measurement, DT) for k in range(int(round(seconds / DT)))]


@pytest.mark.parametrize("mode", ["settle_stop", "double_loop"])
def test_a_loop_stops_at_0_v_once_the_target_is_held_within_tolerance(mode):
    lp = loop(mode)
    assert lp.state.phase == "driving" and lp.state.loop == 1
    assert run(lp, 0.0, 0.1, 1.0, 0.99)[-1] != 0.0, "1 cm rad away: driving"
    volts = run(lp, 0.1, 0.1, 1.0, 1.0 + 0.5 * TOL)
    stopped_after = next(k for k, v in enumerate(volts) if v == 0.0) * DT
    assert 0.02 - 1e-9 <= stopped_after <= 0.02 + DT + 1e-9, "stops after settle_time within the tolerance"
    assert all(v == 0.0 for v in volts[int(round(stopped_after / DT)):])
    assert lp.state.settled and lp.state.target == 1.0


def test_settle_stop_leaves_a_slide_uncorrected_until_the_next_target():
    lp = loop("settle_stop")
    run(lp, 0.0, 0.1, 1.0, 1.0)
    assert lp.state.settled
    assert set(run(lp, 0.1, 1.0, 1.0, 1.0 + 5 * TOL)) == {0.0}, "slid 5 tolerances: still 0 V"
    assert lp.state.settled and lp.state.corrections == 0
    v = lp.update(1.1, 1.0 + 1.5 * TOL, 1.0 + 5 * TOL, DT)  # the reference moved beyond the tolerance
    assert v < 0.0 and lp.state.phase == "driving" and lp.state.loop == 1


def test_double_loop_corrects_a_slide_after_the_delay_with_a_second_loop():
    lp = loop("double_loop")
    run(lp, 0.0, 0.025, 1.0, 1.0)  # within tolerance from t = 0: stops at t = 0.02 s
    assert lp.state.settled
    volts = run(lp, 0.025, 0.045, 1.0, 1.0 + 3 * TOL)  # slid 3 tolerances; recheck due at 0.02 + 0.05 s
    assert set(volts) == {0.0}, "within the recheck delay nothing is done"
    assert lp.update(0.07, 1.0, 1.0 + 3 * TOL, DT) < 0.0, "after the delay the second loop drives back"
    assert lp.state.phase == "driving" and lp.state.loop == 2 and lp.state.corrections == 1


def test_double_loop_leaves_a_slide_within_the_threshold_alone():
    lp = loop("double_loop")
    run(lp, 0.0, 0.1, 1.0, 1.0)
    assert set(run(lp, 0.1, 1.0, 1.0, 1.0 + 0.9 * TOL)) == {0.0}
    assert lp.state.corrections == 0


def test_continuous_is_the_pid_itself():
    lp, pid = loop("continuous"), Pid(GAINS)
    for k in range(200):
        ref, meas = 1.0 + 0.01 * math.sin(k * 0.1), 1.0 + 0.01 * math.sin(k * 0.1 - 0.3)
        assert lp.update(k * DT, ref, meas, DT, 0.02) == pid.update(ref, meas, DT, 0.02)
    assert lp.state.phase == "tracking" and lp.state.loops == 0


def test_a_new_mode_starts_afresh_and_bad_input_changes_nothing():
    lp = loop("double_loop")
    run(lp, 0.0, 0.1, 1.0, 1.0)
    lp.set_params(loop=LoopParams(mode="continuous"))
    assert lp.state.phase == "tracking" and lp.pid.integral == 0.0
    lp.set_params(loop=LoopParams(mode="settle_stop"))
    before = (lp.state, lp.pid.integral)
    with pytest.raises(ValueError, match="finite"):
        lp.update(0.2, float("nan"), 1.0, DT)
    assert (lp.state, lp.pid.integral) == before
    assert "not one of" in check(LoopParams, "mode", "normal")
    assert "outside" in check(LoopParams, "tolerance", -0.1)


@pytest.mark.parametrize("resume", [True, False])
def test_a_new_loop_resumes_the_integral_or_starts_from_zero(resume):
    lp = loop("settle_stop", resume_integral=resume)
    run(lp, 0.0, 0.2, 1.0, 0.995)  # 1.6 tolerances short: the integral builds
    built = lp.pid.integral
    assert built > 0.0 and lp.state.phase == "driving"
    run(lp, 0.2, 0.05, 1.0, 1.0)  # reached: stopped, the integral frozen
    assert lp.state.settled and lp.pid.integral == pytest.approx(built, abs=GAINS.ki * TOL * 0.05)
    stopped_integral = lp.pid.integral
    lp.update(0.3, 1.01, 1.0, DT)  # a new target
    assert lp.state.phase == "driving"
    expected = stopped_integral if resume else 0.0
    assert lp.pid.integral == pytest.approx(expected + GAINS.ki * 0.01 * DT)


def test_a_stopped_loop_refuses_bad_input_without_starting_a_loop():
    lp = loop("double_loop")
    run(lp, 0.0, 0.1, 1.0, 1.0)
    before = lp.state
    for args in ((0.2, 1.1, 1.0, DT, float("nan")), (0.2, 1.1, 1.0, 0.0, 0.0)):
        with pytest.raises(ValueError, match="finite and dt > 0"):
            lp.update(*args)
        assert lp.state == before


def test_new_gains_while_stopped_keep_the_integral_a_next_loop_resumes():
    lp = loop("settle_stop")
    run(lp, 0.0, 0.2, 1.0, 0.995)
    run(lp, 0.2, 0.05, 1.0, 1.0)
    held = lp.pid.integral
    assert lp.state.settled and held > 0.0
    lp.set_params(pid=PidParams(kp=80.0, ki=100.0, kd=2.0, kff=0.9))
    assert lp.pid.integral == held
