"""The position-control study of the paper (Sections III.A-B, IV.A, V.A; Tables 1-3, Figs. 16-21), end to end on
the PyBullet plant: identify the six motors (unloaded, and on the assembled robot), tune them (Ziegler-Nichols and
SIMC), compare step responses, then track the helix in each PID mode. What ``hexa experiment position`` and
``make demo`` run; :func:`write_report` puts the tables (CSV) and figures (PNG) into a report folder.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

from hexa_description import load_motors
from hexa_description.motors import MotorModel, PidGains
from hexa_kinematics import HexaKinematics
from hexa_sim.plant import HexaPlant, PlantConfig

from ..pid import PidParams
from ..position_loop import MODES
from ..sysid import ChirpParams, Identification, Sweep
from ..tuning import DEFAULT_TAU_C, RULES, Tuning, loop_margins, tune
from . import report
from .motor_experiments import StepResponse, identify, step_response
from .position_experiment import HelixRun, PositionExperiment, run_helix

__all__ = ["PAPER_TABLE3", "StudyConfig", "StudyResult", "format_tables", "helix_gains", "run_study", "study_gains",
           "write_csv", "write_report"]


@dataclass(frozen=True)
class StudyConfig:
    """The study's choices. ``unloaded``: a sweep biased so the bare motor turns one way throughout (its friction is
    then a constant); ``assembled``: a sweep about the home pose with a hold (the arm must stay in the workspace);
    tuning ``rule`` and SIMC's ``tau_c`` [s] give the helix's gains; ``period`` [s] is the loops' (the graph's
    200 Hz); ``step`` [rad] the step-response size.
    """

    period: float = 0.005
    unloaded: ChirpParams = field(default_factory=lambda: ChirpParams(amplitude=3.0, bias=6.0, hold_gain=0.0,
                                                                      f_start=0.5, f_end=10.0))
    assembled: ChirpParams = field(default_factory=lambda: ChirpParams(amplitude=3.0, hold_gain=20.0, f_start=1.0,
                                                                       f_end=10.0))
    rule: str = "simc"
    tau_c: float = DEFAULT_TAU_C
    delay_samples: int = 1
    step: float = 0.1
    helix: PositionExperiment = field(default_factory=PositionExperiment)
    modes: tuple[str, ...] = MODES


@dataclass
class StudyResult:
    truth: tuple[MotorModel, ...]                 # the plant's unloaded (a, b, c) per motor
    table1: tuple[MotorModel, ...]                # the paper's
    unloaded: list[tuple[Sweep, Identification]]
    assembled: list[tuple[Sweep, Identification]]
    table2: tuple[PidGains, ...]                  # the paper's gains
    tunings: dict[str, list[Tuning]]              # rule -> per motor, from the unloaded identification
    steps: dict[str, list[StepResponse]]          # "table2" and each rule -> per motor
    margins: dict[str, list[tuple[float, float]]]  # as steps: (gain margin, phase margin [deg]) on the model
    gains: list[PidParams]                        # the helix's
    helix: dict[str, HelixRun] = field(default_factory=dict)


# Table 3 of the paper per motor 1-6: (normal PID, double-loop PID) for MSE [deg^2], MAE [deg], NRMSE
PAPER_TABLE3 = {
    "mse": ((1.64230, 0.95313, 1.39438, 0.93740, 1.21030, 0.85714),
            (0.24507, 0.22764, 0.23438, 0.22605, 0.23187, 0.22733)),
    "mae": ((1.00289, 0.82670, 0.95088, 0.82503, 0.90147, 0.82351),
            (0.33689, 0.33918, 0.33019, 0.33611, 0.33084, 0.34077)),
    "nrmse": ((0.01917, 0.01460, 0.01468, 0.01203, 0.01343, 0.01135),
              (0.00728, 0.00698, 0.00594, 0.00583, 0.00585, 0.00577))}


def helix_gains(models: list[MotorModel], gains: list[PidGains], period: float) -> list[PidParams]:
    """PID parameters for the helix: the tuned gains, kff = a/c of the identified model (eq. 24's steady speed),
    the loops' rate.
    """
    return [PidParams.from_gains(g, kff=m.a / m.c, rate_hz=1.0 / period) for m, g in zip(models, gains, strict=True)]


def study_gains(models: list[MotorModel], config: StudyConfig | None = None) -> list[PidParams]:
    """The helix's PID parameters for ``models`` by the study's rule (what run_study uses on its identified models;
    tests and benchmarks call it on Table 1's).
    """
    cfg = config or StudyConfig()
    return helix_gains(models, [tune(cfg.rule, m, cfg.period, cfg.tau_c, cfg.delay_samples).gains for m in models],
                       cfg.period)


def run_study(config: StudyConfig | None = None, progress=print) -> StudyResult:
    """Everything, in-process and deterministic. ``progress(text)`` hears what runs."""
    cfg = config or StudyConfig()
    motors = load_motors()
    table2 = [m.pid for m in motors.motors]
    hold = PidParams.from_gains(table2[0], rate_hz=1.0 / cfg.period)
    unloaded_plant = PlantConfig(mechanism="rotors_only", ft_noise_scale=0.0)
    with HexaPlant(unloaded_plant) as plant:
        truth = plant.motors.models()
    progress("identifying the six unloaded motors (biased sine sweeps) ...")
    unloaded = identify(unloaded_plant, cfg.unloaded, hold, cfg.period)
    progress("identifying them on the assembled robot (one at a time, the others holding) ...")
    assembled = identify(PlantConfig(ft_noise_scale=0.0), cfg.assembled, hold, cfg.period)
    models = [fit.model for _, fit in unloaded]
    tunings = {rule: [tune(rule, m, cfg.period, cfg.tau_c, cfg.delay_samples) for m in models] for rule in RULES}
    progress("step responses of Table 2's gains and the tuned ones ...")
    plant = PlantConfig(ft_noise_scale=0.0)
    steps = {"table2": [step_response(plant, i, table2[i], cfg.step, period=cfg.period) for i in range(6)]}
    for rule in RULES:
        steps[rule] = [step_response(plant, i, tunings[rule][i].gains, cfg.step, period=cfg.period) for i in range(6)]
    gains = helix_gains(models, [t.gains for t in tunings[cfg.rule]], cfg.period)
    sets = {"table2": table2, **{rule: [t.gains for t in tunings[rule]] for rule in RULES}}
    margins = {name: [loop_margins(m, g, cfg.period, cfg.delay_samples) for m, g in zip(models, gs, strict=True)]
               for name, gs in sets.items()}
    result = StudyResult(truth=truth, table1=tuple(m.model for m in motors.motors), unloaded=unloaded,
                         assembled=assembled, table2=tuple(table2), tunings=tunings, steps=steps, margins=margins,
                         gains=gains)
    kin = HexaKinematics()
    for mode in cfg.modes:
        progress(f"helix in mode {mode} ...")
        result.helix[mode] = run_helix(mode, gains, experiment=cfg.helix, kinematics=kin)
    return result


def write_csv(path: Path, header: list[str], rows) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def write_report(result: StudyResult, folder: Path) -> list[Path]:
    """Tables 1-3 analogues as CSV and the figures as PNG in ``folder``; returns the files written."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    path = folder / "position_table1_sysid.csv"
    rows = []
    for i in range(6):
        u, a = result.unloaded[i][1], result.assembled[i][1]
        t, p = result.truth[i], result.table1[i]
        rows.append([i + 1, t.a, t.b, t.c, p.a, p.b, p.c, u.model.a, u.model.b, u.model.c, u.friction + u.load,
                     u.fit_percent, u.residual_rms, a.model.a, a.model.b, a.model.c, a.friction, a.load,
                     a.fit_percent, a.residual_rms])
    write_csv(path, ["motor", "true_a", "true_b", "true_c", "table1_a", "table1_b", "table1_c", "unloaded_a",
                     "unloaded_b", "unloaded_c", "unloaded_friction_plus_load_V", "unloaded_fit_percent",
                     "unloaded_residual_rms_rad", "assembled_a", "assembled_b", "assembled_c", "assembled_friction_V",
                     "assembled_load_V", "assembled_fit_percent", "assembled_residual_rms_rad"], rows)
    out.append(path)
    path = folder / "position_table2_gains.csv"
    rows = []
    for name, responses in result.steps.items():
        for i, r in enumerate(responses):
            g = result.table2[i] if name == "table2" else result.tunings[name][i].gains
            gm, pm = result.margins[name][i]
            rows.append([name, i + 1, g.kp, g.ki, g.kd, gm, pm, r.overshoot, r.settling_time, r.steady_state_error])
    write_csv(path, ["gains", "motor", "kp", "ki", "kd", "gain_margin", "phase_margin_deg", "overshoot_percent",
                     "settling_time_s", "steady_state_error_rad"], rows)
    out.append(path)
    path = folder / "position_table3.csv"
    rows = []
    for mode, run in result.helix.items():
        tab = run.table()
        for i in range(6):
            rows.append([mode, i + 1, tab.mse[i], tab.mae[i], tab.nrmse[i], run.loops[i], run.corrections[i]])
    write_csv(path, ["mode", "motor", "mse_deg2", "mae_deg", "nrmse", "loops", "corrections"], rows)
    out.append(path)
    figures = {"position_sysid.png": lambda p: report.plot_sysid(p, {"unloaded": result.unloaded,
                                                                     "assembled": result.assembled}),
               "position_steps.png": lambda p: report.plot_steps(p, result.steps),
               "position_helix.png": lambda p: report.plot_helix_modes(p, result.helix)}
    for name, plot in figures.items():
        plot(folder / name)
        out.append(folder / name)
    return out


def format_tables(result: StudyResult) -> str:
    """Tables 1-3 analogues as text."""
    lines = ["Table 1 analogue: eq. (24) per motor, the plant's unloaded truth (= Table 1) vs identified",
             "motor   true a    true c  | unloaded a (err)      c (err)       b    fit  residual | assembled a     c"
             "     b     fit  residual [rad]"]
    for i in range(6):
        t, u, a = result.truth[i], result.unloaded[i][1], result.assembled[i][1]
        lines.append(f"{i + 1:5d} {t.a:8.2f} {t.c:8.2f}  | {u.model.a:8.2f} ({100 * (u.model.a / t.a - 1):+5.1f}%) "
                     f"{u.model.c:7.2f} ({100 * (u.model.c / t.c - 1):+5.1f}%) {u.model.b:6.3f} {u.fit_percent:6.2f}% "
                     f"{u.residual_rms:8.5f} | {a.model.a:7.2f} {a.model.c:6.2f} {a.model.b:6.1f} "
                     f"{a.fit_percent:6.1f}% {a.residual_rms:8.5f}")
    lines += ["", "Table 2 analogue: gains [V/rad, V/(rad s), V s/rad] and 0.1 rad step responses on the robot",
              "(margins of the sampled loop with one period of delay, on the identified unloaded model)",
              "gains    motor      kp        ki      kd    GM     PM   overshoot  settling(5%)  ss error [counts]"]
    res = load_motors().encoder_resolution
    for name, responses in result.steps.items():
        for i, r in enumerate(responses):
            g = result.table2[i] if name == "table2" else result.tunings[name][i].gains
            gm, pm = result.margins[name][i]
            lines.append(f"{name:7s} {i + 1:5d} {g.kp:9.2f} {g.ki:9.2f} {g.kd:7.3f} {gm:5.2f} {pm:5.1f} "
                         f"{r.overshoot:9.1f}% {r.settling_time:10.3f} s {r.steady_state_error / res:12.2f}")
    lines += ["", "Table 3 analogue: helix, encoder angle vs desired; MSE [deg^2], MAE [deg], NRMSE = RMSE / range",
              "mode          motor      MSE       MAE     NRMSE   corrections"]
    for mode, run in result.helix.items():
        tab = run.table()
        for i in range(6):
            lines.append(f"{mode:12s} {i + 1:5d} {tab.mse[i]:9.4f} {tab.mae[i]:9.4f} {tab.nrmse[i]:9.5f} "
                         f"{run.corrections[i]:8d}")
    return "\n".join(lines)

