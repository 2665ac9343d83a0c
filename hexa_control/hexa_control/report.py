"""Figures of the report (matplotlib, headless)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hexa_msgs_py.convert import msg_to_joints, msg_to_pose, stamp_to_seconds  # noqa: E402

__all__ = ["plot_helix_tracking", "plot_plant_experiments", "resample", "pose_series", "joint_series", "save_image"]


def pose_series(samples) -> tuple[np.ndarray, np.ndarray]:
    """(stamps [s], poses (N, 6) [m, rad]) of (receive time, PoseStamped) samples, as a Probe records them."""
    return (np.array([stamp_to_seconds(m.header.stamp) for _, m in samples]),
            np.array([msg_to_pose(m) for _, m in samples]).reshape(-1, 6))


def joint_series(samples) -> tuple[np.ndarray, np.ndarray]:
    """(stamps [s], joint positions (N, 6) [rad]) of (receive time, JointState) samples."""
    return (np.array([stamp_to_seconds(m.header.stamp) for _, m in samples]),
            np.array([msg_to_joints(m)[0] for _, m in samples]).reshape(-1, 6))


def resample(t, t_source, values) -> np.ndarray:
    """``values`` (N, k) given at times ``t_source`` (N,), linearly interpolated at times ``t`` (M,): (M, k)."""
    values = np.asarray(values)
    return np.stack([np.interp(t, t_source, values[:, k]) for k in range(values.shape[1])], axis=1)


def plot_helix_tracking(path: Path, t_pose, actual, t_desired, desired, t_joint, joint_error, t_true=None,
                        true=None) -> None:
    """Desired vs actual plate path (x-y and z over time) and per-motor angle error theta_r - theta.

    Times [s], poses (N, 6) [m, rad], joint_error (M, 6) [rad]; ``true`` the simulator's ground-truth plate
    poses at ``t_true``, if it has them. Saved as PNG at ``path``.
    """
    fig = plt.figure(figsize=(13, 8))
    ax = fig.add_subplot(2, 2, 1)
    ax.plot(desired[:, 0] * 1e3, desired[:, 1] * 1e3, label="desired x_d", lw=2)
    ax.plot(actual[:, 0] * 1e3, actual[:, 1] * 1e3, label="actual x_c (FK of encoders)", lw=1)
    if true is not None:
        ax.plot(true[:, 0] * 1e3, true[:, 1] * 1e3, label="true (simulator)", lw=1)
    ax.set(xlabel="x [mm]", ylabel="y [mm]", title="plate path, top view", aspect="equal")
    ax.legend()
    ax = fig.add_subplot(2, 2, 2)
    ax.plot(t_desired, desired[:, 2] * 1e3, label="desired", lw=2)
    ax.plot(t_pose, actual[:, 2] * 1e3, label="actual (FK)", lw=1)
    if true is not None:
        ax.plot(t_true, true[:, 2] * 1e3, label="true", lw=1)
    ax.set(xlabel="t [s]", ylabel="z [mm]", title="plate height")
    ax.legend()
    ax = fig.add_subplot(2, 2, 3)
    ref = resample(t_pose, t_desired, desired[:, :3])
    ax.plot(t_pose, np.linalg.norm(actual[:, :3] - ref, axis=1) * 1e3, label="FK of encoders")
    if true is not None:
        ax.plot(t_true, np.linalg.norm(true[:, :3] - resample(t_true, t_desired, desired[:, :3]), axis=1) * 1e3,
                label="true", lw=0.8)
        ax.legend()
    ax.set(xlabel="t [s]", ylabel="|x_c - x_d| [mm]", title="plate position error")
    ax = fig.add_subplot(2, 2, 4)
    for k in range(joint_error.shape[1]):
        ax.plot(t_joint, np.degrees(joint_error[:, k]), lw=0.8, label=f"motor {k + 1}")
    ax.set(xlabel="t [s]", ylabel="theta_r - theta [deg]", title="per-motor error")
    ax.legend(ncol=3, fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_plant_experiments(path: Path, ft_trace, dt: float, tare_index: int, tool_weight: float, contacts: dict,
                           drifts: dict) -> None:
    """The PyBullet plant's experiments: F/T Fz before and after a tare (``ft_trace`` (N, 6) sampled every ``dt``
    [s], tared at sample ``tare_index``), contact force against penetration per asked stiffness (``contacts``
    {stiffness [N/m]: [ContactPoint]}), and a stopped motor's drift (``drifts`` {label: DriftTrace}).
    """
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    ax = axes[0]
    t = np.arange(len(ft_trace)) * dt
    ax.plot(t, ft_trace[:, 2], lw=0.6, label="Fz")
    ax.axvline(tare_index * dt, color="k", ls="--", lw=0.8, label="tare")
    ax.axhline(-tool_weight, color="C3", lw=0.8, label="-(tool weight)")
    ax.set(xlabel="t [s]", ylabel="F/T reading Fz [N]", title="F/T sensor at rest (with a bias)")
    ax.legend()
    ax = axes[1]
    for k, points in contacts.items():
        pen = np.array([p.penetration for p in points]) * 1e3
        ax.plot(pen, [p.force for p in points], "o", label=f"measured, asked {k:.0f} N/m")
        span = np.linspace(0.0, pen.max(), 2)
        ax.plot(span, k * span * 1e-3, lw=0.8, color=ax.lines[-1].get_color())
    ax.set(xlabel="penetration [mm]", ylabel="contact force [N]", title="flat obstacle: force vs penetration")
    ax.legend(fontsize=8)
    ax = axes[2]
    for label, d in drifts.items():
        ax.plot(d.time, d.error / d.resolution, lw=0.8, label=f"{label} ({d.max_drift_counts:.1f} counts)")
        ax.axvline(d.stop_time, color=ax.lines[-1].get_color(), ls=":", lw=0.8)
    ax.set(xlabel="t [s]", ylabel="motor 3 error [encoder counts]", title="normal PID: drift after the stop")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def save_image(path: Path, image: np.ndarray) -> None:
    """An RGB image (H, W, 3) uint8 as PNG at ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    plt.imsave(path, image)
