"""The pose of every link of the URDF (hexa_description/urdf/hexa.urdf) from the six arm angles (no rclpy here).

URDF cannot close the six RUS chains, so a viewer is given each link's frame as a transform from its URDF parent:
``base_link -> arm_i`` (the motor: at C_i, yawed by -lambda_i, rotated by theta_i about y, eq. 3),
``arm_i -> fork_i`` (at the arm's tip B_i, the universal joint's first angle about y), ``fork_i -> rod_i``
(the URDF's fixed pitch of pi/2, then the second angle about z, so that the rod's x axis points from B_i to
A_i), ``base_link -> plate`` (the plate pose by FK, eqs. 1-2), and the fixed ``plate -> ft_sensor -> tool``.
Frames follow REP-103: metres, quaternions (x, y, z, w).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_kinematics import HexaKinematics

__all__ = ["LinkTransform", "link_transforms"]


@dataclass(frozen=True)
class LinkTransform:
    parent: str
    child: str
    translation: np.ndarray    # (3,) [m] child origin in the parent frame
    rotation: Rotation         # child axes in the parent frame

    @property
    def quaternion(self) -> np.ndarray:
        """(x, y, z, w)."""
        return self.rotation.as_quat()


def link_transforms(kin: HexaKinematics, theta, pose=None) -> list[LinkTransform]:
    """Every link's transform from its URDF parent for arm angles ``theta`` (6,) [rad]; ``pose`` (6,) [m, rad] the
    plate pose if known (else FK of ``theta``, from the home pose).
    """
    g = kin.geometry
    theta = np.asarray(theta, dtype=float)
    pose = kin.forward(theta) if pose is None else np.asarray(pose, dtype=float)
    plate = Rotation.from_euler("ZYX", pose[3:])                   # eq. (1): Rz(alpha) Ry(beta) Rx(gamma)
    A = pose[:3] + plate.apply(np.array(g.plate_joints))            # eq. (2)
    pitch = Rotation.from_euler("y", np.pi / 2)                     # universal_i_b's origin in the URDF
    out = []
    for i in range(6):
        arm = Rotation.from_euler("z", -g.arm_angles[i]) * Rotation.from_euler("y", theta[i])
        tip = g.base_joints[i] + arm.apply([g.arm_lengths[i], 0.0, 0.0])   # B_i, eq. (3)
        w = arm.inv().apply(A[i] - tip) / g.rod_lengths[i]         # the rod's direction in the arm frame
        # rod x axis = Ry(u_a) Ry(pi/2) Rz(u_b) x = (-cos u_b sin u_a, sin u_b, -cos u_b cos u_a)
        u_b = np.arcsin(np.clip(w[1], -1.0, 1.0))
        u_a = np.arctan2(-w[0], -w[2])
        out += [LinkTransform("base_link", f"arm_{i + 1}", g.base_joints[i].copy(), arm),
                LinkTransform(f"arm_{i + 1}", f"fork_{i + 1}", np.array([g.arm_lengths[i], 0.0, 0.0]),
                              Rotation.from_euler("y", u_a)),
                LinkTransform(f"fork_{i + 1}", f"rod_{i + 1}", np.zeros(3), pitch * Rotation.from_euler("z", u_b))]
    ine = g.inertia
    out += [LinkTransform("base_link", "plate", pose[:3].copy(), plate),
            LinkTransform("plate", "ft_sensor", np.asarray(ine.ft_sensor_offset, dtype=float), Rotation.identity()),
            LinkTransform("ft_sensor", "tool", np.asarray(ine.tool_offset, dtype=float) - ine.ft_sensor_offset,
                          Rotation.identity())]
    return out
