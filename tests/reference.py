"""Independent reference formulas for the tests, written from the paper with numpy/scipy only.

Nothing here calls hexa_kinematics' kernels, so the tests compare two implementations.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation


def rotation(pose: np.ndarray) -> np.ndarray:
    """Eq. (1): R = Rz(alpha) Ry(beta) Rx(gamma), by scipy (intrinsic Z-Y-X)."""
    return Rotation.from_euler("ZYX", np.asarray(pose)[..., 3:]).as_matrix()


def plate_points(geometry, pose: np.ndarray) -> np.ndarray:
    """Eq. (2): A_i^O (..., 6, 3)."""
    R = rotation(pose)
    return np.asarray(pose)[..., None, :3] + np.einsum("...rc,ic->...ir", R, geometry.plate_joints)


def arm_tips(geometry, theta: np.ndarray) -> np.ndarray:
    """Eq. (3): B_i (..., 6, 3)."""
    lam, l = geometry.arm_angles, geometry.arm_lengths
    theta = np.asarray(theta)
    u = np.stack([np.cos(lam) * np.cos(theta), -np.sin(lam) * np.cos(theta), -np.sin(theta)], axis=-1)
    return geometry.base_joints + l[:, None] * u


def closure_error(geometry, pose, theta) -> np.ndarray:
    """| |B_i - A_i| - h_i | (..., 6) [m]."""
    return np.abs(np.linalg.norm(arm_tips(geometry, theta) - plate_points(geometry, pose), axis=-1)
                  - geometry.rod_lengths)


def segment_distance(p1, q1, p2, q2, n: int = 2001) -> float:
    """Distance between two segments by dense sampling of one and exact projection onto the other."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    pts = p1 + s * (q1 - p1)
    d = q2 - p2
    t = np.clip(((pts - p2) @ d) / (d @ d), 0.0, 1.0)[:, None]
    return float(np.min(np.linalg.norm(pts - (p2 + t * d), axis=1)))


def inverse(geometry, pose: np.ndarray, grid: int = 8001) -> np.ndarray:
    """The six arm angles theta_i (6,) [rad] that close the chains at ``pose``, by root finding on eq. (3) alone:
    |B_i(theta) - A_i| = h_i over (-pi, pi], bracketed on a grid and refined by Brent's method, the root on the
    knee-out branch kept (the knee B_i outside the line C_i A_i: (B - C) x (A - C) along the motor axis > 0).
    ValueError when an arm has no such root (eq. 11 fails).
    """
    A = plate_points(geometry, np.asarray(pose, dtype=float))
    C, lam = geometry.base_joints, geometry.arm_angles
    thetas = np.linspace(-np.pi, np.pi, grid)
    out = np.empty(6)
    for i in range(6):
        def tip(theta, i=i):
            angles = np.zeros(6)
            angles[i] = theta
            return arm_tips(geometry, angles)[i]

        def gap(theta, i=i):
            return float(np.linalg.norm(tip(theta) - A[i]) - geometry.rod_lengths[i])

        f = np.linalg.norm(arm_tips(geometry, np.tile(thetas[:, None], (1, 6)))[:, i] - A[i], axis=1) \
            - geometry.rod_lengths[i]
        roots = [brentq(gap, thetas[k], thetas[k + 1], xtol=1e-15, rtol=1e-15)
                 for k in np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))]
        axis = np.array([np.sin(lam[i]), np.cos(lam[i]), 0.0])
        knee_out = [r for r in roots if np.cross(tip(r) - C[i], A[i] - C[i]) @ axis > 0]
        if not knee_out:
            raise ValueError(f"arm {i + 1} cannot reach A_{i + 1} on the knee-out branch (eq. 11)")
        out[i] = knee_out[0]
    return out
