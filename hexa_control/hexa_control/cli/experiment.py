"""``hexa experiment position|ilc|slope``: the paper's experiments on the PyBullet plant, in-process.

* ``position``: identification, tuning, step responses, the helix in each PID mode (Tables 1-3, Figs. 16-21); with
  ``--graph`` the helix also runs through the launched lockstep sim graph, and the two tables are compared.
* ``ilc``: the impedance learning (Table 4, Figs. 22-24) from both initial sets with the paper's law and the
  normalised one, and on obstacles the controller is not told of; with ``--graph sim|hw`` one learning through
  the launched lockstep sim graph, or through the hardware path (the bridge on the board emulator running the
  PyBullet robot, on wall time), beside the first touch in process.
* ``slope``: hybrid control on a slope of unknown pose (Fig. 25) with B_d, K_d given or learnt first (paper law).
* ``touch``: the learning on one obstacle of the user's choosing, judged per iteration as a touch (the first
  contact's peak, the final force, the contact kept at the end); ``--json`` writes the records; ``--graph`` (sim)
  also through the lockstep graph, compared record for record, ``--graph hw`` through the hardware path.

Through the hardware path (``--graph hw``) the F/T sensor's readings come over ``--ft``: the emulated Compute Box's
UDP stream (the default, as on the rig), the emulated DAQ's serial port, or the board's FeedbackFt frames.
"""
from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

from ..approach import APPROACH_MODES
from ..force_loop import FORCE_PATHS
from ..position_loop import MODES


def run_position(report: Path, modes: tuple[str, ...] = MODES, graph: bool = False) -> dict:
    """The study in-process (and through the graph); writes the report; returns {"study", "graph", "seconds"}."""
    import numpy as np

    from hexa_description import load_motors

    from ..experiments.position_study import StudyConfig, format_tables, run_study, write_csv, write_report
    from ..position_loop import LoopParams, encoder_defaults

    t0 = time.monotonic()
    study = run_study(replace(StudyConfig(), modes=modes))
    seconds = {"in_process": time.monotonic() - t0}
    print(format_tables(study))
    files = write_report(study, report)
    graph_runs = {}
    if graph:
        from ..experiments.position_graph import run_helix_graph  # rclpy and the launcher only when asked

        loop = LoopParams(**encoder_defaults(load_motors().encoder_resolution))
        path = report / "position_table3_graph.csv"
        rows = []
        for mode in modes:
            print(f"helix in mode {mode} through the node graph ...", flush=True)
            t1 = time.monotonic()
            run = run_helix_graph(mode, study.gains, loop, StudyConfig().helix)
            seconds[f"graph_{mode}"] = time.monotonic() - t1
            graph_runs[mode] = run
            tab, ref = run.table(), study.helix[mode].table()
            rows += [[mode, i + 1, tab.mse[i], tab.mae[i], tab.nrmse[i], tab.median[i], ref.mae[i], ref.median[i]]
                     for i in range(6)]
            worst = max(float(np.abs(getattr(tab, k) - getattr(ref, k)).max()) for k in ("mse", "mae", "nrmse"))
            print(f"  Table 3 through the graph: MAE {np.round(tab.mae, 4).tolist()} deg; "
                  + ("identical to in-process" if worst == 0.0 else f"differs from in-process by up to {worst:.3g}"))
        write_csv(path, ["mode", "motor", "mse_deg2", "mae_deg", "nrmse", "median_abs_deg", "in_process_mae_deg",
                         "in_process_median_abs_deg"], rows)
        files.append(path)
    for f in files:
        print(f"report: {f.resolve()}")
    print("wall time: " + ", ".join(f"{k} {v:.1f} s" for k, v in seconds.items()))
    return {"study": study, "graph": graph_runs, "seconds": seconds}


def _with_simulator(command):
    """``command``, refused with a clear message when the experiments' dependencies are not installed (the
    control nodes do not need them: hexa_control's package.xml lists them as test dependencies only).
    """
    def run(args: argparse.Namespace) -> int:
        missing = [name for name in ("hexa_sim", "pybullet", "matplotlib") if importlib.util.find_spec(name) is None]
        if missing:
            print(f"hexa experiment: the experiments run the simulator and draw figures; install {missing} "
                  "(the control nodes run without them)", file=sys.stderr)
            return 2
        return command(args)
    return run


def _run(args: argparse.Namespace) -> int:
    run_position(args.report, tuple(args.modes), args.graph)
    return 0


def _progress_bar(total: int, what: str):
    """A tqdm bar on stderr and its tick()."""
    from tqdm import tqdm

    bar = tqdm(total=total, desc=what, unit="trial", leave=False)
    return bar, lambda: bar.update(1)


def run_contact(report: Path, iterations: int = 40, improved_iterations: int = 15) -> dict:
    """The ILC study and the slope in-process; writes the report; returns {"study", "seconds"}."""
    from ..experiments.contact_study import (
        UNKNOWN_ENVIRONMENTS,
        format_contact_tables,
        run_contact_study,
        write_contact_report,
    )

    t0 = time.monotonic()
    bar, tick = _progress_bar(2 * iterations + (2 + len(UNKNOWN_ENVIRONMENTS)) * improved_iterations, "ILC trials")
    with bar:
        study = run_contact_study(iterations, improved_iterations, progress=bar.write, tick=tick)
    seconds = time.monotonic() - t0
    print(format_contact_tables(study))
    for f in write_contact_report(study, report):
        print(f"report: {f.resolve()}")
    wall = {f"{law} from {initial:g}": run.wall_time for (law, initial), run in study.ilc.items()}
    print("wall time: " + ", ".join(f"{k} {v:.1f} s" for k, v in wall.items()) + f"; all {seconds:.1f} s")
    return {"study": study, "seconds": seconds}


def _run_ilc(args: argparse.Namespace) -> int:
    if args.graph is None:
        run_contact(args.report, args.iterations or 40, args.improved_iterations)
        return 0
    import tempfile

    from ..experiments.contact_experiment import run_ilc
    from ..experiments.contact_graph import run_contact_graph
    from ..ilc import IlcParams

    ilc = IlcParams(law=args.law)
    iterations = args.iterations or (40 if args.law == "gradient" else 15)
    first = run_ilc(args.initial, ilc, 1, keep=()).logs[0]   # the first touch in process, for comparison
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory() as tmp:
        logs = run_contact_graph(args.bag or Path(tmp) / "ilc_bag", args.initial, ilc, iterations,
                                 timeout=120.0, target=args.graph, baud=args.baud,
                                 bit_error_rate=args.bit_error_rate, ft=args.ft)
    peak, final = float(logs[0]["peak_force"]), float(logs[-1]["final_force"])
    where = f"the {args.graph} graph" + (f" (F/T over {args.ft})" if args.graph == "hw" else "")
    print(f"{args.law} law from B_d^1 = K_d^1 = {args.initial:g} through {where}, {iterations} "
          f"iterations in {time.monotonic() - t0:.0f} s: first touch peak {peak:.2f} N (in process "
          f"{first.peak_force[2]:.2f} N, ratio {peak / first.peak_force[2]:.2f}), final force of the last "
          f"{final:.3f} N")
    return 0


def _run_slope(args: argparse.Namespace) -> int:
    from ..experiments import report
    from ..experiments.contact_experiment import run_ilc, run_slope
    from ..experiments.contact_study import PAPER_SLOPE, SLOPE_FORCE

    damping, stiffness = args.damping, args.stiffness
    if args.force_path == "motor":
        if args.graph:
            print("hexa experiment slope: --graph hw runs the paper's force path only", file=sys.stderr)
            return 2
        damping = stiffness = 1000.0   # eq. 25's, only where the force loop does not hold z (x_d retreating)
    elif damping is None or stiffness is None:
        print("learning B_d, K_d first: the paper's law, 40 iterations from B_d^1 = K_d^1 = 1 ...", flush=True)
        last = run_ilc(1.0, iterations=40, keep=()).logs[-1]
        damping, stiffness = float(last.next_damping[2]), float(last.next_stiffness[2])
    force = SLOPE_FORCE if args.force is None else args.force
    runs = {"in process": run_slope(damping, stiffness, force_desired=force, force_path=args.force_path)}
    if args.graph == "hw":
        import tempfile

        from hexa_kinematics import HexaKinematics

        from ..experiments.contact_experiment import slope_config, slope_figures, z_impedance
        from ..experiments.contact_graph import run_hw_trial

        setup = slope_config()
        with tempfile.TemporaryDirectory() as tmp:
            run = run_hw_trial(args.bag or Path(tmp) / "slope_bag", setup,
                               z_impedance(HexaKinematics(), damping, stiffness, force), baud=args.baud, ft=args.ft)
        runs["through the hw graph"] = slope_figures(run, setup.trial)
    print(f"slope: force path {args.force_path}, " + ("" if args.force_path == "motor" else
          f"B_d {damping:.1f} N s/m, K_d {stiffness:.2f} N/m, ") + f"f_d {force} N")
    for where, s in runs.items():
        share = "n/a (no ground truth)" if math.isnan(s.contact_share) else f"{100 * s.contact_share:.0f} %"
        print(f"  {where}, sliding: max |F| {s.max_force:.3f} N (paper {PAPER_SLOPE['max_force']}), max |T| "
              f"{s.max_torque:.4f} N m (paper {PAPER_SLOPE['max_torque']}), in contact {share}, RMS error x "
              f"{s.rms_error[0] * 1e3:.2f} mm, y {s.rms_error[1] * 1e3:.2f} mm; touch peak {s.touch_force:.2f} N")
    args.report.mkdir(parents=True, exist_ok=True)
    for where, s in runs.items():
        path = args.report / ("slope.png" if where == "in process" else "slope_hw.png")
        report.plot_slope(path, s.run, PAPER_SLOPE)
        print(f"report: {path.resolve()}")
    return 0


def _print_touch(records) -> None:
    print(f"{'it':>3} {'B_d [N s/m]':>12} {'K_d [N/m]':>10} {'peak [N]':>9} {'(F/T)':>6} {'final [N]':>10} "
          f"{'contact':>8} {'losses':>7} {'rest [mm]':>10}")
    for r in records:
        print(f"{r.iteration:3d} {r.damping:12.1f} {r.stiffness:10.2f} {r.peak_force:9.2f} {r.peak_force_ft:6.2f} "
              f"{r.final_force:10.3f} {r.contact_share_final:8.0%} {r.contact_losses:7d} {r.rest_error * 1e3:10.2f}")


def _run_touch(args: argparse.Namespace) -> int:
    import json
    import tempfile
    from dataclasses import asdict

    from ..experiments.touch_task import TASK_OPTIONS, run_touch, touch_config, touch_task

    if args.bag is not None and not args.graph:
        print("hexa experiment touch: --bag needs --graph", file=sys.stderr)
        return 2
    try:
        task = touch_task(**{name: getattr(args, name) for name in TASK_OPTIONS})
        if args.graph == "hw":   # the board emulator's plant, before the learning in process runs
            from ..experiments.contact_graph import emulator_arguments

            emulator_arguments(touch_config(task))
    except ValueError as err:
        print(f"hexa experiment touch: {err}", file=sys.stderr)
        return 2
    env = task.environment
    print(f"obstacle: {env.kind} at {env.height:.5f} m, {env.stiffness:g} N/m; f_d = {task.force_desired} N, "
          f"{task.law} law from {task.initial:g}, {task.approach} approach, force path {task.force_path}")
    bar, tick = _progress_bar(task.iterations, "touch trials")
    with bar:
        result = run_touch(task, progress=lambda k: tick())
    _print_touch(result.records)
    print(f"wall time {result.ilc.wall_time:.1f} s")
    if args.json is not None:
        args.json.write_text(json.dumps(result.as_dicts(), indent=1) + "\n")
        print(f"records: {args.json.resolve()}")
    if args.graph == "sim":
        from ..experiments.touch_graph import run_touch_graph  # rclpy and the launcher only when asked

        with tempfile.TemporaryDirectory() as tmp:
            graph = run_touch_graph(task, args.bag or Path(tmp) / "touch_bag")
        print("through the node graph:")
        _print_touch(graph)
        same = [asdict(r) for r in graph] == result.as_dicts()
        print("the graph's records are identical to the in-process ones" if same else
              "the graph's records DIFFER from the in-process ones")
        if not same:
            return 1
    elif args.graph == "hw":
        from ..experiments.touch_graph import run_touch_hw

        with tempfile.TemporaryDirectory() as tmp:
            logs = run_touch_hw(task, args.bag or Path(tmp) / "touch_bag", ft=args.ft, baud=args.baud)
        print(f"through the hardware path (F/T over {args.ft}), from the supervisor's iteration logs, beside the "
              f"same figures in process (|f_a - f_d| of F_z: its peak over the trial, its mean's over the last "
              f"0.5 s):")
        print(f"{'it':>3} {'B_d [N s/m]':>12} {'K_d [N/m]':>10} {'peak [N]':>9} {'(in proc.)':>10} {'final [N]':>10} "
              f"{'(in proc.)':>10}")
        for log, ref in zip(logs, result.ilc.logs, strict=False):
            print(f"{int(log['iteration']):3d} {float(log['damping']):12.1f} {float(log['stiffness']):10.2f} "
                  f"{float(log['peak_force']):9.2f} {ref.peak_force[2]:10.2f} {float(log['final_force']):10.3f} "
                  f"{ref.final_force[2]:10.3f}")
    return 0


# hexa_hw_emulators.emulator_process.FT_TRANSPORTS less "none" (not imported here: the experiments' commands load
# their dependencies when they run), the hw graph's `ft` choices
FT_CHOICES = ("udp", "serial", "board")
FT_HELP = ("with --graph hw: how the F/T sensor's readings come: the emulated Compute Box over UDP (default), the "
           "emulated DAQ over a serial port, or the board's FeedbackFt frames")


def add_robot_options(parser: argparse.ArgumentParser) -> None:
    """The robot variant's options (hexa_control.experiments.contact_experiment.RobotVariant)."""
    robot = parser.add_argument_group("the robot (the controller is not told)")
    robot.add_argument("--motor-spread", type=float, default=0.0,
                       help="relative 1-sigma spread of the motors' a and c (default 0: Table 1's)")
    robot.add_argument("--friction-torque", type=float, default=-1.0,
                       help="the gearboxes' friction [N m] (default -1: motors.yaml's)")
    robot.add_argument("--backlash", type=float, default=-1.0,
                       help="the gearboxes' play [rad] (default -1: motors.yaml's)")
    robot.add_argument("--ft-noise-scale", type=float, default=1.0, help="F/T noise, times the data sheet's")
    robot.add_argument("--seed", type=int, default=0, help="seed of the motor spread and the F/T noise")


def register(sub) -> None:
    parser = sub.add_parser("experiment", help="run one of the paper's experiments on the simulator",
                            description=__doc__)
    kinds = parser.add_subparsers(dest="experiment", required=True, metavar="experiment")
    position = kinds.add_parser("position", help="identification, tuning and the helix in each PID mode (Tables 1-3)")
    position.add_argument("--report", type=Path, default=Path("report"), help="folder for CSV and PNG")
    position.add_argument("--modes", nargs="+", choices=MODES, default=list(MODES))
    position.add_argument("--graph", action="store_true", help="also run the helix through the node graph")
    position.set_defaults(func=_with_simulator(_run))
    ilc = kinds.add_parser("ilc", help="impedance learning (Table 4, Figs. 22-24) and unknown obstacles")
    ilc.add_argument("--report", type=Path, default=Path("report"), help="folder for CSV and PNG")
    ilc.add_argument("--iterations", type=int,
                     help="of the paper's law (default 40); with --graph, of the law asked (default 40 for the "
                          "paper's, 15 for the normalised)")
    ilc.add_argument("--improved-iterations", type=int, default=15, help="of the normalised law (default 15)")
    ilc.add_argument("--graph", choices=("sim", "hw"),
                     help="instead, one learning through the launched graph: 'sim' the lockstep sim graph, 'hw' the "
                          "hardware path (the bridge on the board emulator running the PyBullet robot, on wall time)")
    ilc.add_argument("--law", choices=("gradient", "normalised"), default="normalised", help="with --graph")
    ilc.add_argument("--initial", type=float, default=1.0,
                     help="with --graph: B_d^1 = K_d^1 in the paper's units, N s/mm and N/mm (default 1)")
    ilc.add_argument("--baud", type=int, choices=(115200, 1_000_000), default=115200, help="with --graph hw")
    ilc.add_argument("--bit-error-rate", type=float, default=0.0,
                     help="with --graph hw: the link's bit error rate, both ways (the emulator's)")
    ilc.add_argument("--ft", choices=FT_CHOICES, default="udp", help=FT_HELP)
    ilc.add_argument("--bag", type=Path, help="with --graph: record the bag here (a new directory)")
    ilc.set_defaults(func=_with_simulator(_run_ilc))
    slope = kinds.add_parser("slope", help="hybrid control on a slope of unknown pose (Fig. 25)")
    slope.add_argument("--report", type=Path, default=Path("report"), help="folder for the PNG")
    slope.add_argument("--damping", type=float, help="B_d of z [N s/m] (default: learnt first)")
    slope.add_argument("--stiffness", type=float, help="K_d of z [N/m] (default: learnt first)")
    slope.add_argument("--force", type=float, help="f_d along z [N] on the plate (default: the study's 0.5 N)")
    slope.add_argument("--graph", choices=("hw",),
                       help="also through the hardware path (the bridge on the board emulator running the PyBullet "
                            "robot, on wall time)")
    slope.add_argument("--baud", type=int, choices=(115200, 1_000_000), default=115200, help="with --graph hw")
    slope.add_argument("--ft", choices=FT_CHOICES, default="udp", help=FT_HELP)
    slope.add_argument("--bag", type=Path, help="with --graph: record the bag here (a new directory)")
    slope.add_argument("--force-path", choices=FORCE_PATHS, default="impedance",
                       help="'impedance': eq. 25 through the position loops (the paper's, default); 'motor': the force "
                            "loop at the motors after a guarded touch")
    slope.set_defaults(func=_with_simulator(_run_slope))
    touch = kinds.add_parser("touch", help="the impedance learning on one obstacle, judged as a touch (per iteration: "
                                           "first-contact peak, final force, contact kept)")
    touch.add_argument("--environment", choices=("flat", "slope"), default="flat", help="the obstacle's kind")
    where = touch.add_mutually_exclusive_group()
    where.add_argument("--height", type=float,
                       help="its height at x = y = 0 in base_link [m] (default -0.337; the tool's nominal bottom "
                            "at home: -0.335)")
    where.add_argument("--depth", type=float,
                       help="... or its depth below the tool resting at home [m] (measured on the plant first: "
                            "the plate hangs about 1.3 mm below its nominal home)")
    touch.add_argument("--stiffness", type=float, default=5000.0, help="its contact stiffness [N/m]")
    touch.add_argument("--damping", type=float, default=50.0, help="its contact damping [N s/m]")
    touch.add_argument("--slope", type=float, default=0.0, help="its tilt [rad] (environment slope)")
    touch.add_argument("--direction", type=float, default=0.0, help="the azimuth it falls toward [rad]")
    touch.add_argument("--force-desired", type=float, default=0.3, help="f_d up on the plate [N] (default 0.3)")
    touch.add_argument("--law", choices=("gradient", "normalised"), default="normalised", help="the learning law")
    touch.add_argument("--iterations", type=int, default=15, help="learning trials (default 15)")
    touch.add_argument("--initial", type=float, default=1.0,
                       help="B_d^1 = K_d^1 in the paper's units, N s/mm and N/mm (default 1)")
    touch.add_argument("--approach", choices=APPROACH_MODES, default="guarded",
                       help="the force axis: 'guarded' learns the surface and the approach speed, then holds f_d "
                            "(default); 'follow' is the paper's impedance from the start")
    touch.add_argument("--force-path", choices=FORCE_PATHS, default="motor",
                       help="'motor': the force loop on the motors' voltage, below the position loops (default; "
                            "needs --approach guarded); 'impedance': eq. 25 through the position loops (the paper's)")
    add_robot_options(touch)
    touch.add_argument("--json", type=Path, help="write one record per iteration to this file (a JSON array)")
    touch.add_argument("--graph", nargs="?", const="sim", choices=("sim", "hw"),
                       help="also run it through the launched lockstep node graph ('sim', the default), judged from "
                            "its bag, and compare; or through the hardware path ('hw': the bridge on the board "
                            "emulator running the PyBullet robot, on wall time)")
    touch.add_argument("--baud", type=int, choices=(115200, 1_000_000), default=115200, help="with --graph hw")
    touch.add_argument("--ft", choices=FT_CHOICES, default="udp", help=FT_HELP)
    touch.add_argument("--bag", type=Path, help="with --graph: record the bag here (a new directory; default: a "
                                                "temporary one)")
    touch.set_defaults(func=_with_simulator(_run_touch))
