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
    quaternion: np.ndarray     # (4,) (x, y, z, w): child axes in the parent frame

    @property
    def rotation(self) -> Rotation:
        return Rotation.from_quat(self.quaternion)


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
    arm = Rotation.from_euler("ZY", np.column_stack([-np.asarray(g.arm_angles), theta]))   # Rz(-lambda_i) Ry(theta_i)
    reach = np.column_stack([g.arm_lengths, np.zeros((6, 2))])      # B_i in the arm frame
    tip = np.asarray(g.base_joints) + arm.apply(reach)              # B_i, eq. (3)
    w = arm.inv().apply(A - tip) / np.asarray(g.rod_lengths)[:, None]   # the rods' directions in the arm frames
    # rod x axis = Ry(u_a) Ry(pi/2) Rz(u_b) x = (-cos u_b sin u_a, sin u_b, -cos u_b cos u_a)
    fork = Rotation.from_euler("y", np.arctan2(-w[:, 0], -w[:, 2])[:, None])                  # u_a
    rod = pitch * Rotation.from_euler("z", np.arcsin(np.clip(w[:, 1], -1.0, 1.0))[:, None])   # u_b
    # one batch per kind of link, then one row each (scipy's per-call overhead dominates six rotations)
    arm_q, fork_q, rod_q = arm.as_quat(), fork.as_quat(), rod.as_quat()
    out = []
    for i in range(6):
        out += [LinkTransform("base_link", f"arm_{i + 1}", np.array(g.base_joints[i], dtype=float), arm_q[i]),
                LinkTransform(f"arm_{i + 1}", f"fork_{i + 1}", reach[i], fork_q[i]),
                LinkTransform(f"fork_{i + 1}", f"rod_{i + 1}", np.zeros(3), rod_q[i])]
    ine, unit = g.inertia, np.array([0.0, 0.0, 0.0, 1.0])
    out += [LinkTransform("base_link", "plate", pose[:3].copy(), plate.as_quat()),
            LinkTransform("plate", "ft_sensor", np.asarray(ine.ft_sensor_offset, dtype=float), unit),
            LinkTransform("ft_sensor", "tool", np.asarray(ine.tool_offset, dtype=float) - ine.ft_sensor_offset, unit)]
    return out
