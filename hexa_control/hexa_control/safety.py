"""Safety of the hybrid supervisor: contact and collision thresholds, retraction, speed limit, workspace clipping.

Two force thresholds, as libfranka's lower and upper contact/collision thresholds: above ``contact_force`` the
plate is in contact (flagged); above ``collision_force`` it is a collision: the reference retracts
``retract_distance`` along the contact normal (the direction of the measured force on the plate) and stays
there, latched, until :meth:`ForceSafety.reset`. The reference shaper limits the plate's speed and never
returns a pose the inverse kinematics cannot reach: it keeps the furthest reachable point toward the request.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hexa_msgs_py.spec import spec

__all__ = ["SAFETY_STATES", "SafetyParams", "ForceSafety", "ReferenceShaper"]

SAFETY_STATES = ("free", "contact", "collision")


@dataclass(frozen=True)
class SafetyParams:
    contact_force: float = spec(0.5, "|f| above this [N] flags contact (above the F/T noise: 3 sigma of Fz)",
                                low=0.01, high=100.0)
    collision_force: float = spec(40.0, "|f| above this [N] is a collision: retract and latch", low=0.1,
                                  high=500.0)
    retract_distance: float = spec(0.01, "retraction along the contact normal after a collision [m]", low=0.0,
                                   high=0.05)
    max_speed: float = spec(0.05, "maximum plate reference speed [m/s]", low=1e-4, high=1.0)
    max_angular_speed: float = spec(0.5, "maximum plate reference angular speed [rad/s]", low=1e-4, high=10.0)

    def __post_init__(self) -> None:
        if not self.contact_force < self.collision_force:
            raise ValueError(f"need contact_force < collision_force, got {self.contact_force}, "
                             f"{self.collision_force} N")


class ForceSafety:
    """The force thresholds' state machine: free / contact / collision (latched)."""

    def __init__(self, params: SafetyParams) -> None:
        self.params = params
        self.state = "free"
        self.retraction = np.zeros(6)   # pose offset [m] held while the collision is latched
        self.message = ""

    def update(self, force: np.ndarray) -> str:
        """Classify the force on the plate [N] in {O}; on a collision, latch and set the retraction."""
        magnitude = float(np.linalg.norm(force))
        if self.state == "collision":
            return self.state
        if magnitude > self.params.collision_force:
            normal = force / magnitude
            self.retraction = np.concatenate([self.params.retract_distance * normal, np.zeros(3)])
            self.state = "collision"
            self.message = (f"collision: |f| = {magnitude:.1f} N > {self.params.collision_force} N; retracted "
                            f"{self.params.retract_distance * 1e3:.1f} mm along {normal.round(3).tolist()}, "
                            "latched until reset")
        else:
            self.state = "contact" if magnitude > self.params.contact_force else "free"
        return self.state

    def reset(self) -> None:
        self.state, self.retraction, self.message = "free", np.zeros(6), ""


class ReferenceShaper:
    """Speed limit and workspace clipping of the pose reference; ``reachable(pose) -> bool`` is the IK check."""

    def __init__(self, params: SafetyParams, reachable: Callable[[np.ndarray], bool]) -> None:
        self.params = params
        self._reachable = reachable
        self.last: np.ndarray | None = None
        self.clipped = ""   # why the last reference was changed ('' when it was not)

    def reset(self) -> None:
        self.last, self.clipped = None, ""

    def shape(self, pose: np.ndarray, dt: float) -> np.ndarray:
        """The reference to command for the requested ``pose`` [m, rad] after ``dt`` [s]."""
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (6,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"a reference pose must be 6 finite values [m, rad], got {pose.tolist()}")
        self.clipped = ""
        if self.last is None:
            if not self._reachable(pose):
                raise ValueError(f"the first reference {pose.round(4).tolist()} is outside the workspace")
            self.last = pose.copy()
            return pose.copy()
        step = pose - self.last
        scale = 1.0
        for part, limit in ((slice(0, 3), self.params.max_speed), (slice(3, 6), self.params.max_angular_speed)):
            norm = float(np.linalg.norm(step[part]))
            if norm > limit * dt:
                scale = min(scale, limit * dt / norm)
        if scale < 1.0:
            self.clipped = "speed"
        target = self.last + scale * step
        if not self._reachable(target):
            lo, hi = 0.0, 1.0   # bisection on the segment last -> target for the furthest reachable point
            for _ in range(12):
                mid = 0.5 * (lo + hi)
                if self._reachable(self.last + mid * (target - self.last)):
                    lo = mid
                else:
                    hi = mid
            target = self.last + lo * (target - self.last)
            self.clipped = "workspace"
        self.last = target
        return target.copy()
