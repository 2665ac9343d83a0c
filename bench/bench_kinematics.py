"""Kinematics benchmarks (``make bench``): each figure measured in the same run as its naive reference.

References: a straightforward per-pose numpy IK (eqs. 1-7 with the workspace checks, as one would write it
from the paper), the same checks vectorised over the batch in numpy (the reference for batch IK), and
scipy.optimize.fsolve FK from the home pose. Also shown: a vectorised numpy IK of the closure only, without
checks, which does less work than the library.
"""
from __future__ import annotations

import os
import platform
import time

import numpy as np
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from hexa_kinematics import HexaKinematics
from hexa_kinematics.dataset import sample_workspace


def best_of(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def per_call(fn, n: int) -> np.ndarray:
    """Latency of n calls [s], one timing per call."""
    out = np.empty(n)
    for k in range(n):
        t0 = time.perf_counter()
        fn()
        out[k] = time.perf_counter() - t0
    return out


class NaiveIK:
    """Straightforward numpy IK of one pose: eqs. (1)-(7), eq. (11), eqs. (12)-(13) and rod distances."""

    def __init__(self, kin: HexaKinematics) -> None:
        g = kin.geometry
        self.g, self.axP = g, kin._axP

    def __call__(self, pose: np.ndarray) -> np.ndarray:
        g = self.g
        R = Rotation.from_euler("ZYX", pose[3:]).as_matrix()
        A = pose[:3] + g.plate_joints @ R.T
        theta = np.empty(6)
        B = np.empty((6, 3))
        for i in range(6):
            d = g.base_joints[i] - A[i]
            lam, l, h = g.arm_angles[i], g.arm_lengths[i], g.rod_lengths[i]
            a = (h ** 2 - l ** 2 - d @ d) / (2 * l)
            b = np.cos(lam) * d[0] - np.sin(lam) * d[1]
            c = -d[2]
            if abs(a) / np.sqrt(b * b + c * c) > 1:
                raise ValueError("eq. 11")
            sq = np.sqrt(b * b + c * c - a * a)
            theta[i] = np.arctan2(a * c + b * sq, a * b - c * sq)
            B[i] = g.base_joints[i] + l * np.array([np.cos(lam) * np.cos(theta[i]),
                                                    -np.sin(lam) * np.cos(theta[i]), -np.sin(theta[i])])
            rod = B[i] - A[i]
            cone = np.arccos(rod @ (R @ self.axP[i]) / np.linalg.norm(rod))
            arm = B[i] - g.base_joints[i]
            uni = np.arccos(-(arm @ rod) / np.linalg.norm(arm) / np.linalg.norm(rod))
            if cone > g.limits.spherical_cone or not g.limits.universal_angle[0] <= uni <= g.limits.universal_angle[1]:
                raise ValueError("joint limits")
        for i in range(6):
            for j in range(i + 1, 6):
                s = np.linspace(0, 1, 11)[:, None]
                p = A[i] + s * (B[i] - A[i])
                dd = B[j] - A[j]
                t = np.clip((p - A[j]) @ dd / (dd @ dd), 0, 1)[:, None]
                if np.min(np.linalg.norm(p - A[j] - t * dd, axis=1)) < g.rods.min_distance:
                    raise ValueError("collision")
        return theta


def numpy_closure(kin: HexaKinematics, poses: np.ndarray) -> tuple[np.ndarray, ...]:
    """R (n, 3, 3), A (n, 6, 3) and eq. (6)'s a, b, c (n, 6) of a batch of poses, vectorised in numpy."""
    g = kin.geometry
    R = Rotation.from_euler("ZYX", poses[:, 3:]).as_matrix()
    A = poses[:, None, :3] + np.einsum("nrc,ic->nir", R, g.plate_joints)
    d = g.base_joints - A
    l, h, lam = g.arm_lengths, g.rod_lengths, g.arm_angles
    a = (h ** 2 - l ** 2 - np.einsum("nij,nij->ni", d, d)) / (2 * l)
    b = np.cos(lam) * d[..., 0] - np.sin(lam) * d[..., 1]
    return R, A, a, b, -d[..., 2]


def numpy_vectorised_ik(kin: HexaKinematics, poses: np.ndarray) -> np.ndarray:
    """The closure alone (eq. 7), without any check."""
    _, _, a, b, c = numpy_closure(kin, poses)
    sq = np.sqrt(b * b + c * c - a * a)
    return np.arctan2(a * c + b * sq, a * b - c * sq)


def numpy_vectorised_checked_ik(kin: HexaKinematics, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:class:`NaiveIK` vectorised over the batch: the same checks (eq. 11, the arm range, the spherical cone, the
    universal joint, the rod pairs sampled at 11 points), returning (theta, valid mask). The fair numpy reference
    for the checked batch IK.
    """
    g = kin.geometry
    R, A, a, b, c = numpy_closure(kin, poses)
    l, lam = g.arm_lengths, g.arm_angles
    with np.errstate(invalid="ignore"):
        ok = np.abs(a) / np.sqrt(b * b + c * c) <= 1
        sq = np.sqrt(b * b + c * c - a * a)
        theta = np.arctan2(a * c + b * sq, a * b - c * sq)
        ok &= (theta >= g.limits.arm_angle[0]) & (theta <= g.limits.arm_angle[1])
        B = g.base_joints + l[:, None] * np.stack([np.cos(lam) * np.cos(theta), -np.sin(lam) * np.cos(theta),
                                                   -np.sin(theta)], axis=-1)
        rod = B - A
        rod_len = np.linalg.norm(rod, axis=-1)
        axis = np.einsum("nrc,ic->nir", R, kin._axP)
        cone = np.arccos(np.einsum("nij,nij->ni", rod, axis) / rod_len)
        arm = B - g.base_joints
        uni = np.arccos(-np.einsum("nij,nij->ni", arm, rod) / np.linalg.norm(arm, axis=-1) / rod_len)
        ok &= (cone <= g.limits.spherical_cone) & (uni >= g.limits.universal_angle[0]) \
            & (uni <= g.limits.universal_angle[1])
        ok = ok.all(axis=1)
        s = np.linspace(0, 1, 11)[:, None]
        for i in range(6):
            p = A[:, i, None] + s * rod[:, i, None]                     # (n, 11, 3) points along rod i
            for j in range(i + 1, 6):
                dd = rod[:, j]
                t = np.clip(np.einsum("nkc,nc->nk", p - A[:, j, None], dd) / np.einsum("nc,nc->n", dd, dd)[:, None],
                            0, 1)
                gap = np.linalg.norm(p - A[:, j, None] - t[..., None] * dd[:, None], axis=-1).min(axis=1)
                ok &= gap >= g.rods.min_distance
    theta[~ok] = np.nan
    return theta, ok


def fsolve_fk(kin: HexaKinematics, theta: np.ndarray) -> np.ndarray:
    g = kin.geometry
    lam, l = g.arm_angles, g.arm_lengths
    B = g.base_joints + l[:, None] * np.stack([np.cos(lam) * np.cos(theta), -np.sin(lam) * np.cos(theta),
                                               -np.sin(theta)], axis=1)

    def residual(q):
        A = q[:3] + g.plate_joints @ Rotation.from_euler("ZYX", q[3:]).as_matrix().T
        return np.sum((B - A) ** 2, axis=1) - g.rod_lengths ** 2

    return fsolve(residual, np.array(g.home_pose), xtol=1e-12)


def main() -> None:
    kin = HexaKinematics()
    g = kin.geometry
    rng = np.random.default_rng(0)
    lo, hi = g.workspace_box
    poses = lo + (hi - lo) * rng.random((1_000_000, 6))
    valid_poses, valid_theta = sample_workspace(kin, 2000, seed=99)
    kin.inverse(poses[:10000], valid_mask=True)  # compile / warm up
    kin.forward(valid_theta[:10])

    rows = []
    t_ik = best_of(lambda: kin.inverse(poses, valid_mask=True))
    naive = NaiveIK(kin)
    sample = valid_poses[:300]
    t_naive = best_of(lambda: [naive(p) for p in sample], 3) / len(sample)
    t_vec = best_of(lambda: numpy_vectorised_ik(kin, poses), 3)
    checked = poses[:100_000]
    t_chk = best_of(lambda: numpy_vectorised_checked_ik(kin, checked), 3) / len(checked)
    ref_theta, ref_ok = numpy_vectorised_checked_ik(kin, valid_poses)
    if not ref_ok.all() or np.abs(ref_theta - valid_theta).max() > 1e-9:
        raise RuntimeError("the vectorised checked numpy IK disagrees with the library on valid poses")
    ik_rate = len(poses) / t_ik
    rows.append(("batch IK throughput, all checks (1 M poses)", f"{ik_rate / 1e6:.2f} M poses/s",
                 f"vectorised numpy, the same checks {1 / t_chk / 1e6:.3f} M poses/s ({ik_rate * t_chk:.0f}x); "
                 f"naive per-pose numpy {1 / t_naive / 1e3:.1f} k poses/s ({ik_rate * t_naive:.0f}x); "
                 f"vectorised numpy, closure only (no checks) {len(poses) / t_vec / 1e6:.2f} M poses/s "
                 f"({ik_rate * t_vec / len(poses):.1f}x)", ">= 5 M poses/s, >= 10x vectorised numpy"))

    pose = valid_poses[0]
    lat = per_call(lambda: kin.inverse(pose), 20000)
    rows.append(("single-pose IK latency (median / p99)", f"{np.median(lat) * 1e6:.2f} / "
                 f"{np.percentile(lat, 99) * 1e6:.2f} us", f"naive {t_naive * 1e6:.0f} us", "<= 10 us"))

    theta = valid_theta[0]
    lat = per_call(lambda: kin.forward(theta), 20000)
    t_fs = best_of(lambda: [fsolve_fk(kin, t) for t in valid_theta[:100]], 3) / 100
    rows.append(("single-pose FK latency (median / p99)", f"{np.median(lat) * 1e6:.2f} / "
                 f"{np.percentile(lat, 99) * 1e6:.2f} us",
                 f"fsolve from home {t_fs * 1e6:.0f} us ({t_fs / np.median(lat):.0f}x)", "<= 20 us, >= 20x fsolve"))

    big = np.tile(valid_theta, (100, 1))  # 200 k angle sets
    t_fk = best_of(lambda: kin.forward(big), 3)
    rows.append(("batch FK throughput (200 k)", f"{len(big) / t_fk / 1e3:.0f} k poses/s", "", ">= 200 k poses/s"))

    test_poses, test_theta = sample_workspace(kin, 20000, seed=2)
    err = kin.ann_forward(test_theta) - test_poses
    rows.append(("ANN-only accuracy, RMS over 20 k held-out poses",
                 f"{np.sqrt(np.mean(err[:, :3] ** 2)) * 1e3:.4f} mm, "
                 f"{np.degrees(np.sqrt(np.mean(err[:, 3:] ** 2))):.4f} deg", "", "<= 0.1 mm, <= 0.05 deg"))
    back = kin.forward(test_theta)
    rows.append(("FK accuracy after Newton, max over 20 k", f"{np.abs(back - test_poses).max():.1e} m/rad", "",
                 "<= 1e-10"))

    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor())
    print(f"\n## Kinematics benchmarks ({cpu}, {os.cpu_count()} cores, Python {platform.python_version()})\n")
    print("| figure | measured | reference | goal |")
    print("| --- | --- | --- | --- |")
    for row in rows:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
