"""The force path below the position loops on the PyBullet plant (issue 29): the touch on a stiff surface and the
slope of Fig. 25, measured figures against the goals. Deterministic (the lockstep loop in process, seeded noise):
the figures in the comments are what these runs give; a change of the force path moves them.
"""
from __future__ import annotations

import pytest
from measured import assert_measured

from hexa_control.experiments.contact_experiment import run_slope
from hexa_control.experiments.contact_study import PAPER_SLOPE, SLOPE_FORCE
from hexa_control.experiments.touch_task import TouchTask, below_tool, run_touch

pytestmark = pytest.mark.slow


def test_the_force_loop_holds_a_light_touch_on_a_stiff_surface():
    """50 000 N/m, 3 mm below the resting tool, f_d = 0.3 N, 15 iterations. Measured (2026-12-25: the surface learnt
    where x_c was at the touch, the creep planned on x_c at 0.3 mm/s, a creep out of time keeping its reach, the
    compensation's direction filtered at 50 Hz): iteration 15 meets all four goals (peak 0.57 N, final 0.287 N,
    contact 100 %, no loss); on iterations 5-15 the final is 0.27-0.34 N on all 11 and all four goals hold on 10 of
    11 (iteration 12 knocked at 1.82 N and lost contact once). Before (2026-12-24, the surface learnt in the
    reference, 0.6 mm/s): all goals on 4 of 11, iteration 15 peak 0.75 N, final 0.279 N. The paper's path on the
    same obstacle: final 0.65 N, 0 of 11 (docs/control.md).
    """
    result = run_touch(TouchTask(environment=below_tool(0.003, stiffness=50000.0)))
    later = result.records[4:]
    assert [r.iteration for r in later] == list(range(5, 16))
    goals = [abs(r.final_force - 0.3) <= 0.1 and r.peak_force <= 1.0 and r.contact_share_final >= 0.95
             and r.contact_losses == 0 for r in later]
    assert goals[-1], later[-1]   # iteration 15: the judgement
    assert_measured("iteration 15's peak, final [N]", [later[-1].peak_force, later[-1].final_force], [0.567, 0.287])
    # from iteration 5 on the force is held, whatever the touch did
    assert sum(abs(r.final_force - 0.3) <= 0.1 for r in later) == 11, [r.final_force for r in later]
    # measured 10 of 11 (bound before: >= 4, measured 4 then)
    assert sum(goals) >= 9, [(r.peak_force, r.contact_losses) for r in later]
    # between touches the plate rests at x_d: 0.37-0.51 mm measured, the position loops' hold within a count of
    # each motor (0.12 mm of z each) under gravity; the paper's learnt impedance left up to 15 mm
    assert max(r.rest_error for r in result.records[1:]) <= 0.6e-3


def test_the_slope_of_fig_25_with_the_force_loop():
    """Fig. 25's slope, z held by the force loop after a guarded touch (f_d = 0.5 N, the slope study's). Measured
    (2026-12-25, the compensation's direction filtered at 50 Hz): while sliding max |F| 1.350 N, max |T| 0.0269 N m,
    in contact 97.9 % (paper: 1.785 N, 0.0512 N m; unfiltered it was 1.286 N, 0.0282 N m, 98.1 %; at 20 Hz 96.5 %).
    """
    s = run_slope(1000.0, 1000.0, force_desired=SLOPE_FORCE, force_path="motor")
    assert_measured("max |F| [N]", s.max_force, 1.350)
    assert_measured("max |T| [N m]", s.max_torque, 0.0269)
    assert_measured("contact share", s.contact_share, 0.979, rel=0.02)
    # the paper's figures, and the contact goal, as a second judgement: met
    assert s.max_force <= PAPER_SLOPE["max_force"] and s.max_torque <= PAPER_SLOPE["max_torque"]
    assert s.contact_share >= 0.97
