"""Six independent DC motors with the identified model of eq. (24), integrated exactly (zero-order hold).

theta(s)/V(s) = c / (s^2 + a s + b) (Table 1, theta in rad at the gearbox output, V in volts), i.e.
theta'' = -a theta' - b theta + c V. With L neglected as in eq. (23) this is also the DC motor of eqs.
(20)-(21) (b = 0 for an ideal motor; the identified b absorbs a weak restoring load). Encoder quantisation
and the supply's voltage limit are applied here; the plant's other disturbances come with the PyBullet model.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from hexa_description import Motors

__all__ = ["MotorBank", "quantise"]


def quantise(theta: np.ndarray, resolution: float) -> np.ndarray:
    """Encoder reading [rad]: whole counts of ``resolution`` (an incremental encoder counts edges: floor)."""
    return np.floor(np.asarray(theta) / resolution) * resolution


@dataclass
class MotorBank:
    """State and exact discrete dynamics of the six motors.

    Parameters
    ----------
    motors : Motors
        From :func:`hexa_description.load_motors`.
    dt : float
        Integration step [s] (> 0).
    theta0 : array_like, (6,)
        Initial output angles [rad].
    """

    motors: Motors
    dt: float
    theta0: np.ndarray

    def __post_init__(self) -> None:
        if not self.dt > 0:
            raise ValueError(f"require dt > 0, got {self.dt}")
        theta0 = np.asarray(self.theta0, dtype=float)
        if theta0.shape != (6,) or not np.all(np.isfinite(theta0)):
            raise ValueError(f"theta0 must be 6 finite angles, got {theta0}")
        self.voltage_limit = self.motors.rated.voltage
        # per motor: x = [theta, omega], x' = [[0, 1], [-b, -a]] x + [0, c] V, eq. (24); ZOH over dt.
        # Stored as (row, column) arrays of shape (6,) so a step is a few vector operations.
        Ad = np.empty((6, 2, 2))
        Bd = np.empty((6, 2))
        for k, m in enumerate(self.motors.motors):
            M = np.zeros((3, 3))
            M[0, 1] = 1.0
            M[1, 0], M[1, 1], M[1, 2] = -m.model.b, -m.model.a, m.model.c
            E = expm(M * self.dt)
            Ad[k], Bd[k] = E[:2, :2], E[:2, 2]
        self._a00, self._a01, self._a10, self._a11 = Ad[:, 0, 0], Ad[:, 0, 1], Ad[:, 1, 0], Ad[:, 1, 1]
        self._b0, self._b1 = Bd[:, 0], Bd[:, 1]
        self.theta = theta0.copy()
        self.omega = np.zeros(6)
        self.time = 0.0

    def step(self, voltage: np.ndarray, steps: int = 1) -> None:
        """Advance ``steps`` steps holding armature voltages [V], clamped to the supply's +- limit.

        NaN or a wrong shape is refused.
        """
        v = np.asarray(voltage, dtype=float)
        if v.shape != (6,) or not np.all(np.isfinite(v)):
            raise ValueError(f"voltage must be 6 finite values [V], got {v}")
        v = np.clip(v, -self.voltage_limit, self.voltage_limit)
        u0, u1 = self._b0 * v, self._b1 * v
        theta, omega = self.theta, self.omega
        for _ in range(steps):
            theta, omega = self._a00 * theta + self._a01 * omega + u0, self._a10 * theta + self._a11 * omega + u1
        self.theta, self.omega = theta, omega
        self.time += steps * self.dt

    @property
    def rotor_velocity(self) -> np.ndarray:
        """Output shaft speeds [rad/s] (the name the PyBullet plant uses too)."""
        return self.omega.copy()

    def encoder(self) -> np.ndarray:
        """Quantised angles [rad], what the encoders report."""
        return quantise(self.theta, self.motors.encoder_resolution)
