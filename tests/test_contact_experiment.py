"""The contact experiment in-process on the PyBullet plant against the issue's goals (Table 4, Figs. 22-24): the
paper's law from B_d^1 = K_d^1 = 1 and the normalised law beside it. The obstacles and the slope are in
test_contact_slope_obstacle.py.
"""
from __future__ import annotations

import numpy as np
import pytest
from measured import assert_measured, on_host

from hexa_control.experiments.contact_experiment import run_ilc
from hexa_control.ilc import IlcParams
from hexa_kinematics import HexaKinematics

pytestmark = pytest.mark.slow

KIN = HexaKinematics()


@pytest.fixture(scope="module")
def paper_law():
    return run_ilc(1.0, IlcParams(), 40, keep=(), kinematics=KIN)


# Measured (2026-12-24; deterministic: every run gives these): the paper's law from B_d = K_d = 1, 40 iterations:
# first peak 15.78 N; final force 0.369 N at iteration 40 (1.235 N at 39: the finals still wander), <= 1.43 N on
# every iteration from 34; learnt B_d 177.8 N s/m, K_d 66.36 N/m; eq. 33's products at most 0.050 (B) and 0.064 (K).
# The normalised law: <= 0.5 N first at iteration 5 (0.284 N), 0.027 N at 15; the paper's law at iteration 5: 9.11 N.
# On znver3 (2026-12-25, measured.HOST_CPU; the same code): first peak 15.78 N; final 1.191 N at iteration 40 (1.096
# at 39), <= 1.43 N on every iteration from 39; B_d 175.6 N s/m, K_d 63.68 N/m; eq. 33 at most 0.049 and 0.064. The
# normalised law: <= 0.5 N first at iteration 7 (0.004 N), 0.027 N at 15; the paper's law at iteration 7: 8.66 N.
PAPER_LAW = on_host({"peak": 15.78, "final": 0.369, "light_from": 34, "damping": 177.8, "stiffness": 66.36,
                     "check": (0.050, 0.064)},
                    znver3={"peak": 15.78, "final": 1.191, "light_from": 39, "damping": 175.6, "stiffness": 63.68,
                            "check": (0.049, 0.064)})
NORMALISED = on_host({"first": 5, "final": 0.027, "paper_law_then": 9.11},
                     znver3={"first": 7, "final": 0.027, "paper_law_then": 8.66})


def test_paper_law_from_the_simulation_set_reaches_the_papers_final_force(paper_law):
    """The paper's Fig. 22 and Table 4's simulation row: the first trial presses ~15 N, 40 iterations learn."""
    logs = paper_law.logs
    finals = [log.final_force[2] for log in logs]
    assert_measured("first peak [N]", logs[0].peak_force[2], PAPER_LAW["peak"], rel=0.05)
    assert_measured("final force at iteration 40 [N]", finals[-1], PAPER_LAW["final"])
    light = [i for i in range(1, 41) if all(f <= 1.43 for f in finals[i - 1:])]
    assert light and light[0] == PAPER_LAW["light_from"], finals
    damping = [log.damping[2] for log in logs]
    stiffness = [log.stiffness[2] for log in logs]
    assert np.all(np.diff(damping) < 0) and np.all(np.diff(stiffness) < 0)   # a descent, every iteration
    assert_measured("learnt B_d, K_d", [damping[-1], stiffness[-1]], [PAPER_LAW["damping"], PAPER_LAW["stiffness"]])
    check = [max(log.check[0][2] for log in logs), max(log.check[1][2] for log in logs)]
    assert_measured("eq. 33's largest products (B, K)", check, PAPER_LAW["check"])
    # the paper's goals, a second judgement: ~15 N first (10-20), <= 1.4303 N at the end, eq. 33 (< 2) throughout
    assert 10.0 <= logs[0].peak_force[2] <= 20.0 and finals[-1] <= 1.43 and max(check) < 2.0


def test_normalised_law_touches_lightly_within_15_iterations(paper_law):
    """Beyond the paper: <= 0.5 N within 15 iterations, where the paper's law on the same plant is still far."""
    logs = run_ilc(1.0, IlcParams(law="normalised"), 15, keep=(), kinematics=KIN).logs
    first = next(log.iteration for log in logs if log.final_force[2] <= 0.5)
    assert first == NORMALISED["first"], [log.final_force[2] for log in logs]
    assert_measured("final force at iteration 15 [N]", logs[-1].final_force[2], NORMALISED["final"])
    assert_measured("the paper's law at that iteration [N]", paper_law.logs[first - 1].final_force[2],
                    NORMALISED["paper_law_then"])
    assert first <= 15   # the goal
