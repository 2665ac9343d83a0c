"""Validation of the PyBullet plant, in-process (no ROS, no control stack): what tests/test_plant.py asserts and
``make demo`` reports.

The joints are driven by :func:`track`, a plain PD with velocity feedforward on the encoders at the physics rate:
the experiment's instrument, not the product's controller (that is hexa_control's motor controller).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_description import Geometry
from hexa_kinematics import HexaKinematics

from .environment import Environment
from .plant import GRAVITY, HexaPlant, PlantConfig

__all__ = ["ContactPoint", "measure_contact", "tool_weight", "track"]


def track(plant: HexaPlant, refs: np.ndarray, rates: np.ndarray, kp: float = 60.0, kd: float = 1.0,
          kff: float = 0.93, every=None) -> list:
    """Drive the six motors along joint references (N, 6) [rad] and rates [rad/s], one physics step per row:
    V = kp (theta_r - encoder) + kd (theta_r' - theta') + kff theta_r'. ``every(k)``, if given, is called after
    step k and its results are returned.
    """
    out = []
    for k in range(len(refs)):
        plant.step(kp * (refs[k] - plant.encoder()) + kd * (rates[k] - plant.rotor_velocity) + kff * rates[k])
        if every is not None:
            out.append(every(k))
    return out


@dataclass(frozen=True)
class ContactPoint:
    commanded_depth: float  # plate commanded this far below home [m]
    penetration: float      # of the tool into the surface, ground truth [m]
    force: float            # normal contact force, ground truth [N]
    ft_z: float             # the F/T sensor's Fz [N] (contact minus the tool's weight)

    @property
    def stiffness(self) -> float:
        """Force / penetration [N/m]."""
        return self.force / self.penetration


def measure_contact(environment: Environment, depths=(0.002, 0.003), hold_steps: int = 1200,
                    kinematics: HexaKinematics | None = None) -> list[ContactPoint]:
    """Press a flat obstacle: the plate is commanded ``depths`` [m] below home in turn (held ``hold_steps``
    each); returns what the ground truth and the F/T sensor show at the end of each hold.
    """
    if environment.kind != "flat":
        raise ValueError(f"measure_contact presses a flat obstacle, got a {environment.kind!r} environment")
    kin = kinematics or HexaKinematics()
    out = []
    with HexaPlant(PlantConfig(environment=environment, ft_noise_scale=0.0)) as p:
        for depth in depths:
            pose = np.asarray(p.geometry.home_pose, dtype=float) - [0, 0, depth, 0, 0, 0]
            refs = np.tile(kin.inverse(pose), (hold_steps, 1))
            track(p, refs, np.zeros_like(refs), kp=150.0)
            force = p.contact_force() @ environment.normal
            pose = p.plate_pose()
            centre = pose[:3] + Rotation.from_euler("ZYX", pose[3:]).as_matrix() @ p.geometry.inertia.tool_offset
            penetration = p.geometry.inertia.tool_radius - environment.distance(centre)
            out.append(ContactPoint(depth, penetration, float(force), float(p.ft_reading()[2])))
    return out


def tool_weight(geometry: Geometry) -> float:
    """The tool's weight [N] below the F/T sensor."""
    return geometry.inertia.tool.mass * GRAVITY
