"""The paper's position experiment on the PyBullet plant (Section V.A, Table 3): the helix in the three PID modes
with the gains the study tunes, backlash, coupling and gravity on; measured against the issue's goals.
"""
from __future__ import annotations

import csv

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


def test_the_position_command_identifies_tunes_and_tracks(hexa, tmp_path):
    """``hexa experiment position --modes continuous``: the study from the command line. Its Table 1 CSV carries the
    unloaded sweep's fit of each motor within 5 % of the plant's truth in a and c (eq. (24)), its Table 3 CSV the
    helix in the one mode asked, whose MAE the printed Table 3 carries, and the figures are written.
    """
    code, out, err = hexa("experiment", "position", "--modes", "continuous", "--report", str(tmp_path))
    assert code == 0, err
    with (tmp_path / "position_table1_sysid.csv").open() as f:
        table1 = list(csv.DictReader(f))
    truth = {i + 1: m.model for i, m in enumerate(load_motors().motors)}
    assert len(table1) == 6
    for row in table1:
        true = truth[int(row["motor"])]
        assert float(row["true_a"]) == pytest.approx(true.a, rel=1e-12), row
        assert float(row["true_c"]) == pytest.approx(true.c, rel=1e-12), row
        for key, value in (("a", true.a), ("c", true.c)):
            assert abs(float(row[f"unloaded_{key}"]) / value - 1.0) <= 0.05, (row["motor"], key, row[f"unloaded_{key}"])
    with (tmp_path / "position_table3.csv").open() as f:
        table3 = list(csv.DictReader(f))
    assert [(r["mode"], int(r["motor"])) for r in table3] == [("continuous", i) for i in range(1, 7)]
    printed = {int(line.split()[1]): float(line.split()[3]) for line in out.splitlines()
               if line.startswith("continuous ") and len(line.split()) == 6}   # mode motor MSE MAE NRMSE corrections
    assert printed == {int(r["motor"]): round(float(r["mae_deg"]), 4) for r in table3}, (printed, table3)
    for name in ("position_sysid.png", "position_steps.png", "position_helix.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
