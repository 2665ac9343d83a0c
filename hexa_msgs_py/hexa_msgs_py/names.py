"""Topic names, frame ids, joint and node names of the Hexa stack: the interface, in one place (REP-103 units)."""
from __future__ import annotations

__all__ = ["N_MOTORS", "JOINT_NAMES", "JOINT_STATES", "FT_WRENCH", "JOINT_REFERENCE", "JOINT_EFFORT", "POSE_DESIRED",
           "POSE_REFERENCE", "PLATE_POSE", "DIAGNOSTICS", "CLOCK", "APPLIED_VOLTAGE", "BRIDGE_VOLTAGE", "BASE_FRAME",
           "PLATE_FRAME", "FT_FRAME", "TRUE_PLATE_POSE", "TRUE_CONTACT_FORCE", "ZERO_FT_SERVICE", "RESET_SERVICE",
           "BRIDGE_ZERO_FT_SERVICE", "FT_SENSOR_ZERO_SERVICE", "MOTORS_ENABLED", "motor_command", "own"]

N_MOTORS = 6
#: Joint names in /joint_states and /joint_reference, in motor order.
JOINT_NAMES = tuple(f"motor_{i}" for i in range(1, N_MOTORS + 1))

JOINT_STATES = "/joint_states"             # sensor_msgs/JointState: position [rad], velocity [rad/s]
FT_WRENCH = "/ft_sensor/wrench"            # geometry_msgs/WrenchStamped, frame ft_sensor, N and N m
JOINT_REFERENCE = "/joint_reference"       # sensor_msgs/JointState: theta_r [rad], theta_r_dot [rad/s]
JOINT_EFFORT = "/joint_effort"             # sensor_msgs/JointState: effort, the torque per arm [N m] the PIDs add
POSE_DESIRED = "/plate/pose_desired"       # geometry_msgs/PoseStamped: x_d
POSE_REFERENCE = "/plate/pose_reference"   # geometry_msgs/PoseStamped: x_r, what IK solves
PLATE_POSE = "/plate/pose"                 # geometry_msgs/PoseStamped: x_c, FK of /joint_states
DIAGNOSTICS = "/diagnostics"               # diagnostic_msgs/DiagnosticArray
CLOCK = "/clock"                           # rosgraph_msgs/Clock, when the plant publishes simulated time
# std_msgs/Bool, latched (qos.LATCHED_QOS), on change: true while the motors apply the PIDs' commands (the bridge: the
# board enabled; the plant and the bridge: false while a command conflict holds them at 0 V)
MOTORS_ENABLED = "/motors_enabled"
# The names under /hexa_plant, /hexa_bridge and /hexa_ft_sensor are the plant's, the bridge's and the F/T driver's own
# (created as own(name), ~/...): these are what they resolve to under the nodes' default names, for the nodes that
# use them.
APPLIED_VOLTAGE = "/hexa_plant/applied_voltage"  # sensor_msgs/JointState, effort = voltage applied [V]
BRIDGE_VOLTAGE = "/hexa_bridge/applied_voltage"  # sensor_msgs/JointState, effort = voltage the board applied [V]
# Simulator ground truth, for evaluation only (no controller may subscribe): the true plate pose (frame base_link)
# and the force the environment exerts on the tool ({O}, N; the point of contact is the tool's tip).
TRUE_PLATE_POSE = "/hexa_plant/ground_truth/plate_pose"        # geometry_msgs/PoseStamped
TRUE_CONTACT_FORCE = "/hexa_plant/ground_truth/contact_force"  # geometry_msgs/Vector3Stamped
ZERO_FT_SERVICE = "/hexa_plant/zero_ft_sensor"  # std_srvs/Trigger: tare the F/T sensor ("SET ZERO POINT")
RESET_SERVICE = "/hexa_plant/reset"             # std_srvs/Trigger: the robot back to home, at rest
BRIDGE_ZERO_FT_SERVICE = "/hexa_bridge/zero_ft_sensor"  # std_srvs/Trigger: the board tares its F/T sensor
FT_SENSOR_ZERO_SERVICE = "/hexa_ft_sensor/zero_ft_sensor"  # std_srvs/Trigger: the F/T driver tares the sensor

BASE_FRAME = "base_link"   # {O}
PLATE_FRAME = "plate"      # {P}
FT_FRAME = "ft_sensor"


_OWNERS = ("hexa_plant", "hexa_bridge", "hexa_ft_sensor")   # the default node names of the nodes that own names here


def own(name: str) -> str:
    """The private form ``~/...`` of a name the plant, the bridge or the F/T driver owns (``/hexa_plant/...``, ...):
    what the node creates its topic or service as, so that a renamed node offers it under its own name.
    ``own(TRUE_PLATE_POSE)`` is ``~/ground_truth/plate_pose``.
    """
    _, owner, rest = (name.split("/", 2) + ["", ""])[:3]
    if not name.startswith("/") or owner not in _OWNERS or not rest:
        raise ValueError(f"{name!r} is not a name of the plant, the bridge or the F/T driver "
                         f"(/{'/... or /'.join(_OWNERS)}/...)")
    return "~/" + rest


def motor_command(i: int) -> str:
    """``/motor_<i>/command``: sensor_msgs/JointState (one name, effort = armature voltage [V], stamped with the
    measurement it answers) for motor i (1-based).
    """
    if not 1 <= i <= N_MOTORS:
        raise ValueError(f"motor index must be in 1..{N_MOTORS}, got {i}")
    return f"/motor_{i}/command"

