"""Impedance control in the position-based form of Fig. 5 (Section III.C, eqs. 25-26), per Cartesian axis.

The force error drives a compliance offset x_i of the plate; the position loops track x_r = x_d + S x_i. With
x_c tracking x_r, x_d - x_c = -S x_i, so eq. (25), M_d (x_d'' - x_c'') + B_d (x_d' - x_c') + K_d (x_d - x_c)
= f_e with f_e = f_d - f_a, becomes on the force-controlled axes

    M_d x_i'' + B_d x_i' + K_d x_i = f_a - f_d                                       (eq. 25)

f_a is the wrench the environment exerts on the plate (the F/T sensor's reading after a tare, rotated to {O}):
pressing down on a surface, f_a,z > 0 and x_i,z grows, so a growing contact force moves the plate away from the
surface. Integrated by backward Euler (unconditionally stable for positive M, B, K at any rate).

Axis selection (Raibert and Craig [18]): S = diag(selection) in a task frame {T} (rotation ``task_frame`` of
{O}); 1 = force (impedance) controlled, 0 = position controlled. Fisher and Mujtaba [29] showed that Raibert
and Craig's joint-space selection J^-1 S J mixes the two subspaces; here the selection is applied to Cartesian
offsets in an orthonormal task frame before the full inverse kinematics, so position and force axes stay the
orthogonal complements they are meant to be (OUR CHOICE of the correction).

Units (REP-103): translations m, N, kg, N s/m, N/m; rotations rad, N m, kg m^2, N m s/rad, N m/rad; the
rotational offsets are small-angle increments of the Euler angles of eq. (1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_description import Geometry, Motors, load_ft_sensor, load_motors
from hexa_msgs_py.spec import spec

__all__ = ["ZETA_POLICIES", "ImpedanceParams", "Admittance", "apparent_inertia", "damping_ratio", "impedance_defaults",
           "project_zeta"]

ZETA_POLICIES = ("project", "reject")
_SIX = 6


def _six(name: str, values, low: float, high: float) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (_SIX,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be 6 finite values [x, y, z, alpha, beta, gamma], got {list(values)}")
    if np.any(arr < low) or np.any(arr > high):
        raise ValueError(f"{name} = {arr.tolist()} must lie in [{low}, {high}]")
    return arr


@dataclass(frozen=True)
class ImpedanceParams:
    """Impedance of eq. (25) per axis [x, y, z, alpha, beta, gamma] of the task frame.

    ``mass`` defaults to 1 here; the supervisor node and the experiments replace it with the plate's apparent
    inertia (:func:`apparent_inertia`). B_d and K_d default to the paper's simulation start B_d^1 = K_d^1 = 1 in
    its units (N s/mm, N/mm; see docs/paper.md, "Force control"), i.e. 1000 N s/m and 1000 N/m.
    """

    mass: tuple = spec((1.0,) * 6, "M_d per axis [kg | kg m^2] (default: the plate's apparent inertia)")
    damping: tuple = spec((1000.0, 1000.0, 1000.0, 1.0, 1.0, 1.0), "B_d per axis [N s/m | N m s/rad]")
    stiffness: tuple = spec((1000.0, 1000.0, 1000.0, 1.0, 1.0, 1.0), "K_d per axis [N/m | N m/rad]")
    force_desired: tuple = spec((0.0,) * 6, "f_d per axis in the task frame [N | N m] (on the plate)")
    selection: tuple = spec((0.0,) * 6, "1 = force (impedance) controlled axis, 0 = position (default: all position)")
    task_frame: tuple = spec((0.0, 0.0, 0.0), "task frame {T} in {O}: Euler angles alpha, beta, gamma [rad] (ZYX)")
    zeta_min: float = spec(1.1, "lower bound of the damping ratio of eq. (26) (the paper: zeta > 1)", low=1.0,
                           high=1000.0)
    zeta_max: float = spec(1e4, "upper bound of the damping ratio of eq. (26)", low=1.0, high=1e9)
    zeta_policy: str = spec("project", "a (B_d, K_d) outside the zeta bounds: 'project' K_d onto them, or 'reject'",
                            choices=ZETA_POLICIES)
    max_offset: float = spec(0.03, "clamp of the translational compliance offset |x_i| [m]", low=0.0, high=0.2)

    def __post_init__(self) -> None:
        m = _six("mass", self.mass, 1e-6, 1e4)
        b = _six("damping", self.damping, 0.0, 1e6)
        k = _six("stiffness", self.stiffness, 0.0, 1e7)
        _six("force_desired", self.force_desired, -200.0, 200.0)
        sel = _six("selection", self.selection, 0.0, 1.0)
        if not np.all((sel == 0.0) | (sel == 1.0)):
            raise ValueError(f"selection must hold 0 (position) or 1 (force) per axis, got {sel.tolist()}")
        frame = np.asarray(self.task_frame, dtype=float)
        if frame.shape != (3,) or not np.all(np.isfinite(frame)):
            raise ValueError(f"task_frame must be 3 finite Euler angles [rad], got {list(self.task_frame)}")
        if not self.zeta_min < self.zeta_max:
            raise ValueError(f"need zeta_min < zeta_max, got {self.zeta_min}, {self.zeta_max}")
        if self.zeta_policy == "reject":
            zeta = damping_ratio(b, k, m)
            bad = sel.astype(bool) & ((zeta < self.zeta_min) | (zeta > self.zeta_max))
            if bad.any():
                raise ValueError(f"damping ratio zeta = B/(2 sqrt(K M)) (eq. 26) = {zeta[bad].round(3).tolist()} on "
                                 f"axes {np.flatnonzero(bad).tolist()} is outside [{self.zeta_min}, {self.zeta_max}]"
                                 " (zeta_policy 'reject'; 'project' would lower or raise K_d instead)")


def damping_ratio(damping, stiffness, mass) -> np.ndarray:
    """Zeta = B_d / (2 sqrt(K_d M_d)) per axis (eq. 26); inf where K_d = 0."""
    b, k, m = (np.asarray(v, dtype=float) for v in (damping, stiffness, mass))
    denominator = 2.0 * np.sqrt(k * m)
    return np.divide(b, denominator, out=np.full(np.broadcast(b, denominator).shape, np.inf), where=denominator > 0)


def project_zeta(damping, stiffness, mass, zeta_min: float, zeta_max: float) -> tuple[np.ndarray, np.ndarray]:
    """K_d moved onto zeta_min <= zeta <= zeta_max (eq. 26) with B_d kept, and the mask of the axes changed.

    K_d is the one moved (OUR CHOICE): lowering the stiffness is the safe side for a stiff contact, and B_d is what
    the learning sets the contact force with.
    """
    b, k, m = (np.asarray(v, dtype=float) for v in (damping, stiffness, mass))
    k_high = (b / (2.0 * zeta_min)) ** 2 / m
    k_low = (b / (2.0 * zeta_max)) ** 2 / m
    out = np.clip(k, k_low, k_high)
    return out, ~np.isclose(out, k, rtol=1e-12, atol=0.0)


def apparent_inertia(geometry: Geometry, motors: Motors, jacobian: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """The plate's apparent inertia per axis [kg, kg, kg, kg m^2 x3] at one pose: the diagonal of
    M_x = J^T diag(I_i) J + M_plate with J = d theta / d[v; omega] = J_theta^-1 J_x (``jacobian`` = the
    (J_x, diag J_theta) of :meth:`HexaKinematics.jacobian`), I_i the rotor inertia reflected to the output plus
    the arm's about its axis, and M_plate the rigid plate + F/T sensor + tool (rods left out: 4 % of the total).
    """
    jx, jt = jacobian
    jac = jx / jt[:, None]
    inertia = geometry.inertia
    arm = inertia.arm.inertia_diag[1] + inertia.arm.mass * inertia.arm_com ** 2
    chain = np.array([c.inertia for c in motors.dc_constants()]) + arm
    sensor_mass = load_ft_sensor().mass
    body_mass = inertia.plate.mass + sensor_mass + inertia.tool.mass
    rot = inertia.plate.inertia_diag + inertia.ft_sensor_inertia + inertia.tool.inertia_diag
    for mass, offset in ((sensor_mass, inertia.ft_sensor_offset), (inertia.tool.mass, inertia.tool_offset)):
        r = np.asarray(offset, dtype=float)
        rot = rot + mass * (r @ r - r ** 2)  # parallel axes about {P}'s origin
    return np.diag(jac.T @ np.diag(chain) @ jac) + np.concatenate([[body_mass] * 3, rot])


def impedance_defaults(kinematics, **overrides) -> ImpedanceParams:
    """ImpedanceParams with M_d = the plate's apparent inertia at home (``kinematics`` a HexaKinematics), the rest
    from ``overrides`` or the defaults: what the supervisor node and the experiments use.
    """
    g = kinematics.geometry
    mass = apparent_inertia(g, load_motors(), kinematics.jacobian(g.home_pose))
    return ImpedanceParams(**{"mass": tuple(float(m) for m in mass), **overrides})


class Admittance:
    """The compliance offset x_i of eq. (25) in {O}: state x_i [m, rad] and its rate, stepped with f_a."""

    def __init__(self, params: ImpedanceParams) -> None:
        self.offset = np.zeros(_SIX)   # x_i in the task frame
        self.rate = np.zeros(_SIX)
        self.set_params(params)

    def set_params(self, params: ImpedanceParams) -> np.ndarray:
        """Take new parameters (the state is kept); returns the mask of axes whose K_d was projected."""
        self.params = params
        self.mass = np.asarray(params.mass, dtype=float)
        self.damping = np.asarray(params.damping, dtype=float)
        self.stiffness, projected = project_zeta(params.damping, params.stiffness, params.mass, params.zeta_min,
                                                 params.zeta_max)
        self.selection = np.asarray(params.selection, dtype=float)
        self._rot = Rotation.from_euler("ZYX", params.task_frame).as_matrix()
        return projected & self.selection.astype(bool)

    def set_impedance(self, damping: np.ndarray, stiffness: np.ndarray) -> None:
        """New B_d, K_d (from the learning; already within its bounds): K_d projected onto the zeta bounds."""
        self.damping = np.asarray(damping, dtype=float).copy()
        self.stiffness, _ = project_zeta(damping, stiffness, self.mass, self.params.zeta_min, self.params.zeta_max)

    @property
    def zeta(self) -> np.ndarray:
        return damping_ratio(self.damping, self.stiffness, self.mass)

    def to_task(self, vector6: np.ndarray) -> np.ndarray:
        """A 6-vector (force, torque or a pose increment) from {O} to the task frame."""
        return np.concatenate([self._rot.T @ vector6[:3], self._rot.T @ vector6[3:]])

    def to_base(self, vector6: np.ndarray) -> np.ndarray:
        return np.concatenate([self._rot @ vector6[:3], self._rot @ vector6[3:]])

    def reset(self) -> None:
        self.offset[:] = 0.0
        self.rate[:] = 0.0

    def force_error(self, wrench: np.ndarray) -> np.ndarray:
        """f_e = f_d - f_a in the task frame for a wrench f_a on the plate in {O} [N, N m]."""
        return np.asarray(self.params.force_desired, dtype=float) - self.to_task(wrench)

    def step(self, wrench: np.ndarray, dt: float, engaged: np.ndarray | None = None) -> np.ndarray:
        """Advance x_i by ``dt`` [s] under the plate's wrench f_a in {O}; returns S x_i in {O} [m, rad]. Force axes
        not ``engaged`` (6 bools; default all) keep x_i = 0 (a guarded approach before its touch).
        """
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be > 0 s, got {dt}")
        active = self.selection if engaged is None else self.selection * engaged
        drive = -self.force_error(wrench) * active   # f_a - f_d on the force axes (eq. 25)
        m, b, k = self.mass, self.damping, self.stiffness
        # backward Euler of m x'' + b x' + k x = drive
        self.rate = (m * self.rate + dt * (drive - k * self.offset)) / (m + dt * b + dt * dt * k)
        self.offset = (self.offset + dt * self.rate) * active
        self.rate *= active
        lim = self.params.max_offset
        norm = float(np.linalg.norm(self.offset[:3]))
        if norm > lim:
            self.offset[:3] *= lim / norm
        return self.to_base(self.offset)
