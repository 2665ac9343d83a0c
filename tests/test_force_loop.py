"""The force path below the position loops (hexa_control.force_loop): the loop's limits, the wrench's way to the arms
through J^T, the supervisor's safety on it, and the PID's torque-to-voltage step.
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_control.force_loop import LIFT_OFF, SETTLE_TIME, ForceLoop, ForceLoopParams
from hexa_control.motor_controller import MotorController
from hexa_control.pid import PidParams
from hexa_control.position_loop import LoopParams
from hexa_control.supervisor_runtime import SupervisorRuntime
from hexa_description import load_motors
from hexa_kinematics import HexaKinematics

DT = 0.005
Z = np.array([False, False, True, False, False, False])


UP = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])   # u: the surface pushes the plate up
BELOW = np.full(6, -0.01)   # the learnt surface, 10 mm below


def run(loop: ForceLoop, error: float, seconds: float, engaged=Z, pressed: float = 1.0) -> list[float]:
    """w_z over ``seconds`` of a constant force error [N], in contact (``pressed`` above the 0.2 N touch force)."""
    out = []
    for _ in range(int(round(seconds / DT))):
        out.append(float(loop.step(engaged, np.where(Z, pressed, 0.0), 0.2, UP, BELOW, np.where(Z, error, 0.0),
                                   np.zeros(6), DT)[2]))
    return out


def test_the_integral_stops_at_the_limit_and_leaves_it_at_once_when_the_error_turns():
    p = ForceLoopParams(force_path="motor", force_kp=0.0, force_ki=10.0, force_limit=2.0)
    loop = ForceLoop(p)
    w = run(loop, 1.0, 10.0)   # a force too small for 10 s: it would wind up to -100 N without the clamp
    assert min(w) == pytest.approx(-2.0) and w[-1] == pytest.approx(-2.0)
    back = run(loop, -1.0, 0.5)
    # from the limit the integral comes back at k_i |f_e| = 10 N/s: through 0 after 0.2 s, not after 10 s
    crossing = next(k for k, v in enumerate(back) if v > 0.0) * DT
    assert crossing == pytest.approx(0.2, abs=2 * DT)


def test_the_wrench_is_rate_limited_and_decays_to_zero_at_that_rate_when_disengaged():
    p = ForceLoopParams(force_path="motor", force_kp=5.0, force_ki=0.0, force_limit=10.0, force_rate=100.0,
                        force_ki_range=(0.0, 240.0))
    loop = ForceLoop(p)
    w = np.array(run(loop, 1.0, 0.2))   # a 5 N step asked at once
    assert np.abs(np.diff(np.concatenate([[0.0], w]))).max() <= 100.0 * DT + 1e-12
    assert w[-1] == pytest.approx(-5.0)
    off = np.array(run(loop, 1.0, 0.2, engaged=np.zeros(6, dtype=bool)))
    assert np.abs(np.diff(np.concatenate([[w[-1]], off]))).max() <= 100.0 * DT + 1e-12
    assert off[-1] == 0.0 and loop.integral[2] == 0.0
    assert not loop.friction().any()   # no compensation on an axis not engaged


def test_out_of_contact_the_wrench_is_zero_and_the_reference_approaches_the_surface_decelerating():
    """A lift-off (the low-passed force below LIFT_OFF of the touch force) hands the axis back to the approach: no
    push in free space; the reference moves toward the learnt surface, fast far above it, at engage_speed near it.
    """
    p = ForceLoopParams(force_path="motor", force_kp=0.0, force_ki=10.0)
    loop = ForceLoop(p)
    run(loop, 0.3, 0.5)   # in contact, pressing
    assert loop.contact[2] and loop.wrench[2] < 0.0
    run(loop, 0.3, 0.1, pressed=0.2 * LIFT_OFF + 0.01)   # below the touch force, above the lift-off: in contact
    assert loop.contact[2]
    run(loop, 0.3, 0.1, pressed=0.2 * LIFT_OFF - 0.01)
    assert not loop.contact[2] and loop.wrench[2] == 0.0 and loop.integral[2] == 0.0
    assert loop.friction()[2] == pytest.approx(-p.approach_compensation)   # toward the surface: down
    surface = np.full(6, -0.005)
    heights = []
    current = np.zeros(6)
    for _ in range(800):   # the position loops carry the plate: x_c is the last reference
        loop.step(Z, np.zeros(6), 0.2, UP, surface, np.where(Z, 0.3, 0.0), current, DT)
        heights.append(loop.follow[2] - surface[2])
        current = loop.follow.copy()
    speed = -np.diff(heights) / DT
    # the speed is planned on x_c's height above the surface (the reference's of the step before)
    assert speed[0] == pytest.approx(np.sqrt(2 * p.engage_deceleration * (heights[0] - p.creep_height)), rel=0.02)
    assert speed[-1] == pytest.approx(p.engage_speed) and heights[-1] < p.creep_height


def test_in_contact_the_reference_follows_the_encoders_through_the_low_pass():
    loop = ForceLoop(ForceLoopParams(force_path="motor", reference_cutoff_hz=2.0))
    current = np.zeros(6)
    pressed = np.where(Z, 1.0, 0.0)
    loop.step(Z, pressed, 0.2, UP, BELOW, np.zeros(6), current, DT)
    current = np.full(6, 1e-3)   # every axis moves 1 mm
    for _ in range(int(0.5 / DT)):
        loop.step(Z, pressed, 0.2, UP, BELOW, np.zeros(6), current, DT)
    # the engaged axis lags as a first-order of 2 Hz (exp(-2 pi 2 0.5) = 0.2 % left); the others are x_c itself
    assert loop.follow[2] == pytest.approx(1e-3 * (1.0 - np.exp(-2 * np.pi * 2.0 * 0.5)), rel=0.02)
    assert np.array_equal(loop.follow[~Z], current[~Z])


@pytest.mark.parametrize(("pressed", "error", "factor"), [
    ((1.0, 0.0, 1.0), 0.3, 0.5),   # a lift-off, then back in contact, still off f_d: halved (the lift-off rules)
    ((1.0,), 0.2, 2.0),            # settled 0.2 N off f_d (> 0.05 N): doubled
    ((1.0,), 0.02, 1.0),           # within the tolerance: kept
    ((0.0,), 0.3, 1.0),            # no contact: nothing learnt
])
def test_the_integral_gain_is_learnt_from_lift_offs_and_the_settled_error(pressed, error, factor):
    p = ForceLoopParams(force_path="motor", force_ki=10.0)
    loop = ForceLoop(p)
    for level in pressed:
        run(loop, error, 4 * SETTLE_TIME, pressed=level)
    log = loop.end_trial()
    assert log.gain[2] == 10.0 and log.next_gain[2] == pytest.approx(10.0 * factor)
    assert loop.gain[2] == log.next_gain[2]
    assert log.lift_offs[2] == (1 if len(pressed) > 1 else 0)
    assert np.isnan(log.settled_error[2]) == (pressed == (0.0,))
    for _ in range(20):   # the range holds it
        run(loop, 0.3, 4 * SETTLE_TIME)
        loop.end_trial()
    assert loop.gain[2] == p.force_ki_range[1]


def test_a_bad_gain_range_is_refused():
    with pytest.raises(ValueError, match="force_ki_range"):
        ForceLoopParams(force_ki_range=(5.0, 1.0))
    with pytest.raises(ValueError, match="force_ki must lie in"):
        ForceLoopParams(force_ki=300.0)


def test_the_twist_jacobian_maps_arm_rates_to_the_plate_twist():
    """J theta' = the plate's twist, checked against IK finite differences along each translation at a tilted pose."""
    kin = HexaKinematics()
    pose = kin.geometry.home_pose + np.array([0.01, -0.005, -0.01, 0.05, -0.03, 0.02])
    jac = kin.twist_jacobian(pose)
    h = 1e-6
    for axis in range(3):
        step = np.zeros(6)
        step[axis] = h
        rates = (kin.inverse(pose + step) - kin.inverse(pose - step)) / (2 * h)
        assert np.allclose(jac @ rates, np.eye(6)[axis], atol=1e-6)


def motor_runtime(**values) -> tuple[SupervisorRuntime, HexaKinematics]:
    kin = HexaKinematics()
    base = {"selection": [0, 0, 1, 0, 0, 0], "force_desired": [0, 0, 0.3, 0, 0, 0], "approach": "guarded",
            "force_path": "motor"}
    return SupervisorRuntime.from_values(base | values, kin), kin


def touch(runtime: SupervisorRuntime, home: np.ndarray, force: float, ticks: int, t0: float = 0.0) -> float:
    t = t0
    for k in range(ticks):
        t = t0 + k * DT
        runtime.set_desired(home + np.array([0, 0, -0.01, 0, 0, 0]), t)
        runtime.set_current(home, t)
        runtime.set_wrench(np.array([0, 0, force, 0, 0, 0]), t)
        runtime.step(t, t)
    return t


def test_the_motor_path_presses_through_the_arms_and_stops_on_a_stale_reading_or_a_collision():
    runtime, kin = motor_runtime()
    home = kin.geometry.home_pose
    t = touch(runtime, home, 0.5, 100)   # touched (0.5 N low-passed above 0.2 N)
    assert runtime.core.approach.touched[2]
    t = touch(runtime, home, 0.1, 40, t + DT)   # then too light: the loop presses down
    effort = runtime.effort
    down = kin.inverse(home - np.array([0, 0, 1e-4, 0, 0, 0])) - kin.inverse(home)
    assert effort @ down > 0.0   # virtual work: the torques move the plate down
    # the F/T reading goes stale: the hold gives no joint effort
    runtime.set_current(home, t + 0.3)
    assert runtime.stale(t + 0.3) and not runtime.effort.any()
    # a collision: no joint effort either
    runtime2, _ = motor_runtime()
    t = touch(runtime2, home, 0.5, 100)
    touch(runtime2, home, 150.0, 1, t + DT)
    assert runtime2.core.safety.state == "collision" and not runtime2.effort.any()


def test_the_motor_path_needs_a_guarded_approach():
    with pytest.raises(ValueError, match="needs approach 'guarded'"):
        motor_runtime(approach="follow")
    runtime, _ = motor_runtime()
    from hexa_control.approach import ApproachParams
    with pytest.raises(ValueError, match="needs 'guarded'"):
        runtime.core.set_approach_params(ApproachParams(approach="follow"))


def controller(effort_limit: float = 3.0) -> tuple[MotorController, float]:
    motors = load_motors()
    dc = motors.dc_constants()[0]
    volts = dc.resistance / dc.torque_constant
    pid = PidParams(**MotorController.pid_defaults(motors, 1))
    ctrl = MotorController(pid, LoopParams(**MotorController.loop_defaults(motors)), volts_per_torque=volts,
                           effort_voltage_limit=effort_limit)
    return ctrl, volts


def test_the_joint_effort_becomes_r_tau_over_k_volts_within_its_limit_and_never_stale():
    ctrl, volts = controller()
    ref, _ = controller()
    for c in (ctrl, ref):
        c.set_reference(0.1, 0.0, 0.0, 0.0)
    ctrl.set_effort(0.1, 0.0)
    for k in range(5):
        t = k * DT
        assert ctrl.step(t, 0.1, t) - ref.step(t, 0.1, t) == pytest.approx(0.1 * volts)
    ctrl.set_effort(50.0, 5 * DT)   # 50 N m: far beyond the 3 V the effort may add
    t = 5 * DT
    assert ctrl.step(t, 0.1, t) - ref.step(t, 0.1, t) == pytest.approx(3.0)
    # older than the PID's input_timeout (0.5 s): no push from it
    t = 5 * DT + ctrl.loop.pid.params.input_timeout + 0.1
    ctrl.set_reference(0.1, 0.0, t, t)
    ref.set_reference(0.1, 0.0, t, t)
    assert ctrl.step(t, 0.1, t) == pytest.approx(ref.step(t, 0.1, t)) and ctrl.effort_voltage == 0.0
    ctrl.set_powered(False)
    assert ctrl.step(t + DT, 0.1, t + DT) == 0.0
    with pytest.raises(ValueError, match="finite"):
        ctrl.set_effort(float("nan"), t)


def test_out_of_contact_the_compensation_points_to_the_surface_either_way_and_the_reference_stays_behind_x_d():
    """f_d < 0 (the surface above, pushing the plate down): the compensation is toward it, +z; the reference
    approaches it but never passes x_d.
    """
    down = -UP
    loop = ForceLoop(ForceLoopParams(force_path="motor"))
    surface, desired = np.full(6, 0.01), np.full(6, 0.002)   # the surface 10 mm above, x_d 2 mm above
    follow = []
    for _ in range(400):
        loop.step(Z, np.zeros(6), 0.2, down, surface, np.zeros(6), np.zeros(6), DT, desired=desired)
        follow.append(loop.follow[2])
    assert loop.friction()[2] == pytest.approx(loop.params.approach_compensation)
    assert max(follow) == pytest.approx(0.002) and follow[0] > 0.0


def test_a_changed_force_axis_or_a_hold_leaves_no_push_behind():
    """In contact and pressing, then f_d of z set to 0 (no guarded axis left): the next step's joint effort is 0.
    After a stale F/T reading, the first step back starts the force loop afresh (no integral, no jump past the rate
    limit over the hold's long dt).
    """
    from hexa_control.impedance import ImpedanceParams

    runtime, kin = motor_runtime()
    home = kin.geometry.home_pose
    t = touch(runtime, home, 0.5, 100)
    t = touch(runtime, home, 0.1, 40, t + DT)
    assert runtime.effort.any()
    p = runtime.core.admittance.params
    runtime.core.retune_impedance(ImpedanceParams(**{**vars(p), "force_desired": (0.0,) * 6}))
    touch(runtime, home, 0.1, 1, t + DT)
    assert not runtime.effort.any() and not runtime.core.force_loop.engaged.any()

    runtime, _ = motor_runtime()
    t = touch(runtime, home, 0.5, 100)
    t = touch(runtime, home, 0.1, 200, t + DT)   # pressing for 1 s: the integral built up
    assert abs(runtime.core.force_loop.integral[2]) > 1.0
    runtime.set_current(home, t + 0.5)
    assert runtime.stale(t + 0.5)
    touch(runtime, home, 0.1, 1, t + 0.5)   # back: one step of 0.5 s; contact is judged afresh (0.1 N < 0.2 N)
    loop = runtime.core.force_loop
    assert loop.integral[2] == 0.0 and loop.wrench[2] == 0.0   # held on, it would have jumped by k_i f_e 0.5 s


def test_the_integral_holds_while_an_effort_acts_and_no_effort_acts_while_holding():
    ctrl, _ = controller()
    ctrl.set_reference(0.2, 0.0, 0.0, 0.0)
    ctrl.step(0.0, 0.1, 0.0)
    free = ctrl.loop.pid.integral
    ctrl.step(DT, 0.1, DT)
    assert ctrl.loop.pid.integral > free   # 0.1 rad off: it integrates
    ctrl.set_effort(0.1, DT)
    held = ctrl.loop.pid.integral
    for k in range(2, 6):
        ctrl.step(k * DT, 0.1, k * DT)
    assert ctrl.loop.pid.integral == held and ctrl.effort_voltage != 0.0
    # the reference times out (0.5 s): the loop holds the measured angle, and the effort no longer acts
    t = ctrl.loop.pid.params.input_timeout + 0.1
    ctrl.set_effort(0.1, t)
    ctrl.step(t, 0.1, t)
    assert ctrl.status.startswith("reference timed out") and ctrl.effort_voltage == 0.0


def after_a_touch_at_home() -> tuple[SupervisorRuntime, np.ndarray, float]:
    """A motor-path supervisor after one learning trial that touched with x_c at home (the surface learnt there):
    the runtime, the home pose and the trial's last stamp [s].
    """
    runtime, kin = motor_runtime()
    home = kin.geometry.home_pose
    runtime.start_trial(0.0)
    t = touch(runtime, home, 0.5, 100)
    runtime.stop_trial(t)
    return runtime, home, t


def test_a_trial_that_engaged_and_never_touched_keeps_the_surface_beyond_its_furthest_reach():
    """A slow creep can run out of trial time before it touches. The surface then lies beyond the furthest x_c
    reached while engaged: that is the next trial's surface (forgetting it, the next trial came down at full speed
    and knocked at 9-12 N: docs/control.md).
    """
    runtime, home, t = after_a_touch_at_home()
    core = runtime.core
    learnt = core.admittance.to_task(home)[2]
    assert core.approach.surface[2] == pytest.approx(learnt, abs=1e-12)
    runtime.start_trial(t)
    x_c, reached = home.copy(), []
    for k in range(201):   # trial 2 from rest at home: 1 s of creep, the plate carried exactly, no contact
        t += DT
        runtime.set_desired(home + np.array([0, 0, -0.01 if k else 0.0, 0, 0, 0]), t)
        runtime.set_current(x_c, t)
        runtime.set_wrench(np.zeros(6), t)
        x_r = runtime.step(t, t)
        reached.append(core.admittance.to_task(x_c)[2])
        x_c = x_r.copy()
    assert core.force_loop.engaged[2] and not core.force_loop.contact[2]
    runtime.stop_trial(t)
    assert np.isnan(core.approach_log.touch_reference[2])   # no touch
    assert core.approach.surface[2] == pytest.approx(min(reached), abs=1e-12)
    assert core.gain_log.reach[2] == core.approach.surface[2]
    # it crept at engage_speed below the learnt surface (x_c started at it): 1 s at 0.3 mm/s
    assert learnt - core.approach.surface[2] == pytest.approx(core.force_loop.params.engage_speed * 1.0, rel=0.05)


def test_an_engaged_axis_stays_engaged_while_a_50_hz_x_d_holds_still_between_its_steps():
    """On the wall clock x_d comes at 50 Hz (the trajectory node) to a 200 Hz supervisor. The creep's reference
    catches up with a held x_d between two of its steps; the axis must stay engaged then (it was not: the creep
    restarted each x_d step from the approach's reference and the plate met the surface at x_d's speed, 4-9 N through
    the hw graph), and leave only when x_d retreats.
    """
    runtime, home, t = after_a_touch_at_home()
    core = runtime.core
    runtime.start_trial(t)
    x_c, engaged = home.copy(), []
    for k in range(400):   # 2 s: x_d 2 mm above the surface, then down at 5 mm/s, updated every 4th step
        t += DT
        z = 0.002 - 0.005 * (k // 4) * 4 * DT
        runtime.set_desired(home + np.array([0, 0, max(z, -0.01), 0, 0, 0]), t)
        runtime.set_current(x_c, t)
        runtime.set_wrench(np.zeros(6), t)
        x_c = runtime.step(t, t).copy()
        engaged.append(bool(core.force_loop.engaged[2]))
    first = engaged.index(True)
    assert all(engaged[first:]), engaged[first:].count(False)
    # within the creep the reference moved at the creep's speed, not x_d's 5 mm/s
    assert home[2] - x_c[2] < 0.002
    for _ in range(8):   # x_d retreats: disengaged
        t += DT
        runtime.set_desired(home + np.array([0, 0, 0.005, 0, 0, 0]), t)
        runtime.set_current(x_c, t)
        runtime.set_wrench(np.zeros(6), t)
        x_c = runtime.step(t, t).copy()
    assert not core.force_loop.engaged[2]
