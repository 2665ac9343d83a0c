"""Impedance (eqs. 25-26), the ILC of eqs. 27-33, the safety limits and the hybrid supervisor's core: fast, no ROS,
no plant (a 1-D contact model where one is needed).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexa_control.hybrid import HybridSupervisor
from hexa_control.ilc import IlcParams, ImpedanceLearning
from hexa_control.impedance import Admittance, ImpedanceParams, damping_ratio, impedance_defaults, project_zeta
from hexa_control.safety import ForceSafety, ReferenceShaper, SafetyParams
from hexa_kinematics import HexaKinematics

Z = (0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
KIN = HexaKinematics()
HOME = np.asarray(KIN.geometry.home_pose, dtype=float)


def reachable(pose):
    return KIN.inverse(pose, valid_mask=True)[1]


def test_pressing_moves_the_plate_away_and_settles_at_f_over_k():
    """A constant 5 N up on the plate (pressing a surface below): x_i,z rises to f/K_d (eq. 25's steady state),
    without overshoot (zeta > 1), and the position-controlled axes do not move.
    """
    adm = Admittance(ImpedanceParams(mass=(4.0,) * 6, damping=(800.0,) * 6, stiffness=(1000.0,) * 6, selection=Z))
    wrench = np.array([3.0, 0.0, 5.0, 0.1, 0.0, 0.0])
    z = [adm.step(wrench, 0.005)[2] for _ in range(2000)]
    assert z[-1] == pytest.approx(5.0 / 1000.0, rel=1e-3)
    assert max(z) <= 5.0 / 1000.0 * (1 + 1e-9)
    assert np.all(np.diff(z) >= -1e-15)
    assert np.allclose(adm.offset[[0, 1, 3, 4, 5]], 0.0)


def test_the_translational_offset_stops_at_max_offset():
    """100 N on a 1000 N/m axis asks for 0.1 m of offset (f/K_d); with ``max_offset`` 0.03 m it stops at 0.03 m,
    and along a tilted force (x and z) the clamp keeps the direction of the offset; with the bound above f/K_d, the
    offset settles at f/K_d as without one.
    """
    xz = (1.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    gains = {"mass": (4.0,) * 6, "damping": (800.0,) * 6, "stiffness": (1000.0,) * 6, "selection": xz}
    push = np.array([60.0, 0.0, 80.0, 0.0, 0.0, 0.0])   # |f| = 100 N: f/K_d = (60, 0, 80) mm
    clamped = Admittance(ImpedanceParams(**gains, max_offset=0.03))
    free = Admittance(ImpedanceParams(**gains, max_offset=0.2))
    for _ in range(3000):
        a, b = clamped.step(push, 0.005), free.step(push, 0.005)
    assert np.linalg.norm(a[:3]) == pytest.approx(0.03, rel=1e-12)
    assert a[:3] == pytest.approx(0.03 * np.array([0.6, 0.0, 0.8]), abs=1e-12)
    assert b[:3] == pytest.approx([0.06, 0.0, 0.08], rel=1e-3)


def test_force_desired_is_tracked_with_zero_stiffness():
    """K_d = 0 makes the z axis an integrating force controller: at rest the force equals f_d (here the offset
    stops where a 1-D spring environment pushes back with exactly f_d).
    """
    adm = Admittance(ImpedanceParams(mass=(4.0,) * 6, damping=(300.0,) * 6, stiffness=(0.0,) * 6, selection=Z,
                                     force_desired=(0, 0, 0.4, 0, 0, 0), zeta_max=1e12))
    k_env, depth, x_i = 5000.0, 0.002, 0.0   # the surface 2 mm above where x_d presses
    for _ in range(4000):
        force = k_env * max(0.0, depth - x_i)
        x_i = adm.step(np.array([0, 0, force, 0, 0, 0]), 0.005)[2]
    assert k_env * (depth - x_i) == pytest.approx(0.4, rel=1e-3)


def test_task_frame_selects_along_a_tilted_normal():
    """With the task frame tilted about y, a force along the tilted z moves the plate along it, not along {O}'s z."""
    tilt = 0.3
    adm = Admittance(ImpedanceParams(mass=(4.0,) * 6, damping=(800.0,) * 6, stiffness=(1000.0,) * 6, selection=Z,
                                     task_frame=(0.0, tilt, 0.0)))
    normal = np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    for _ in range(2000):
        offset = adm.step(np.concatenate([2.0 * normal, np.zeros(3)]), 0.005)
    np.testing.assert_allclose(offset[:3], 2.0 / 1000.0 * normal, rtol=1e-3, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(b=st.one_of(st.just(0.0), st.floats(1e-3, 1e4)), k=st.floats(0.0, 1e5), m=st.floats(0.01, 50.0),
       zmin=st.floats(1.0, 5.0), span=st.floats(1.5, 1e4))
def test_projection_lands_on_the_zeta_bounds_and_keeps_b(b, k, m, zmin, span):
    zmax = zmin * span
    k_new, changed = project_zeta([b], [k], [m], zmin, zmax)
    zeta = damping_ratio([b], k_new, [m])[0]
    assert zmin * (1 - 1e-9) <= zeta <= zmax * (1 + 1e-9) or (b == 0 and k_new[0] == 0)  # B_d = 0: only K_d = 0
    inside = zmin <= damping_ratio([b], [k], [m])[0] <= zmax
    assert bool(changed[0]) == (not inside and k_new[0] != k)


def test_zeta_reject_policy_refuses_an_underdamped_request():
    with pytest.raises(ValueError, match="eq. 26.*outside"):
        ImpedanceParams(mass=(4.0,) * 6, damping=(10.0,) * 6, stiffness=(1000.0,) * 6, selection=Z,
                        zeta_policy="reject")
    adm = Admittance(ImpedanceParams(mass=(4.0,) * 6, damping=(10.0,) * 6, stiffness=(1000.0,) * 6, selection=Z))
    assert adm.zeta[2] == pytest.approx(1.1)   # projected: K_d lowered onto zeta_min


@pytest.mark.parametrize("values", [(np.nan,) * 6, (1.0,) * 5, (-1.0,) * 6])
def test_bad_impedance_parameters_are_refused(values):
    with pytest.raises(ValueError, match="damping"):
        ImpedanceParams(damping=values)


def test_apparent_inertia_is_the_plate_and_the_reflected_arms():
    """At home M_z is the plate + sensor + tool plus six reflected rotors (J (d theta/dz)^2); the value here is
    recomputed by hand from hexa_description, independently of the Jacobian product.
    """
    mass = np.asarray(impedance_defaults(KIN).mass)
    dz = 1e-6
    dtheta = (KIN.inverse(HOME + [0, 0, dz, 0, 0, 0]) - KIN.inverse(HOME - [0, 0, dz, 0, 0, 0])) / (2 * dz)
    from hexa_description import load_ft_sensor, load_motors

    g = KIN.geometry.inertia
    arm = g.arm.inertia_diag[1] + g.arm.mass * g.arm_com ** 2
    chain = np.array([c.inertia for c in load_motors().dc_constants()]) + arm
    expected = float(chain @ dtheta ** 2) + g.plate.mass + load_ft_sensor().mass + g.tool.mass
    assert mass[2] == pytest.approx(expected, rel=1e-4)
    assert mass[0] == pytest.approx(mass[1], rel=0.05)


# --- learning ----------------------------------------------------------------------------------------------
def trial_samples(damping: float, stiffness: float, n: int = 400, dt: float = 0.005):
    """A stiff environment: x_c stays at the surface while x_d goes 10 mm below it at 5 mm/s; the force follows
    eq. 25 with the trial's B_d, K_d (M_d neglected): f_a = -(B x_e' + K x_e).
    """
    t = np.arange(n) * dt
    xe = -np.minimum(0.005 * t, 0.01)
    xde = np.gradient(xe, dt)
    fa = np.maximum(0.0, -(damping * xde + stiffness * xe))
    return xe, xde, -fa


def run_learning(params: IlcParams, iterations: int, b0=1000.0, k0=1000.0):
    learn = ImpedanceLearning(params, [0, 0, b0, 0, 0, 0], [0, 0, k0, 0, 0, 0], Z)
    forces = []
    for _ in range(iterations):
        xe, xde, fe = trial_samples(learn.damping[2], learn.stiffness[2])
        for a, b, c in zip(xe, xde, fe, strict=True):
            learn.observe([0, 0, a, 0, 0, 0], [0, 0, b, 0, 0, 0], [0, 0, c, 0, 0, 0], True, 0.005, 2.0)
        forces.append(learn.end_trial().peak_force[2])
    return learn, np.array(forces)


def test_gradient_law_descends_the_force():
    """Eq. 31 with the descent sign lowers B_d, K_d and the peak force every iteration."""
    learn, forces = run_learning(IlcParams(beta_damping=1000.0, beta_stiffness=500.0), 20)
    assert np.all(np.diff(forces) < 0)
    assert learn.damping[2] < 1000.0 and learn.stiffness[2] < 1000.0
    assert forces[-1] < 0.9 * forces[0]


def test_printed_difference_error_stalls():
    """Eq. 28 as printed (f_e^k - f_e^(k-1)) stops learning once the force stops changing, far from light contact."""
    _, forces = run_learning(IlcParams(error_signal="difference"), 20)
    _, descent = run_learning(IlcParams(), 20)
    assert abs(forces[-1] - forces[-2]) < 0.01 * forces[-1]
    assert forces[-1] > descent[-1] * 1.2


def test_eq33_adapts_a_too_large_beta():
    """beta_K = 1e6 1/m^2 with x_e ~ 1 cm gives beta <x_e^2> ~ 50 >> 2: it is halved until the check holds."""
    learn, forces = run_learning(IlcParams(beta_stiffness=1e6), 3)
    log = learn.history[0]
    assert any("eq. 33 failed" in n for n in log.notes)
    assert log.check[1][2] < 2.0
    assert np.all(np.isfinite(forces))


def test_normalised_law_is_the_gauss_newton_step():
    """On a force that is exactly linear in (B_d, K_d) with f_d = 0, the normalised step (1 - step) scales both
    per iteration, whatever their start or the trial's speeds (the gradient law's progress depends on both).
    """
    learn, forces = run_learning(IlcParams(law="normalised", step=0.5, damping_bounds=(0.01, 1e5)), 6, b0=3000.0,
                                 k0=700.0)
    b = [log.damping[2] for log in learn.history]
    k = [log.stiffness[2] for log in learn.history]
    np.testing.assert_allclose(np.array(b[1:]) / b[:-1], 0.5, rtol=1e-6)
    np.testing.assert_allclose(np.array(k[1:]) / k[:-1], 0.5, rtol=1e-6)
    assert forces[-1] < 0.05 * forces[0]


def test_no_contact_learns_nothing():
    learn = ImpedanceLearning(IlcParams(), [0, 0, 500, 0, 0, 0], [0, 0, 500, 0, 0, 0], Z)
    learn.observe(np.zeros(6), np.zeros(6), np.zeros(6), False, 0.005)
    log = learn.end_trial()
    assert learn.damping[2] == 500 and "no contact" in log.notes[0]


def test_non_finite_samples_are_refused():
    learn = ImpedanceLearning(IlcParams(), [0, 0, 500, 0, 0, 0], [0, 0, 500, 0, 0, 0], Z)
    with pytest.raises(ValueError, match="finite"):
        learn.observe([0, 0, np.nan, 0, 0, 0], np.zeros(6), np.zeros(6), True, 0.005)
    assert learn.end_trial().contact == 0


# --- safety --------------------------------------------------------------------------------------------------
def test_collision_retracts_along_the_normal_and_latches():
    safety = ForceSafety(SafetyParams(collision_force=20.0, retract_distance=0.01))
    assert safety.update(np.array([0.0, 0.0, 0.3])) == "free"
    assert safety.update(np.array([0.0, 0.0, 2.0])) == "contact"
    assert safety.update(np.array([0.0, 30.0, 40.0])) == "collision"
    np.testing.assert_allclose(safety.retraction[:3], [0.0, 0.006, 0.008])
    assert safety.update(np.zeros(3)) == "collision"   # latched
    safety.reset()
    assert safety.update(np.zeros(3)) == "free"


def test_speed_limit_clips_the_step():
    shaper = ReferenceShaper(SafetyParams(max_speed=0.05), reachable)
    shaper.shape(HOME, 0.005)
    out = shaper.shape(HOME + [0.01, 0, 0, 0, 0, 0], 0.005)
    assert out[0] == pytest.approx(0.05 * 0.005) and shaper.clipped == "speed"


@settings(max_examples=60, deadline=None)
@given(direction=st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6), reach=st.floats(0.05, 2.0))
def test_workspace_clipping_never_commands_an_unreachable_pose(direction, reach):
    shaper = ReferenceShaper(SafetyParams(max_speed=1.0, max_angular_speed=10.0), reachable)
    shaper.shape(HOME, 0.01)
    request = HOME + reach * np.asarray(direction) * [0.2, 0.2, 0.2, 1.5, 1.5, 1.5]
    out = shaper.shape(request, 10.0)
    assert reachable(out)
    if not reachable(request):
        assert shaper.clipped == "workspace"


def test_shaper_refuses_nan_and_keeps_its_state():
    shaper = ReferenceShaper(SafetyParams(), reachable)
    shaper.shape(HOME, 0.005)
    with pytest.raises(ValueError, match="finite"):
        shaper.shape(HOME * np.nan, 0.005)
    np.testing.assert_allclose(shaper.last, HOME)


def test_supervisor_rotates_the_wrench_into_the_base_frame():
    """A plate rolled by gamma reads the same world force in a rotated sensor frame; x_i must not care."""
    imp = impedance_defaults(KIN, selection=Z)
    outs = []
    for gamma in (0.0, 0.2):
        sup = HybridSupervisor(imp, SafetyParams(), IlcParams(), reachable)
        pose = HOME + [0, 0, 0, 0, 0, gamma]
        c, s = np.cos(gamma), np.sin(gamma)
        world = np.array([0.0, 0.0, 3.0])
        sensor = np.array([[1, 0, 0], [0, c, s], [0, -s, c]]) @ world   # R_x(gamma)^T
        for _ in range(50):
            out = sup.step(pose, pose, np.concatenate([sensor, np.zeros(3)]), 0.005)
        outs.append(out[2] - pose[2])
    assert outs[0] > 0 and outs[1] == pytest.approx(outs[0], rel=1e-6)


def test_within_trial_learning_moves_during_the_trial_only():
    """Quantity 'within': B_d, K_d change sample by sample (Figs. 23-24), end_trial adds nothing; over one trial
    the total step is the 'mean' law's (weights dt / trial duration, all samples in contact).
    """
    xe, xde, fe = trial_samples(1000.0, 1000.0)
    learners = {q: ImpedanceLearning(IlcParams(quantity=q), [0, 0, 1000, 0, 0, 0], [0, 0, 1000, 0, 0, 0], Z)
                for q in ("within", "mean")}
    seen = []
    for a, b, c in zip(xe, xde, fe, strict=True):
        for learn in learners.values():
            learn.observe([0, 0, a, 0, 0, 0], [0, 0, b, 0, 0, 0], [0, 0, c, 0, 0, 0], True, 0.005, len(xe) * 0.005)
        seen.append(learners["within"].damping[2])
    before_end = learners["within"].damping[2]
    for learn in learners.values():
        learn.end_trial()
    assert len(set(seen)) > 100 and learners["within"].damping[2] == before_end
    assert learners["within"].damping[2] == pytest.approx(learners["mean"].damping[2], rel=0.01)
