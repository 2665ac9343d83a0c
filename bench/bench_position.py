"""Position experiment benchmark (``make bench``): wall time of the helix experiment (one turn of the issue's
helix, 9 s of robot time plus 0.5 s hold and 0.5 s tail) per PID mode in-process (the lockstep sim graph in one
process) and through the launched lockstep graph (the figure includes the graph's start-up).

In-process runs are timed three times, the best is the figure (the host's speed varies up to 2x between runs); the graph
run once per mode.
"""
from __future__ import annotations

import os
import platform
import time

from hexa_control.experiments.position_experiment import run_helix
from hexa_control.experiments.position_graph import run_helix_graph
from hexa_control.experiments.position_study import study_gains
from hexa_control.position_loop import MODES, LoopParams, encoder_defaults
from hexa_description import load_motors
from hexa_kinematics import HexaKinematics


def main() -> None:
    motors = load_motors()
    models = [m.model for m in motors.motors]
    gains = study_gains(models)
    loop = LoopParams(**encoder_defaults(motors.encoder_resolution))
    kin = HexaKinematics()
    print(f"helix experiment (1 turn, 10 s of robot time), {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}")
    print(f"{'mode':14s} {'in-process [s]':>15s} {'graph [s]':>10s}   mean over the motors, in-process / graph [deg]")
    for mode in MODES:
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            inproc = run_helix(mode, gains, loop, kinematics=kin)
            times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        graph = run_helix_graph(mode, gains, loop)
        wall = time.perf_counter() - t0
        a, b = inproc.table(), graph.table()
        print(f"{mode:14s} {min(times):15.2f} {wall:10.1f}   MAE {a.mae.mean():.4f} / {b.mae.mean():.4f}"
              + ("" if (a.mae == b.mae).all() else "  (DIFFER)"))


if __name__ == "__main__":
    main()
