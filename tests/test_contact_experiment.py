"""The contact experiment in-process on the PyBullet plant against the issue's goals (Table 4, Figs. 22-24): the
paper's law from B_d^1 = K_d^1 = 1 and the normalised law beside it. The obstacles and the slope are in
test_contact_slope_obstacle.py.
"""
from __future__ import annotations

import numpy as np
import pytest

from hexa_control.experiments.contact_experiment import run_ilc
from hexa_control.ilc import IlcParams
from hexa_kinematics import HexaKinematics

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
