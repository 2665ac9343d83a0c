"""The touch sweep's core (hexa_control.experiments.sweep) without Ray: its axes, its cells and their keys, the
per-cell summary, the files it resumes from, a cell that raises, and the command's refusals. The sweeps on Ray
(local and a two-node cluster) are in test_sweep_ray.py.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hexa_cli.main import build_parser
from hexa_cli.main import main as hexa_main
from hexa_control.experiments.contact_experiment import RobotVariant, config_parameters
from hexa_control.experiments.sweep import (
    Cell,
    SweepFiles,
    parse_grid,
    parse_range,
    run_cell,
    run_sweep,
    summarise,
    sweep_cells,
)
from hexa_control.experiments.sweep_report import cell_label, plot_sweep, sweep_map
from hexa_control.experiments.touch_task import TASK_OPTIONS, TouchGoals, TouchRecord, touch_config, touch_task
from hexa_control.ilc import IlcParams
from hexa_control.impedance import ImpedanceParams
from hexa_msgs_py.spec import from_values
from hexa_sim.plant_params import PlantParams


def test_an_axis_is_an_option_of_the_touch_command_and_its_values_its_type():
    assert parse_grid("stiffness=1000,5e4") == ("stiffness", [1000.0, 50000.0])
    assert parse_grid("force-path=motor,impedance") == ("force_path", ["motor", "impedance"])
    assert parse_grid("motor-spread=0,0.1") == ("motor_spread", [0.0, 0.1])
    assert parse_range("depth=0.001:0.006") == ("depth", (0.001, 0.006))


@pytest.mark.parametrize("text, parse, message", [
    ("stifness=1,2", parse_grid, "unknown sweep axis 'stifness'; allowed: "),
    ("seed=1,2", parse_grid, "unknown sweep axis 'seed'"),             # the repeats set the seed
    ("stiffness=1000,stiff", parse_grid, "'stiff' is not a number"),
    ("stiffness=1000,1000", parse_grid, "a value given twice"),
    ("stiffness", parse_grid, "wants NAME=V1,V2"),
    ("law=a:b", parse_range, "a range needs a numeric axis"),
    ("depth=0.006:0.001", parse_range, "need LO < HI"),
    ("depth=0.001", parse_range, "wants NAME=LO:HI"),
])
def test_a_bad_axis_is_refused_saying_what_is_allowed(text, parse, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        parse(text)


def test_cells_are_the_grid_times_the_sample_times_the_repeats_each_repeat_on_its_own_seed():
    cells = sweep_cells({"stiffness": [1e3, 5e3], "depth": [0.001, 0.003, 0.006]}, {"damping": (10.0, 100.0)},
                        samples=2, seed=7, repeats=2, iterations=4)
    assert len(cells) == 2 * 3 * 2 * 2
    assert [c.index for c in cells] == list(range(len(cells)))
    assert {c.seed for c in cells if c.repeat == 0} == {7} and {c.seed for c in cells if c.repeat == 1} == {8}
    damping = sorted({dict(c.options)["damping"] for c in cells})
    assert len(damping) == 2 and all(10.0 <= d <= 100.0 for d in damping)
    assert all(dict(c.options)["iterations"] == 4 for c in cells)
    assert len({c.key for c in cells}) == len(cells)
    # the sample is the seed's: drawn again it is the same, on another seed it is not
    again = sweep_cells({"stiffness": [1e3, 5e3], "depth": [0.001, 0.003, 0.006]}, {"damping": (10.0, 100.0)},
                        samples=2, seed=7, repeats=2, iterations=4)
    assert [c.key for c in again] == [c.key for c in cells]
    other = sweep_cells({}, {"damping": (10.0, 100.0)}, samples=2, seed=8)
    assert {dict(c.options)["damping"] for c in other}.isdisjoint(damping)


def test_a_cells_key_is_its_task_and_seed_not_its_place_in_the_sweep():
    one = sweep_cells({"stiffness": [1e3, 5e3]})
    two = sweep_cells({"stiffness": [5e3, 1e3, 2e4]})
    assert one[1].key == two[0].key and one[0].key == two[1].key and one[1].index != two[0].index
    assert sweep_cells({"stiffness": [1000]})[0].key == one[0].key      # 1000 and 1000.0: one stiffness
    assert sweep_cells({"stiffness": [1e3]}, iterations=14)[0].key != one[0].key
    assert sweep_cells({"stiffness": [1e3]}, seed=1)[0].key != one[0].key


@pytest.mark.parametrize("kwargs, message", [
    ({"grid": {"stiffness": [1.0]}, "ranges": {"stiffness": (1.0, 2.0)}, "samples": 1}, "both a grid and a range"),
    ({"grid": {"iterations": [1, 2]}}, "the iterations are --iterations"),
    ({"ranges": {"depth": (0.001, 0.002)}}, "needs --samples >= 1"),
    ({"repeats": 0}, "need --repeats >= 1"),
    ({"grid": {"stifness": [1.0]}}, "unknown sweep axes"),
    ({"grid": {"seed": [1, 2]}}, "unknown sweep axes"),
    ({"grid": {"height": [-0.34]}, "ranges": {"depth": (0.001, 0.002)}, "samples": 1}, "height or its depth"),
])
def test_a_sweep_that_cannot_be_made_is_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sweep_cells(**kwargs)


def record(iteration: int, met: bool) -> TouchRecord:
    """A touch record toward f_d 0.3 N meeting all four goals, or missing the peak's."""
    return TouchRecord(iteration=iteration, damping=1000.0, stiffness=1000.0, peak_force=0.5 if met else 2.0,
                       final_force=0.31, contact_share_final=1.0, contact_losses=0, peak_force_ft=0.6,
                       rest_error=1e-4)


def test_the_goals_are_the_touch_tasks_four():
    goals = TouchGoals()
    assert goals.met(record(1, True), 0.3) == {"final": True, "peak": True, "contact": True, "losses": True}
    assert goals.met(record(1, False), 0.3)["peak"] is False
    bad = TouchRecord(1, 0.0, 0.0, 0.5, 0.45, 0.9, 2, 0.5, 0.0)
    assert goals.met(bad, 0.3) == {"final": False, "peak": True, "contact": False, "losses": False}
    # 5 % of f_d when that is larger than 0.1 N: 5 N is held within 0.25 N
    assert goals.met(TouchRecord(1, 0.0, 0.0, 0.5, 5.2, 1.0, 0, 0.5, 0.0), 5.0)["final"] is True
    assert goals.met(TouchRecord(1, 0.0, 0.0, 0.5, 5.3, 1.0, 0, 0.5, 0.0), 5.0)["final"] is False


def rows(cell: Cell, pattern: list[bool]) -> list[dict]:
    """A cell's records with all four goals met where ``pattern`` says (the peak's missed elsewhere)."""
    goals = TouchGoals()
    out = []
    for k, met in enumerate(pattern, start=1):
        r = record(k, met)
        out.append(cell.head() | {"iteration": k, "peak_force": r.peak_force, "final_force": r.final_force,
                                  "contact_share_final": 1.0, "contact_losses": 0, "error": "", "wall_time": 1.0,
                                  "peak_rss_mb": 300.0, "host": "h", "node": ""}
                   | {f"met_{g}": ok for g, ok in goals.met(r, 0.3).items()})
    return out


def test_a_cell_converges_at_the_first_iteration_from_which_all_four_goals_held_to_the_last():
    cells = sweep_cells({"stiffness": [1e3, 5e3, 2e4, 5e4]}, iterations=5)
    records = pd.DataFrame(rows(cells[0], [False, True, False, True, True]) + rows(cells[1], [True] * 5)
                           + rows(cells[2], [True, True, True, True, False]) + cells[3].failed("ValueError: no"))
    summary = summarise(records).set_index("cell")
    assert summary.loc[0, "converged_at"] == 4.0 and summary.loc[1, "converged_at"] == 1.0
    assert np.isnan(summary.loc[2, "converged_at"]) and not summary.loc[2, "converged"]
    assert summary.loc[2, "final_met_at"] == 1.0 and np.isnan(summary.loc[2, "peak_met_at"])
    assert summary.loc[3, "failed"] and summary.loc[3, "error"] == "ValueError: no"
    assert not summary.loc[3, "converged"] and np.isnan(summary.loc[3, "final_force"])
    assert summary["converged"].tolist() == [True, True, False, False]


def test_the_map_takes_the_median_iteration_over_the_repeats_that_converged():
    cells = sweep_cells({"stiffness": [1e3], "depth": [0.003]}, repeats=3, iterations=5)
    records = pd.DataFrame(rows(cells[0], [False, True, True, True, True]) + rows(cells[1], [False] * 3 + [True] * 2)
                           + rows(cells[2], [True] * 4 + [False]))
    table = sweep_map(summarise(records))
    assert table[["converged_at", "converged", "failed", "repeats"]].values.tolist() == [[3.0, 2 / 3, 0, 3]]


def test_a_resumed_sweep_runs_only_what_its_files_do_not_hold_and_writes_each_cell_once(tmp_path):
    cells = sweep_cells({"stiffness": [1e3, 5e3, 2e4]}, iterations=2)
    files = SweepFiles(tmp_path / "s.parquet")
    assert files.done() == set()
    files.add(rows(cells[2], [True, True]))
    files.add(rows(cells[0], [False, True]))
    assert files.done() == {cells[0].key, cells[2].key}
    files.add(rows(cells[1], [True, False]))
    summary = files.finish(cells)
    assert not files.parts.exists()
    records = pd.read_parquet(files.out)
    assert records[["cell", "iteration"]].values.tolist() == [[0, 1], [0, 2], [1, 1], [1, 2], [2, 1], [2, 2]]
    assert summary["key"].tolist() == [c.key for c in cells]
    assert pd.read_parquet(files.summary).equals(summary)
    # a sweep with one more cell, resumed from the finished file: the new cell's part joins the three; a part of a
    # cell the file holds too (killed after the file was written, before the parts went) is kept once
    more = sweep_cells({"stiffness": [1e3, 5e3, 2e4, 5e4]}, iterations=2)
    assert files.done() == {c.key for c in cells}
    files.add(rows(more[3], [True, True]))
    files.add(rows(cells[0], [False, True]))
    assert files.finish(more)["cell"].tolist() == [0, 1, 2, 3]
    assert pd.read_parquet(files.out)[["cell", "iteration"]].values.tolist() == [
        [k, i] for k in range(4) for i in (1, 2)]


def test_a_sweep_pointed_at_another_sweeps_file_is_refused_and_the_file_kept(tmp_path):
    cells = sweep_cells({"stiffness": [1e3, 5e3]}, iterations=2)
    files = SweepFiles(tmp_path / "s.parquet")
    for c in cells:
        files.add(rows(c, [True, True]))
    files.finish(cells)
    before = files.out.read_bytes()
    with pytest.raises(ValueError, match=r"holds 1 cell\(s\) that are not in this sweep"):
        run_sweep(cells[:1], files)
    assert files.out.read_bytes() == before


def test_a_cell_that_raises_is_one_failed_row_with_its_error():
    (row,) = run_cell(Cell((("iterations", 1), ("stiffness", 3.0)), seed=0))
    assert row["iteration"] == -1 and "stiffness" in row["error"] and "ValueError" in row["error"]
    assert not any(row[f"met_{g}"] for g in TouchGoals.NAMES) and np.isnan(row["peak_force"])


def test_the_robot_variant_reaches_the_plant_and_only_the_plant():
    task = touch_task(height=-0.337, motor_spread=0.1, friction_torque=0.2, backlash=0.0, ft_noise_scale=2.0, seed=5)
    varied = config_parameters(touch_config(task), ImpedanceParams(), IlcParams())
    nominal = config_parameters(touch_config(touch_task(height=-0.337)), ImpedanceParams(), IlcParams())
    plant = from_values(PlantParams, varied["hexa_plant"]).plant_config()
    assert (plant.motor_spread, plant.friction_torque, plant.backlash, plant.ft_noise_scale, plant.seed) == (
        0.1, 0.2, 0.0, 2.0, 5)
    assert from_values(PlantParams, nominal["hexa_plant"]).plant_config().friction_torque is None   # motors.yaml's
    # the controller is not told: every node's parameters but the plant's are the nominal robot's
    assert {n: v for n, v in varied.items() if n != "hexa_plant"} == {
        n: v for n, v in nominal.items() if n != "hexa_plant"}
    with pytest.raises(ValueError, match=r"motor_spread = 0.5 is outside the allowed range \[0.0, 0.3\]"):
        RobotVariant(motor_spread=0.5)
    with pytest.raises(ValueError, match="unknown touch task options"):
        touch_task(stifness=1.0)


def test_the_command_refuses_a_cell_its_task_refuses_before_any_runs(tmp_path, capsys):
    out = tmp_path / "s.parquet"
    code = hexa_main(["sweep", "touch", "--grid", "stiffness=5000,3", "--iterations", "1", "--out", str(out)])
    assert code == 2 and "need stiffness in [10, 1e7] N/m" in capsys.readouterr().err
    assert not out.exists() and not SweepFiles(out).parts.exists()
    assert hexa_main(["sweep", "touch", "--grid", "stiffness=5000", "--workers", "0", "--out", str(out)]) == 2
    assert "--workers must be >= 1" in capsys.readouterr().err


def test_the_report_of_a_sweep_that_is_not_there_says_so(tmp_path, capsys, monkeypatch):
    assert hexa_main(["report", "sweep", str(tmp_path / "none.parquet"), "--out", str(tmp_path)]) == 2
    assert "no sweep records at" in capsys.readouterr().err
    monkeypatch.chdir(tmp_path)
    assert hexa_main(["report", "sweep"]) == 2 and "needs the sweep's records" in capsys.readouterr().err


def test_a_map_shows_failed_repeats_beside_the_others_figure(tmp_path):
    cells = sweep_cells({"stiffness": [1e3, 5e3], "depth": [0.003]}, repeats=2, iterations=3)
    records = pd.DataFrame(rows(cells[0], [True] * 3) + cells[1].failed("ValueError: no")
                           + rows(cells[2], [False] * 3) + rows(cells[3], [True] * 3))
    summary = summarise(records)
    table = sweep_map(summary).set_index("stiffness")
    assert table.loc[1e3, ["converged_at", "failed", "repeats"]].tolist() == [1.0, 1, 2]
    assert cell_label("converged_at", 1.0, 1, 2) == "1\n1/2 failed"
    assert cell_label("converged_at", np.nan, 2, 2) == "2/2 failed"
    assert cell_label("final_force", 0.3121, 0, 1) == "0.31" and cell_label("converged_at", np.nan, 0, 1) == "not met"
    plot_sweep(tmp_path / "map.png", summary)
    with pytest.raises(ValueError, match="sweep the obstacle's depth"):
        plot_sweep(tmp_path / "map.png", summary.assign(depth=np.nan))


def test_the_touch_commands_defaults_are_the_tasks():
    """The parser of hexa experiment touch repeats TASK_OPTIONS' defaults (it builds its help without the simulator)."""
    args = build_parser().parse_args(["experiment", "touch"])
    assert {name: getattr(args, name) for name in TASK_OPTIONS} == TASK_OPTIONS
