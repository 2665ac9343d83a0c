"""Calibration sensitivity (``make bench``): how much Table 3's result rests on the gearbox friction we chose.

The gearbox's Coulomb friction is OUR CHOICE (motors.yaml ``friction_torque``, 0.15 N m; the paper gives none). It
was chosen so that the settle-stop ("normal PID") helix errors are the size the paper measured and the double-loop
PID beats it by >= 4x in MSE on every motor (tests/test_position_experiment.py). This runs the position experiment
(the helix in both modes, in process, the study's gains) at 0.10, 0.15, 0.20 and 0.25 N m and prints, per friction,
the MSE ratio normal / double-loop (smallest and largest over the six motors) and both modes' MAE range.
"""
from __future__ import annotations

import os
import platform
import time

import numpy as np

from hexa_control.experiments.position_experiment import PositionExperiment, run_helix
from hexa_control.experiments.position_study import PAPER_TABLE3, study_gains
from hexa_description import load_motors

FRICTIONS = (0.10, 0.15, 0.20, 0.25)   # [N m] at the output


def main() -> None:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor())
    motors = load_motors()
    gains = study_gains([m.model for m in motors.motors])
    print(f"\n## Calibration sensitivity: Table 3 against the gearbox friction ({cpu}, {os.cpu_count()} cores)\n")
    print("| friction [N m] | MSE ratio normal / double-loop (min-max over motors) | MAE normal [deg] | "
          "MAE double-loop [deg] | wall [s] |")
    print("| --- | --- | --- | --- | --- |")
    for friction in FRICTIONS:
        t0 = time.monotonic()
        exp = PositionExperiment(plant={"ft_noise_scale": 0.0, "friction_torque": friction})
        normal, double = (run_helix(mode, gains, experiment=exp).table() for mode in ("settle_stop", "double_loop"))
        ratio = normal.mse / double.mse
        mark = " (the choice)" if np.isclose(friction, motors.gearbox.friction_torque) else ""
        print(f"| {friction:.2f}{mark} | {ratio.min():.1f}-{ratio.max():.1f} | {normal.mae.min():.2f}-"
              f"{normal.mae.max():.2f} | {double.mae.min():.2f}-{double.mae.max():.2f} | "
              f"{time.monotonic() - t0:.0f} |", flush=True)
    paper = {k: np.array(PAPER_TABLE3[k]) for k in ("mse", "mae")}
    ratio = paper["mse"][0] / paper["mse"][1]
    normal, double = paper["mae"]
    print(f"\nthe paper's Table 3: MSE ratio {ratio.min():.1f}-{ratio.max():.1f}, MAE normal {normal.min():.2f}-"
          f"{normal.max():.2f} deg, double-loop {double.min():.2f}-{double.max():.2f} deg; the test's bound: "
          "ratio >= 4 on every motor")


if __name__ == "__main__":
    main()
