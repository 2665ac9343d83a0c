"""Plate trajectories x_d(t): the paper's helix (Fig. 14) and point-to-point moves, validated against the
workspace before they start. Poses [x, y, z, alpha, beta, gamma] in {O}, m and rad; time in s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hexa_kinematics import HexaKinematics
from hexa_msgs_py.spec import spec

__all__ = ["HelixParams", "Helix", "Hold", "PointToPoint", "Sequence", "Schedule", "TrajectoryParams", "RUNS", "touch",
           "validate"]


def _smooth_progress(t: np.ndarray, duration: float, ramp: float) -> tuple[np.ndarray, np.ndarray]:
    """Progress s(t) in [0, duration - ramp] with speed s' rising 0 -> 1 over ``ramp`` (smoothstep 3u^2 - 2u^3),
    1 in the middle and falling back to 0 over the last ``ramp``: no velocity step at the start or end.
    """
    t = np.clip(np.asarray(t, dtype=float), 0.0, duration)

    def up(x):  # integral and value of the smoothstep speed over [0, ramp]
        u = np.clip(x / ramp, 0.0, 1.0)
        return ramp * (u ** 3 - u ** 4 / 2), 3 * u ** 2 - 2 * u ** 3

    s_up, v_up = up(t)
    s_down, v_down = up(duration - t)
    total = duration - ramp
    s = np.where(t < ramp, s_up, np.where(t > duration - ramp, total - s_down, t - ramp / 2))
    v = np.where(t < ramp, v_up, np.where(t > duration - ramp, v_down, 1.0))
    return s, v


@dataclass(frozen=True)
class HelixParams:
    """The helix of Fig. 14: it starts at the home pose and winds down around a vertical axis."""

    radius: float = spec(0.025, "helix radius [m]", low=0.001, high=0.05, read_only=True)
    rise: float = spec(0.015, "descent per turn [m]", low=0.0, high=0.05, read_only=True)
    period: float = spec(8.0, "time of one turn at full speed [s]", low=1.0, high=120.0, read_only=True)
    turns: float = spec(1.0, "number of turns", low=0.1, high=20.0, read_only=True)
    ramp: float = spec(1.0, "speed ramp at the start and the end [s]", low=0.01, high=10.0, read_only=True)


class Helix:
    """x_d(t) of the helix, with the ramps of :func:`_smooth_progress`; constant orientation."""

    def __init__(self, start_pose, params: HelixParams) -> None:
        self.start = np.asarray(start_pose, dtype=float)
        self.params = params
        self.duration = params.turns * params.period + params.ramp

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Poses (N, 6) and pose rates (N, 6) [m/s, rad/s] at times t (N,) [s]."""
        p = self.params
        t = np.atleast_1d(np.asarray(t, dtype=float))
        s, v = _smooth_progress(t, self.duration, p.ramp)
        omega = 2 * math.pi / p.period
        phi, dphi = omega * s, omega * v
        pose = np.tile(self.start, (len(t), 1))
        rate = np.zeros((len(t), 6))
        centre = self.start[:2] - [p.radius, 0.0]
        pose[:, 0] = centre[0] + p.radius * np.cos(phi)
        pose[:, 1] = centre[1] + p.radius * np.sin(phi)
        pose[:, 2] = self.start[2] - p.rise * phi / (2 * math.pi)
        rate[:, 0] = -p.radius * np.sin(phi) * dphi
        rate[:, 1] = p.radius * np.cos(phi) * dphi
        rate[:, 2] = -p.rise * dphi / (2 * math.pi)
        return pose, rate


class PointToPoint:
    """Minimum-jerk moves through ``waypoints`` (K, 6), ``segment_time`` [s] each, from ``start_pose``."""

    def __init__(self, start_pose, waypoints, segment_time: float) -> None:
        flat = np.asarray(waypoints, dtype=float).ravel()
        if flat.size == 0 or flat.size % 6:
            raise ValueError(f"waypoints must hold 6 numbers per pose, got {flat.size} numbers")
        pts = flat.reshape(-1, 6)
        if not segment_time > 0:
            raise ValueError(f"require segment_time > 0 s, got {segment_time}")
        if not np.all(np.isfinite(pts)):
            raise ValueError("waypoints must be finite")
        self.points = np.vstack([np.asarray(start_pose, dtype=float), pts])
        self.segment_time = float(segment_time)
        self.duration = self.segment_time * len(pts)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        seg = np.minimum((t // self.segment_time).astype(int), len(self.points) - 2)
        u = (t - seg * self.segment_time) / self.segment_time
        shape = 10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5
        dshape = (30 * u ** 2 - 60 * u ** 3 + 30 * u ** 4) / self.segment_time
        delta = self.points[seg + 1] - self.points[seg]
        return self.points[seg] + shape[:, None] * delta, dshape[:, None] * delta


class Hold:
    """x_d held at ``pose`` (6,) [m, rad]: a path of no duration."""

    duration = 0.0

    def __init__(self, pose) -> None:
        self.pose = np.asarray(pose, dtype=float)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        n = len(np.atleast_1d(t))
        return np.tile(self.pose, (n, 1)), np.zeros((n, 6))


class Sequence:
    """``paths`` played one after the other, each from where the one before it ends (the caller's to ensure)."""

    def __init__(self, *paths) -> None:
        if not paths:
            raise ValueError("a sequence needs at least one path")
        self.paths = paths
        self.ends = np.cumsum([p.duration for p in paths])
        self.duration = float(self.ends[-1])

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        which = np.minimum(np.searchsorted(self.ends, t, side="right"), len(self.paths) - 1)
        starts = self.ends - [p.duration for p in self.paths]
        pose, rate = np.empty((len(t), 6)), np.empty((len(t), 6))
        for k, path in enumerate(self.paths):
            here = which == k
            if here.any():
                pose[here], rate[here] = path.sample(t[here] - starts[k])
        return pose, rate


def touch(home, depth: float, segment_time: float) -> PointToPoint:
    """The touch of Fig. 10 as the panel's "run the touch" plays it: ``depth`` [m] down along -z of {O} from
    ``home`` in one segment, a dwell of one segment there, back up in one segment (``segment_time`` [s] each).
    """
    down = np.asarray(home, dtype=float) - [0.0, 0.0, depth, 0.0, 0.0, 0.0]
    return PointToPoint(home, [down, down, home], segment_time)


class Schedule:
    """A path played in time: it starts ``start_delay`` [s] after :meth:`start` (holding its start pose until then)
    and afterwards holds its end pose, or starts over with ``loop``.
    """

    def __init__(self, path, start_delay: float, loop: bool = False) -> None:
        if loop:
            start, end = path.sample([0.0, path.duration])[0]
            if not np.allclose(start, end, atol=1e-9):
                raise ValueError(f"loop needs a path that ends where it starts; it ends at {end.round(4).tolist()}")
        self.path, self.start_delay, self.loop = path, start_delay, loop
        self.t0: float | None = None

    def start(self, t: float) -> None:
        """The path starts moving at ``t`` + start_delay [s]."""
        self.t0 = t + self.start_delay

    def elapsed(self, t: float) -> float:
        """Time on the path at ``t`` [s]: negative before it moves (and -start_delay before :meth:`start`)."""
        if self.t0 is None:
            return -self.start_delay
        e = t - self.t0
        return e % self.path.duration if self.loop and e > 0 else e

    def done(self, t: float) -> bool:
        """True once the path, started and not looping, holds its end pose at ``t`` [s]."""
        return self.t0 is not None and not self.loop and self.elapsed(t) >= self.path.duration

    def pose(self, t: float) -> np.ndarray:
        """x_d (6,) [m, rad] at ``t`` [s]."""
        return self.path.sample(self.elapsed(t))[0][0]


@dataclass(frozen=True)
class TrajectoryParams:
    mode: str = spec("helix", "trajectory kind", choices=("helix", "point_to_point"), read_only=True)
    rate_hz: float = spec(100.0, "publishing rate with clock: wall [Hz] (lockstep: every tick)", low=1.0,
                          high=2000.0, read_only=True)
    start_delay: float = spec(0.5, "hold the start pose this long before moving [s]", low=0.0, high=60.0,
                              read_only=True)
    ready_topic: str = spec("/joint_reference", "start only when this topic has ready_subscribers subscribers",
                            read_only=True)
    ready_subscribers: int = spec(6, "subscribers of ready_topic that mean the graph is up (the six PIDs, each "
                                     "with its own reader, also in a container)",
                                  low=0, high=100, read_only=True)
    loop: bool = spec(False, "start over at the end", read_only=True)
    waypoints: tuple = spec((0.0,), "point_to_point: poses [x, y, z, alpha, beta, gamma] ... in m and rad",
                            read_only=True)
    segment_time: float = spec(2.0, "point_to_point, ~/run_touch and the move home before a run: time per move [s]",
                               low=0.05, high=600.0, read_only=True)
    autostart: bool = spec(True, "play the path once the graph is up (false: hold home until ~/run_helix or "
                                 "~/run_touch)", read_only=True)
    touch_depth: float = spec(0.014, "~/run_touch: how far the touch goes down from home along -z of {O} [m] "
                                     "(Fig. 10: 14 mm)", low=0.0, high=0.05, read_only=True)

    def schedule(self, helix: HelixParams, kinematics: HexaKinematics) -> "Schedule":
        """The path of ``mode`` from the home pose, played with the start delay and loop; ValueError when it leaves
        the workspace or a loop does not end where it starts.
        """
        home = kinematics.geometry.home_pose
        if not self.autostart:
            return Schedule(Hold(home), 0.0)
        path = Helix(home, helix) if self.mode == "helix" else PointToPoint(home, self.waypoints, self.segment_time)
        schedule = Schedule(path, self.start_delay, self.loop)
        validate(path, kinematics)
        return schedule

    def run(self, kind: str, held, helix: HelixParams, kinematics: HexaKinematics) -> Schedule:
        """The schedule of a run asked while x_d holds ``held`` (6,): ``kind`` of :data:`RUNS` from home, after a
        move home in one segment when ``held`` is elsewhere, starting at once; ValueError when it leaves the
        workspace.
        """
        if kind not in RUNS:
            raise ValueError(f"unknown run {kind!r}; the runs are {list(RUNS)}")
        home = np.asarray(kinematics.geometry.home_pose, dtype=float)
        path = Helix(home, helix) if kind == "helix" else touch(home, self.touch_depth, self.segment_time)
        held = np.asarray(held, dtype=float)
        if not np.allclose(held, home, atol=1e-9):
            path = Sequence(PointToPoint(held, [home], self.segment_time), path)
        validate(path, kinematics)
        return Schedule(path, 0.0)


RUNS = ("helix", "touch")   # what a run service plays (the panel's buttons)


def validate(trajectory, kin: HexaKinematics, step: float = 0.01) -> None:
    """Raise ValueError naming the first time and reason at which ``trajectory`` leaves the workspace."""
    times = np.arange(0.0, trajectory.duration + step, step)
    poses, _ = trajectory.sample(times)
    _, ok = kin.inverse(poses, valid_mask=True)
    if not ok.all():
        k = int(np.flatnonzero(~ok)[0])
        report = kin.check_workspace(poses[k])
        raise ValueError(f"trajectory leaves the workspace at t = {times[k]:.2f} s, pose {poses[k].round(4).tolist()}:"
                         f" {'; '.join(map(str, report.violations))}")
