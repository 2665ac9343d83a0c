"""System identification (hexa_control.sysid) and tuning (hexa_control.tuning): the fit against data from an
independent simulation of eq. (24), then on the PyBullet plant against its true (a, b, c); the tuning rules
against the closed loops they promise.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from hexa_control.experiments.motor_experiments import identify, step_response
from hexa_control.experiments.position_study import StudyConfig
from hexa_control.pid import PidParams
from hexa_control.sysid import ChirpParams, Sweep, chirp_voltage, fit_motor_model, sweep_from_log
from hexa_control.tuning import loop_margins, simc, tune, ultimate_gain, ziegler_nichols
from hexa_description import load_motors
from hexa_description.motors import MotorModel
from hexa_sim.motor_model import quantise
from hexa_sim.plant import HexaPlant, PlantConfig

MOTORS = load_motors()
RES = MOTORS.encoder_resolution
PERIOD = 0.005
TABLE2 = MOTORS.motors[0].pid
HOLD = PidParams.from_gains(TABLE2, rate_hz=1.0 / PERIOD)


def lsim_sweep(model: MotorModel, chirp: ChirpParams, friction: float = 0.0) -> Sweep:
    """Eq. (24) by scipy.signal.lsim at 1 kHz (plus a constant friction voltage opposing a motor that turns one
    way), sampled every PERIOD through the encoder's quantiser.
    """
    fine = np.arange(0.0, chirp.duration + 2 * chirp.settle, 1e-3)
    volts = chirp_voltage(chirp, np.floor(fine / PERIOD) * PERIOD - chirp.settle)  # held per PERIOD
    drive = volts - friction * (volts > 0)
    _, theta, _ = signal.lsim(signal.lti([model.c], [1.0, model.a, model.b]), drive, fine, interp=False)
    step = round(PERIOD / 1e-3)
    return Sweep(motor=0, time=fine[::step], voltage=volts[::step], angle=quantise(theta[::step], RES))


@pytest.mark.slow   # 9 s (2-core AMD EPYC VM, 2026-12-21)
def test_fit_recovers_eq_24_from_an_independent_simulation_through_the_encoder():
    truth = MotorModel(a=34.92, b=0.07, c=37.69)
    chirp = StudyConfig().unloaded
    for friction in (0.0, 0.45):
        fit = fit_motor_model(lsim_sweep(truth, chirp, friction))
        assert fit.model.a == pytest.approx(truth.a, rel=0.01) and fit.model.c == pytest.approx(truth.c, rel=0.01)
        assert fit.friction + fit.load == pytest.approx(friction, abs=0.03)
        assert fit.fit_percent > 99.0 and fit.residual_rms < RES


@pytest.mark.slow   # 6.5 s
def test_without_its_friction_term_the_paper_model_is_biased():
    truth = MotorModel(a=34.92, b=0.07, c=37.69)
    sweep = lsim_sweep(truth, ChirpParams(amplitude=3.0, bias=4.0, hold_gain=0.0), friction=0.45)
    plain, full = fit_motor_model(sweep, friction=False), fit_motor_model(sweep)
    assert abs(plain.model.a / truth.a - 1) > 0.05 > abs(full.model.a / truth.a - 1), (plain.model, full.model)


@pytest.mark.slow
def test_unloaded_plant_motors_within_5_percent_of_the_plants_truth():
    """With a 10 % seeded spread the plant's motors are not Table 1's: the fit must find the plant's."""
    config = PlantConfig(mechanism="rotors_only", ft_noise_scale=0.0, motor_spread=0.1, seed=3)
    with HexaPlant(config) as plant:
        truth = plant.motors.models()
    runs = identify(config, StudyConfig().unloaded, HOLD, PERIOD)
    for (sweep, fit), true in zip(runs, truth, strict=True):
        assert abs(fit.model.a / true.a - 1) < 0.05 and abs(fit.model.c / true.c - 1) < 0.05, (sweep.motor, fit, true)
        assert fit.fit_percent > 99.0
    moved = [abs(t.c / p.c - 1) for t, p in zip(truth, (m.model for m in MOTORS.motors), strict=True)]
    assert max(moved) > 0.05, "the spread moved some motor away from Table 1"


@pytest.mark.slow
def test_on_the_assembled_robot_the_arm_adds_inertia_and_the_held_arms_a_spring():
    unloaded = identify(PlantConfig(mechanism="rotors_only", ft_noise_scale=0.0), StudyConfig().unloaded, HOLD,
                        PERIOD, motors=[0])[0][1]
    assembled = identify(PlantConfig(ft_noise_scale=0.0), StudyConfig().assembled, HOLD, PERIOD, motors=[0])[0][1]
    assert assembled.model.c < 0.8 * unloaded.model.c, "1/J falls"
    assert assembled.model.a / assembled.model.c == pytest.approx(unloaded.model.a / unloaded.model.c, rel=0.15)
    assert assembled.model.b > 10.0, "the five held loops push back through the plate"
    assert assembled.fit_percent > 90.0


def test_sweep_from_a_log_holds_each_command_until_the_next_sample():
    t_state = np.array([0.0, 0.01, 0.02, 0.03, 0.04])
    # commands answering the samples at 0.0, 0.01 and 0.03, 1 ms later; none answers 0.02
    sweep = sweep_from_log(2, t_state, np.arange(5.0), np.array([0.001, 0.011, 0.031]), np.array([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(sweep.voltage, [1.0, 2.0, 2.0, 3.0])
    np.testing.assert_array_equal(sweep.angle, [0.0, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(sweep.time, [0.0, 0.01, 0.02, 0.03])
    with pytest.raises(ValueError, match="increase"):
        sweep_from_log(0, t_state[::-1], np.arange(5.0), np.array([0.0]), np.array([1.0]))


def test_bad_sweeps_are_refused():
    with pytest.raises(ValueError, match="rise"):
        ChirpParams(f_start=5.0, f_end=1.0)
    with pytest.raises(ValueError, match="hold_gain = 0"):
        ChirpParams(bias=3.0, hold_gain=10.0)
    still = Sweep(0, np.arange(100) * PERIOD, np.ones(100), np.zeros(100))
    with pytest.raises(ValueError, match="did not move"):
        fit_motor_model(still)


def closed_loop_radius(model: MotorModel, kp: float, delay_samples: int) -> float:
    """Largest pole magnitude of kp * (ZOH eq. 24 with delay) in unity feedback (scipy, not python-control)."""
    num, den, _ = signal.cont2discrete(([model.c], [1.0, model.a, model.b]), PERIOD, method="zoh")
    num = np.trim_zeros(np.ravel(num), "f")
    den = np.concatenate([den, np.zeros(delay_samples)])
    char = np.polyadd(den, kp * num)
    return float(np.abs(np.roots(char)).max())


@pytest.mark.parametrize("delay", [0, 1, 2])
def test_ziegler_nichols_ultimate_gain_is_the_stability_limit(delay):
    model = MOTORS.motors[0].model
    ku, tu = ultimate_gain(model, PERIOD, delay)
    assert closed_loop_radius(model, 0.97 * ku, delay) < 1.0 < closed_loop_radius(model, 1.03 * ku, delay)
    zn = ziegler_nichols(model, PERIOD, delay).gains
    assert zn.kp == pytest.approx(0.6 * ku) and zn.ki == pytest.approx(zn.kp / (tu / 2))


def pid_loop_radius(model: MotorModel, gains, scale: float, delay_samples: int = 1, cutoff_hz: float = 10.0) -> float:
    """Largest closed-loop pole magnitude with the PID as hexa_control.pid computes it, scaled by ``scale``:
    C(z) = kp + ki T / (z - 1) + kd alpha (z - 1) / (T (z - 1 + alpha)), polynomials by numpy.
    """
    alpha = PERIOD / (PERIOD + 1.0 / (2 * np.pi * cutoff_hz))
    z1, zf = np.array([1.0, -1.0]), np.array([1.0, alpha - 1.0])
    num_c = np.polyadd(np.polyadd(gains.kp * np.polymul(z1, zf), gains.ki * PERIOD * zf),
                       gains.kd * alpha / PERIOD * np.polymul(z1, z1))
    den_c = np.polymul(z1, zf)
    num_g, den_g, _ = signal.cont2discrete(([model.c], [1.0, model.a, model.b]), PERIOD, method="zoh")
    num_g = np.trim_zeros(np.ravel(num_g), "f")
    den_g = np.concatenate([den_g, np.zeros(delay_samples)])
    char = np.polyadd(np.polymul(den_c, den_g), scale * np.polymul(num_c, num_g))
    return float(np.abs(np.roots(char)).max())


def test_loop_margins_are_those_of_the_implemented_pid():
    model = MOTORS.motors[0].model
    for rule in ("simc", "zn"):
        gains = tune(rule, model, PERIOD).gains
        gm, _ = loop_margins(model, gains, PERIOD, 1)
        assert pid_loop_radius(model, gains, 0.97 * gm) < 1.0 < pid_loop_radius(model, gains, 1.03 * gm), rule
    assert loop_margins(model, tune("simc", model, PERIOD).gains, PERIOD)[0] > 2.0
    assert loop_margins(model, tune("zn", model, PERIOD).gains, PERIOD)[0] < 1.5, "ZN is near its limit"


def test_simc_slows_with_tau_c():
    model = MOTORS.motors[0].model
    tight, loose = simc(model, PERIOD, tau_c=0.0075), simc(model, PERIOD, tau_c=0.05)
    assert loose.gains.kp < tight.gains.kp and loose.gains.ki < tight.gains.ki
    assert loop_margins(model, loose.gains, PERIOD)[0] > loop_margins(model, tight.gains, PERIOD)[0]
    with pytest.raises(ValueError, match="rule"):
        tune("imc", model, PERIOD)
    with pytest.raises(ValueError, match="real stable poles"):
        tune("simc", MotorModel(a=1.0, b=10.0, c=1.0), PERIOD)


@pytest.mark.slow
def test_step_responses_rank_the_rules_as_their_designs_promise():
    plant = PlantConfig(ft_noise_scale=0.0)
    model = MOTORS.motors[0].model
    zn = step_response(plant, 0, tune("zn", model, PERIOD).gains)
    sc = step_response(plant, 0, tune("simc", model, PERIOD, tau_c=0.02).gains)
    paper = step_response(plant, 0, TABLE2)
    assert zn.overshoot > 40.0 > sc.overshoot > paper.overshoot, (zn.overshoot, sc.overshoot, paper.overshoot)
    for r in (zn, sc, paper):
        assert abs(r.steady_state_error) < RES and np.isfinite(r.settling_time)


@pytest.mark.slow   # 8.6 s
def test_a_sweep_with_late_samples_is_fitted_with_the_holds_it_had():
    """Every 20th sample 2 ms late (the voltage held that much longer), as on DDS under load."""
    truth = MotorModel(a=34.92, b=0.07, c=37.69)
    chirp = StudyConfig().unloaded
    late = np.where(np.arange(int(round((chirp.duration + 2 * chirp.settle) / PERIOD))) % 20 == 19, 0.002, 0.0)
    times = np.concatenate([[0.0], np.cumsum(PERIOD + late)[:-1]])
    volts = chirp_voltage(chirp, times - chirp.settle)
    fine = np.arange(0.0, times[-1] + PERIOD, 1e-4)
    held = volts[np.searchsorted(times, fine, side="right") - 1]
    _, theta, _ = signal.lsim(signal.lti([truth.c], [1.0, truth.a, truth.b]), held, fine, interp=False)
    angle = quantise(np.interp(times, fine, theta), RES)
    fit = fit_motor_model(Sweep(0, times, volts, angle))
    assert fit.model.a == pytest.approx(truth.a, rel=0.01) and fit.model.c == pytest.approx(truth.c, rel=0.01)
    with pytest.raises(ValueError, match="increase"):
        fit_motor_model(Sweep(0, times[::-1], volts, angle))


def test_a_known_input_delay_is_modelled():
    """Commands landing 2 ms after their sample (lsim of the shifted voltage): with the delay given the fit is
    within 1 %, without it a and c come out biased.
    """
    truth = MotorModel(a=34.92, b=0.07, c=37.69)
    chirp = StudyConfig().unloaded
    step, lag = 50, 20  # 0.1 ms grid: a sample every 50 points, its command 20 points (2 ms) later
    n = int(round((chirp.duration + 2 * chirp.settle) / PERIOD))
    times = np.arange(n) * PERIOD
    volts = chirp_voltage(chirp, times - chirp.settle)
    index = (np.arange(n * step) - lag) // step  # which sample's command holds at each grid point
    drive = np.where(index >= 0, volts[np.maximum(index, 0)], 0.0)
    _, theta, _ = signal.lsim(signal.lti([truth.c], [1.0, truth.a, truth.b]), drive, np.arange(n * step) * 1e-4,
                              interp=False)
    sweep = Sweep(0, times, volts, quantise(theta[::step], RES))
    known, ignored = fit_motor_model(sweep, input_delay=0.002), fit_motor_model(sweep)
    assert known.model.a == pytest.approx(truth.a, rel=0.01) and known.model.c == pytest.approx(truth.c, rel=0.01)
    assert abs(ignored.model.c / truth.c - 1) > 2 * abs(known.model.c / truth.c - 1)
    with pytest.raises(ValueError, match="input_delay"):
        fit_motor_model(sweep, input_delay=0.01)


def test_the_bridge_frames_held_over_a_period_are_time_averaged():
    """What the motor got between two states through the bridge: each frame's voltage from its arrival on."""
    from hexa_control.cli.topic_io import _mean_held

    t = np.array([0.0, 0.0021, 0.0071])   # arrivals [s]
    v = np.array([1.0, 3.0, -2.0])
    assert _mean_held(t, v, 0.0, 0.005) == pytest.approx((1.0 * 0.0021 + 3.0 * 0.0029) / 0.005)
    assert _mean_held(t, v, 0.005, 0.010) == pytest.approx((3.0 * 0.0021 - 2.0 * 0.0029) / 0.005)
    assert _mean_held(t, v, 0.008, 0.009) == pytest.approx(-2.0)
