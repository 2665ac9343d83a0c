"""Experiments on the PyBullet plant, in-process (no ROS): what tests/test_plant.py asserts and ``make demo`` reports.

The joints are driven by :func:`track`, a plain PD with velocity feedforward on the encoders at the physics rate:
the experiment's instrument, not the product's controller (that is hexa_control.pid in the motor PID nodes).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_description import Geometry
from hexa_kinematics import HexaKinematics
from hexa_sim.environment import Environment
from hexa_sim.plant import GRAVITY, HexaPlant, PlantConfig

from .pid import PidParams
from .position_loop import LoopParams, PositionLoop
from .trajectory import Helix, HelixParams

__all__ = ["ContactPoint", "DriftTrace", "helix_references", "measure_contact", "settle_stop_drift", "tool_weight",
           "track"]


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


def helix_references(plant: HexaPlant, kinematics: HexaKinematics, params: HelixParams | None = None):
    """The helix of Fig. 14 from the home pose, sampled at the plant's step: poses (N, 6), joint references
    (N, 6) by IK and their rates.
    """
    helix = Helix(plant.geometry.home_pose, params or HelixParams())
    t = np.arange(0.0, helix.duration, plant.config.dt)
    poses, _ = helix.sample(t)
    refs = kinematics.inverse(poses)
    return poses, refs, np.gradient(refs, plant.config.dt, axis=0)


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


@dataclass(frozen=True)
class DriftTrace:
    time: np.ndarray        # [s]
    error: np.ndarray       # motor 3's true angle minus its target [rad]
    stop_time: float        # when the settle loop stopped driving [s]
    resolution: float       # one encoder count [rad]

    @property
    def max_drift_counts(self) -> float:
        """Largest motion after the stop, |theta(t) - theta(stop)|, in encoder counts (the settle loop stops
        within a count of its target; that residual is not drift).
        """
        after = self.time >= self.stop_time
        if not after.any():
            return 0.0
        moved = self.error[after] - self.error[after][0]
        return float(np.abs(moved).max() / self.resolution)


def settle_stop_drift(config: PlantConfig, seconds: float = 3.0, kinematics: HexaKinematics | None = None
                      ) -> DriftTrace:
    """The paper's normal PID on motor 3 (Section III.B): :class:`~.position_loop.PositionLoop` in mode settle_stop
    (kp 20 V/rad, ki 100 V/(rad s), kd 0.5 V s/rad, not Table 2's: those stick in the gearbox friction a few counts
    short) drives it to its home angle until within one encoder count for 50 ms, then stops (0 V). The other five
    hold their arms (PD with velocity feedforward) while the plate sways 20 mm in x (period 4 s), so the arms'
    coupling, gravity and backlash act on the stopped motor.
    """
    kin = kinematics or HexaKinematics()
    with HexaPlant(config) as p:
        dt, res, target = p.config.dt, p.encoder_resolution, p.home_angles[2]
        loop = PositionLoop(PidParams(kp=20.0, ki=100.0, kd=0.5, rate_hz=1.0 / dt),
                            LoopParams(mode="settle_stop", tolerance=1.01 * res, settle_time=0.05))
        t = np.arange(0.0, seconds, dt)
        poses = np.tile(np.asarray(p.geometry.home_pose, dtype=float), (len(t), 1))
        poses[:, 0] = 0.02 * np.sin(2 * math.pi * t / 4.0)
        refs = kin.inverse(poses)
        refs[:, 2] = target
        rates = np.gradient(refs, dt, axis=0)
        stop_time, error = math.inf, np.empty(len(t))
        for k in range(len(t)):
            enc = p.encoder()
            v = 14.5 * (refs[k] - enc) + 0.5 * (rates[k] - p.rotor_velocity) + 0.93 * rates[k]
            v[2] = loop.update(t[k], target, enc[2], dt)
            if stop_time == math.inf and loop.phase == "stopped":
                stop_time = t[k]
            p.step(v)
            error[k] = p.rotor_angle[2] - target
        return DriftTrace(time=t, error=error, stop_time=stop_time, resolution=res)


def tool_weight(geometry: Geometry) -> float:
    """The tool's weight [N] below the F/T sensor."""
    return geometry.inertia.tool.mass * GRAVITY
