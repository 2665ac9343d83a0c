"""Beyond Table 4 (Section V.B): the learning on obstacles the controller is not told of, the hybrid control on a
slope of unknown pose (Fig. 25), and the ``hexa experiment ilc|slope`` commands. Apart from
test_contact_experiment.py, whose 40-trial fixture is the longest in-process run: pytest-xdist keeps a module on
one worker (``--dist loadscope``), so these run on the other.
"""
from __future__ import annotations

import csv

import pytest
from measured import assert_measured, on_host

from hexa_control.experiments.contact_experiment import ContactConfig, run_ilc, run_slope
from hexa_control.ilc import IlcParams
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

pytestmark = pytest.mark.slow

KIN = HexaKinematics()


def test_learning_on_an_obstacle_it_is_not_told_of():
    """A four times stiffer obstacle, 2 mm lower than the default, 10 iterations of the normalised law. Measured
    (2026-12-24): first peak 17.10 N; finals 9.53, 5.51, 2.02, 1.22 N, then 0.016 N at iteration 5 and 0.006-0.61 N
    after (the issue's 0.5 N goal met from iteration 5, but for iteration 7's 0.611 N re-touch). On znver3
    (2026-12-25, measured.HOST_CPU): peak 17.10 N; finals 9.53, 5.57, 2.86, 1.35 N, then 0.279 N at iteration 5,
    the largest of 5-10, and 0.003-0.094 N after.
    """
    setup = ContactConfig(environment=Environment(kind="flat", height=-0.339, stiffness=20000.0))
    logs = run_ilc(1.0, IlcParams(law="normalised"), 10, setup=setup, keep=(), kinematics=KIN).logs
    assert_measured("first peak [N]", logs[0].peak_force[2], 17.10)
    finals = [log.final_force[2] for log in logs]
    assert_measured("finals of iterations 1-4 [N]", finals[:4],
                    on_host([9.53, 5.51, 2.02, 1.22], znver3=[9.53, 5.57, 2.86, 1.35]))
    assert next(i for i, f in enumerate(finals, 1) if f <= 0.5) == 5, finals   # the first light one
    assert_measured("the largest final of iterations 5-10 [N]", max(finals[4:]), on_host(0.611, znver3=0.279))
    # the goal (0.5 N), as a second judgement: met by the last iteration
    assert finals[-1] <= 0.5


# Fig. 25's run on the paper's path, at an impedance near the paper law's learnt one (220 N s/m, 45 N/m; the
# table's run learns 169, 60: docs/control.md). Measured
# (2026-12-24, the in-process run and the command's print of it): while sliding max |F| 2.52 N, max |T| 0.0542 N m,
# in contact 88.0 % of the time, RMS error x 0.49 mm, y 0.21 mm; the plate 3.26 mm lower at the far end. The
# paper's 1.785 N and 0.0512 N m are not met on this path (docs/control.md; the force path below the position
# loops meets them: test_force_path_experiment.py).
SLOPE_FIGURES = {"max_force": 2.52, "max_torque": 0.0542, "contact_share": 0.880, "rms_x": 0.49e-3, "rms_y": 0.21e-3}


def test_slope_is_followed_in_light_contact():
    """Fig. 25: the plate slides 30 mm on a 0.1 rad slope of unknown pose in contact, forces of a few N."""
    run = run_slope(220.0, 45.0, force_desired=0.5, kinematics=KIN)
    assert_measured("max |F| [N]", run.max_force, SLOPE_FIGURES["max_force"])
    assert_measured("max |T| [N m]", run.max_torque, SLOPE_FIGURES["max_torque"])
    assert_measured("contact share", run.contact_share, SLOPE_FIGURES["contact_share"], rel=0.03)
    assert_measured("RMS error x, y [m]", run.rms_error, [SLOPE_FIGURES["rms_x"], SLOPE_FIGURES["rms_y"]])
    z = run.run.true_pose[:, 2]
    assert_measured("z drop along the slope [m]", z[0] - z.min(), 3.26e-3, rel=0.05)   # 0.1 rad over 30 mm: 3 mm


def test_the_slope_command_prints_and_plots_the_run(hexa, tmp_path):
    """``hexa experiment slope --damping --stiffness``: the same run from the command line, its figures printed
    (read back here: the in-process run's above, to the print's digits) and Fig. 25's plot written.
    """
    code, out, err = hexa("experiment", "slope", "--damping", "220", "--stiffness", "45", "--report", str(tmp_path))
    assert code == 0, err
    line = next(line for line in out.splitlines() if line.strip().startswith("in process, sliding"))
    number = lambda label: float(line.split(label, 1)[1].split()[0])   # noqa: E731
    assert_measured("printed max |F| [N]", number("max |F|"), SLOPE_FIGURES["max_force"])
    assert_measured("printed max |T| [N m]", number("max |T|"), SLOPE_FIGURES["max_torque"])
    assert_measured("printed contact [%]", number("in contact"), 100 * SLOPE_FIGURES["contact_share"], rel=0.03)
    assert_measured("printed RMS x, y [mm]", [number("RMS error x"), number(" y ")],
                    [1e3 * SLOPE_FIGURES["rms_x"], 1e3 * SLOPE_FIGURES["rms_y"]], abs_tol=0.01)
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
