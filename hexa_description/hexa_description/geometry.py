"""The robot's geometry, joint limits and inertia, read from ``config/geometry.yaml``.

Frames and symbols follow Section II of the paper: {O} is the base frame (z up, x toward the centre of
edge C1C2), {P} the plate frame; C_i arm pivots, lambda_i arm direction angles (eq. 4), l_i arm lengths,
h_i rod lengths, A_i^P plate joints. Lengths in m, angles in rad, masses in kg, inertias in kg m^2.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._validate import DescriptionError, Reader, frozen
from .paths import config_dir

__all__ = ["Chain", "JointLimits", "RodSpec", "SingularityThresholds", "BodyInertia", "Inertia",
           "Geometry", "load_geometry", "N_CHAINS"]

N_CHAINS = 6


@dataclass(frozen=True)
class Chain:
    """One RUS chain: motor arm (R), universal joint (U), rod, spherical joint (S) at the plate."""

    name: str
    base_joint: np.ndarray   # C_i in {O} [m], (3,)
    arm_angle: float         # lambda_i [rad], eq. (3)-(4)
    arm_length: float        # l_i [m]
    rod_length: float        # h_i [m]
    plate_joint: np.ndarray  # A_i^P in {P} [m], (3,)


@dataclass(frozen=True)
class JointLimits:
    """Joint limits of Section II.A.1(b)."""

    arm_angle: tuple[float, float]        # theta_i range [rad]
    spherical_cone: float                 # Psi of Fig. 2, cone half-angle [rad]
    universal_angle: tuple[float, float]  # arm-rod angle of eqs. (12)-(13) [rad]


@dataclass(frozen=True)
class RodSpec:
    radius: float        # [m]
    min_distance: float  # minimum safe axis-to-axis distance between rods [m]


@dataclass(frozen=True)
class SingularityThresholds:
    min_transmission_index: float  # in (0, 1)
    max_condition_number: float    # of the length-normalised J_x
    characteristic_length: float   # [m], scales the angular columns of J_x


@dataclass(frozen=True)
class BodyInertia:
    mass: float               # [kg]
    inertia_diag: np.ndarray  # principal inertia about the centre of mass [kg m^2], (3,)


@dataclass(frozen=True)
class Inertia:
    arm: BodyInertia
    arm_com: float              # centre of mass distance from C_i along the arm [m]
    universal_cross: BodyInertia  # the cross between the universal joint's two axes
    rod: BodyInertia
    plate: BodyInertia
    plate_com: np.ndarray       # in {P} [m]
    ft_sensor_offset: np.ndarray  # sensor frame origin in {P} [m]
    ft_sensor_inertia: np.ndarray  # about the sensor's centre of mass [kg m^2]; its mass is in ft_sensor.yaml
    tool: BodyInertia           # the contact probe
    tool_offset: np.ndarray     # centre of the spherical tool tip in {P} [m]
    tool_radius: float          # [m]


@dataclass(frozen=True)
class Geometry:
    """Validated geometry of the Hexa robot. Arrays are read-only."""

    chains: tuple[Chain, ...]
    home_pose: np.ndarray          # [x, y, z, alpha, beta, gamma] in {O}, m and rad, (6,)
    limits: JointLimits
    rods: RodSpec
    workspace_box: tuple[np.ndarray, np.ndarray]  # (min, max) poses, (6,) each
    singularity: SingularityThresholds
    inertia: Inertia
    source: str = "geometry.yaml"

    @property
    def base_joints(self) -> np.ndarray:
        """C_i, (6, 3) [m] in {O}."""
        return frozen(np.array([c.base_joint for c in self.chains]))

    @property
    def arm_angles(self) -> np.ndarray:
        """lambda_i, (6,) [rad]."""
        return frozen(np.array([c.arm_angle for c in self.chains]))

    @property
    def arm_lengths(self) -> np.ndarray:
        """l_i, (6,) [m]."""
        return frozen(np.array([c.arm_length for c in self.chains]))

    @property
    def rod_lengths(self) -> np.ndarray:
        """h_i, (6,) [m]."""
        return frozen(np.array([c.rod_length for c in self.chains]))

    @property
    def plate_joints(self) -> np.ndarray:
        """A_i^P, (6, 3) [m] in {P}."""
        return frozen(np.array([c.plate_joint for c in self.chains]))

    @property
    def kinematic_hash(self) -> str:
        """SHA-256 of every number that the kinematics depend on (chains, home, limits, rods, box).

        The forward-kinematics ANN stores it, so weights trained for another geometry are refused.
        """
        parts = [self.base_joints, self.arm_angles, self.arm_lengths, self.rod_lengths, self.plate_joints,
                 self.home_pose, np.array(self.limits.arm_angle), np.array([self.limits.spherical_cone]),
                 np.array(self.limits.universal_angle), np.array([self.rods.radius, self.rods.min_distance]),
                 self.workspace_box[0], self.workspace_box[1]]
        digest = hashlib.sha256()
        for part in parts:
            digest.update(np.ascontiguousarray(part, dtype="<f8").tobytes())
        return digest.hexdigest()


def _body(reader: Reader) -> BodyInertia:
    return BodyInertia(mass=reader.positive("mass"), inertia_diag=reader.vector("inertia_diag", 3, 0.0))


def _parse(doc: Reader) -> Geometry:
    chains = []
    for item in doc.items("chains", N_CHAINS):
        arm = item.positive("arm_length")
        rod = item.positive("rod_length")
        chains.append(Chain(name=item.string("name"), base_joint=item.vector("base_joint", 3),
                            arm_angle=item.number("arm_angle", -2 * math.pi, 2 * math.pi),
                            arm_length=arm, rod_length=rod, plate_joint=item.vector("plate_joint", 3)))
    names = [c.name for c in chains]
    if len(set(names)) != N_CHAINS:
        raise DescriptionError(f"{doc.where}.chains: chain names must be unique, got {names}")

    lim = doc.sub("limits")
    limits = JointLimits(arm_angle=lim.interval("arm_angle", -math.pi, math.pi),
                         spherical_cone=lim.number("spherical_cone", 0.0, math.pi / 2, low_open=True),
                         universal_angle=lim.interval("universal_angle", 0.0, math.pi))
    rods_r = doc.sub("rods")
    rods = RodSpec(radius=rods_r.positive("radius"), min_distance=rods_r.positive("min_distance"))
    if rods.min_distance < 2 * rods.radius:
        raise DescriptionError(f"{rods_r.where}.min_distance: {rods.min_distance} is less than two rod radii "
                               f"({2 * rods.radius}); rods would intersect")
    box_r = doc.sub("workspace_box")
    box = (box_r.vector("min", 6), box_r.vector("max", 6))
    if not np.all(box[0] < box[1]):
        raise DescriptionError(f"{box_r.where}: every entry of min must be below max, got {box}")
    home = doc.vector("home_pose", 6)
    if not np.all((box[0] <= home) & (home <= box[1])):
        raise DescriptionError(f"{doc.where}.home_pose: {home.tolist()} is outside workspace_box")
    sing_r = doc.sub("singularity")
    singularity = SingularityThresholds(
        min_transmission_index=sing_r.number("min_transmission_index", 0.0, 1.0, low_open=True),
        max_condition_number=sing_r.number("max_condition_number", 1.0, low_open=True),
        characteristic_length=sing_r.positive("characteristic_length"))
    inr = doc.sub("inertia")
    arm_r, plate_r, tool_r = inr.sub("arm"), inr.sub("plate"), inr.sub("tool")
    ft_r = inr.sub("ft_sensor")
    inertia = Inertia(arm=_body(arm_r), arm_com=arm_r.positive("com_along_arm"),
                      universal_cross=_body(inr.sub("universal_cross")), rod=_body(inr.sub("rod")),
                      plate=_body(plate_r), plate_com=plate_r.vector("com", 3),
                      ft_sensor_offset=ft_r.vector("offset", 3), ft_sensor_inertia=ft_r.vector("inertia_diag", 3, 0.0),
                      tool=_body(tool_r), tool_offset=tool_r.vector("offset", 3),
                      tool_radius=tool_r.positive("radius"))
    return Geometry(chains=tuple(chains), home_pose=home, limits=limits, rods=rods, workspace_box=box,
                    singularity=singularity, inertia=inertia, source=doc.where)


def load_geometry(path: str | Path | None = None) -> Geometry:
    """Read and validate the geometry (default: the package's ``config/geometry.yaml``).

    Raises
    ------
    DescriptionError
        If the file is unreadable or a field is missing, malformed or out of range; the message names the
        field, e.g. ``geometry.yaml.chains[2].arm_length: missing field``.
    """
    return _parse(Reader.from_file(Path(path) if path else config_dir() / "geometry.yaml"))
