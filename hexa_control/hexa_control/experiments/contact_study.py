"""The paper's force-control results reproduced in-process: Table 4 and Figs. 22-24 (the ILC from both initial
sets, with the paper's law and the normalised one), unknown environments, and Fig. 25 (the slope).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment

from ..ilc import IlcParams
from . import report
from .contact_experiment import SLOPE, ContactConfig, IlcRun, SlopeRun, run_ilc, run_slope
from .position_study import write_csv

__all__ = ["PAPER_TABLE4", "PAPER_SLOPE", "UNKNOWN_ENVIRONMENTS", "ContactStudy", "format_contact_tables",
           "run_contact_study", "write_contact_report"]

# Table 4 in the paper's units (N s/mm, N/mm, N) and Fig. 25's maxima (N, N m)
PAPER_TABLE4 = {
    "simulation": {"initial": 1.0, "final_damping": 0.3826, "final_stiffness": 0.0001, "final_force": 1.4303},
    "experiment": {"initial": 5.0, "final_damping": 0.5386, "final_stiffness": 0.0005, "final_force": 1.6256}}
PAPER_SLOPE = {"max_force": 1.785, "max_torque": 0.0512}
PAPER_BETAS = (0.001, 0.0005)
# obstacles the controller is not told of: (stiffness asked of PyBullet [N/m], surface height [m]; tool at -0.335)
UNKNOWN_ENVIRONMENTS = ((2000.0, -0.336), (5000.0, -0.338), (20000.0, -0.339))
SLOPE_FORCE = 0.5  # [N] f_d on the slope: light contact kept (0.3 N lost it 20 % of the slide, 1 N pressed harder)


@dataclass
class ContactStudy:
    """``ilc`` {(law, initial): IlcRun}; ``environments`` [(Environment, IlcRun)]; the slope with the paper law's
    learnt (B_d, K_d) [SI] from the simulation set.
    """

    ilc: dict[tuple[str, float], IlcRun] = field(default_factory=dict)
    environments: list[tuple[Environment, IlcRun]] = field(default_factory=list)
    slope: SlopeRun | None = None
    slope_impedance: tuple[float, float] = (0.0, 0.0)


def run_contact_study(iterations: int = 40, improved_iterations: int = 15, progress=print,
                      tick=None) -> ContactStudy:
    """Everything in-process and deterministic. ``progress(text)`` hears what runs, ``tick()`` each trial."""
    kin = HexaKinematics()
    study = ContactStudy()
    for law, n, keep in (("gradient", iterations, (1, 10, 20, iterations)),
                         ("normalised", improved_iterations, (1, 5, 10, improved_iterations))):
        for initial in (1.0, 5.0):
            progress(f"ILC, {law} law, B_d^1 = K_d^1 = {initial:g} (paper units), {n} iterations ...")
            study.ilc[(law, initial)] = run_ilc(initial, IlcParams(law=law), n, keep=keep, kinematics=kin,
                                                progress=lambda k: tick and tick())
    for stiffness, height in UNKNOWN_ENVIRONMENTS:
        env = Environment(kind="flat", height=height, stiffness=stiffness)
        progress(f"ILC (normalised) on an obstacle of {stiffness:.0f} N/m at z = {height * 1e3:.0f} mm ...")
        study.environments.append((env, run_ilc(1.0, IlcParams(law="normalised"), improved_iterations,
                                                ContactConfig(environment=env), keep=(), kinematics=kin,
                                                progress=lambda k: tick and tick())))
    last = study.ilc[("gradient", 1.0)].logs[-1]
    study.slope_impedance = (float(last.next_damping[2]), float(last.next_stiffness[2]))
    progress(f"hybrid control on a slope of {SLOPE.slope} rad (Fig. 25) with the learnt B_d, K_d ...")
    study.slope = run_slope(*study.slope_impedance, force_desired=SLOPE_FORCE, kinematics=kin)
    return study


def _first_below(run: IlcRun, bound: float) -> int | None:
    return next((log.iteration for log in run.logs if log.final_force[2] <= bound), None)


def write_contact_report(study: ContactStudy, folder: Path) -> list[Path]:
    """CSV and PNG of the study in ``folder``; returns the files written."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    path = folder / "ilc_iterations.csv"
    rows = [[law, initial, log.iteration, log.damping[2], log.stiffness[2], log.peak_force[2], log.final_force[2],
             log.position_error[2], log.beta[0], log.beta[1], log.check[0][2], log.check[1][2], "; ".join(log.notes)]
            for (law, initial), run in study.ilc.items() for log in run.logs]
    write_csv(path, ["law", "initial_paper_units", "iteration", "damping_Ns_per_m", "stiffness_N_per_m",
                     "peak_force_N", "final_force_N", "position_error_rms_m", "beta_B", "beta_K", "eq33_B", "eq33_K",
                     "notes"], rows)
    out.append(path)
    path = folder / "ilc_table4.csv"
    rows = []
    for name, paper in PAPER_TABLE4.items():
        for law in ("gradient", "normalised"):
            run = study.ilc[(law, paper["initial"])]
            last = run.logs[-1]
            rows.append([name, law, len(run.logs), PAPER_BETAS[0] if law == "gradient" else "",
                         PAPER_BETAS[1] if law == "gradient" else "", paper["initial"], paper["initial"],
                         last.next_damping[2] / 1000.0, last.next_stiffness[2] / 1000.0, run.logs[0].peak_force[2],
                         last.final_force[2], last.peak_force[2], _first_below(run, 1.43), _first_below(run, 0.5),
                         paper["final_damping"], paper["final_stiffness"], paper["final_force"], run.wall_time])
    write_csv(path, ["set", "law", "iterations", "beta_B_s2_per_mm2", "beta_K_per_mm2", "initial_Bd_Ns_per_mm",
                     "initial_Kd_N_per_mm", "final_Bd_Ns_per_mm", "final_Kd_N_per_mm", "first_peak_force_N",
                     "final_force_N", "final_peak_force_N", "first_iteration_final_force_le_1.43N",
                     "first_iteration_final_force_le_0.5N", "paper_final_Bd", "paper_final_Kd", "paper_final_force_N",
                     "wall_time_s"], rows)
    out.append(path)
    path = folder / "ilc_environments.csv"
    rows = [[env.stiffness, env.height, run.logs[0].peak_force[2], run.logs[-1].final_force[2],
             run.logs[-1].peak_force[2], run.logs[-1].next_damping[2], run.logs[-1].next_stiffness[2]]
            for env, run in study.environments]
    write_csv(path, ["stiffness_N_per_m", "surface_height_m", "first_peak_force_N", "final_force_N",
                     "final_peak_force_N", "final_Bd_Ns_per_m", "final_Kd_N_per_m"], rows)
    out.append(path)
    if study.slope is not None:
        run = study.slope.run
        path = folder / "slope.csv"
        write_csv(path, ["t_s", "x_d", "z_d", "x_c", "z_c", "Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "true_Fz"],
                  np.column_stack([run.time, run.desired[:, 0], run.desired[:, 2], run.current[:, 0],
                                   run.current[:, 2], run.force, run.torque, run.true_force[:, 2]]).tolist())
        out.append(path)
    figures = {"ilc_force.png": lambda p: report.plot_ilc_force(p, study.ilc),
               "ilc_parameters.png": lambda p: report.plot_ilc_parameters(p, study.ilc)}
    if study.slope is not None:
        figures["slope.png"] = lambda p: report.plot_slope(p, study.slope.run, PAPER_SLOPE)
    for name, plot in figures.items():
        plot(folder / name)
        out.append(folder / name)
    return out


def format_contact_tables(study: ContactStudy) -> str:
    """Table 4 side by side with the paper's, the environments and the slope, as text."""
    lines = ["Table 4 analogue (B_d in N s/mm, K_d in N/mm as the paper; forces in N: the first trial's peak, the last "
             "trial's final = mean over its last 0.5 s, and its peak)",
             "set         law         its  initial  final B_d  final K_d   first peak  final F  (peak)  "
             "<=1.43N at  <=0.5N at | paper: B_d    K_d      F"]
    for name, paper in PAPER_TABLE4.items():
        for law in ("gradient", "normalised"):
            run = study.ilc[(law, paper["initial"])]
            last = run.logs[-1]
            lines.append(f"{name:11s} {law:10s} {len(run.logs):4d} {paper['initial']:7g} "
                         f"{last.next_damping[2] / 1e3:10.4f} {last.next_stiffness[2] / 1e3:10.5f} "
                         f"{run.logs[0].peak_force[2]:11.2f} {last.final_force[2]:8.3f} ({last.peak_force[2]:5.2f}) "
                         f"{_first_below(run, 1.43)!s:>10} {_first_below(run, 0.5)!s:>10} | "
                         f"{paper['final_damping']:8.4f} {paper['final_stiffness']:8.4f} {paper['final_force']:7.4f}")
    lines += ["", "Unknown obstacles (normalised law): stiffness [N/m], height [mm] -> first peak, final force [N]"]
    for env, run in study.environments:
        lines.append(f"  {env.stiffness:7.0f} N/m at {env.height * 1e3:6.1f} mm: first peak "
                     f"{run.logs[0].peak_force[2]:6.2f} N, final {run.logs[-1].final_force[2]:.3f} N after "
                     f"{len(run.logs)} iterations")
    if study.slope is not None:
        s = study.slope
        lines += ["", f"Fig. 25 analogue: slope {SLOPE.slope} rad, B_d = {study.slope_impedance[0]:.1f} N s/m, "
                      f"K_d = {study.slope_impedance[1]:.2f} N/m, f_d = {SLOPE_FORCE} N: sliding, max |F| "
                      f"{s.max_force:.3f} N (paper {PAPER_SLOPE['max_force']}), max |T| {s.max_torque:.4f} N m (paper "
                      f"{PAPER_SLOPE['max_torque']}), in contact {100 * s.contact_share:.0f} % of the time, RMS "
                      f"position error x {s.rms_error[0] * 1e3:.2f} mm, y {s.rms_error[1] * 1e3:.2f} mm; the touch "
                      f"before it peaks at {s.touch_force:.2f} N"]
    return "\n".join(lines)
