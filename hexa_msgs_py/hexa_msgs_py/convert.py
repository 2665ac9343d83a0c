"""numpy <-> message conversions, with validation: a malformed or non-finite message raises MessageError.

What a subscriber receives may come from any process on the DDS domain, so every ``msg_to_*`` refuses, besides
malformed and non-finite messages, a frame id other than the one the topic carries, joint names outside the
robot's, and (given the bounds) values beyond what the sensor or motor can produce; :func:`check_stamp` refuses a
stamp far from the receiver's clock.

Poses are [x, y, z, alpha, beta, gamma] (m, rad) with R = Rz(alpha) Ry(beta) Rx(gamma), the paper's eq. (1);
in messages they are a position and a unit quaternion.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from sensor_msgs.msg import JointState

from .names import BASE_FRAME, FT_FRAME, JOINT_NAMES

__all__ = ["MessageError", "pose_fields", "fields_to_pose", "wire_pose", "pose_to_msg", "msg_to_pose",
           "joints_to_msg", "msg_to_joints", "wrench_to_msg", "msg_to_wrench", "vector_to_msg", "msg_to_vector",
           "euler_to_quaternion", "quaternion_to_euler", "stamp_to_seconds", "seconds_to_stamp", "stamp_to_ns",
           "ns_to_stamp", "command_to_msg", "msg_to_command", "check_stamp", "STAMP_TOLERANCE",
           "JOINT_READING_MARGIN", "JOINT_SPEED_MARGIN", "POSE_BOX_MARGIN", "plausible_pose_box"]

#: [s] how far a message's stamp may be from the receiving node's clock (the hosts' clocks must agree better)
STAMP_TOLERANCE = 1.0
#: [rad] how far past the arm's mechanical stops an encoder reading may lie (backlash, compliance, the count): OUR
#: CHOICE, a tenth of a radian, some 16 encoder counts
JOINT_READING_MARGIN = 0.1
#: how many times the motors' top speed a joint velocity (measured or referenced) may reach: OUR CHOICE
JOINT_SPEED_MARGIN = 2.0
#: how far past geometry.yaml's workspace_box a plate pose, desired or measured, may lie, in the box's half-widths
#: on each side (the box doubled about its centre): OUR CHOICE. The box is where the FK network was trained; the
#: experiments' helix reaches 20 mm past it (x = -70 mm), while a plate above the base or far out is no pose at all
POSE_BOX_MARGIN = 1.0
_KNOWN_JOINTS = frozenset(JOINT_NAMES)


class MessageError(ValueError):
    """A message cannot be converted: wrong names, sizes or frame, a non-finite or out-of-range value, a zero
    quaternion, a stamp far from the receiver's clock.
    """


def check_stamp(stamp: Time, now: float, tolerance: float = STAMP_TOLERANCE) -> float:
    """The stamp [s]; MessageError when it is more than ``tolerance`` [s] from ``now`` (the node's clock [s])."""
    t = stamp_to_seconds(stamp)
    if not abs(t - now) <= tolerance:
        raise MessageError(f"stamp {t:.3f} s is {t - now:+.3f} s from this node's clock (allowed +-{tolerance} s)")
    return t


def _frame(header, frame_id: str, what: str) -> None:
    if header.frame_id != frame_id:
        raise MessageError(f"{what} must be in frame {frame_id!r}, got {header.frame_id!r}")


def _checked(values: list[float], what: str, low: float, high: float) -> list[float]:
    """``values`` (floats), refused when one is not finite or outside [``low``, ``high``]: plain Python, as a
    message holds a handful of values, where each numpy call costs more than the check.
    """
    if not all(map(math.isfinite, values)):
        raise MessageError(f"{what} holds a non-finite value: {values}")
    if values and (min(values) < low or max(values) > high):
        raise MessageError(f"{what} {[round(v, 6) for v in values]} outside [{low}, {high}]")
    return values


def _bounded(arr: np.ndarray, what: str, low, high) -> np.ndarray:
    """``arr``, refused when an entry is outside [``low``, ``high``] (scalars, or sequences of its length)."""
    values = arr.tolist()
    if isinstance(low, (int, float)):
        inside = min(values) >= low and max(values) <= high
    else:
        inside = all(lo <= v <= hi for v, lo, hi in zip(values, low, high, strict=True))
    if not inside:
        raise MessageError(f"{what} {[round(v, 6) for v in values]} outside [{low}, {high}]")
    return arr


def seconds_to_stamp(t: float) -> Time:
    sec = math.floor(t)
    return Time(sec=int(sec), nanosec=min(int(round((t - sec) * 1e9)), 999_999_999))


def stamp_to_seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_to_ns(stamp: Time) -> int:
    """A stamp as whole nanoseconds: the exact key by which lockstep nodes match inputs of the same tick."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def ns_to_stamp(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def euler_to_quaternion(alpha: float, beta: float, gamma: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of R = Rz(alpha) Ry(beta) Rx(gamma)."""
    ca, sa = math.cos(alpha / 2), math.sin(alpha / 2)
    cb, sb = math.cos(beta / 2), math.sin(beta / 2)
    cg, sg = math.cos(gamma / 2), math.sin(gamma / 2)
    return (ca * cb * sg - sa * sb * cg, ca * sb * cg + sa * cb * sg, sa * cb * cg - ca * sb * sg,
            ca * cb * cg + sa * sb * sg)


def quaternion_to_euler(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """(alpha, beta, gamma) of a unit quaternion, inverse of :func:`euler_to_quaternion` for |beta| < pi/2."""
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (x * y + w * z)
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    return math.atan2(r10, r00), math.asin(max(-1.0, min(1.0, -r20))), math.atan2(r21, r22)


def _finite(values: Sequence[float], what: str, entries: str | None = None) -> np.ndarray:
    """``values`` as a float array, refused when not finite or, with ``entries`` (e.g. "x, y, z, ..."), when
    not exactly those entries.
    """
    arr = np.asarray(values, dtype=float)
    if entries is not None and arr.shape != (entries.count(",") + 1,):
        raise MessageError(f"{what} must have the entries [{entries}], got shape {arr.shape}")
    # math.isfinite per entry: a node's messages hold a handful of values, where numpy's reductions cost more
    if not all(map(math.isfinite, arr.tolist())):
        raise MessageError(f"{what} holds a non-finite value: {arr.tolist()}")
    return arr


def pose_fields(pose) -> tuple[float, float, float, float, float, float, float]:
    """(x, y, z, qx, qy, qz, qw): what a PoseStamped carries of ``pose`` (6,)."""
    p = _finite(pose, "pose", "x, y, z, alpha, beta, gamma")
    return (float(p[0]), float(p[1]), float(p[2]), *euler_to_quaternion(*p[3:]))


def fields_to_pose(fields: Sequence[float]) -> np.ndarray:
    """[x, y, z, alpha, beta, gamma] of (x, y, z, qx, qy, qz, qw); the quaternion is normalised, and must not be
    near zero.
    """
    xyz = _finite(fields[:3], "pose position")
    q = _finite(fields[3:], "pose orientation")
    norm = float(np.linalg.norm(q))
    if norm < 0.5 or norm > 1.5:
        raise MessageError(f"pose orientation is not a unit quaternion (norm {norm:.3g})")
    return np.concatenate([xyz, quaternion_to_euler(*(q / norm))])


def wire_pose(pose) -> np.ndarray:
    """``pose`` as a subscriber receives it, through a PoseStamped's position and unit quaternion (the same
    arithmetic as :func:`pose_to_msg` then :func:`msg_to_pose`, without building the message).
    """
    return fields_to_pose(pose_fields(pose))


def pose_to_msg(pose, stamp: Time, frame_id: str = BASE_FRAME) -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    pos, ori = msg.pose.position, msg.pose.orientation
    pos.x, pos.y, pos.z, ori.x, ori.y, ori.z, ori.w = pose_fields(pose)
    return msg


def plausible_pose_box(workspace_box) -> tuple[list[float], list[float]]:
    """(low, high) (6,) each [m, rad]: ``workspace_box`` widened by POSE_BOX_MARGIN of its half-widths each side."""
    low, high = (np.asarray(b, dtype=float) for b in workspace_box)
    margin = POSE_BOX_MARGIN * (high - low) / 2.0
    return (low - margin).tolist(), (high + margin).tolist()


def msg_to_pose(msg: PoseStamped, frame_id: str = BASE_FRAME, box=None) -> np.ndarray:
    """[x, y, z, alpha, beta, gamma] of a pose in ``frame_id``; the quaternion is normalised, and must not be near
    zero; with ``box`` = (low, high) (6,) each, the pose must lie in it.
    """
    _frame(msg.header, frame_id, "pose")
    pos, ori = msg.pose.position, msg.pose.orientation
    pose = fields_to_pose([pos.x, pos.y, pos.z, ori.x, ori.y, ori.z, ori.w])
    return pose if box is None else _bounded(pose, "pose", *box)


def joints_to_msg(position, stamp: Time, velocity=None, names: Sequence[str] = JOINT_NAMES) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = [float(v) for v in _finite(position, "joint position")]
    if velocity is not None:
        msg.velocity = [float(v) for v in _finite(velocity, "joint velocity")]
    return msg


def msg_to_joints(msg: JointState, names: Sequence[str] = JOINT_NAMES, low: float = -math.inf,
                  high: float = math.inf, speed: float = math.inf) -> tuple[np.ndarray, np.ndarray | None]:
    """(position, velocity or None) ordered as ``names``; every name must be present, once, and a joint of the
    robot; values finite, positions in [``low``, ``high``] [rad], velocities within +-``speed`` [rad/s].
    """
    index = {n: k for k, n in enumerate(msg.name)}
    if len(index) != len(msg.name) or not _KNOWN_JOINTS.issuperset(index):
        raise MessageError(f"joint state names must be distinct joints of {list(JOINT_NAMES)}, got {list(msg.name)}")
    missing = [n for n in names if n not in index]
    if missing:
        raise MessageError(f"joint state lacks {missing} (has {list(msg.name)})")
    if len(msg.position) != len(msg.name):
        raise MessageError(f"joint state has {len(msg.name)} names but {len(msg.position)} positions")
    position, velocity = msg.position, msg.velocity
    pos = np.array(_checked([float(position[index[n]]) for n in names], "joint position", low, high))
    vel = None
    if len(velocity) == len(msg.name):
        vel = np.array(_checked([float(velocity[index[n]]) for n in names], "joint velocity", -speed, speed))
    elif len(velocity):
        raise MessageError(f"joint state has {len(msg.name)} names but {len(msg.velocity)} velocities")
    return pos, vel


def command_to_msg(joint: str, voltage: float, stamp: Time) -> JointState:
    """A motor command (/motor_<i>/command): a JointState naming the one joint, effort = armature voltage [V],
    stamped with the measurement it answers (a lockstep plant steps when every motor answered its tick).
    """
    if not math.isfinite(voltage):
        raise MessageError(f"motor command must be a finite voltage, got {voltage}")
    msg = JointState(name=[joint], effort=[float(voltage)])
    msg.header.stamp = stamp
    return msg


def msg_to_command(msg: JointState, joint: str, limit: float = math.inf) -> float:
    """The voltage [V] a command message gives ``joint``; MessageError when it names another joint, has no single
    effort, a non-finite one or one beyond +-``limit`` [V].
    """
    if list(msg.name) != [joint] or len(msg.effort) != 1:
        raise MessageError(f"a command for {joint} names exactly [{joint!r}] with one effort [V], got names "
                           f"{list(msg.name)} and {len(msg.effort)} efforts")
    return float(_bounded(_finite(msg.effort, "motor command"), "motor command [V]", -limit, limit)[0])


def wrench_to_msg(wrench, stamp: Time, frame_id: str = FT_FRAME) -> WrenchStamped:
    w = _finite(wrench, "wrench", "Fx, Fy, Fz, Tx, Ty, Tz")
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(v) for v in w[:3])
    msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(v) for v in w[3:])
    return msg


def msg_to_wrench(msg: WrenchStamped, frame_id: str = FT_FRAME, limit=math.inf) -> np.ndarray:
    """[Fx, Fy, Fz, Tx, Ty, Tz] (N, N m) of a wrench in ``frame_id``, each within +-``limit`` (a scalar or (6,): the
    sensor's range).
    """
    _frame(msg.header, frame_id, "wrench")
    f, t = msg.wrench.force, msg.wrench.torque
    w = _finite([f.x, f.y, f.z, t.x, t.y, t.z], "wrench")
    if isinstance(limit, (int, float)):
        return _bounded(w, "wrench", -limit, limit)
    return _bounded(w, "wrench", [-x for x in limit], list(limit))


def vector_to_msg(vector, stamp: Time, frame_id: str = BASE_FRAME) -> Vector3Stamped:
    """A 3-vector (a force [N] in the ground-truth topics) as Vector3Stamped."""
    v = _finite(vector, "vector", "x, y, z")
    msg = Vector3Stamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.vector.x, msg.vector.y, msg.vector.z = (float(x) for x in v)
    return msg


def msg_to_vector(msg: Vector3Stamped) -> np.ndarray:
    return _finite([msg.vector.x, msg.vector.y, msg.vector.z], "vector")
