"""The guarded approach (hexa_control.approach) on a synthetic surface: the touch stops the reference, the task's
retreat releases it, the next trial slows down near the learnt surface at the learnt speed, and a lift-off after the
touch is seen (the learning then stiffens the impedance).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hexa_control.approach import ApproachParams, GuardedApproach
from hexa_control.ilc import IlcParams, ImpedanceLearning
from hexa_control.impedance import damping_ratio
from hexa_control.supervisor_runtime import SupervisorRuntime
from hexa_kinematics import HexaKinematics
from hexa_msgs_py.spec import from_values

DT = 0.005
Z = np.array([False, False, True, False, False, False])
UP = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
SURFACE = -0.003     # [m] the synthetic surface along z
STIFFNESS = 2000.0   # [N/m]


def trial(approach: GuardedApproach, path: np.ndarray, lag: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Run x_d's z ``path`` [m]; the plate follows the reference ``lag`` ticks late and is pushed up by a spring
    below SURFACE. Returns the references' z and the forces.
    """
    approach.begin_trial()
    refs, forces, plate = [], [], [0.0] * lag
    for z in path:
        force = STIFFNESS * max(0.0, SURFACE - plate[-lag])
        ref = approach.step(z * UP, plate[-1] * UP, force * UP, DT)
        plate.append(ref[2])
        refs.append(ref[2])
        forces.append(force)
    return np.array(refs), np.array(forces)


def down_and_back(depth: float = 0.008, seconds: float = 2.0) -> np.ndarray:
    n = int(seconds / DT)
    return np.concatenate([np.linspace(0.0, -depth, n), np.full(n, -depth), np.linspace(-depth, 0.0, n)])


def test_follow_mode_is_the_paper_x_d_untouched():
    approach = GuardedApproach(ApproachParams(), Z, UP)
    assert not approach.active
    path = down_and_back()
    refs, _ = trial(approach, path)
    np.testing.assert_array_equal(refs, path)


def test_the_touch_stops_the_reference_and_the_retreat_releases_it():
    approach = GuardedApproach(ApproachParams(approach="guarded"), Z, UP)
    path = down_and_back()
    refs, forces = trial(approach, path)
    touched = np.argmax(forces > 0.0)
    # x_d goes 5 mm below the surface; the reference stops within a millimetre of it and stays while x_d dwells
    assert refs.min() > SURFACE - 1e-3
    dwell = slice(len(path) // 3, 2 * len(path) // 3)
    assert np.ptp(refs[dwell]) == 0.0
    # the retreat: x_d comes back up past the touch and the reference follows it home
    assert refs[-1] == path[-1] == 0.0
    assert touched > 0 and not approach.touched[2]


def test_the_next_trial_slows_down_near_the_learnt_surface():
    params = ApproachParams(approach="guarded", approach_speed=0.001, approach_margin=2e-4)
    approach = GuardedApproach(params, Z, UP)
    trial(approach, down_and_back())
    log = approach.end_trial()
    # the surface is where the reference met it, corrected by the lag at the touch's speed: measured -3.208 mm
    # (the reference 4 ticks ahead of the plate at 4.0 mm/s, the touch at 0.2 N low-passed, the lag at 0.03 s)
    assert log.surface[2] == pytest.approx(-3.208e-3, abs=2e-5)
    assert log.touch_speed[2] == pytest.approx(4.010e-3, rel=1e-3)
    assert log.margin[2] == pytest.approx(params.approach_margin + abs(log.touch_speed[2]) * params.approach_lag)
    # the touch's low-passed peak, 0.617 N, against touch_peak 0.6: the speed for the next trial is the touch's
    # scaled by their ratio (4.0 x 0.97 mm/s), at its 1 mm/s ceiling
    assert log.touch_peak[2] == pytest.approx(0.6165, rel=1e-3)
    assert log.speed[2] == params.approach_speed
    refs, forces = trial(approach, down_and_back())
    near = refs[:-1] < log.surface[2] + log.margin[2]        # the steps that start near the surface
    assert near.any()
    assert (-np.diff(refs)[near]).max() <= log.speed[2] * DT * (1 + 1e-9)   # go at the learnt speed
    # and it still touches, lighter: at 1 mm/s the low-passed peak is 0.325 N (measured), below touch_peak, so the
    # speed learnt next stays at the ceiling
    second = approach.end_trial()
    assert second.touch_peak[2] == pytest.approx(0.3254, rel=1e-3) and forces.max() == pytest.approx(0.3254, rel=1e-3)
    assert second.surface[2] == pytest.approx(-3.138e-3, abs=2e-5)


def test_the_learnt_speed_aims_the_next_touch_at_touch_peak():
    """Below its ceiling the next trial's speed is the touch's scaled by touch_peak over the touch's low-passed peak
    (a peak linear in the speed): measured 4.010 mm/s x 0.6 / 0.6165 N = 3.902 mm/s.
    """
    params = ApproachParams(approach="guarded", approach_speed=0.01)
    approach = GuardedApproach(params, Z, UP)
    trial(approach, down_and_back())
    log = approach.end_trial()
    assert log.speed[2] == pytest.approx(3.902e-3, rel=1e-3)


def test_a_noisy_force_below_the_threshold_is_no_touch():
    approach = GuardedApproach(ApproachParams(approach="guarded", touch_force=0.2), Z, UP)
    rng = np.random.default_rng(1)
    approach.begin_trial()
    for z in np.linspace(0.0, -0.002, 400):
        approach.step(z * UP, z * UP, rng.normal(0.0, 0.15) * UP, DT)   # the HEX-E's F_z noise, nothing touched
    assert not approach.touched.any()
    assert np.isnan(approach.end_trial().touch_reference[2])


@pytest.mark.parametrize("values", [dict(approach="push"), dict(touch_force=0.7, touch_peak=0.6),
                                    dict(approach_speed=1e-4, approach_min_speed=2e-4), dict(approach_lag=-1.0)])
def test_bad_approach_parameters_are_refused(values):
    with pytest.raises(ValueError):
        from_values(ApproachParams, values)   # as the node checks a set request


def test_a_held_axis_whose_force_vanishes_has_lifted_off():
    approach = GuardedApproach(ApproachParams(approach="guarded"), Z, UP)
    approach.begin_trial()
    for k in range(400):   # 1 N from tick 100 to 200, then nothing: the plate left the surface
        force = 1.0 if 100 <= k < 200 else 0.0
        approach.step(-1e-5 * k * UP, -1e-5 * k * UP, force * UP, DT)
    log = approach.end_trial()
    assert log.lifted[2] and not log.lifted[[0, 1, 3, 4, 5]].any()


def test_stiffening_keeps_the_damping_ratio_within_the_bounds():
    learning = ImpedanceLearning(IlcParams(stiffness_bounds=(0.1, 3000.0)), [1000.0] * 6, [1000.0] * 6, Z)
    mass = np.full(6, 5.0)
    before = damping_ratio(learning.damping, learning.stiffness, mass)
    learning.stiffen(Z, 2.0)
    assert learning.stiffness[2] == 2000.0 and learning.stiffness[0] == 1000.0   # the force axis only
    assert damping_ratio(learning.damping, learning.stiffness, mass)[2] == pytest.approx(before[2])
    learning.stiffen(Z, 2.0)
    assert learning.stiffness[2] == 3000.0   # the bound


def test_the_supervisor_reports_what_the_guarded_approach_learnt():
    kin = HexaKinematics()
    home = kin.geometry.home_pose
    runtime = SupervisorRuntime.from_values({"approach": "guarded", "selection": [0, 0, 1, 0, 0, 0],
                                             "force_desired": [0, 0, 0.3, 0, 0, 0]}, kin)
    runtime.start_trial(0.0)
    for k in range(600):   # x_d 6 mm down in 3 s; the plate where the reference was; a spring 3 mm below home
        t = k * DT
        pose = home + [0.0, 0.0, -0.002 * t, 0.0, 0.0, 0.0]
        x_c = runtime.last_reference if runtime.last_reference is not None else pose
        runtime.set_desired(pose, t)
        runtime.set_current(x_c, t)
        runtime.set_wrench(np.array([0.0, 0.0, STIFFNESS * max(0.0, home[2] + SURFACE - x_c[2]), 0, 0, 0]), t)
        assert runtime.step(t, t) is not None
    result = runtime.stop_trial(3.0)
    # measured: the surface 3.140 mm below home (the spring's 3 mm, the 0.2 N touch and the lag correction), the
    # next trial's speed at the 2 mm/s ceiling (the touch at x_d's 2 mm/s peaked below touch_peak)
    assert result.values["surface"] == pytest.approx(home[2] - 3.140e-3, abs=2e-5)
    assert result.values["approach_speed"] == pytest.approx(0.002) and not result.values["lifted"]


def test_a_touch_held_into_the_next_trial_is_released_by_its_retreat():
    approach = GuardedApproach(ApproachParams(approach="guarded"), Z, UP)
    n = int(2.0 / DT)
    trial(approach, np.linspace(0.0, -0.008, n))   # down onto the surface; the trial ends pressing
    assert approach.touched[2]
    approach.end_trial()
    refs, _ = trial(approach, np.linspace(-0.008, 0.0, n))   # the next trial starts in contact, then retreats
    assert not approach.touched[2] and refs[-1] == 0.0


def test_a_live_f_d_guards_the_axes_it_names():
    kin = HexaKinematics()
    runtime = SupervisorRuntime.from_values({"approach": "guarded", "selection": [0, 0, 1, 0, 0, 0]}, kin)
    core = runtime.core
    assert not core.approach.active   # f_d = 0: the paper's impedance, nothing to guard
    core.retune_impedance(replace(core.admittance.params, force_desired=(0.0, 0.0, 0.3, 0.0, 0.0, 0.0)))
    assert core.approach.active and core.approach.guarded.tolist() == Z.tolist()
    assert core.approach.direction[2] == 1.0


@pytest.mark.parametrize("lead", [0.0005, 0.0015])
def test_a_held_axis_learns_the_surface_where_x_c_was_at_the_touch(lead):
    """Under the motor force path another loop holds the axis's reference (``hold``). The plate leads that reference
    by what the gearboxes' play and the motors' counts leave under gravity, which changes from trial to trial
    (measured 0.6-1.3 mm, docs/control.md): the reference at the touch spreads with it, x_c does not. So a held axis
    learns the surface where x_c was at the touch (the force loop plans its creep on x_c's height).
    """
    approach = GuardedApproach(ApproachParams(approach="guarded", approach_lag=0.05), Z, UP)
    approach.begin_trial()
    at_touch = None
    for z in np.linspace(0.0, -0.006, 2000):   # 0.6 mm/s: the force loop's creep
        plate = z - lead
        force = STIFFNESS * max(0.0, SURFACE - plate)
        hold = np.full(6, np.nan)
        hold[2] = z
        approach.step(np.full(6, -0.006) * UP, plate * UP, force * UP, DT, hold=hold)
        if at_touch is None and approach.touched[2]:
            at_touch = plate
    log = approach.end_trial()
    assert at_touch is not None
    assert log.surface[2] == pytest.approx(at_touch, abs=1e-12)   # x_c at the touch, no lag added
    # whatever the lead: below the surface by the 0.13 mm that 0.2 N (touch_force) compresses it and the force's
    # low-pass (touch_cutoff_hz) take at 0.6 mm/s (measured -0.1328 mm at both leads)
    assert log.surface[2] == pytest.approx(SURFACE - 0.1328e-3, abs=1e-6)
