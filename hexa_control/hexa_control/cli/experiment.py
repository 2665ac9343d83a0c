"""``hexa experiment position``: the paper's position-control study on the PyBullet plant (identification, tuning,
step responses, the helix in each PID mode: Tables 1-3, Figs. 16-21), in-process; with ``--graph`` the helix also
runs through the node graph (``hexa launch sim`` plus the trajectory) and the two are compared.
"""
from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

from ..position_loop import MODES


def run_position(report: Path, modes: tuple[str, ...] = MODES, graph: bool = False) -> dict:
    """The study in-process (and through the graph); writes the report; returns {"study", "graph", "seconds"}."""
    import numpy as np

    from hexa_description import load_motors

    from ..position_loop import LoopParams, encoder_defaults
    from ..position_study import StudyConfig, format_tables, run_study, write_csv, write_report

    t0 = time.monotonic()
    study = run_study(replace(StudyConfig(), modes=modes))
    seconds = {"in_process": time.monotonic() - t0}
    print(format_tables(study))
    files = write_report(study, report)
    graph_runs = {}
    if graph:
        from ..position_graph import run_helix_graph  # rclpy and the launcher only when asked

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
            for name in ("mae", "median"):
                print(f"  {name} [deg] graph {np.round(getattr(tab, name), 3).tolist()}, "
                      f"in-process {np.round(getattr(ref, name), 3).tolist()}")
        write_csv(path, ["mode", "motor", "mse_deg2", "mae_deg", "nrmse", "median_abs_deg", "in_process_mae_deg",
                         "in_process_median_abs_deg"], rows)
        files.append(path)
    for f in files:
        print(f"report: {f.resolve()}")
    print("wall time: " + ", ".join(f"{k} {v:.1f} s" for k, v in seconds.items()))
    return {"study": study, "graph": graph_runs, "seconds": seconds}


def _run(args: argparse.Namespace) -> int:
    run_position(args.report, tuple(args.modes), args.graph)
    return 0


def register(sub) -> None:
    parser = sub.add_parser("experiment", help="run one of the paper's experiments on the simulator",
                            description=__doc__)
    kinds = parser.add_subparsers(dest="experiment", required=True, metavar="experiment")
    position = kinds.add_parser("position", help="identification, tuning and the helix in each PID mode (Tables 1-3)")
    position.add_argument("--report", type=Path, default=Path("report"), help="folder for CSV and PNG")
    position.add_argument("--modes", nargs="+", choices=MODES, default=list(MODES))
    position.add_argument("--graph", action="store_true", help="also run the helix through the node graph")
    position.set_defaults(func=_run)
