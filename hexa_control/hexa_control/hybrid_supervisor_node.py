"""``hexa_supervisor``: the force/position hybrid supervisor of Fig. 5 (hexa_control.hybrid) between the
trajectory (/plate/pose_desired, x_d) and the kinematics node (/plate/pose_reference, x_r).

It reads /plate/pose (x_c, FK of the encoders) and /ft_sensor/wrench (the tared F/T reading). With no axis
force-controlled (``selection`` all 0, the sim graph's default) it forwards each x_d through the safety limits
(speed, workspace); with force axes it runs the impedance at every wrench message. Without an F/T reading yet
it does not command the force axes and says so; when x_c or the readings are older than ``input_timeout`` it
holds the last reference, republished every HOLD_PERIOD (never a made-up zero force), and reports an error.

Learning (B_d, K_d by the ILC of eq. 31): ``~/start_learning`` starts a trial, ``~/stop_learning`` ends it and
learns from it; ``~/reset_learning`` goes back to the B_d, K_d parameters; ``~/reset_collision`` releases a latched
collision; ``~/zero_ft_sensor`` forwards a tare to the plant or bridge (names.ZERO_FT_SERVICE). Published:
``~/impedance`` (std_msgs/Float64MultiArray, rows B_d, K_d, zeta over the six axes), ``~/force_error``
(WrenchStamped f_e in the task frame), ``~/iteration`` (DiagnosticArray of each learning iteration's log) and
/diagnostics (safety state, iteration, clipping).
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger

from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import (
    MessageError,
    msg_to_pose,
    msg_to_wrench,
    pose_to_msg,
    seconds_to_stamp,
    stamp_to_seconds,
    wrench_to_msg,
)
from hexa_msgs_py.node import ERROR, OK, WARN, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from .hybrid import HybridSupervisor, SupervisorParams
from .ilc import IlcParams
from .impedance import ImpedanceParams, impedance_defaults
from .safety import SafetyParams

__all__ = ["SupervisorNodeParams", "HybridSupervisorNode", "main"]

HOLD_PERIOD = 0.05      # [s] without a fresh x_r the last one is republished this often (the PIDs time out at 0.5 s)
IMPEDANCE_PERIOD = 0.05  # [s] ~/impedance at most this often (state for plots and bags, not for control)


@dataclass(frozen=True)
class SupervisorNodeParams:
    input_timeout: float = spec(0.2, "x_c or an F/T reading older than this [s]: hold the last reference",
                                low=0.01, high=10.0)
    ft_service: str = spec(names.ZERO_FT_SERVICE, "the plant's or bridge's tare service (std_srvs/Trigger)",
                           read_only=True)


class HybridSupervisorNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_supervisor", **kwargs)
        kin = HexaKinematics()
        self.node_params = declare(self, SupervisorNodeParams).value
        mass = impedance_defaults(kin).mass
        imp = declare(self, ImpedanceParams, {"mass": mass}, on_change=self._on_impedance).value
        ilc = declare(self, IlcParams, on_change=lambda p: self.core.set_learning_params(p)).value
        safety = declare(self, SafetyParams, on_change=lambda p: self.core.set_safety_params(p)).value
        sup = declare(self, SupervisorParams, on_change=self._on_supervisor).value
        # the core learns only inside a trial (~/start_learning .. ~/stop_learning)
        self.core = HybridSupervisor(imp, safety, ilc, lambda pose: kin.inverse(pose, valid_mask=True)[1],
                                     SupervisorParams(learning=False, velocity_cutoff_hz=sup.velocity_cutoff_hz))
        self._learning_wanted = sup.learning
        self._impedance = imp
        self._desired: np.ndarray | None = None
        self._current: tuple[np.ndarray, float] | None = None   # x_c and its receive time [s]
        self._wrench: tuple[np.ndarray, float, float] | None = None  # reading, stamp, receive time [s]
        self._last_step: float | None = None
        self._status, self._level = "waiting for x_d and x_c", WARN
        self._dropped = 0
        self._projected = ""
        self._trial_started: float | None = None
        self._pub_ref = self.create_publisher(PoseStamped, names.POSE_REFERENCE, qos.STATE_QOS)
        self._pub_imp = self.create_publisher(Float64MultiArray, "~/impedance", qos.STATE_QOS)
        self._pub_fe = self.create_publisher(WrenchStamped, "~/force_error", qos.STATE_QOS)
        self._pub_iter = self.create_publisher(DiagnosticArray, "~/iteration", qos.DIAGNOSTICS_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.create_subscription(PoseStamped, names.POSE_DESIRED, self._on_desired, qos.STATE_QOS)
        self.create_subscription(PoseStamped, names.PLATE_POSE, self._on_current, qos.STATE_QOS)
        self.create_subscription(WrenchStamped, names.FT_WRENCH, self._on_wrench, qos.STATE_QOS)
        # the tare is forwarded from a helper node spun in its own thread: a service handler cannot await another
        # service on the EventsExecutor of this rclpy (async service callbacks fail there: ros2/rclpy#1473)
        # (without the process's --ros-args: a __node remap would give it this node's name and parameter services)
        self._helper = rclpy.create_node("hexa_supervisor_ft_client", context=self.context,
                                         use_global_arguments=False, start_parameter_services=False)
        self._ft_client = self._helper.create_client(Trigger, self.node_params.ft_service)
        self._helper_executor = SingleThreadedExecutor(context=self.context)
        self._helper_executor.add_node(self._helper)
        self._helper_thread = threading.Thread(target=self._spin_helper, daemon=True)
        self._helper_thread.start()
        for service, handler in (("~/start_learning", self._start_learning), ("~/stop_learning", self._stop_learning),
                                 ("~/reset_learning", self._reset_learning),
                                 ("~/reset_collision", self._reset_collision)):
            self.create_service(Trigger, service, handler)
        self.create_service(Trigger, "~/zero_ft_sensor", self._zero_ft)
        self._last_reference: tuple[np.ndarray, float] | None = None   # x_r and when it was published [s]
        self._holding = False   # the last step was refused: _hold republishes the last x_r
        self._impedance_published = -np.inf
        self.create_timer(HOLD_PERIOD, self._hold)
        self.create_timer(1.0, self._publish_diagnostics)

    # --- parameters ---------------------------------------------------------------------------------------
    def _on_impedance(self, imp: ImpedanceParams) -> None:
        old = self._impedance
        self._impedance = imp
        if imp.damping != old.damping or imp.stiffness != old.stiffness or imp.selection != old.selection:
            projected = self.core.set_impedance_params(imp)   # new B_d, K_d: the learning starts from them
        else:
            projected = self.core.admittance.set_params(imp)
            self.core.admittance.set_impedance(self.core.learning.damping, self.core.learning.stiffness)
        if projected.any():
            zeta = self.core.admittance.zeta
            self._projected = (f"K_d projected to {self.core.admittance.stiffness[projected].round(3).tolist()} on "
                               f"axes {np.flatnonzero(projected).tolist()} to keep zeta in [{imp.zeta_min}, "
                               f"{imp.zeta_max}] (now {zeta[projected].round(3).tolist()})")
            self.get_logger().warning(self._projected)
        else:
            self._projected = ""

    def _on_supervisor(self, sup: SupervisorParams) -> None:
        self._learning_wanted = sup.learning
        learning = sup.learning and self._trial_started is not None
        self.core.params = SupervisorParams(learning=learning, velocity_cutoff_hz=sup.velocity_cutoff_hz)

    # --- inputs -------------------------------------------------------------------------------------------
    def _pose(self, msg: PoseStamped) -> np.ndarray | None:
        try:
            return msg_to_pose(msg)
        except MessageError as err:
            self._dropped += 1
            self.get_logger().warning(f"dropped a pose: {err}", throttle_duration_sec=5.0)
            return None

    def _on_desired(self, msg: PoseStamped) -> None:
        pose = self._pose(msg)
        if pose is None:
            return
        self._desired = pose
        if not self.core.admittance.selection.any():
            self._step(stamp_to_seconds(msg.header.stamp))

    def _on_current(self, msg: PoseStamped) -> None:
        pose = self._pose(msg)
        if pose is not None:
            self._current = (pose, now_seconds(self))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        try:
            wrench = msg_to_wrench(msg)
        except MessageError as err:
            self._dropped += 1
            self.get_logger().warning(f"dropped an F/T reading: {err}", throttle_duration_sec=5.0)
            return
        self._wrench = (wrench, stamp_to_seconds(msg.header.stamp), now_seconds(self))
        if self.core.admittance.selection.any():
            self._step(self._wrench[1])

    # --- the control step ---------------------------------------------------------------------------------
    def _step(self, stamp: float) -> None:
        if self._desired is None or self._current is None:
            return
        now = now_seconds(self)
        timeout = self.node_params.input_timeout
        prev, self._last_step = self._last_step, stamp
        if prev is None or stamp <= prev:
            self.core.shaper.reset()
            dt = 0.005
        else:
            dt = stamp - prev
        x_c, received = self._current
        force_axes = bool(self.core.admittance.selection.any())
        if now - received > timeout or (force_axes and self._wrench is not None and now - self._wrench[2] > timeout):
            self._status, self._level = f"x_c or the F/T reading is older than {timeout} s: holding", ERROR
            self._holding = True   # _hold republishes the last reference
            return
        if self._wrench is None:
            wrench = np.zeros(6)   # used only when no axis is force-controlled (no force enters then)
            if force_axes:
                self._status, self._level = "no F/T reading yet: not commanding the force axes", WARN
                return
        else:
            wrench = self._wrench[0]
        try:
            x_r = self.core.step(self._desired, x_c, wrench, dt)
        except ValueError as err:
            self._status, self._level = f"refused: {err}", ERROR
            self._holding = True
            return
        st = self.core.state
        if st.safety == "collision":
            self._status, self._level = st.message, ERROR
        else:
            self._status, self._level = f"{st.safety}" + (f"; reference clipped ({st.clipped})" if st.clipped
                                                          else ""), OK
        # x_r is stamped with the time it is for (x_d's or the F/T reading's stamp), not with when it was computed:
        # the kinematics node differentiates successive references over their stamps, and messages bunched by a
        # stall would otherwise give it near-zero dt and huge rates (it did: bursts on the PyBullet helix)
        stamp_msg = seconds_to_stamp(stamp)
        self._pub_ref.publish(pose_to_msg(x_r, stamp_msg))
        self._last_reference = (x_r, now)
        self._holding = False
        if force_axes:
            self._pub_fe.publish(wrench_to_msg(st.force_error, stamp_msg, "task"))
            if now - self._impedance_published >= IMPEDANCE_PERIOD:
                self._impedance_published = now
                self._publish_impedance()

    def _hold(self) -> None:
        """Hold: while steps are refused (stale inputs, a refused reference), republish the last x_r so the robot
        stays where it is (the PIDs stop commanding a stale reference, and the arms would sink unpowered). A late
        x_d alone is no reason: the PIDs extrapolate the last reference with its rate meanwhile.
        """
        if self._last_reference is None or not self._holding:
            return
        x_r, published = self._last_reference
        now = now_seconds(self)
        if now - published >= HOLD_PERIOD:
            self._pub_ref.publish(pose_to_msg(x_r, self.get_clock().now().to_msg()))
            self._last_reference = (x_r, now)

    def _publish_impedance(self) -> None:
        st = self.core.state
        msg = Float64MultiArray()
        msg.layout.dim = [MultiArrayDimension(label="B_d,K_d,zeta", size=3, stride=18),
                          MultiArrayDimension(label="x,y,z,alpha,beta,gamma", size=6, stride=6)]
        msg.data = [float(v) for v in np.concatenate([st.damping, st.stiffness, np.minimum(st.zeta, 1e12)])]
        self._pub_imp.publish(msg)

    # --- services -----------------------------------------------------------------------------------------
    def _start_learning(self, _request, response):
        self._trial_started = now_seconds(self)
        self.core.params = SupervisorParams(learning=self._learning_wanted,
                                            velocity_cutoff_hz=self.core.params.velocity_cutoff_hz)
        cleared = self.core.begin_trial()
        response.success = True
        response.message = (f"trial of iteration {self.core.learning.iteration} started"
                            + ("" if cleared else " (in contact: the compliance offset is kept)")
                            + ("" if self._learning_wanted else " (parameter learning is false: it will not learn)"))
        return response

    def _stop_learning(self, _request, response):
        if self._trial_started is None:
            response.success, response.message = False, "no trial running: call ~/start_learning first"
            return response
        self.core.trial_duration = now_seconds(self) - self._trial_started
        log = self.core.end_trial(restart=False)   # the robot goes on from where it is
        self._trial_started = None
        self.core.params = SupervisorParams(learning=False, velocity_cutoff_hz=self.core.params.velocity_cutoff_hz)
        if log is None:
            response.success, response.message = True, "trial ended; learning is off: nothing learnt"
            return response
        values = {"iteration": log.iteration, "damping": log.damping[2], "stiffness": log.stiffness[2],
                  "next_damping": log.next_damping[2], "next_stiffness": log.next_stiffness[2],
                  "peak_force": log.peak_force[2], "final_force": log.final_force[2],
                  "position_error": log.position_error[2], "contact_samples": log.contact,
                  "notes": "; ".join(log.notes)}
        self._pub_iter.publish(diagnostic_array(self, OK, f"iteration {log.iteration}", values))
        response.success = True
        response.message = ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in values.items())
        return response

    def _reset_learning(self, _request, response):
        self.core.reset_learning()
        response.success, response.message = True, "learning reset to the B_d, K_d parameters (iteration 1)"
        return response

    def _reset_collision(self, _request, response):
        was = self.core.safety.state
        self.core.reset_collision()
        response.success = True
        response.message = "collision released" if was == "collision" else f"no collision latched (state {was})"
        return response

    def _spin_helper(self) -> None:
        try:
            self._helper_executor.spin()
        except Exception:  # noqa: BLE001 - the context shut down with the node: the thread ends
            pass

    def _zero_ft(self, _request, response):
        service = self.node_params.ft_service
        if not self._ft_client.service_is_ready():
            response.success = False
            response.message = f"{service} is not offered (no plant or bridge with an F/T sensor)"
            return response
        done = threading.Event()
        future = self._ft_client.call_async(Trigger.Request())
        future.add_done_callback(lambda _: done.set())
        if not done.wait(timeout=5.0):
            future.cancel()
            response.success, response.message = False, f"{service} did not answer within 5 s"
            return response
        result = future.result()
        response.success, response.message = result.success, f"forwarded to {service}: {result.message}"
        return response

    def destroy_node(self) -> None:
        self._helper_executor.shutdown(timeout_sec=1.0)
        self._helper_thread.join(timeout=2.0)
        self._helper.destroy_node()
        super().destroy_node()

    def _publish_diagnostics(self) -> None:
        st = self.core.state
        message = self._status + (f"; {self._projected}" if self._projected else "")
        self._pub_diag.publish(diagnostic_array(self, self._level, message, {
            "safety": st.safety, "iteration": st.iteration, "learning_trial": self._trial_started is not None,
            "damping": np.round(st.damping, 4).tolist(), "stiffness": np.round(st.stiffness, 4).tolist(),
            "zeta": np.round(np.minimum(st.zeta, 1e12), 3).tolist(),
            "force_error": np.round(st.force_error, 4).tolist(),
            "clipped": st.clipped, "dropped_messages": self._dropped}))


def main(args: list[str] | None = None) -> None:
    run(HybridSupervisorNode, args)


COMPOSABLE = HybridSupervisorNode
