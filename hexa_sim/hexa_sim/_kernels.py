"""Compiled per-step helpers of the PyBullet plant (internal). Lengths in m, angles in rad."""
from __future__ import annotations

import math

import numpy as np
from numba import njit


def pack_geometry(C, arm_angles, l, h, AP) -> np.ndarray:
    """(6, 10) rows [C_i (3), cos lambda_i, sin lambda_i, l_i, h_i, A_i^P (3)] for :func:`closure_errors`."""
    return np.ascontiguousarray(np.column_stack([C, np.cos(arm_angles), np.sin(arm_angles), l, h, AP]),
                                dtype=np.float64)


@njit(cache=True)
def closure_errors(q, geo, plate_pos, plate_quat, out):
    """Loop-closure error [m] of each chain: |rod end - A_i|, with A_i = P + R A_i^P (eq. 2).

    ``q`` (6, 4) holds per chain the rotor angle, the backlash joint, and the universal joint's two angles; the
    rod end is C_i + Rz(-lambda_i) Ry(theta_i) ([l_i, 0, 0] + h_i d), theta = rotor +
    backlash (eq. 3 for the arm tip) and the rod direction in the arm frame Ry(u_a) Rx(u_b) (0, 0, -1).
    ``geo`` is :func:`pack_geometry`'s, ``plate_quat`` (x, y, z, w); the errors go into ``out`` (6,), the largest
    is returned.
    """
    x, y, z, w = plate_quat[0], plate_quat[1], plate_quat[2], plate_quat[3]
    R00, R01, R02 = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    R10, R11, R12 = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    R20, R21, R22 = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)
    worst = 0.0
    for i in range(6):
        cl, sl, l, h = geo[i, 3], geo[i, 4], geo[i, 5], geo[i, 6]
        th = q[i, 0] + q[i, 1]
        ct, st = math.cos(th), math.sin(th)
        ca, sa = math.cos(q[i, 2]), math.sin(q[i, 2])
        cb, sb = math.cos(q[i, 3]), math.sin(q[i, 3])
        # rod direction d in the arm frame; the arm frame is Ry(theta) of the chain frame
        dx, dy, dz = -sa * cb, sb, -ca * cb
        vx = l + h * dx
        vy = h * dy
        vz = h * dz
        # Ry(theta): (x, y, z) -> (ct x + st z, y, -st x + ct z); then Rz(-lambda): x' = c x + s y, y' = -s x + c y
        px, py, pz = ct * vx + st * vz, vy, -st * vx + ct * vz
        ex = geo[i, 0] + cl * px + sl * py
        ey = geo[i, 1] - sl * px + cl * py
        ez = geo[i, 2] + pz
        ax = plate_pos[0] + R00 * geo[i, 7] + R01 * geo[i, 8] + R02 * geo[i, 9]
        ay = plate_pos[1] + R10 * geo[i, 7] + R11 * geo[i, 8] + R12 * geo[i, 9]
        az = plate_pos[2] + R20 * geo[i, 7] + R21 * geo[i, 8] + R22 * geo[i, 9]
        e = math.sqrt((ex - ax) ** 2 + (ey - ay) ** 2 + (ez - az) ** 2)
        out[i] = e
        if e > worst:
            worst = e
    return worst


def warm_up() -> None:
    """Compile the kernels (cached on disk after the first run)."""
    closure_errors(np.zeros((6, 4)), np.zeros((6, 10)), np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(6))
