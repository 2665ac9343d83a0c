"""Figures of the report (matplotlib, headless)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hexa_msgs_py import names  # noqa: E402
from hexa_msgs_py.convert import msg_to_joints, msg_to_pose, stamp_to_seconds  # noqa: E402

__all__ = ["plot_bag_contact", "plot_ilc_force", "plot_ilc_parameters", "plot_slope", "plot_touch",
           "plot_helix_modes", "plot_helix_tracking", "plot_plant_experiments", "plot_steps", "plot_sysid", "resample",
           "pose_series", "joint_series", "save_image"]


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


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_sysid(path: Path, groups: dict) -> None:
    """Sine sweeps and fits (Fig. 8's identification): per group ({label: [(Sweep, Identification)]}) the first
    motor's measured and simulated angle with the voltage, then every motor's fit [%].
    """
    fig, axes = plt.subplots(1, len(groups) + 1, figsize=(5 * (len(groups) + 1), 4.5), squeeze=False)
    axes = axes[0]
    for ax, (label, runs) in zip(axes[:-1], groups.items(), strict=True):
        sweep, fit = runs[0]
        ax.plot(sweep.time, np.degrees(sweep.angle - sweep.angle[0]), lw=1, label="encoder")
        ax.plot(sweep.time, np.degrees(fit.response - sweep.angle[0]), lw=0.8, ls="--",
                label=f"eq. (24) fit, {fit.fit_percent:.1f} %")
        ax2 = ax.twinx()
        ax2.plot(sweep.time, sweep.voltage, color="C2", lw=0.4, alpha=0.5)
        ax2.set_ylabel("voltage [V]", color="C2")
        ax.set(xlabel="t [s]", ylabel="angle from start [deg]", title=f"motor {sweep.motor + 1}, {label}")
        ax.legend(loc="upper left", fontsize=8)
    ax = axes[-1]
    width = 0.8 / len(groups)
    for k, (label, runs) in enumerate(groups.items()):
        ax.bar([s.motor + 1 + (k - (len(groups) - 1) / 2) * width for s, _ in runs], [f.fit_percent for _, f in runs],
               width, label=label)
    ax.set(xlabel="motor", ylabel="fit [%]", ylim=(80, 100), title="fit per motor")
    ax.legend()
    _save(fig, path)


def plot_steps(path: Path, steps: dict) -> None:
    """Step responses of motor 1 per gain set (``steps`` {name: [StepResponse] per motor})."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, responses in steps.items():
        r = responses[0]
        ax.plot(r.time, np.degrees(r.angle), lw=1, label=f"{name}: overshoot {r.overshoot:.0f} %, "
                                                         f"settles in {r.settling_time:.2f} s")
    r = next(iter(steps.values()))[0]
    ax.axhline(np.degrees(r.step), color="k", lw=0.6)
    ax.axhspan(np.degrees(r.step * (1 - r.band)), np.degrees(r.step * (1 + r.band)), color="k", alpha=0.08)
    ax.set(xlabel="t [s]", ylabel="motor 1 angle from start [deg]", title="0.1 rad step on the assembled robot")
    ax.legend(fontsize=8)
    _save(fig, path)


def plot_helix_modes(path: Path, runs: dict) -> None:
    """Figs. 16-21 analogue: per motor the desired and measured angle over the helix and, below, the error of each
    mode (``runs`` {mode: HelixRun}).
    """
    fig, axes = plt.subplots(4, 3, figsize=(16, 12), sharex=True)
    for i in range(6):
        top, bottom = axes[2 * (i // 3), i % 3], axes[2 * (i // 3) + 1, i % 3]
        first = next(iter(runs.values()))
        top.plot(first.time, np.degrees(first.desired[:, i]), color="k", lw=2, label="desired")
        for mode, run in runs.items():
            top.plot(run.time, np.degrees(run.encoder[:, i]), lw=0.8, label=mode)
            bottom.plot(run.time, np.degrees(run.encoder[:, i] - run.desired[:, i]), lw=0.6, label=mode)
        top.set(ylabel=f"theta_{i + 1} [deg]", title=f"motor {i + 1}")
        bottom.set(ylabel="error [deg]")
        if i >= 3:
            bottom.set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].legend(fontsize=8)
    _save(fig, path)


def plot_ilc_force(path: Path, runs: dict) -> None:
    """Fig. 22 analogue: the contact force F_z over the trial of chosen iterations, per learning run
    (``runs`` {(law, initial): IlcRun}).
    """
    fig, axes = plt.subplots(1, len(runs), figsize=(5 * len(runs), 4.2), sharey=True, squeeze=False)
    for ax, ((law, initial), run) in zip(axes[0], runs.items(), strict=True):
        for k, trace in sorted(run.traces.items()):
            ax.plot(trace.time, trace.force[:, 2], lw=0.8, label=f"iteration {k}")
        ax.set(xlabel="t [s]", title=f"{law} law, B_d^1 = K_d^1 = {initial:g}")
        ax.legend(fontsize=8)
    axes[0, 0].set_ylabel("F_z on the plate (F/T) [N]")
    _save(fig, path)


def plot_ilc_parameters(path: Path, runs: dict) -> None:
    """Figs. 23-24 analogue: B_d, K_d (paper units, N s/mm and N/mm) and the final and peak force per iteration."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.5))
    for (law, initial), run in runs.items():
        its = [log.iteration for log in run.logs]
        label = f"{law}, start {initial:g}"
        axes[0].semilogy(its, [log.damping[2] / 1e3 for log in run.logs], marker=".", label=label)
        axes[1].semilogy(its, [log.stiffness[2] / 1e3 for log in run.logs], marker=".", label=label)
        line, = axes[2].semilogy(its, [log.final_force[2] for log in run.logs], marker=".", label=f"{label}: final")
        axes[2].semilogy(its, [log.peak_force[2] for log in run.logs], ls=":", color=line.get_color())
    axes[0].set(xlabel="iteration", ylabel="B_d [N s/mm]", title="damping (Fig. 23)")
    axes[1].set(xlabel="iteration", ylabel="K_d [N/mm]", title="stiffness (Fig. 24)")
    axes[2].axhline(1.4303, color="k", lw=0.6, ls="--")
    axes[2].set(xlabel="iteration", ylabel="force [N]", title="final (solid) and peak (dotted) force; paper 1.43 N")
    for ax in axes:
        ax.legend(fontsize=7)
    _save(fig, path)


def plot_touch(path: Path, results: dict, shown=(1, 15)) -> None:
    """The touch task on one obstacle by each force path (``results``: {label: touch_task.TouchResult}), side by side:
    F_z of the F/T reading (thin) and of the true contact (thick) over the trial of the ``shown`` iterations.
    """
    fig, axes = plt.subplots(1, len(results), figsize=(7 * len(results), 4.5), sharey=True, squeeze=False)
    for ax, (label, result) in zip(axes[0], results.items(), strict=True):
        for k in shown:
            trace = result.ilc.traces.get(k)
            if trace is None:
                continue
            line, = ax.plot(trace.time, trace.force[:, 2], lw=0.5, alpha=0.5, label=f"iteration {k}: F/T")
            ax.plot(trace.time, trace.true_force[:, 2], lw=1.4, color=line.get_color(), label=f"iteration {k}: true")
        ax.axhline(result.task.force_desired, color="k", lw=0.6, ls="--")
        env = result.task.environment
        ax.set(xlabel="t [s] from the trial's start", ylabel="F_z on the plate [N]", ylim=(-0.5, 5.0),
               title=f"{label}: {env.kind} {env.stiffness:g} N/m (dashed: f_d)")
        ax.legend(fontsize=7)
    _save(fig, path)


def plot_slope(path: Path, run, paper: dict) -> None:
    """Fig. 25 analogue: the F/T force and torque while the plate slides on the slope, and x, z tracking."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    for j, name in enumerate("xyz"):
        axes[0].plot(run.time, run.force[:, j], lw=0.8, label=f"F_{name}")
        axes[1].plot(run.time, run.torque[:, j], lw=0.8, label=f"T_{name}")
    axes[0].axhline(paper["max_force"], color="k", lw=0.6, ls="--", label="paper max |F|")
    axes[1].axhline(paper["max_torque"], color="k", lw=0.6, ls="--", label="paper max |T|")
    axes[2].plot(run.time, run.desired[:, 0] * 1e3, color="k", lw=1.5, label="x_d")
    axes[2].plot(run.time, run.current[:, 0] * 1e3, lw=0.8, label="x_c")
    axes[2].plot(run.time, (run.current[:, 2] - run.current[0, 2]) * 1e3, lw=0.8, label="z_c (from start)")
    axes[0].set(ylabel="force [N]", title="hybrid control on the slope: z force-controlled, x, y position-controlled")
    axes[1].set(ylabel="torque [N m]")
    axes[2].set(xlabel="t [s]", ylabel="[mm]")
    for ax in axes:
        ax.legend(fontsize=8, ncol=4)
    _save(fig, path)


def plot_bag_contact(path: Path, series: dict, impedance_topic: str) -> None:
    """A recorded contact run: F_z (F/T, and the ground truth if recorded), B_d and K_d of z over time, and the z of
    x_d, x_r and x_c. ``series`` {topic: (stamps, values)} as :func:`.bag_report.read_bag` gives it.
    """
    t0 = series[names.FT_WRENCH][0][0]
    fig, axes = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    t, w = series[names.FT_WRENCH]
    axes[0].plot(t - t0, w[:, 2], lw=0.6, label="F_z (F/T)")
    if names.TRUE_CONTACT_FORCE in series:
        t, f = series[names.TRUE_CONTACT_FORCE]
        axes[0].plot(t - t0, f[:, 2], lw=0.8, label="contact force (ground truth)")
    if impedance_topic in series:
        t, imp = series[impedance_topic]
        axes[1].semilogy(t - t0, imp[:, 2], label="B_d z [N s/m]")
        axes[1].semilogy(t - t0, np.maximum(imp[:, 8], 1e-3), label="K_d z [N/m]")
    for topic, label in ((names.POSE_DESIRED, "x_d"), (names.POSE_REFERENCE, "x_r"), (names.PLATE_POSE, "x_c")):
        if topic in series:
            t, pose = series[topic]
            axes[2].plot(t - t0, pose[:, 2] * 1e3, lw=0.8, label=label)
    axes[0].set(ylabel="force [N]", title="contact run from the bag")
    axes[1].set(ylabel="impedance of z")
    axes[2].set(xlabel="t [s]", ylabel="z [mm]")
    for ax in axes:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        else:   # e.g. no ~/impedance: the supervisor publishes it only while it controls a force
            ax.text(0.5, 0.5, "not in the bag", transform=ax.transAxes, ha="center", va="center")
    _save(fig, path)


def save_image(path: Path, image: np.ndarray) -> None:
    """An RGB image (H, W, 3) uint8 as PNG at ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    plt.imsave(path, image)
