"""``make demo``: the kinematics demonstration, the sim graph (PyBullet plant) tracking one helix period, the
plant's experiments in-process (F/T tare, contact stiffness, the drift of a stopped motor), the position-control
study (identification, tuning, the helix in each PID mode in-process and through the graph), the force-control
study (the impedance learning of Table 4, unknown obstacles, the slope of Fig. 25) and learning trials through the
graph recorded in a bag whose figures ``hexa report`` rebuilds; screenshots of the operator panel during a touch
and the helix; the touch task on stiff obstacles and a small sweep of it on Ray (its map); then report/index.md with
every table beside the paper's values and every figure.
"""
from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState

from hexa_cli.graph import load_graph, override
from hexa_cli.launch import Launcher
from hexa_cli.probe import Probe
from hexa_kinematics import HexaKinematics
from hexa_kinematics import demo as kinematics_demo
from hexa_msgs_py import names
from hexa_panel.browser import panel_screenshots
from hexa_sim import plant_experiments as exp
from hexa_sim.environment import Environment
from hexa_sim.plant import HexaPlant, PlantConfig

from ..cli.experiment import run_contact, run_position
from ..ilc import IlcParams
from ..supervisor_runtime import iteration_values
from .bag_report import read_bag, write_bag_report
from .contact_experiment import ContactConfig, config_parameters, z_impedance
from .contact_graph import run_contact_graph
from .contact_study import format_contact_tables
from .motor_experiments import settle_stop_drift
from .position_study import PAPER_TABLE3, format_tables
from .report import (
    joint_series,
    plot_helix_tracking,
    plot_plant_experiments,
    plot_touch,
    pose_series,
    resample,
    save_image,
)
from .sweep import SweepFiles, run_sweep, sweep_cells
from .sweep_report import plot_sweep, sweep_map
from .touch_task import TouchResult, TouchTask, below_tool, run_touch, tool_at_rest

GRAPH_SET = ("normalised", 1.0)   # (law, B_d^1 = K_d^1 in paper units) of the learning run through the graph
# the touch task's runs (depth below the resting tool [m], the obstacle, the force path); the first two: touch.png
DEMO_TOUCH = ((0.003, {"stiffness": 50000.0}, "impedance"), (0.003, {"stiffness": 50000.0}, "motor"),
              (0.003, {"stiffness": 200000.0}, "motor"), (0.001, {"stiffness": 5000.0}, "motor"),
              (0.003, {"kind": "slope", "slope": 0.15, "stiffness": 5000.0}, "motor"))
# the demo's sweep (hexa sweep touch's axes; 12 cells of DEMO_SWEEP_ITERATIONS: about 2 min on 2 cores)
DEMO_SWEEP = {"stiffness": [1000.0, 5000.0, 50000.0], "depth": [0.001, 0.003], "motor_spread": [0.0, 0.1]}
DEMO_SWEEP_ITERATIONS = 5


def run_helix(report_dir: Path, start_delay: float = 2.5) -> tuple[float, float]:
    """Launch the sim graph headless for one helix period; return the RMS plate error [m] after 1 s of motion of
    the FK of the encoders (what the controllers see) and of the simulator's true plate pose.
    """
    graph = load_graph("sim", {"panel": "false"})   # the helix measured without the panel's load
    traj = yaml.safe_load(graph.params_file.read_text())["hexa_trajectory"]["ros__parameters"]
    traj.update(turns=1.0, start_delay=start_delay)
    probe = Probe({names.PLATE_POSE: PoseStamped, names.POSE_DESIRED: PoseStamped,
                   names.JOINT_STATES: JointState, names.JOINT_REFERENCE: JointState,
                   names.TRUE_PLATE_POSE: PoseStamped})
    with tempfile.TemporaryDirectory() as tmp:
        launcher = Launcher(override(graph, Path(tmp), {"hexa_trajectory": traj}), echo=lambda line: None)
        print("launching the sim graph (plant, kinematics, 6 PIDs, trajectory) ...", flush=True)
        with launcher:
            if not probe.wait_for(names.POSE_DESIRED, 1, timeout=60):
                raise RuntimeError("the trajectory node did not start")
            duration = traj["turns"] * traj["period"] + traj.get("ramp", 1.0) + start_delay + 0.5
            time.sleep(duration)
    probe.close()
    t_des, des = pose_series(probe.take(names.POSE_DESIRED))
    t_pose, pose = pose_series(probe.take(names.PLATE_POSE))
    t_true, true = pose_series(probe.take(names.TRUE_PLATE_POSE))
    t_js, js = joint_series(probe.take(names.JOINT_STATES))
    t_ref, ref = joint_series(probe.take(names.JOINT_REFERENCE))
    t0 = t_des[0]
    keep = t_pose >= t0
    joint_err = resample(t_js, t_ref, ref) - js
    keep_js = t_js >= t_ref[0]
    keep_true = t_true >= t0
    plot_helix_tracking(report_dir / "helix_tracking.png", t_pose[keep] - t0, pose[keep], t_des - t0, des,
                        t_js[keep_js] - t0, joint_err[keep_js], t_true[keep_true] - t0, true[keep_true])
    ref_pose = resample(t_pose, t_des, des[:, :3])
    err = np.linalg.norm(pose[:, :3] - ref_pose, axis=1)
    np.savetxt(report_dir / "helix_tracking.csv", np.column_stack([t_pose - t0, pose, ref_pose, err]),
               delimiter=",", header="t_s,x,y,z,alpha,beta,gamma,x_d,y_d,z_d,error_m", comments="")
    true_err = np.linalg.norm(true[:, :3] - resample(t_true, t_des, des[:, :3]), axis=1)

    def rms(t, e):
        moving = (t >= t0 + start_delay + 1.0) & (t <= t_des[-1])
        return float(np.sqrt(np.mean(e[moving] ** 2)))

    return rms(t_pose, err), rms(t_true, true_err)


def run_plant_experiments(report_dir: Path) -> None:
    """The PyBullet plant in-process: F/T before and after a tare, contact stiffness, stopped-motor drift."""
    kin = HexaKinematics()
    with HexaPlant(PlantConfig(ft_bias=(0.3, -0.2, 0.8, 0.01, -0.005, 0.002))) as plant:
        refs = np.tile(plant.home_angles, (1000, 1))
        reading = np.array(exp.track(plant, refs, np.zeros_like(refs), every=lambda k: plant.ft_reading()))
        weight = exp.tool_weight(plant.geometry)
        before = reading[500:].mean(axis=0)
        plant.tare()
        after = np.array(exp.track(plant, refs, np.zeros_like(refs), every=lambda k: plant.ft_reading()))
        ft_trace = np.vstack([reading, after])
    print(f"F/T at rest, bias (0.3, -0.2, 0.8) N: Fz {before[2]:.3f} N = bias + tool weight -{weight:.3f} N; "
          f"after the tare: mean |F| {np.abs(after[:, :3].mean(axis=0)).max():.4f} N")
    contacts = {}
    for k in (2000.0, 5000.0, 20000.0):
        points = exp.measure_contact(Environment(kind="flat", height=-0.336, stiffness=k, damping=50.0),
                                     depths=(0.002, 0.003, 0.004, 0.005), kinematics=kin)
        contacts[k] = points
        print(f"flat obstacle, asked {k:.0f} N/m: measured " +
              ", ".join(f"{p.stiffness:.0f}" for p in points) + " N/m (force / penetration at 2-5 mm)")
    on = settle_stop_drift(PlantConfig(ft_noise_scale=0.0), kinematics=kin)
    off = settle_stop_drift(PlantConfig(ft_noise_scale=0.0, gravity=False, backlash=0.0, friction_torque=0.0),
                                kinematics=kin)
    print(f"motor 3 stopped at its target (normal PID): drifts {on.max_drift_counts:.1f} encoder counts with "
          f"gravity, backlash, friction and coupling; {off.max_drift_counts:.1f} with them off")
    plot_plant_experiments(report_dir / "pybullet_plant.png", ft_trace, 1e-3, len(reading), weight, contacts,
                           {"disturbances on": on, "disturbances off": off})
    with HexaPlant(PlantConfig(visual=True, environment=Environment(kind="flat"))) as plant:
        save_image(report_dir / "pybullet_robot.png", plant.render(640, 480))


def format_touch_rows(runs: list[tuple[float, TouchResult]]) -> str:
    """Iteration 15 (the last) of each (depth [m], run): its obstacle, force path and figures, one row each."""
    head = ("obstacle                         depth  path       peak true [N]  final [N]  contact share  losses  "
            "rest [mm]")
    rows = []
    for depth, result in runs:
        env, r = result.task.environment, result.records[-1]
        name = f"{env.kind} {env.stiffness:g} N/m" + (f", {env.slope:g} rad" if env.kind == "slope" else "")
        rows.append(f"{name:32s} {depth * 1e3:4.1f}  {result.task.force_path:9s} "
                    f"{r.peak_force:14.2f} {r.final_force:10.3f} {r.contact_share_final:14.0%} {r.contact_losses:7d} "
                    f"{r.rest_error * 1e3:10.2f}")
    return "\n".join([head, *rows])


def format_touch(result: TouchResult) -> str:
    """The touch task's records as a table."""
    env = result.task.environment
    head = (f"{env.kind} obstacle at {env.height * 1e3:.1f} mm, {env.stiffness:g} N/m; f_d = "
            f"{result.task.force_desired} N; {result.task.law} law from {result.task.initial:g}; "
            f"{result.task.approach} approach, force path {result.task.force_path}\n"
            "  it  B_d [N s/m]  K_d [N/m]  peak true [N]  peak F/T [N]  final [N]  contact share  losses  rest [mm]")
    rows = [f"{r.iteration:4d} {r.damping:12.1f} {r.stiffness:10.1f} {r.peak_force:14.2f} {r.peak_force_ft:13.2f} "
            f"{r.final_force:10.3f} {r.contact_share_final:14.0%} {r.contact_losses:7d} {r.rest_error * 1e3:10.2f}"
            for r in result.records]
    return "\n".join([head, *rows])


def write_index(folder: Path, helix: tuple[float, float], position: dict, contact: dict, graph_trials: list,
                differing: list[int], touch: list[tuple[float, TouchResult]], sweep: str, wall: float) -> Path:
    """report/index.md: the tables (ours beside the paper's) and the figures of this run."""
    study = position["study"]
    table3 = study.helix
    paper3 = "\n".join(f"{i + 1:5d} " + "  ".join(f"{PAPER_TABLE3[k][j][i]:8.5f}" for k in ("mse", "mae", "nrmse")
                                                   for j in (0, 1)) for i in range(6))
    ours3 = "\n".join(f"{i + 1:5d} " + "  ".join(f"{getattr(table3[mode].table(), k)[i]:8.5f}"
                                                   for k in ("mse", "mae", "nrmse")
                                                   for mode in ("settle_stop", "double_loop")) for i in range(6))
    head3 = "motor   MSE normal  MSE double  MAE normal  MAE double NRMSE normal NRMSE double"
    trials = "\n".join(f"{t.get('iteration')}: B_d {float(t['damping']):.1f} -> {float(t['next_damping']):.1f} N s/m, "
                       f"K_d {float(t['stiffness']):.1f} -> {float(t['next_stiffness']):.1f} N/m, peak "
                       f"{float(t['peak_force']):.2f} N, final {float(t['final_force']):.3f} N" for t in graph_trials)
    agreement = ("its iteration logs equal the in-process run's, value for value" if not differing else
                 f"its iteration logs DIFFER from the in-process run's in trials {differing}")
    panel = "\n".join(f"![{name}]({name})" for name in ("panel_touch.png", "panel_helix.png")
                      if (folder / name).exists())
    figures = ["helix_tracking.png", "pybullet_plant.png", "pybullet_robot.png", "position_sysid.png",
               "position_steps.png", "position_helix.png", "ilc_force.png", "ilc_parameters.png", "slope.png",
               "bag_contact.png", "touch.png", "sweep_map.png"]
    text = f"""# hexa: the paper reproduced on the simulated robot

Made by `make demo` in {wall / 60:.1f} min. Paper: B.-P. Huynh, C.-W. Wu, Y.-L. Kuo, Force/Position Hybrid Control
for a Hexa Robot Using Gradient Descent Iterative Learning Control Algorithm, IEEE Access 7, 2019. Units: SI unless
a column says otherwise; Table 4 prints B_d, K_d in the paper's N s/mm, N/mm. Choices and corrections: docs/paper.md.

## The sim graph: one helix over DDS
RMS plate error after the first second: {helix[0] * 1e3:.2f} mm by the encoders' FK, {helix[1] * 1e3:.2f} mm true.

## Position control: Tables 1-3 (Table 1 = the plant's truth, Table 2 = the first gain set)
```
{format_tables(study)}
```

Table 3 side by side (deg^2, deg; ours first, then the paper's):
```
ours:
{head3}
{ours3}
paper:
{head3}
{paper3}
```

## Force control: Table 4, unknown obstacles, the slope (Figs. 22-25)
```
{format_contact_tables(contact["study"])}
```

The {GRAPH_SET[0]} law from B_d^1 = K_d^1 = {GRAPH_SET[1]:g} through the lockstep node graph (recorded in
`contact_bag/`, figures by `hexa report report/contact_bag`); {agreement}:
```
{trials}
```

## The touch task (`hexa experiment touch`, beyond the paper)
The guarded approach learns where the surface is; the force loop at the motors (the touch task's default) or the
paper's position-based impedance then holds f_d = 0.3 N (docs/control.md "The touch" and "The force path"). Iteration
15 of each obstacle (depth below the resting tool), `touch.png`: both paths on 50 000 N/m, iterations 1 and 15:
```
{format_touch_rows(touch)}
```
Per iteration, the force loop on 50 000 N/m:
```
{format_touch(touch[1][1])}
```

## A sweep of the touch task (`hexa sweep touch`, on Ray)
{sweep}

## The operator panel (Fig. 13 in the browser)
The sim graph with the obstacle and the impedance the graph's learning ended with, driven from the panel's page
(headless Chromium): SET ZERO POINT, start learning, run the touch (3 s in: the dwell at the bottom), stop learning
once it has ended (the iteration row), run the helix (5 s in).

{panel}

## Figures
""" + "\n".join(f"![{name}]({name})" for name in figures if (folder / name).exists()) + "\n"
    path = folder / "index.md"
    path.write_text(text)
    return path


def run_demo_sweep(report: Path) -> str:
    """DEMO_SWEEP from scratch on a local Ray, its map at report/sweep_map.png; its description and table (markdown)."""
    files = SweepFiles(report / "sweep.parquet")
    for path in (files.out, files.summary):
        path.unlink(missing_ok=True)
    shutil.rmtree(files.parts, ignore_errors=True)
    cells = sweep_cells(DEMO_SWEEP, iterations=DEMO_SWEEP_ITERATIONS)
    result = run_sweep(cells, files)
    plot_sweep(report / "sweep_map.png", result["summary"])
    axes = " ".join(f"--grid {k.replace('_', '-')}={','.join(f'{v:g}' for v in values)}"
                    for k, values in DEMO_SWEEP.items())
    return (f"`hexa sweep touch {axes} --iterations {DEMO_SWEEP_ITERATIONS} --out report/sweep.parquet`: "
            f"{len(cells)} cells in {result['seconds']:.0f} s, {int(result['summary']['converged'].sum())} "
            f"converged (all four goals of the touch held from an iteration to the last), "
            f"{int(result['summary']['failed'].sum())} failed; `sweep_map.png` (`hexa report sweep "
            f"report/sweep.parquet`):\n```\n{sweep_map(result['summary']).to_string(index=False)}\n```")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report", type=Path, default=Path("report"))
    args = parser.parse_args(argv)
    t0 = time.monotonic()
    kinematics_demo.main()
    print()
    helix = run_helix(args.report)
    print(f"helix tracked through the node graph on the PyBullet plant: RMS plate error {helix[0] * 1e3:.3f} mm by "
          f"the encoders' FK, {helix[1] * 1e3:.3f} mm true (after the first second)")
    print()
    print("the PyBullet plant's experiments, in-process ...", flush=True)
    run_plant_experiments(args.report)
    for name in ("helix_tracking.png", "pybullet_plant.png", "pybullet_robot.png"):
        print(f"report: {(args.report / name).resolve()}")
    print()
    print("position control (hexa experiment position --graph) ...", flush=True)
    position = run_position(args.report, graph=True)
    print()
    print("force control (hexa experiment ilc, the slope) ...", flush=True)
    contact = run_contact(args.report)
    print()
    bag = args.report / "contact_bag"
    if bag.exists():
        shutil.rmtree(bag)
    local = contact["study"].ilc[GRAPH_SET]
    print(f"the {GRAPH_SET[0]} law's learning from B_d^1 = K_d^1 = {GRAPH_SET[1]:g} through the lockstep node graph "
          f"({len(local.logs)} trials) ...", flush=True)
    graph_trials = run_contact_graph(bag, GRAPH_SET[1], IlcParams(law=GRAPH_SET[0]), trials=len(local.logs))
    in_process = [{k: str(v) for k, v in iteration_values(log).items()} for log in local.logs]
    differing = [k + 1 for k, (a, b) in enumerate(zip(graph_trials, in_process, strict=True)) if a != b]
    print("the graph's iteration logs equal the in-process ones, value for value" if not differing else
          f"the graph's iteration logs differ from the in-process ones in trials {differing}")
    for f in write_bag_report(read_bag(bag), args.report):
        print(f"report: {f.resolve()}")
    print()
    print("the operator panel in a browser, during a touch and the helix ...", flush=True)
    learnt = graph_trials[-1]
    impedance = z_impedance(HexaKinematics(), float(learnt["next_damping"]), float(learnt["next_stiffness"]))
    for f in panel_screenshots(args.report, config_parameters(ContactConfig(), impedance, IlcParams(law=GRAPH_SET[0]))):
        print(f"report: {f.resolve()}")
    print()
    print("the touch task (hexa experiment touch) on stiff obstacles, by both force paths ...", flush=True)
    resting = tool_at_rest()
    touch = [(depth, run_touch(TouchTask(environment=below_tool(depth, resting, **env), force_path=path)))
             for depth, env, path in DEMO_TOUCH]
    print(format_touch_rows(touch))
    plot_touch(args.report / "touch.png", {"position-based impedance (the paper's path)": touch[0][1],
                                           "force loop at the motors": touch[1][1]})
    print(f"report: {(args.report / 'touch.png').resolve()}")
    print()
    print("a sweep of the touch task on a local Ray (hexa sweep touch) ...", flush=True)
    sweep = run_demo_sweep(args.report)
    print(sweep)
    index = write_index(args.report, helix, position, contact, graph_trials, differing, touch, sweep,
                        time.monotonic() - t0)
    print(f"report: {index.resolve()}  ({(time.monotonic() - t0) / 60:.1f} min)")


if __name__ == "__main__":
    main()
