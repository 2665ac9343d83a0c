"""Voltage-driven DC gear motors at the gearbox output: torque from armature voltage and shaft speed.

J theta'' + B theta' + k theta = K i - tau_load and V = R i + K theta' (eqs. 20-23 with L neglected as in eq. 23),
so the torque the motor puts on its rotor is tau = K (V - K theta') / R - B theta' - k theta. J, K, B, k come from
Table 1 through :meth:`hexa_description.motors.MotorModel.dc_constants`; the rotor inertia J is a body of the
multibody plant, which integrates theta'' (hexa_sim.plant). The supply clamps V to +- the rated voltage.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexa_description import Motors
from hexa_description.motors import DcConstants, MotorModel

__all__ = ["DcMotorBank"]


@dataclass(frozen=True)
class DcMotorBank:
    """The six motors' constants as arrays (shape (6,)), optionally spread from motor to motor.

    Parameters
    ----------
    constants : tuple of DcConstants
        One per motor.
    voltage_limit : float
        Supply limit [V]; commands are clamped to +- this.
    """

    constants: tuple[DcConstants, ...]
    voltage_limit: float

    @classmethod
    def from_motors(cls, motors: Motors, spread: float = 0.0, rng: np.random.Generator | None = None
                    ) -> "DcMotorBank":
        """Motors of ``motors.yaml``; with ``spread`` > 0 each motor's Table 1 a and c are multiplied by
        (1 + spread * N(0, 1)) drawn from ``rng`` (a relative 1-sigma spread, at most 0.3), before the constants
        are derived.
        """
        if not 0.0 <= spread <= 0.3:
            raise ValueError(f"motor spread must be in [0, 0.3] (relative 1-sigma), got {spread}")
        if spread > 0.0 and rng is None:
            raise ValueError("a motor spread needs a random generator (seeded, for determinism)")
        choice = motors.dc_motor
        constants = []
        for m in motors.motors:
            model = m.model
            if spread > 0.0:
                fa, fc = 1.0 + spread * rng.standard_normal(2)
                model = MotorModel(a=model.a * max(fa, 0.1), b=model.b, c=model.c * max(fc, 0.1))
            constants.append(model.dc_constants(choice.resistance, choice.viscous_share))
        return cls(constants=tuple(constants), voltage_limit=motors.rated.voltage)

    def __post_init__(self) -> None:
        c = self.constants
        object.__setattr__(self, "inertia", np.array([x.inertia for x in c]))
        object.__setattr__(self, "_k", np.array([x.torque_constant for x in c]))
        object.__setattr__(self, "_r", np.array([x.resistance for x in c]))
        object.__setattr__(self, "_b", np.array([x.damping for x in c]))
        object.__setattr__(self, "_spring", np.array([x.spring for x in c]))

    def models(self) -> tuple[MotorModel, ...]:
        """The unloaded (a, b, c) of eq. (24) of each motor of this bank (the truth a system identification
        should find on an unloaded motor).
        """
        return tuple(x.model() for x in self.constants)

    def clamp(self, voltage: np.ndarray) -> np.ndarray:
        """Armature voltages [V] the supply delivers: clamped to +- ``voltage_limit``."""
        return np.clip(voltage, -self.voltage_limit, self.voltage_limit)

    def torque(self, voltage: np.ndarray, theta: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Torque on the rotors [N m] at (clamped) voltages [V], angles [rad] and speeds [rad/s] (eqs. 20-22)."""
        current = (voltage - self._k * omega) / self._r          # eq. (21) with L = 0 (eq. 23)
        # eq. (20); Table 1's b is a weak spring toward theta = 0, the arm horizontal (0.4 mN m at home: negligible)
        return self._k * current - self._b * omega - self._spring * theta
