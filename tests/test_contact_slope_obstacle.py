"""Beyond Table 4 (Section V.B): the learning on obstacles the controller is not told of, the hybrid control on a
slope of unknown pose (Fig. 25), and the ``hexa experiment ilc|slope`` commands. Apart from
test_contact_experiment.py, whose 40-trial fixture is the longest in-process run: pytest-xdist keeps a module on
one worker (``--dist loadscope``), so these run on the other.
"""
from __future__ import annotations

import csv

import numpy as np
import pytest

from hexa_control.experiments.contact_experiment import ContactConfig, run_ilc, run_slope
from hexa_control.ilc import IlcParams
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

pytestmark = pytest.mark.slow

KIN = HexaKinematics()


def test_learning_on_an_obstacle_it_is_not_told_of():
    """A four times stiffer obstacle, 2 mm lower than the default: the same learning still gets below 0.5 N."""
    setup = ContactConfig(environment=Environment(kind="flat", height=-0.339, stiffness=20000.0))
    logs = run_ilc(1.0, IlcParams(law="normalised"), 10, setup=setup, keep=(), kinematics=KIN).logs
    assert logs[0].peak_force[2] > 10.0
    assert min(log.final_force[2] for log in logs) <= 0.5


def test_slope_is_followed_in_light_contact():
    """Fig. 25: with the paper law's learnt impedance (~220 N s/m, ~45 N/m) the plate slides 30 mm on a 0.1 rad
    slope of unknown pose in contact, forces of a few N (the paper: 1.785 N, 0.0512 N m), x, y within 1 mm.
    """
    run = run_slope(220.0, 45.0, force_desired=0.5, kinematics=KIN)
    assert run.contact_share >= 0.8
    assert run.max_force <= 3.5 and run.max_torque <= 0.1
    assert np.all(run.rms_error <= 1e-3)
    z = run.run.true_pose[:, 2]
    assert z.min() < z[0] - 0.002   # it went down the slope (3 mm lower at the far end)


def test_the_slope_command_prints_and_plots_the_run(hexa, tmp_path):
    """``hexa experiment slope --damping --stiffness``: the same run from the command line, its figures printed
    (read back here against the bounds above) and Fig. 25's plot written.
    """
    code, out, err = hexa("experiment", "slope", "--damping", "220", "--stiffness", "45", "--report", str(tmp_path))
    assert code == 0, err
    line = next(line for line in out.splitlines() if line.strip().startswith("in process, sliding"))
    number = lambda label: float(line.split(label, 1)[1].split()[0])   # noqa: E731
    assert number("max |F|") <= 3.5 and number("max |T|") <= 0.1, line
    assert number("in contact") >= 80.0, line
    assert number("RMS error x") <= 1.0 and number(" y ") <= 1.0, line
    assert (tmp_path / "slope.png").stat().st_size > 10_000


def test_the_ilc_command_reports_the_libraries_learning(hexa, tmp_path):
    """``hexa experiment ilc`` with 2 trials of the paper's law and 1 of the normalised one: the report's iteration
    rows are the library's run from the same set (its first two trials, to the last digit written: the
    same deterministic code), for both laws and both initial sets, and Table 4's CSV has a row per set and law.
    """
    code, out, err = hexa("experiment", "ilc", "--iterations", "2", "--improved-iterations", "1",
                          "--report", str(tmp_path))
    assert code == 0, err
    with (tmp_path / "ilc_iterations.csv").open() as f:
        rows = list(csv.DictReader(f))
    runs = {(r["law"], float(r["initial_paper_units"])) for r in rows}
    assert len(runs) == 4 and {law for law, _ in runs} == {"gradient", "normalised"}, runs
    assert {(law, len([r for r in rows if (r["law"], float(r["initial_paper_units"])) == (law, i)]))
            for law, i in runs} == {("gradient", 2), ("normalised", 1)}
    library = run_ilc(1.0, IlcParams(), 2, keep=(), kinematics=KIN).logs
    ours = [r for r in rows if r["law"] == "gradient" and float(r["initial_paper_units"]) == 1.0]
    for row, log in zip(ours, library, strict=True):
        assert int(row["iteration"]) == log.iteration
        for key, value in (("damping_Ns_per_m", log.damping[2]), ("stiffness_N_per_m", log.stiffness[2]),
                           ("peak_force_N", log.peak_force[2]), ("final_force_N", log.final_force[2])):
            assert float(row[key]) == pytest.approx(value, rel=1e-9, abs=1e-12), (key, row[key], value)
    with (tmp_path / "ilc_table4.csv").open() as f:
        table4 = list(csv.DictReader(f))
    assert len(table4) == 4 and {r["law"] for r in table4} == {"gradient", "normalised"}, table4
    assert "report: " in out and "wall time: " in out
