"""Inverse and forward kinematics, workspace and singularity of the Hexa robot (paper Section II).

Conventions: pose = [x, y, z, alpha, beta, gamma] of {P} in {O} (m, rad), R = Rz(alpha) Ry(beta) Rx(gamma)
(eq. 1); theta = the six arm angles (rad), positive downward as in eq. (3).

Choices and corrections of the paper, also listed in docs/paper.md:

* Coefficients of eq. (6). Substituting eq. (3) into eq. (5) with d = C_i - A_i gives
  ``a = (h^2 - l^2 - |d|^2) / (2 l)``, ``b = cos(lambda) d_x - sin(lambda) d_y``, ``c = -d_z`` for every chain.
  For chains 3-6 the paper's eqs. (8)-(10) (after their factor 2) carry the opposite sign on the y terms
  (``b = +-sqrt(3) y - x``): with lambda = 2pi/3, eq. (3) gives ``2b = -x - sqrt(3) y``. We use eq. (3) and
  check every solution by the closure |B_i - A_i| = h_i in the tests.
* Root of eq. (7). We write eq. (7) with atan2 (the paper's arctan loses the quadrant):
  ``theta = atan2(a c + s b sqrt(D), a b - s c sqrt(D))``, D = b^2 + c^2 - a^2, and take s = +1. That root is
  the knee-out working mode: ``c cos(theta) - b sin(theta) = -s sqrt(D) < 0`` means the arm tip B_i lies on the
  outer side of the line C_i A_i, so at home the arms point outward and down (about 27 deg) with the rods
  running inward to the plate. The other root folds the arm inward under the base.
* Eq. (14) is the distance between infinite lines; the rods are segments A_i B_i, so the collision check
  uses the segment-segment distance.
* The spherical-joint cone (Fig. 2) is measured about the rod direction at the home pose, fixed in {P};
  the universal-joint limit bounds the arm-rod angle of eqs. (12)-(13).
* Singularity. The paper's "power inspired measure" [8] is not defined there. We use the motion/force
  transmission indices of Wang, Liu et al. (power ratios, in [0, 1]): the input index of chain i is
  |cos| of the angle between the rod and the arm tip's velocity (the fraction of the motor's power that the
  rod can carry; 0 at a serial singularity), the output index is |cos| of the angle between the rod and the
  velocity of A_i when only motor i moves (0 at a parallel singularity, where J_x loses rank).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hexa_description import Geometry, load_geometry

from . import _kernels as K
from .errors import ForwardKinematicsError, WorkspaceError
from .fk_model import FkNetwork, default_weights_path
from .reports import SingularityReport, Violation, WorkspaceReport

__all__ = ["HexaKinematics"]

_PAIRS_1BASED = tuple((int(i) + 1, int(j) + 1) for i, j in K.PAIRS)
_FK_REASONS = {K.FK_NOT_CONVERGED: "Newton-Raphson did not converge",
               K.FK_SINGULAR: "the closure Jacobian is singular",
               K.FK_OTHER_BRANCH: "the solution is in another assembly mode (not knee-out)",
               K.FK_NONFINITE: "the arm angles are not finite"}


def _as_batch(values, name: str) -> tuple[np.ndarray, bool]:
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == 6:
        return np.ascontiguousarray(arr[None, :]), True
    if arr.ndim == 2 and arr.shape[1] == 6:
        return np.ascontiguousarray(arr), False
    raise ValueError(f"{name} must have shape (6,) or (N, 6), got {arr.shape}")


class HexaKinematics:
    """Kinematics of one Hexa robot.

    Parameters
    ----------
    geometry : Geometry, optional
        Default: :func:`hexa_description.load_geometry`.
    fk_weights : path, optional
        Forward-kinematics network weights (default: the file shipped with the package). Loaded on the first
        call to :meth:`forward`; refused if trained for another geometry.

    Examples
    --------
    >>> kin = HexaKinematics()
    >>> theta = kin.inverse(kin.geometry.home_pose)
    >>> bool(np.allclose(kin.forward(theta), kin.geometry.home_pose, atol=1e-10))
    True
    """

    #: Newton step below which forward kinematics has converged [m, rad]; the error after it is ~ its square.
    fk_tolerance = 1e-11
    fk_max_iterations = 20

    def __init__(self, geometry: Geometry | None = None, fk_weights: str | Path | None = None) -> None:
        self.geometry = geometry if geometry is not None else load_geometry()
        g = self.geometry
        lam = g.arm_angles
        lim = g.limits
        self._C = np.ascontiguousarray(g.base_joints)
        self._cl, self._sl = np.cos(lam), np.sin(lam)
        self._l = np.ascontiguousarray(g.arm_lengths)
        self._h = np.ascontiguousarray(g.rod_lengths)
        self._AP = np.ascontiguousarray(g.plate_joints)
        self._lim = np.array([lim.arm_angle[0], lim.arm_angle[1], -2.0, math.cos(lim.universal_angle[1]),
                              math.cos(lim.universal_angle[0]), g.rods.min_distance])
        # spherical joint axes: the rod direction (A_i -> B_i) at home, expressed in {P}
        self._axP = np.zeros((6, 3))
        home = np.array(g.home_pose, dtype=float)
        theta_home = self._solve(home[None, :])[0][0]
        R = np.empty((3, 3))
        A = np.empty((6, 3))
        B = np.empty((6, 3))
        K.plate_points(home, self._AP, R, A)
        for i in range(6):
            K.arm_tip(self._C, self._cl, self._sl, self._l, i, math.cos(theta_home[i]), math.sin(theta_home[i]), B)
        self._axP = np.ascontiguousarray(((B - A) / self._h[:, None]) @ R)
        self._lim[2] = math.cos(lim.spherical_cone)
        self._fk_weights = Path(fk_weights) if fk_weights else default_weights_path()
        self._net: FkNetwork | None = None

    # ------------------------------------------------------------------ inverse kinematics
    def _geo(self) -> tuple:
        return self._C, self._cl, self._sl, self._l, self._h, self._AP, self._axP, self._lim

    def _solve(self, poses: np.ndarray, detail: bool = False):
        n = poses.shape[0]
        theta = np.empty((n, 6))
        status = np.empty(n, dtype=np.int64)
        if detail:
            extra = (np.empty((n, 6)), np.empty((n, 6)), np.empty((n, 6)), np.empty((n, 15)))
            K.ik_serial(poses, *self._geo(), True, theta, status, *extra)
            return theta, status, extra
        if n >= 2 * K.CHUNK:
            K.ik_parallel(poses, *self._geo(), theta, status)
        else:
            dummy = np.empty((1, 1))
            K.ik_serial(poses, *self._geo(), False, theta, status, dummy, dummy, dummy, dummy)
        return theta, status, None

    def inverse(self, pose, *, valid_mask: bool = False):
        """Arm angles theta [rad] for plate pose(s) [m, rad], eqs. (1)-(7).

        Parameters
        ----------
        pose : array_like, (6,) or (N, 6)
            [x, y, z, alpha, beta, gamma] of {P} in {O}.
        valid_mask : bool
            Batch mode without raising: return ``(theta, mask)``; rows outside the workspace are NaN in theta
            and False in mask.

        Raises
        ------
        WorkspaceError
            (without ``valid_mask``) if a pose is not finite or breaks a condition of Section II.A.1; the
            message names the pose's row, the chain (or rod pair), the condition, the value and the limit.
        """
        poses, single = _as_batch(pose, "pose")
        theta, status, _ = self._solve(poses)
        bad = status != 0
        if valid_mask:
            theta[bad] = np.nan
            return (theta[0], bool(not bad[0])) if single else (theta, ~bad)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            report = self.check_workspace(poses[k])
            where = "" if single else f"pose[{k}] "
            raise WorkspaceError(f"{where}{poses[k].tolist()} is outside the workspace: "
                                 + "; ".join(map(str, report.violations)),
                                 list(report.violations), None if single else k)
        return theta[0] if single else theta

    def check_workspace(self, pose) -> WorkspaceReport:
        """Report all three workspace conditions of Section II.A.1 at one pose, without raising."""
        poses, single = _as_batch(pose, "pose")
        if not single:
            raise ValueError("check_workspace takes one pose of shape (6,); use inverse(..., valid_mask=True) "
                             "for batches")
        theta, status, (ratio, cos_cone, cos_u, dist) = self._solve(poses, detail=True)
        st = int(status[0])
        lim = self.geometry.limits
        violations: list[Violation] = []
        if st >> K.NONFINITE_BIT & 1:
            violations.append(Violation("mathematical", "finite", (), math.nan, "finite numbers"))
            nan6 = np.full(6, np.nan)
            return WorkspaceReport(poses[0], nan6, nan6, nan6, nan6, np.full(15, np.nan), _PAIRS_1BASED,
                                   tuple(violations))
        cone = np.where(np.isnan(theta[0]), np.nan, np.arccos(np.clip(cos_cone[0], -1, 1)))
        uang = np.where(np.isnan(theta[0]), np.nan, np.arccos(np.clip(cos_u[0], -1, 1)))
        for i in range(6):
            if st >> (4 * i) & 1:
                violations.append(Violation("mathematical", "eq11", (i + 1,), float(ratio[0, i]),
                                            "|a|/sqrt(b^2+c^2) <= 1 (eq. 11)"))
            if st >> (4 * i + 1) & 1:
                violations.append(Violation("joint_limits", "arm_angle", (i + 1,), float(theta[0, i]),
                                            f"[{lim.arm_angle[0]}, {lim.arm_angle[1]}] rad"))
            if st >> (4 * i + 2) & 1:
                violations.append(Violation("joint_limits", "spherical_cone", (i + 1,), float(cone[i]),
                                            f"<= Psi = {lim.spherical_cone} rad"))
            if st >> (4 * i + 3) & 1:
                violations.append(Violation("joint_limits", "universal_angle", (i + 1,), float(uang[i]),
                                            f"[{lim.universal_angle[0]}, {lim.universal_angle[1]}] rad"))
        for p, pair in enumerate(_PAIRS_1BASED):
            if st >> (K.COLLISION_BIT0 + p) & 1:
                violations.append(Violation("collision", "rod_distance", pair, float(dist[0, p]),
                                            f">= {self.geometry.rods.min_distance} m"))
        return WorkspaceReport(poses[0], theta[0], ratio[0], cone, uang, dist[0], _PAIRS_1BASED,
                               tuple(violations))

    # ------------------------------------------------------------------ velocity relation, singularity
    def jacobian(self, pose, theta=None) -> tuple[np.ndarray, np.ndarray]:
        """J_x (6, 6) and the diagonal of J_theta (6,) of ``J_x [v; omega] = J_theta theta_dot``.

        v [m/s] is the plate centre's velocity and omega [rad/s] the plate's angular velocity, both in {O};
        row i of J_x is [w_i^T, ((R A_i^P) x w_i)^T] with w_i = B_i - A_i. ``theta`` defaults to inverse(pose)
        (which raises WorkspaceError outside the workspace).
        """
        poses, single = _as_batch(pose, "pose")
        if not single:
            raise ValueError("jacobian takes one pose of shape (6,)")
        th = self.inverse(poses[0]) if theta is None else np.asarray(theta, dtype=float).reshape(6)
        Jx = np.empty((6, 6))
        jt = np.empty(6)
        K.jacobian_kernel(poses[0], np.ascontiguousarray(th), self._C, self._cl, self._sl, self._l, self._AP,
                          Jx, jt)
        return Jx, jt

    def twist_jacobian(self, pose, theta=None) -> np.ndarray:
        """J (6, 6) with [v; omega] = J theta_dot (J_x^-1 diag(J_theta)); its transpose maps a wrench on the plate
        [N, N m] in {O} to the arm torques [N m] that exert it (virtual work). LinAlgError at a singularity.
        """
        jx, jt = self.jacobian(pose, theta)
        return np.linalg.solve(jx, np.diag(jt))

    def singularity(self, pose) -> SingularityReport:
        """Determinant, condition number and per-chain transmission indices at ``pose`` (see module notes)."""
        Jx, jt = self.jacobian(pose)
        s = self.geometry.singularity
        h = self._h
        Jn = Jx / h[:, None]
        Jn[:, 3:] /= s.characteristic_length
        input_index = np.abs(jt) / (h * self._l)
        with np.errstate(all="ignore"):
            cond = float(np.linalg.cond(Jn))
            det = float(np.linalg.det(Jn))
            try:
                T = np.linalg.inv(Jx)  # column i: the plate twist when only motor i moves, J_x T e_i = e_i
                # velocity of A_i under that twist; its component along the unit rod is (J_x T)_ii / h_i = 1/h_i
                v_a = T[:3].T + np.cross(T[3:].T, self._plate_arms(pose))
                output_index = (1.0 / h) / np.linalg.norm(v_a, axis=1)
            except np.linalg.LinAlgError:
                output_index = np.zeros(6)
        transmission = np.minimum(input_index, output_index)
        reasons = []
        if transmission.min() < s.min_transmission_index:
            i = int(np.argmin(transmission))
            reasons.append(f"chain {i + 1} transmission index {transmission[i]:.3g} < "
                           f"{s.min_transmission_index}")
        if not cond <= s.max_condition_number:
            reasons.append(f"condition number {cond:.3g} > {s.max_condition_number}")
        return SingularityReport(det, cond, input_index, output_index, transmission, bool(reasons),
                                 "; ".join(reasons))

    def _plate_arms(self, pose) -> np.ndarray:
        """R A_i^P in {O} (6, 3) [m]."""
        R = np.empty((3, 3))
        A = np.empty((6, 3))
        p = np.asarray(pose, dtype=float)
        K.plate_points(p, self._AP, R, A)
        return A - p[:3]

    # ------------------------------------------------------------------ forward kinematics
    @property
    def network(self) -> FkNetwork:
        """The forward-kinematics ANN (loaded on first use)."""
        if self._net is None:
            self._net = FkNetwork.load(self._fk_weights, self.geometry.kinematic_hash)
        return self._net

    def forward(self, theta, guess=None, *, valid_mask: bool = False):
        """Plate pose [m, rad] from arm angles theta [rad]: ANN guess, then Newton-Raphson (Section II.B).

        Parameters
        ----------
        theta : array_like, (6,) or (N, 6)
            Arm angles [rad].
        guess : array_like, optional
            Start poses instead of the network's output (e.g. the previous pose of a control loop).
        valid_mask : bool
            Return ``(pose, mask)`` instead of raising; failed rows are NaN.

        Raises
        ------
        ForwardKinematicsError
            If Newton-Raphson does not converge, the Jacobian is singular, the solution is in another assembly
            mode, or theta is not finite. A wrong pose is never returned.
        """
        thetas, single = _as_batch(theta, "theta")
        poses, status = self._forward(thetas, guess)
        bad = status != K.FK_OK
        if valid_mask:
            poses[bad] = np.nan
            return (poses[0], bool(not bad[0])) if single else (poses, ~bad)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            reason = _FK_REASONS[int(status[k])]
            where = "" if single else f"theta[{k}] "
            raise ForwardKinematicsError(f"forward kinematics failed for {where}{thetas[k].tolist()}: {reason}",
                                         None if single else k, reason)
        return poses[0] if single else poses

    def _forward(self, thetas: np.ndarray, guess, max_iterations: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        n = thetas.shape[0]
        if guess is None:
            guesses, use_guess = np.empty((1, 6)), False
        else:
            guesses, _ = _as_batch(guess, "guess")
            if guesses.shape[0] != n:
                raise ValueError(f"guess must match theta: {guesses.shape[0]} rows for {n} angle sets")
            use_guess = True
        poses = np.empty((n, 6))
        status = np.empty(n, dtype=np.int64)
        iters = np.empty(n, dtype=np.int64)
        args = (thetas, guesses, use_guess, self._C, self._cl, self._sl, self._l, self._h, self._AP,
                *self.network.arrays(), self.fk_tolerance,
                self.fk_max_iterations if max_iterations is None else max_iterations, poses, status, iters)
        if n >= 2 * K.CHUNK:
            K.fk_parallel(*args)
        else:
            K.fk_range(0, n, *args)
        return poses, status

    def ann_forward(self, theta) -> np.ndarray:
        """The network's pose alone, before Newton-Raphson (for accuracy reports), (N, 6) or (6,)."""
        thetas, single = _as_batch(theta, "theta")
        poses, _ = self._forward(thetas, None, max_iterations=0)  # zero Newton steps: the network's output
        return poses[0] if single else poses
