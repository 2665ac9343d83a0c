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
    """50 000 N/m, 3 mm below the resting tool, f_d = 0.3 N, 15 iterations. Measured (2026-12-24, the surface learnt
    in the reference's coordinates): iteration 15 meets all four goals (peak 0.75 N, final 0.279 N, contact 100 %,
    no loss); on iterations 5-15 the final is 0.24-0.32 N on 10 of 11 (iteration 10: 0.153 N after a 1.5 N knock
    and a lift-off) and all four goals hold on 4 of 11. Before, with the surface learnt where x_c met it: final
    0.22-0.32 N on all 11, all goals on 5 of 11, iteration 15 knocked at 3.83 N (which touches knock moves with any
    change of the loop; the held force does not). The paper's path on the same obstacle: final 0.65 N, 0 of 11
    (docs/control.md).
    """
    result = run_touch(TouchTask(environment=below_tool(0.003, stiffness=50000.0)))
    later = result.records[4:]
    assert [r.iteration for r in later] == list(range(5, 16))
    goals = [abs(r.final_force - 0.3) <= 0.1 and r.peak_force <= 1.0 and r.contact_share_final >= 0.95
             and r.contact_losses == 0 for r in later]
    assert goals[-1], later[-1]   # iteration 15: the judgement
    assert_measured("iteration 15's peak, final [N]", [later[-1].peak_force, later[-1].final_force], [0.75, 0.279])
    # from iteration 5 on the force is held, whatever the touch did
    assert sum(abs(r.final_force - 0.3) <= 0.1 for r in later) >= 10, [r.final_force for r in later]
    assert sum(goals) >= 4, [(r.peak_force, r.contact_losses) for r in later]
    # between touches the plate rests at x_d: 0.37-0.51 mm measured, the position loops' hold within a count of
    # each motor (0.12 mm of z each) under gravity; the paper's learnt impedance left up to 15 mm
    assert max(r.rest_error for r in result.records[1:]) <= 0.6e-3


def test_the_slope_of_fig_25_with_the_force_loop():
    """Fig. 25's slope, z held by the force loop after a guarded touch (f_d = 0.5 N, the slope study's). Measured
    (2026-12-24): while sliding max |F| 1.29 N, max |T| 0.028 N m, in contact 98 % (paper: 1.785 N, 0.0512 N m).
    """
    s = run_slope(1000.0, 1000.0, force_desired=SLOPE_FORCE, force_path="motor")
    assert_measured("max |F| [N]", s.max_force, 1.286)
    assert_measured("max |T| [N m]", s.max_torque, 0.0282)
    assert_measured("contact share", s.contact_share, 0.981, rel=0.02)
    # the paper's figures, and the contact goal, as a second judgement: met
    assert s.max_force <= PAPER_SLOPE["max_force"] and s.max_torque <= PAPER_SLOPE["max_torque"]
    assert s.contact_share >= 0.97
