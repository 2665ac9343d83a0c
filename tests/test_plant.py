"""The PyBullet plant (hexa_sim.plant): motors, closure, F/T sensor, contact, disturbances, determinism.

Every figure is measured on the simulated multibody and compared with an independent reference: scipy's step
response of eq. (24), the kinematics library's FK, the tool's weight, the environment's surface.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import signal

from hexa_control.experiments.motor_experiments import settle_stop_drift
from hexa_control.trajectory import Helix, HelixParams
from hexa_description import load_ft_sensor, load_geometry
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment
from hexa_sim.plant import HexaPlant, MechanismBrokenError, PlantConfig
from hexa_sim.plant_experiments import measure_contact, tool_weight, track

KIN = HexaKinematics()


def helix_references(plant: HexaPlant, kinematics: HexaKinematics, params: HelixParams | None = None):
    """The helix of Fig. 14 from the home pose, sampled at the plant's step: poses (N, 6), joint references
    (N, 6) by IK and their rates.
    """
    helix = Helix(plant.geometry.home_pose, params or HelixParams())
    t = np.arange(0.0, helix.duration, plant.config.dt)
    poses, _ = helix.sample(t)
    refs = kinematics.inverse(poses)
    return poses, refs, np.gradient(refs, plant.config.dt, axis=0)


@pytest.fixture(scope="module")
def plant():
    with HexaPlant(PlantConfig(ft_noise_scale=0.0)) as p:
        yield p


def test_unloaded_motor_step_reproduces_table_1():
    """The six rotors alone, a 6 V step: theta(t) follows c / (s^2 + a s + b) of each motor's Table 1 row."""
    with HexaPlant(PlantConfig(mechanism="rotors_only", friction_torque=0.0)) as rig:
        theta0 = rig.rotor_angle
        n = int(0.6 / rig.config.dt)
        sim = np.array([rig.step(np.full(6, 6.0)) or rig.rotor_angle - theta0 for _ in range(n)])
        t = np.arange(1, n + 1) * rig.config.dt
        for i, motor in enumerate(rig.motors_spec.motors):
            m = motor.model
            _, ref = signal.step(signal.lti([m.c * 6.0], [1.0, m.a, m.b]), T=t)
            err = np.max(np.abs(sim[:, i] - ref)) / np.max(np.abs(ref))
            assert err < 0.01, f"{motor.name}: step response differs from Table 1 by {err:.2%}"


def test_closure_and_fk_along_the_helix(plant):
    """The sim graph's helix at the default 1 kHz step: closure <= 0.05 mm throughout, and the simulated plate
    pose matches the kinematics library's FK of the simulated arm angles to 0.1 mm.
    """
    plant.reset()
    poses, refs, rates = helix_references(plant, KIN)
    fk_err = []

    def check(k):
        if k % 50 == 0:
            truth = plant.plate_pose()
            fk = KIN.forward(plant.arm_angle, guess=truth)
            fk_err.append((np.linalg.norm(fk[:3] - truth[:3]), np.abs(fk[3:] - truth[3:]).max()))
        return plant.closure_errors.max()

    closure = np.array(track(plant, refs, rates, every=check))
    assert closure.max() <= 0.05e-3, f"closure error {closure.max() * 1e3:.4f} mm"
    position, angle = np.array(fk_err).max(axis=0)
    assert position <= 0.1e-3, f"plate vs FK(arm angles): {position * 1e3:.4f} mm"
    assert angle <= 1e-3, f"plate vs FK(arm angles): {math.degrees(angle):.4f} deg"
    # and it did move: the helix was tracked to a few encoder counts
    assert np.linalg.norm(plant.plate_pose()[:2] - poses[-1, :2]) < 2e-3
    assert np.ptp(refs, axis=0).max() > 0.05


def test_ft_reads_the_tool_weight_and_tares_to_zero():
    bias = (0.8, -0.5, 1.2, 0.02, -0.01, 0.005)
    with HexaPlant(PlantConfig(ft_noise_scale=0.0)) as clean, HexaPlant(PlantConfig(ft_bias=bias, seed=4)) as noisy:
        refs = np.tile(clean.home_angles, (300, 1))
        for p in (clean, noisy):
            track(p, refs, np.zeros_like(refs))
        weight = tool_weight(clean.geometry)
        np.testing.assert_allclose(clean.ft_reading(), [0, 0, -weight, 0, 0, 0], atol=2e-3 * weight + 1e-6)
        reading = np.array(track(noisy, refs[:200], np.zeros((200, 6)), every=lambda k: noisy.ft_reading()))
        np.testing.assert_allclose(reading.mean(axis=0), np.array(bias) + [0, 0, -weight, 0, 0, 0], atol=0.05)
        noisy.tare()
        after = np.array(track(noisy, refs[:300], np.zeros((300, 6)), every=lambda k: noisy.ft_reading()))
        assert np.all(np.abs(after.mean(axis=0)) < [0.02, 0.02, 0.05, 1e-3, 1e-3, 1e-3])
        # the output noise is the data sheet's, whatever the sampling step
        sensor = load_ft_sensor()
        np.testing.assert_allclose(after.std(axis=0), np.concatenate([sensor.force_noise, sensor.torque_noise]),
                                   rtol=0.2)


def test_ft_moments_are_about_the_sensor_frame():
    """Tilt the plate: the tool's weight then has a moment about the sensor origin, r x F with r the tool's centre
    of mass below the sensor face (a moment about the tool's centre of mass would be zero).
    """
    with HexaPlant(PlantConfig(ft_noise_scale=0.0)) as p:
        pose = np.asarray(p.geometry.home_pose, dtype=float) + [0, 0, 0, 0, 0.15, 0]
        refs = np.tile(KIN.inverse(pose), (800, 1))
        track(p, refs, np.zeros_like(refs))
        tilt = p.plate_pose()
        rot = np.array([[math.cos(tilt[4]), 0, math.sin(tilt[4])], [0, 1, 0], [-math.sin(tilt[4]), 0,
                                                                             math.cos(tilt[4])]])
        weight = tool_weight(p.geometry)
        f_sensor = rot.T @ [0.0, 0.0, -weight]                 # weight in the sensor frame
        r = np.asarray(p.geometry.inertia.tool_offset) - p.geometry.inertia.ft_sensor_offset
        reading = p.ft_reading()
        np.testing.assert_allclose(reading[:3], f_sensor, atol=0.02 * weight)
        np.testing.assert_allclose(reading[3:], np.cross(r, f_sensor), atol=0.03 * abs(np.cross(r, f_sensor)[1]))
        assert abs(reading[4]) > 1e-3


@pytest.mark.parametrize("stiffness", [2000.0, 5000.0])
def test_flat_obstacle_gives_the_documented_stiffness(stiffness):
    """Press the flat obstacle by commanding the plate 2 and 3 mm below home (1 mm above is the surface):
    contact force / measured penetration is the environment's stiffness within 1.5 % (measured: 2000 N/m 1984-2002,
    5000 N/m 4972-4984; deterministic, in process).
    """
    env = Environment(kind="flat", height=-0.336, stiffness=stiffness, damping=50.0)
    points = measure_contact(env, kinematics=KIN)
    weight = tool_weight(KIN.geometry)
    for point in points:
        assert point.penetration > 2e-4, f"no contact at {point.commanded_depth * 1e3} mm"
        # the F/T sensor sees the contact force minus the tool's weight
        assert point.ft_z == pytest.approx(point.force - weight, abs=0.05)
    np.testing.assert_allclose([pt.stiffness for pt in points], stiffness, rtol=0.015)


@pytest.mark.parametrize("direction", [0.0, math.pi / 2])
def test_slope_pushes_along_its_normal(direction):
    """A 0.3 rad slope falling toward ``direction``: pressed from above, the contact force leans the same way."""
    env = Environment(kind="slope", height=-0.337, slope=0.3, direction=direction, stiffness=5000.0, friction=0.1)
    normal = np.array([math.sin(0.3) * math.cos(direction), math.sin(0.3) * math.sin(direction), math.cos(0.3)])
    with HexaPlant(PlantConfig(environment=env, ft_noise_scale=0.0)) as p:
        pose = np.asarray(p.geometry.home_pose, dtype=float) - [0, 0, 0.004, 0, 0, 0]
        refs = np.tile(KIN.inverse(pose), (1200, 1))
        track(p, refs, np.zeros_like(refs), kp=150.0)
        force = p.contact_force()
        assert np.linalg.norm(force) > 1.0
        along = force @ normal
        # static contact with friction 0.1: inside the friction cone about the surface's normal
        assert np.linalg.norm(force - along * normal) <= 0.1 * along * 1.01


def test_stopped_motor_drifts_with_the_disturbances_on():
    on = settle_stop_drift(PlantConfig(ft_noise_scale=0.0), kinematics=KIN)
    assert on.stop_time < 1.5, "the settle loop never reached its target"
    assert on.max_drift_counts >= 3.0, f"motor 3 drifted only {on.max_drift_counts:.1f} counts after stopping"
    off = settle_stop_drift(PlantConfig(ft_noise_scale=0.0, gravity=False, backlash=0.0, friction_torque=0.0),
                            kinematics=KIN)
    assert off.stop_time < 1.5
    assert off.max_drift_counts < on.max_drift_counts / 2


def test_same_seed_same_outputs_bit_for_bit():
    cfg = PlantConfig(seed=7, motor_spread=0.05, environment=Environment(kind="flat", height=-0.337))
    volts = np.random.default_rng(1).uniform(-3, 3, (400, 6))

    def run(config):
        with HexaPlant(config) as p:
            rows = []
            for v in volts:
                p.step(v)
                rows.append(np.concatenate([p.encoder(), p.rotor_velocity, p.ft_reading(), p.plate_pose()]))
            return np.array(rows)

    first, second = run(cfg), run(cfg)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, run(PlantConfig(seed=8, motor_spread=0.05,
                                                     environment=Environment(kind="flat", height=-0.337))))


def test_motor_spread_changes_the_motors():
    with HexaPlant(PlantConfig(mechanism="rotors_only", motor_spread=0.1, seed=2)) as p:
        spread = [m.a for m in p.motors.models()]
        table = [m.model.a for m in p.motors_spec.motors]
        assert 0.02 < np.std(np.array(spread) / table - 1) < 0.3


def test_reset_returns_to_home_exactly(plant):
    plant.reset()
    home = np.asarray(plant.geometry.home_pose)
    np.testing.assert_allclose(plant.plate_pose(), home, atol=1e-9)
    # the arms on the home pose, each resting on the gravity side of its play
    np.testing.assert_allclose(plant.arm_angle, plant.home_angles, atol=1e-12)
    np.testing.assert_allclose(plant.rotor_angle, plant.home_angles - plant.backlash / 2, atol=1e-12)
    start = (plant.rotor_angle, plant.plate_pose())
    plant.step(np.full(6, 4.0), steps=200)
    assert np.abs(plant.rotor_angle - start[0]).max() > 0.05
    t_before = plant.time
    plant.reset()
    assert np.array_equal(plant.rotor_angle, start[0]) and np.array_equal(plant.plate_pose(), start[1])
    assert plant.time == t_before, "simulated time never goes back"


def test_plate_centre_of_mass_offset_is_placed_once():
    """With the plate's centre of mass off its frame origin, the plate still starts on the home pose, closed."""
    geo = load_geometry()
    com = np.array([0.004, -0.002, 0.001])
    shifted = dataclasses.replace(geo, inertia=dataclasses.replace(geo.inertia, plate_com=com))
    with HexaPlant(PlantConfig(ft_noise_scale=0.0), geometry=shifted) as p:
        assert p.max_closure_error < 1e-9
        np.testing.assert_allclose(p.plate_pose(), geo.home_pose, atol=1e-9)
        p.step(np.zeros(6), 50)
        assert p.max_closure_error < 0.05e-3


def test_bad_voltage_is_refused_and_changes_nothing(plant):
    plant.reset()
    before = (plant.time, plant.rotor_angle)
    for bad in ([np.nan] * 6, [1.0] * 5, [np.inf, 0, 0, 0, 0, 0]):
        with pytest.raises(ValueError, match="6 finite values"):
            plant.step(bad)
    assert plant.time == before[0] and np.array_equal(plant.rotor_angle, before[1])


def test_broken_mechanism_raises(plant):
    """Tear the plate 3 mm off its chains (as an impact would): the plant says so instead of returning the state
    of a robot that cannot exist.
    """
    plant.reset()
    pos, quat = plant._client.getBasePositionAndOrientation(plant.plate)
    plant._client.resetBasePositionAndOrientation(plant.plate, np.add(pos, [0.0, 0.0, 0.003]), quat)
    with pytest.raises(MechanismBrokenError, match="loop closure error"):
        plant.step(np.zeros(6))
    plant.reset()
    plant.step(np.zeros(6))  # and a reset repairs it


def test_surface_through_the_tool_is_refused():
    with pytest.raises(ValueError, match="cuts the tool"):
        HexaPlant(PlantConfig(environment=Environment(kind="flat", height=-0.320)))


@pytest.mark.parametrize("bad, match", [
    (dict(dt=0.5), "physics step"), (dict(mechanism="delta"), "mechanism"), (dict(backlash=-0.1), "backlash"),
    (dict(ft_bias=(1.0,)), "ft_bias"), (dict(motor_spread=0.5), None), (dict(stop_stiffness=-1.0), "stop_stiffness")])
def test_bad_config_is_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        HexaPlant(PlantConfig(**bad)).close()


@pytest.mark.parametrize("bad", [dict(kind="wall"), dict(kind="flat", slope=0.2), dict(kind="slope", slope=1.0),
                                 dict(height=0.1), dict(stiffness=float("nan"))])
def test_bad_environment_is_refused(bad):
    with pytest.raises(ValueError):
        Environment(**bad)


def test_render_shows_the_robot():
    with HexaPlant(PlantConfig(visual=True, environment=Environment(kind="flat"))) as p:
        image = p.render(160, 120)
    assert image.shape == (120, 160, 3)
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20, "more than a background"
    with HexaPlant() as p, pytest.raises(RuntimeError, match="visual=True"):
        p.render()


@pytest.mark.slow
@pytest.mark.parametrize("motors", ["one", "all"])
@pytest.mark.parametrize("period", [1, 5, 50, 500], ids=lambda n: f"every {n} ms")
def test_bang_bang_voltages_keep_the_mechanism_closed(plant, motors, period):
    """+-12 V alternating every ``period`` physics steps (1 ms each) for 10 s, on motor 1 or on all six (in
    phase, the hardest on the chains): in-rating inputs break no real robot, so the plant keeps its chains closed.
    From 50 ms on the arms reach their mechanical stops (without stops the chains tore there; the largest closure
    error, 500 ms on motor 1 with the others unpowered: 0.49 mm of the 0.5 mm allowed).
    """
    plant.reset()
    mask = np.array([1.0, 0, 0, 0, 0, 0]) if motors == "one" else np.ones(6)
    for k in range(10_000 // period):
        plant.step(12.0 * (-1) ** k * mask, period)
    assert plant.max_closure_error < plant.config.closure_limit, plant.max_closure_error
