"""The kinematics of a control loop, step by step: what the kinematics node runs on each message, and the
in-process runner too (no ROS here).

* :meth:`KinematicsStep.reference`: IK of x_r (eqs. 1-7). The joint reference rate is the backward difference of
  successive solutions over their stamps (None until two references were solved, or when a stamp does not
  advance). An unreachable or singular reference is refused: the last valid solution is given again with zero
  rate, so the motors hold;
* :meth:`KinematicsStep.current`: FK of the measured arm angles (Section II.B), warm-started from the last pose
  (the network's guess after a failure).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ForwardKinematicsError, WorkspaceError
from .kinematics import HexaKinematics

__all__ = ["JointReference", "KinematicsStep"]


@dataclass(frozen=True)
class JointReference:
    """theta_r (6,) [rad] and its rate [rad/s] (None: not known yet); ``refusal`` is why x_r was refused ('' if
    it was solved; theta_r is then the last valid solution, held).
    """

    position: np.ndarray
    velocity: np.ndarray | None
    refusal: str = ""


class KinematicsStep:
    def __init__(self, kinematics: HexaKinematics | None = None) -> None:
        self.kin = kinematics or HexaKinematics()
        self.kin.forward(self.kin.inverse(self.kin.geometry.home_pose))  # load the network, compile the kernels
        self._theta: np.ndarray | None = None
        self._stamp: float | None = None
        self._pose: np.ndarray | None = None
        self.counts = {"refused_references": 0, "fk_failures": 0}
        self.last_refusal = ""

    def reference(self, pose: np.ndarray, stamp: float) -> JointReference | None:
        """theta_r for x_r = ``pose`` [m, rad] stamped ``stamp`` [s]; None when it is refused before any was valid."""
        try:
            theta = self.kin.inverse(pose)
        except WorkspaceError as err:
            self.counts["refused_references"] += 1
            self.last_refusal = str(err)
            return None if self._theta is None else JointReference(self._theta, np.zeros(6), self.last_refusal)
        self.last_refusal = ""
        velocity = None
        if self._theta is not None and self._stamp is not None and stamp > self._stamp:
            velocity = (theta - self._theta) / (stamp - self._stamp)
        self._theta, self._stamp = theta, stamp
        return JointReference(theta, velocity)

    def current(self, theta: np.ndarray) -> np.ndarray:
        """x_c [m, rad] of the measured arm angles; ForwardKinematicsError (counted) when Newton fails."""
        try:
            self._pose = self.kin.forward(theta, guess=self._pose)
        except ForwardKinematicsError:
            self.counts["fk_failures"] += 1
            self._pose = None
            raise
        return self._pose
