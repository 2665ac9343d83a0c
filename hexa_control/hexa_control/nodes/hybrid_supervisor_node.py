"""``hexa_supervisor``: the force/position hybrid supervisor of Fig. 5 (hexa_control.hybrid) between the
trajectory (/plate/pose_desired, x_d) and the kinematics node (/plate/pose_reference, x_r).

It reads /plate/pose (x_c, FK of the encoders) and /ft_sensor/wrench (the tared F/T reading); the policy (stale
inputs, hold, trials) is hexa_control.supervisor_runtime's. ``clock: wall``: with no axis force-controlled
(``selection`` all 0, the sim graph's default) it forwards each x_d through the safety limits (speed, workspace);
with force axes it runs the impedance at every wrench message; while it holds, the held reference is republished
every HOLD_PERIOD. ``clock: lockstep``: one step per tick, once x_d, x_c and (with a force axis) the F/T reading
stamped with the tick are in; a refused step answers the tick with the held reference.

Learning (B_d, K_d by the ILC of eq. 31): ``~/start_learning`` starts a trial, ``~/stop_learning`` ends it and
learns from it; ``~/reset_learning`` goes back to the B_d, K_d parameters; ``~/reset_collision`` releases a latched
collision; ``~/zero_ft_sensor`` forwards a tare to the plant, the bridge or the F/T driver (``ft_service``; answered
on a thread of its own: hexa_msgs_py.node.ServiceThread). Published:
``~/impedance`` (std_msgs/Float64MultiArray, rows B_d, K_d, zeta over the six axes), ``~/force_error``
(WrenchStamped f_e in the task frame), ``~/iteration`` (DiagnosticArray of each learning iteration's log) and
/diagnostics (safety state, iteration, clipping).
"""
from __future__ import annotations

import threading

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger

from hexa_description import load_ft_sensor
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import (
    MessageError,
    check_stamp,
    msg_to_pose,
    msg_to_wrench,
    plausible_pose_box,
    pose_to_msg,
    stamp_to_ns,
    stamp_to_seconds,
    wrench_to_msg,
)
from hexa_msgs_py.lockstep import LastAnswer, StampSync
from hexa_msgs_py.node import OK, Drops, ServiceThread, declare_clock, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare

from ..approach import ApproachParams
from ..force_loop import ForceLoopParams
from ..hybrid import SupervisorParams
from ..ilc import IlcParams
from ..impedance import ImpedanceParams
from ..safety import SafetyParams
from ..supervisor_runtime import WARN as LEVEL_WARN
from ..supervisor_runtime import SupervisorNodeParams, SupervisorRuntime, impedance_overrides

__all__ = ["HybridSupervisorNode", "main"]

FT_DISCOVERY = 2.0   # [s] how long a tare waits for the F/T service to be discovered before it is refused

HOLD_PERIOD = 0.05      # [s] without a fresh x_r the last one is republished this often (the PIDs time out at 0.5 s)
IMPEDANCE_PERIOD = 0.05  # [s] ~/impedance at most this often (state for plots and bags, not for control)


class HybridSupervisorNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_supervisor", **kwargs)
        self.lockstep = declare_clock(self)
        kin = HexaKinematics()
        self.node_params = declare(self, SupervisorNodeParams).value
        imp = declare(self, ImpedanceParams, impedance_overrides(kin), on_change=self._on_impedance).value
        ilc = declare(self, IlcParams, on_change=lambda p: self.core.set_learning_params(p)).value
        safety = declare(self, SafetyParams, on_change=lambda p: self.core.set_safety_params(p)).value
        sup = declare(self, SupervisorParams, on_change=lambda p: self.runtime.set_supervisor_params(p)).value
        approach = declare(self, ApproachParams, on_change=lambda p: self.core.set_approach_params(p),
                           check=self._refused_approach).value
        force_loop = declare(self, ForceLoopParams, on_change=lambda p: self.core.set_force_loop_params(p)).value
        self.runtime = SupervisorRuntime.build(imp, ilc, safety, sup, self.node_params, kin, approach, force_loop)
        self.core = self.runtime.core
        self._impedance = imp
        self._sync = StampSync(("desired", "current", "wrench"))
        self._answer = LastAnswer()
        self._drops = Drops(self)
        ft = load_ft_sensor()
        # a reading beyond twice the sensor's nominal capacity is no measurement (OUR CHOICE of the margin)
        self._ft_limit = (2.0 * np.concatenate([ft.force_range, ft.torque_range])).tolist()
        self._box = plausible_pose_box(kin.geometry.workspace_box)   # no pose, desired or measured, lies outside
        self._projected = ""
        self._pub_ref = self.create_publisher(PoseStamped, names.POSE_REFERENCE, qos.STATE_QOS)
        # the motor force path's torques ride beside x_r, one message per x_r, on either path (0 on the paper's): a
        # PID with effort_input waits for it in lockstep
        self._pub_effort = self.create_publisher(JointState, names.JOINT_EFFORT, qos.STATE_QOS)
        self._pub_imp = self.create_publisher(Float64MultiArray, "~/impedance", qos.STATE_QOS)
        self._pub_fe = self.create_publisher(WrenchStamped, "~/force_error", qos.STATE_QOS)
        self._pub_iter = self.create_publisher(DiagnosticArray, "~/iteration", qos.DIAGNOSTICS_QOS)
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.create_subscription(PoseStamped, names.POSE_DESIRED, self._on_desired, qos.STATE_QOS)
        self.create_subscription(PoseStamped, names.PLATE_POSE, self._on_current, qos.STATE_QOS)
        self.create_subscription(WrenchStamped, names.FT_WRENCH, self._on_wrench, qos.STATE_QOS)
        # the tare is forwarded: its handler waits for the plant's, bridge's or F/T driver's answer on a thread of its
        # own (a service handler cannot await another service on the EventsExecutor of this rclpy, ros2/rclpy#1473;
        # waiting on this node's executor would block it, and composed every node's, the one answering too)
        self._ft_client = self.create_client(Trigger, self.node_params.ft_service)
        self._tare_thread = ServiceThread(self, [(Trigger, "~/zero_ft_sensor", self._zero_ft)])
        for service, handler in (("~/start_learning", self._start_learning), ("~/stop_learning", self._stop_learning),
                                 ("~/reset_learning", self._reset_learning),
                                 ("~/reset_collision", self._reset_collision)):
            self.create_service(Trigger, service, handler)
        self._impedance_published = -np.inf
        if not self.lockstep:
            self.create_timer(HOLD_PERIOD, self._hold)
        self.create_timer(1.0, self._publish_diagnostics)

    # --- parameters ---------------------------------------------------------------------------------------
    def _refused_approach(self, approach: ApproachParams) -> str | None:
        """Why the motor force path cannot take ``approach`` (it engages where the guarded approach nears the
        surface), or None.
        """
        if self.core.force_loop.motor and approach.approach != "guarded":
            return f"approach {approach.approach!r} cannot serve force_path 'motor': it needs 'guarded'"
        return None

    def _on_impedance(self, imp: ImpedanceParams) -> None:
        old = self._impedance
        self._impedance = imp
        if imp.damping != old.damping or imp.stiffness != old.stiffness or imp.selection != old.selection:
            projected = self.core.set_impedance_params(imp)   # new B_d, K_d: the learning starts from them
        else:
            projected = self.core.retune_impedance(imp)
        if projected.any():
            zeta = self.core.admittance.zeta
            self._projected = (f"K_d projected to {self.core.admittance.stiffness[projected].round(3).tolist()} on "
                               f"axes {np.flatnonzero(projected).tolist()} to keep zeta in [{imp.zeta_min}, "
                               f"{imp.zeta_max}] (now {zeta[projected].round(3).tolist()})")
            self.get_logger().warning(self._projected)
        else:
            self._projected = ""

    # --- inputs -------------------------------------------------------------------------------------------
    def _check_stamp(self, msg) -> None:
        """Clock wall: MessageError for a stamp far from now (in lockstep the stamps are the ticks)."""
        if not self.lockstep:
            check_stamp(msg.header.stamp, now_seconds(self))

    def _pose(self, msg: PoseStamped) -> np.ndarray | None:
        try:
            pose = msg_to_pose(msg, box=self._box)
            self._check_stamp(msg)
            return pose
        except MessageError as err:
            self._drops("pose", err)
            return None

    def _on_desired(self, msg: PoseStamped) -> None:
        pose = self._pose(msg)
        if pose is None:
            return
        if self.lockstep:
            return self._arrived(msg.header.stamp, "desired", pose)
        self.runtime.set_desired(pose, stamp_to_seconds(msg.header.stamp))
        if not self.runtime.force_axes:
            self._step(msg.header.stamp, now_seconds(self))

    def _on_current(self, msg: PoseStamped) -> None:
        pose = self._pose(msg)
        if pose is None:
            return
        if self.lockstep:
            return self._arrived(msg.header.stamp, "current", pose)
        self.runtime.set_current(pose, now_seconds(self))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        try:
            wrench = msg_to_wrench(msg, limit=self._ft_limit)
            self._check_stamp(msg)
        except MessageError as err:
            self._drops("F/T reading", err)
            return
        if self.lockstep:
            return self._arrived(msg.header.stamp, "wrench", wrench)
        self.runtime.set_wrench(wrench, now_seconds(self))
        if self.runtime.force_axes:
            self._step(msg.header.stamp, now_seconds(self))

    def _arrived(self, stamp, name: str, value: np.ndarray) -> None:
        """Lockstep: step once the tick's x_d, x_c (and, with a force axis, F/T reading) are in; every tick gets an
        x_r (the held one when the step is refused); a re-sent tick gets the same answer again.
        """
        key = stamp_to_ns(stamp)
        if name == "wrench" and not self.runtime.force_axes:
            return   # position control only: the step does not wait for the F/T, so it never uses it
        if (repeat := self._answer.repeat(key)) is not None:
            self._publish(*repeat)
            return
        self._sync.required = ("desired", "current", "wrench") if self.runtime.force_axes else ("desired", "current")
        inputs = self._sync.put(name, key, value)
        if inputs is None:
            return
        t = stamp_to_seconds(stamp)
        self.runtime.set_desired(inputs["desired"], t)
        self.runtime.set_current(inputs["current"], t)
        if "wrench" in inputs:
            self.runtime.set_wrench(inputs["wrench"], t)
        x_r = self.runtime.step(t, t)
        if x_r is None:
            x_r = self.runtime.held_reference()
        self._publish_reference(x_r, stamp, t)

    # --- the control step ---------------------------------------------------------------------------------
    def _step(self, stamp, now: float) -> None:
        x_r = self.runtime.step(stamp_to_seconds(stamp), now)
        if x_r is not None:
            self._publish_reference(x_r, stamp, now)

    def _publish_reference(self, x_r: np.ndarray, stamp, now: float) -> None:
        """x_r stamped with the time it is for (x_d's or the F/T reading's stamp), not with when it was computed:
        the kinematics node differentiates successive references over their stamps.
        """
        while self.runtime.ended:
            self._publish_iteration(self.runtime.ended.pop(0))
        msg = pose_to_msg(x_r, stamp)
        effort = JointState(header=msg.header, name=list(names.JOINT_NAMES), effort=self.runtime.effort.tolist())
        self._answer.store(stamp_to_ns(stamp), msg, effort)
        self._publish(msg, effort)
        if self.runtime.force_axes:
            self._pub_fe.publish(wrench_to_msg(self.core.state.force_error, stamp, "task"))
            if now - self._impedance_published >= IMPEDANCE_PERIOD:
                self._impedance_published = now
                self._publish_impedance()

    def _publish(self, reference: PoseStamped, effort: JointState) -> None:
        """The joint effort first: a PID waiting for both in lockstep commands on the second."""
        self._pub_effort.publish(effort)
        self._pub_ref.publish(reference)

    def _hold(self) -> None:
        """Wall clock: while steps are refused or stopped (stale inputs, a refused reference), republish the held x_r
        every HOLD_PERIOD so the robot stays where it is (the PIDs keep tracking it, rather than holding wherever their
        reference timeout finds the arms). A late x_d alone is no reason: the PIDs extrapolate the last reference
        meanwhile.
        """
        held = self.runtime.held_reference(answer_every_tick=False)   # (before its first x_r, none)
        now = now_seconds(self)
        self.runtime.stale(now)   # a silent F/T sensor stops the steps of a force axis: hold
        # every tick: the timer keeps the period (a check of the time since the last republish against the same
        # period would skip each tick that fires a little early, down to half the rate)
        if self.runtime.holding and held is not None:
            msg = pose_to_msg(held, self.get_clock().now().to_msg())
            self._publish(msg, JointState(header=msg.header, name=list(names.JOINT_NAMES),
                                          effort=[0.0] * names.N_MOTORS))

    def _publish_impedance(self) -> None:
        st = self.core.state
        msg = Float64MultiArray()
        msg.layout.dim = [MultiArrayDimension(label="B_d,K_d,zeta", size=3, stride=18),
                          MultiArrayDimension(label="x,y,z,alpha,beta,gamma", size=6, stride=6)]
        msg.data = [float(v) for v in np.concatenate([st.damping, st.stiffness, np.minimum(st.zeta, 1e12)])]
        self._pub_imp.publish(msg)

    # --- services -----------------------------------------------------------------------------------------
    def _start_learning(self, _request, response):
        response.success, response.message = True, self.runtime.start_trial(now_seconds(self))
        return response

    def _stop_learning(self, _request, response):
        result = self.runtime.stop_trial(now_seconds(self))
        self._publish_iteration(result)
        response.success, response.message = result.success, result.message
        return response

    def _publish_iteration(self, result) -> None:
        if result.values is not None:
            self._pub_iter.publish(diagnostic_array(self, OK, f"iteration {result.values['iteration']}",
                                                    result.values))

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

    def _zero_ft(self, _request, response):
        service = self.node_params.ft_service
        # a graph just started: its plant's or bridge's service may not be discovered yet (FT_DISCOVERY)
        if not self._ft_client.wait_for_service(timeout_sec=FT_DISCOVERY):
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
        self._tare_thread.destroy()
        super().destroy_node()

    def _publish_diagnostics(self) -> None:
        st = self.core.state
        message = self.runtime.status + (f"; {self._projected}" if self._projected else "")
        level = self.runtime.level
        if self.core.force_loop.motor and self.count_subscribers(names.JOINT_EFFORT) == 0:
            # the force loop's torques would reach no motor: its axis would be held by nothing
            message += f"; force_path motor, but no PID takes {names.JOINT_EFFORT} (their effort_input is false)"
            level = max(level, LEVEL_WARN)
        self._pub_diag.publish(diagnostic_array(self, bytes([level]), message, {
            "safety": st.safety, "iteration": st.iteration, "learning_trial": self.runtime.trial_started is not None,
            "damping": np.round(st.damping, 4).tolist(), "stiffness": np.round(st.stiffness, 4).tolist(),
            "zeta": np.round(np.minimum(st.zeta, 1e12), 3).tolist(),
            "force_error": np.round(st.force_error, 4).tolist(),
            "clipped": st.clipped} | self._drops.values()))


def main(args: list[str] | None = None) -> None:
    run(HybridSupervisorNode, args)


COMPOSABLE = HybridSupervisorNode
