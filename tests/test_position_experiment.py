"""The paper's position experiment on the PyBullet plant (Section V.A, Table 3): the helix in the three PID modes
with the gains the study tunes, backlash, coupling and gravity on; measured against the issue's goals.
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_control.experiments.position_experiment import error_table, run_helix
from hexa_control.experiments.position_study import study_gains
from hexa_description import load_motors

pytestmark = pytest.mark.slow
MOTORS = load_motors()


@pytest.fixture(scope="module")
def runs():
    models = [m.model for m in MOTORS.motors]  # the plant's truth; the study uses its identified models
    gains = study_gains(models)
    return {mode: run_helix(mode, gains) for mode in ("continuous", "settle_stop", "double_loop")}


def test_double_loop_beats_the_normal_pid_by_4x_in_mse_on_every_motor(runs):
    ratio = runs["settle_stop"].table().mse / runs["double_loop"].table().mse
    assert np.all(ratio >= 4.0), ratio
    assert all(c > 0 for c in runs["double_loop"].corrections), "the second loop ran on every motor"
    assert all(c == 0 for c in runs["settle_stop"].corrections)


def test_the_always_on_pid_is_best_and_near_the_encoder_floor(runs):
    cont, dbl = runs["continuous"].table(), runs["double_loop"].table()
    assert np.all(cont.mse < dbl.mse)
    rms_floor = np.degrees(MOTORS.encoder_resolution) / np.sqrt(12)  # a perfect loop seen through the encoder
    assert np.all(np.sqrt(cont.mse) < 2.0 * rms_floor), (np.sqrt(cont.mse), rms_floor)  # measured 1.3-1.5x


def test_the_normal_pid_leaves_the_slide_a_stopped_motor_takes(runs):
    settle = runs["settle_stop"]
    stopped = settle.phase == 2
    assert stopped.mean() > 0.3, "settle_stop spends much of the helix stopped"
    true_err = np.abs(settle.rotor - settle.desired)[stopped]
    assert np.percentile(true_err, 99) > 5 * MOTORS.encoder_resolution, "it slides several counts while stopped"


def test_error_table_normalises_by_the_desired_range():
    desired = np.column_stack([np.linspace(0.0, 1.0, 101)] * 6)
    table = error_table(desired, desired + np.radians(0.5))
    np.testing.assert_allclose(table.mae, 0.5)
    np.testing.assert_allclose(table.mse, 0.25)
    np.testing.assert_allclose(table.nrmse, 0.5 / np.degrees(1.0))
