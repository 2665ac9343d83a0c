"""Compile the numba kernels once at install time (``make setup``), so that the nodes' first start on a fresh
machine loads them from the cache instead of compiling for seconds (a graph stopped meanwhile missed its SIGINT
deadline, and unpowered arms sank while the kinematics compiled).
"""
from __future__ import annotations

import numpy as np

from hexa_kinematics import HexaKinematics
from hexa_kinematics import _kernels as kernels
from hexa_sim.plant import HexaPlant, PlantConfig


def main() -> None:
    kin = HexaKinematics()
    home = np.asarray(kin.geometry.home_pose, dtype=float)
    theta = kin.inverse(home)
    kin.forward(theta)
    kin.jacobian(home)
    kin.check_workspace(home)
    kin.inverse(np.tile(home, (2 * kernels.CHUNK, 1)))   # the parallel batch kernel
    with HexaPlant(PlantConfig()) as plant:
        plant.step(np.zeros(6))
    print("numba kernels compiled and cached")


if __name__ == "__main__":
    main()
