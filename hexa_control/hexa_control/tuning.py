"""PID tuning from an identified motor model, eq. (24) (Section III.A).

* :func:`ziegler_nichols`: the paper's rule, in the ultimate-gain variant WITH THE SAMPLING DELAY (OUR CHOICE; the
  paper only says "Ziegler-Nichols in Simulink"). Eq. (24) alone, c / (s^2 + a s + b), never reaches -180 deg of
  phase, so a continuous loop has no ultimate gain; the digital loop has one: the model discretised for the
  zero-order hold (python-control ``c2d``) with ``delay_samples`` periods of computation and transport delay.
  Ku is its gain margin (``control.stability_margins``), Tu = 2 pi / the phase-crossover frequency, and the
  classic table gives kp = 0.6 Ku, Ti = Tu / 2, Td = Tu / 8.
* :func:`simc`: Skogestad's SIMC rule (J. Process Control 13, 2003) for a second-order plant with delay: the two
  poles of eq. (24) give k' = c / p_fast (the integrating gain when b -> 0) and tau2 = 1 / p_fast, the effective
  delay is theta = (delay_samples + 1/2) T (the hold's half period), and with the closed-loop time constant tau_c:
  Kc = 1 / (k' (tau_c + theta)), tau_I = min(1 / p_slow, 4 (tau_c + theta)), tau_D = tau2, converted from the
  series form to the parallel gains of :class:`~.pid.Pid`.
Gains in V/rad, V/(rad s) and V s/rad, as Table 2.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hexa_description.motors import MotorModel, PidGains

from .pid import PidParams

__all__ = ["DEFAULT_TAU_C", "RULES", "Tuning", "loop_margins", "simc", "tune", "ultimate_gain", "ziegler_nichols"]

RULES = ("zn", "simc")
DEFAULT_TAU_C = 0.02  # [s] SIMC's closed-loop time constant for these motors: see docs/control.md "Tuning"


@dataclass(frozen=True)
class Tuning:
    """Gains from a rule, and what the rule measured on the model (``details``: name -> value with unit)."""

    rule: str
    gains: PidGains
    details: dict[str, str]


def _check(model: MotorModel, period: float, delay_samples: int) -> None:
    if not (model.a > 0 and model.c > 0 and model.b >= 0 and model.a * model.a > 4 * model.b):
        raise ValueError(f"tuning needs a > 0, c > 0, 0 <= b < a^2/4 (two real stable poles), got {model}")
    if not period > 0 or delay_samples < 0:
        raise ValueError(f"need period > 0 s and delay_samples >= 0, got {period}, {delay_samples}")


def _sampled_plant(model: MotorModel, period: float, delay_samples: int):
    """Eq. (24) behind a zero-order hold of ``period`` [s] and ``delay_samples`` periods of delay (python-control)."""
    import control  # here, not at the top: `hexa tune --help` needs RULES, not python-control's 1 s import

    _check(model, period, delay_samples)
    plant = control.c2d(control.tf([model.c], [1.0, model.a, model.b]), period, method="zoh")
    return plant * control.tf([1.0], [1.0] + [0.0] * delay_samples, period)


def ultimate_gain(model: MotorModel, period: float, delay_samples: int = 1) -> tuple[float, float]:
    """(Ku [V/rad], Tu [s]) of the sampled loop: eq. (24) behind a zero-order hold of ``period`` [s] and
    ``delay_samples`` periods of delay, under proportional control.
    """
    import control

    gm, _, _, wcg, _, _ = control.stability_margins(_sampled_plant(model, period, delay_samples), method="frd")
    if not (math.isfinite(gm) and math.isfinite(wcg) and wcg > 0):
        raise ValueError(f"the sampled loop of {model} has no finite ultimate gain")
    return float(gm), 2 * math.pi / float(wcg)


def loop_margins(model: MotorModel, gains: PidGains, period: float, delay_samples: int = 1,
                 derivative_cutoff_hz: float = PidParams().derivative_cutoff_hz) -> tuple[float, float]:
    """(gain margin, phase margin [deg]) of the loop as :class:`~.pid.Pid` runs it: eq. (24) behind the hold and
    ``delay_samples`` periods of delay, under kp e + an integral that enters the output one sample late + kd on the
    measured velocity through its first-order low-pass of ``derivative_cutoff_hz``.
    """
    import control

    alpha = period / (period + 1.0 / (2 * math.pi * derivative_cutoff_hz))
    pid = (control.tf([gains.kp], [1.0], period) + control.tf([gains.ki * period], [1.0, -1.0], period)
           + control.tf([gains.kd * alpha / period, -gains.kd * alpha / period], [1.0, alpha - 1.0], period))
    gm, pm, *_ = control.stability_margins(pid * _sampled_plant(model, period, delay_samples), method="frd")
    return float(gm), float(pm)


def ziegler_nichols(model: MotorModel, period: float, delay_samples: int = 1) -> Tuning:
    """Classic Ziegler-Nichols PID from the sampled loop's ultimate gain and period."""
    ku, tu = ultimate_gain(model, period, delay_samples)
    kp, ti, td = 0.6 * ku, tu / 2.0, tu / 8.0
    return Tuning("zn", PidGains(kp=kp, ki=kp / ti, kd=kp * td),
                  {"Ku": f"{ku:.2f} V/rad", "Tu": f"{tu * 1e3:.1f} ms",
                   "delay": f"{delay_samples} x {period * 1e3:g} ms"})


def simc(model: MotorModel, period: float, tau_c: float, delay_samples: int = 1) -> Tuning:
    """SIMC PID with closed-loop time constant ``tau_c`` [s] (tau_c = theta is SIMC's tight tuning)."""
    _check(model, period, delay_samples)
    if not tau_c > 0:
        raise ValueError(f"tau_c must be > 0 s, got {tau_c}")
    root = math.sqrt(model.a * model.a - 4 * model.b)
    p_fast = (model.a + root) / 2
    p_slow = 2 * model.b / (model.a + root)  # the small root, without cancellation
    k_int = model.c / p_fast                 # SIMC's k / tau1 with k = c / b, tau1 = 1 / p_slow
    theta = (delay_samples + 0.5) * period
    kc = 1.0 / (k_int * (tau_c + theta))
    tau_i = 4 * (tau_c + theta) if p_slow == 0 else min(1.0 / p_slow, 4 * (tau_c + theta))
    tau_d = 1.0 / p_fast
    return Tuning("simc", PidGains(kp=kc * (1 + tau_d / tau_i), ki=kc / tau_i, kd=kc * tau_d),
                  {"tau_c": f"{tau_c * 1e3:.1f} ms", "theta": f"{theta * 1e3:.1f} ms", "Kc": f"{kc:.2f} V/rad",
                   "tau_I": f"{tau_i * 1e3:.1f} ms", "tau_D": f"{tau_d * 1e3:.1f} ms"})


def tune(rule: str, model: MotorModel, period: float, tau_c: float = DEFAULT_TAU_C, delay_samples: int = 1) -> Tuning:
    """Dispatch on ``rule`` (one of RULES)."""
    if rule == "zn":
        return ziegler_nichols(model, period, delay_samples)
    if rule == "simc":
        return simc(model, period, tau_c, delay_samples)
    raise ValueError(f"rule must be one of {list(RULES)}, got {rule!r}")
