"""The paper's position experiment on the PyBullet plant (Section V.A, Table 3): the helix in the three PID modes
with the gains the study tunes, backlash, coupling and gravity on; measured against the issue's goals.
"""
from __future__ import annotations

import csv

import numpy as np
import pytest
from measured import assert_measured, on_host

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


# Measured (2026-12-24) on this study's gains: settle_stop's MSE over double_loop's per motor; continuous's RMS error
# over the encoder's floor (one count, uniform: res / sqrt(12)); settle_stop's share of the helix stopped and the
# 99th percentile of its true error then [counts]; the double loop's corrections per motor. What they catch: a settle
# tolerance of 0.75 count instead of half a count (encoder_defaults) gave stopped 0.570, corrections 64-87, motor
# 3's ratio 27.4 and the double loop's MSE 0.046-0.080 deg^2.
MSE_RATIO = [18.68, 30.37, 9.23, 10.44, 15.03, 45.23]
# [deg^2]; on znver3 (2026-12-25; measured.HOST_CPU) 0.0459, 0.0376, 0.0637, 0.0465, 0.0538, 0.0478, the other
# figures within their tolerances there (ratio 21.2, 32.4, 9.10, 9.82, 14.6, 46.8; corrections 13, 27, 28, 17, 16, 31)
DOUBLE_LOOP_MSE = on_host([0.0554, 0.0405, 0.0631, 0.0438, 0.0526, 0.0495],
                          znver3=[0.0459, 0.0376, 0.0637, 0.0465, 0.0538, 0.0478])
CONTINUOUS_OVER_FLOOR = [1.444, 1.310, 1.531, 1.354, 1.352, 1.311]
STOPPED_SHARE, STOPPED_P99_COUNTS = 0.4314, 14.52
CORRECTIONS = [13, 22, 27, 17, 15, 31]
# the unloaded sweep's fit of a and c, relative error against the plant's truth per motor (``hexa experiment position``)
UNLOADED_FIT = [(0.0342, 0.0332), (0.0323, 0.0314), (0.0354, 0.0344), (0.0269, 0.0257), (0.0341, 0.0331),
                (0.0365, 0.0360)]


def test_double_loop_beats_the_normal_pid_by_4x_in_mse_on_every_motor(runs):
    ratio = runs["settle_stop"].table().mse / runs["double_loop"].table().mse
    # the ratio moves a lot with small changes (the second loop's corrections are count-quantised): 25 % per motor
    assert_measured("MSE settle_stop / double_loop per motor", ratio, MSE_RATIO, rel=0.25)
    assert np.all(ratio >= 4.0), ratio   # the goal, met
    assert_measured("double_loop's MSE per motor [deg^2]", runs["double_loop"].table().mse, DOUBLE_LOOP_MSE)
    assert_measured("double-loop corrections per motor", runs["double_loop"].corrections, CORRECTIONS, rel=0.25)
    assert all(c == 0 for c in runs["settle_stop"].corrections)


def test_the_always_on_pid_is_best_and_near_the_encoder_floor(runs):
    cont, dbl = runs["continuous"].table(), runs["double_loop"].table()
    assert np.all(cont.mse < dbl.mse)
    rms_floor = np.degrees(MOTORS.encoder_resolution) / np.sqrt(12)  # a perfect loop seen through the encoder
    assert_measured("continuous RMS over the encoder floor", np.sqrt(cont.mse) / rms_floor, CONTINUOUS_OVER_FLOOR,
                    rel=0.05)


def test_the_normal_pid_leaves_the_slide_a_stopped_motor_takes(runs):
    settle = runs["settle_stop"]
    stopped = settle.phase == 2
    assert_measured("settle_stop's share of the helix stopped", stopped.mean(), STOPPED_SHARE)
    true_err = np.abs(settle.rotor - settle.desired)[stopped]
    assert_measured("p99 of the true error while stopped [counts]",
                    np.percentile(true_err, 99) / MOTORS.encoder_resolution, STOPPED_P99_COUNTS)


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
        for key, value in (("a", true.a), ("c", true.c)):   # the goal: within 5 %
            assert abs(float(row[f"unloaded_{key}"]) / value - 1.0) <= 0.05, (row["motor"], key, row[f"unloaded_{key}"])
        # and the measured fit (2026-12-24): +2.6 ... +3.7 % per motor and parameter, within half a percentage point
        unloaded = [float(row["unloaded_a"]) / true.a - 1.0, float(row["unloaded_c"]) / true.c - 1.0]
        assert_measured(f"motor {row['motor']}: unloaded fit a, c against the truth", unloaded,
                        UNLOADED_FIT[int(row["motor"]) - 1], rel=0.0, abs_tol=0.005)
    with (tmp_path / "position_table3.csv").open() as f:
        table3 = list(csv.DictReader(f))
    assert [(r["mode"], int(r["motor"])) for r in table3] == [("continuous", i) for i in range(1, 7)]
    printed = {int(line.split()[1]): float(line.split()[3]) for line in out.splitlines()
               if line.startswith("continuous ") and len(line.split()) == 6}   # mode motor MSE MAE NRMSE corrections
    assert printed == {int(r["motor"]): round(float(r["mae_deg"]), 4) for r in table3}, (printed, table3)
    for name in ("position_sysid.png", "position_steps.png", "position_helix.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
