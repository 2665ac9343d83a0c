"""Contact experiment benchmark (``make bench``): wall time of the ILC experiment in-process (the lockstep sim graph
in one process), 40 iterations of the repeated touch with the paper's law, against the goal of 60 s; the touch task
on its default obstacle (15 iterations, guarded approach) against its goal of 60 s per obstacle; and the cost of one
supervisor control step (impedance, learning sample, safety, workspace check) without the plant.
"""
from __future__ import annotations

import os
import platform
import time

import numpy as np

from hexa_control.experiments.contact_experiment import TouchTrial, run_ilc
from hexa_control.experiments.touch_task import TouchTask, run_touch
from hexa_control.hybrid import HybridSupervisor
from hexa_control.ilc import IlcParams
from hexa_control.impedance import impedance_defaults
from hexa_control.safety import SafetyParams
from hexa_kinematics import HexaKinematics


def main() -> None:
    kin = HexaKinematics()
    print(f"ILC experiment, {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}")
    t0 = time.perf_counter()
    run = run_ilc(1.0, IlcParams(), 40, keep=(), kinematics=kin)
    wall = time.perf_counter() - t0
    robot = TouchTrial().start(40)
    print(f"40 iterations ({robot:.0f} s of robot time) in-process: {wall:.1f} s wall (goal <= 60 s), "
          f"{robot / wall:.1f}x real time, final force {run.logs[-1].final_force[2]:.2f} N")
    task = TouchTask()
    touch = run_touch(task, kinematics=kin)
    last = touch.records[-1]
    print(f"touch task, {task.iterations} iterations ({TouchTrial().start(task.iterations):.0f} s of robot time): "
          f"{touch.ilc.wall_time:.1f} s wall (goal <= 60 s per obstacle); iteration {last.iteration}: peak "
          f"{last.peak_force:.2f} N, final {last.final_force:.3f} N, contact {last.contact_share_final:.0%}")
    sup = HybridSupervisor(impedance_defaults(kin, selection=(0, 0, 1, 0, 0, 0)), SafetyParams(), IlcParams(),
                           lambda pose: kin.inverse(pose, valid_mask=True)[1])
    home = np.asarray(kin.geometry.home_pose, dtype=float)
    wrench = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    n = 5000
    t0 = time.perf_counter()
    for _ in range(n):
        sup.step(home, home, wrench, 0.005)
    print(f"one supervisor step: {(time.perf_counter() - t0) / n * 1e6:.0f} us")


if __name__ == "__main__":
    main()
