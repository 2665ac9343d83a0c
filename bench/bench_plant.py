"""PyBullet plant benchmark (``make bench``): real-time factor of the plant stepping at 1 kHz with the state,
F/T and closure readout every step, and the step cost by phase (motor model, physics, readout).

Run in-process, no ROS. Each configuration is timed five times over 2000 steps after 500 warm-up steps at 3 V on
all motors; the best run is the figure (the host's speed can vary up to 2x between runs).
"""
from __future__ import annotations

import os
import platform

import numpy as np

from hexa_sim.plant import HexaPlant, PlantConfig

STEPS, WARM_UP, REPEAT = 2000, 500, 5
VOLTAGE = np.full(6, 3.0)

CONFIGS = {
    "default (backlash, friction, gravity, F/T noise)": PlantConfig(closure_limit=0.01),
    "disturbances off": PlantConfig(backlash=0.0, friction_torque=0.0, gravity=False, ft_noise_scale=0.0,
                                    closure_limit=0.01),
    "solver_iterations 10": PlantConfig(solver_iterations=10, closure_limit=0.01),
}


def best_breakdown(config: PlantConfig) -> dict[str, float]:
    runs = []
    with HexaPlant(config) as plant:
        for _ in range(REPEAT):
            plant.reset()
            plant.step(VOLTAGE * 0.1, WARM_UP)
            runs.append(plant.cost_breakdown(STEPS, VOLTAGE * 0.1))
    return min(runs, key=lambda r: r["total"])


def main() -> None:
    print(f"PyBullet plant at 1 kHz, {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}")
    print(f"{'configuration':52s} {'RTF':>6s} {'step':>8s} {'motor':>8s} {'physics':>8s} {'readout':>8s}  [us]")
    for name, config in CONFIGS.items():
        b = best_breakdown(config)
        dt = config.dt
        print(f"{name:52s} {dt / b['total']:6.1f} {b['total'] * 1e6:8.1f} {b['motor'] * 1e6:8.1f} "
              f"{b['physics'] * 1e6:8.1f} {b['readout'] * 1e6:8.1f}")
    print("goal: RTF >= 20 in-process with readout every step")


if __name__ == "__main__":
    main()
