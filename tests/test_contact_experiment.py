"""The contact experiments in-process on the PyBullet plant against the issue's goals (Table 4, Figs. 22-25):
the paper's law from B_d^1 = K_d^1 = 1, the normalised law beside it, an obstacle the controller is not told of,
and the slope.
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_control.experiments.contact_experiment import ContactConfig, run_ilc, run_slope
from hexa_control.ilc import IlcParams
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

pytestmark = pytest.mark.slow

KIN = HexaKinematics()


@pytest.fixture(scope="module")
def paper_law():
    return run_ilc(1.0, IlcParams(), 40, keep=(), kinematics=KIN)


def test_paper_law_from_the_simulation_set_reaches_the_papers_final_force(paper_law):
    """Goal: the first trial presses ~15 N (the paper's Fig. 22); after 40 iterations the final force <= 1.43 N."""
    logs = paper_law.logs
    assert 10.0 <= logs[0].peak_force[2] <= 20.0
    assert logs[-1].final_force[2] <= 1.43
    damping = [log.damping[2] for log in logs]
    stiffness = [log.stiffness[2] for log in logs]
    assert np.all(np.diff(damping) < 0) and np.all(np.diff(stiffness) < 0)   # a descent, every iteration
    assert all(log.check[0][2] < 2.0 and log.check[1][2] < 2.0 for log in logs)   # eq. 33 held throughout


def test_normalised_law_touches_lightly_within_15_iterations(paper_law):
    """Beyond the paper: <= 0.5 N within 15 iterations, where the paper's law on the same plant is still far."""
    logs = run_ilc(1.0, IlcParams(law="normalised"), 15, keep=(), kinematics=KIN).logs
    first = next(log.iteration for log in logs if log.final_force[2] <= 0.5)
    assert first <= 15
    assert paper_law.logs[first - 1].final_force[2] > 2.0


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
