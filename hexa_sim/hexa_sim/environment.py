"""What the plate's tool can touch: free space, a flat obstacle (the paper's Fig. 10) or a slope (Fig. 15).

The surface is a plane through (0, 0, ``height``) in {O} whose normal is tilted from +z by ``slope`` toward the
azimuth ``direction`` (rad about +z; the surface falls toward that azimuth). It is the top face of a static box.
Its position and stiffness are the simulator's secret: controllers only see the F/T sensor. PyBullet's contact is
a spring-damper through ERP/CFM (``contactStiffness`` [N/m], ``contactDamping`` [N s/m]); the stiffness actually
obtained is measured by tests/test_plant.py and reported in docs/simulation.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

__all__ = ["KINDS", "Environment"]

KINDS = ("free", "flat", "slope")
_HALF_SIZE = (0.15, 0.15, 0.02)  # [m] half extents of the obstacle box


@dataclass(frozen=True)
class Environment:
    """A contact environment. Units: m, rad, N/m, N s/m."""

    kind: str = "free"
    height: float = -0.340        # surface height at x = y = 0 in {O} [m] (tool bottom at home: -0.335)
    slope: float = 0.0            # tilt of the surface [rad], only for "slope", in [0, 0.5]
    direction: float = 0.0        # azimuth toward which the surface falls [rad]
    stiffness: float = 5000.0     # contact stiffness asked of PyBullet [N/m]
    damping: float = 50.0         # contact damping asked of PyBullet [N s/m]
    friction: float = 0.3         # Coulomb friction coefficient

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"environment kind must be one of {KINDS}, got {self.kind!r}")
        for name in ("height", "slope", "direction", "stiffness", "damping", "friction"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"environment {name} must be finite, got {getattr(self, name)}")
        if not -0.40 <= self.height <= -0.20:
            raise ValueError(f"environment height {self.height} m is outside [-0.40, -0.20] m (below the base)")
        if not 0.0 <= self.slope <= 0.5:
            raise ValueError(f"environment slope {self.slope} rad is outside [0, 0.5] rad")
        if self.kind != "slope" and self.slope != 0.0:
            raise ValueError(f"a {self.kind!r} environment has no slope (got {self.slope}); use kind 'slope'")
        if not (10.0 <= self.stiffness <= 1e7 and 0.0 <= self.damping <= 1e5 and 0.0 <= self.friction <= 2.0):
            raise ValueError(f"need stiffness in [10, 1e7] N/m, damping in [0, 1e5] N s/m, friction in [0, 2], got "
                             f"{self.stiffness}, {self.damping}, {self.friction}")

    @property
    def normal(self) -> np.ndarray:
        """Unit normal of the surface in {O}, pointing up out of the obstacle."""
        s = self.slope if self.kind == "slope" else 0.0
        return np.array([math.sin(s) * math.cos(self.direction), math.sin(s) * math.sin(self.direction),
                         math.cos(s)])

    def distance(self, point: np.ndarray) -> float:
        """Signed distance [m] of a point in {O} above the surface (negative inside the obstacle)."""
        return float(np.dot(np.asarray(point) - (0.0, 0.0, self.height), self.normal))

    def build(self, client) -> int | None:
        """Create the obstacle in a PyBullet client; returns its body id (None for free space)."""
        if self.kind == "free":
            return None
        n = self.normal
        axis = np.cross((0.0, 0.0, 1.0), n)
        angle = math.asin(min(1.0, float(np.linalg.norm(axis))))
        quat = (0.0, 0.0, 0.0, 1.0) if angle == 0.0 else \
            (*(axis / np.linalg.norm(axis) * math.sin(angle / 2)), math.cos(angle / 2))
        centre = np.array([0.0, 0.0, self.height]) - n * _HALF_SIZE[2]
        shape = client.createCollisionShape(p.GEOM_BOX, halfExtents=_HALF_SIZE)
        visual = client.createVisualShape(p.GEOM_BOX, halfExtents=_HALF_SIZE, rgbaColor=(0.6, 0.5, 0.4, 1.0))
        body = client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape, baseVisualShapeIndex=visual,
                                      basePosition=centre.tolist(), baseOrientation=quat)
        client.changeDynamics(body, -1, contactStiffness=self.stiffness, contactDamping=self.damping,
                              lateralFriction=self.friction)
        return body
