"""``hexa_plant``: the simulated robot. Publishes /joint_states and /ft_sensor/wrench, takes /motor_<i>/command.

Backends (parameter ``backend``): ``pybullet``, the closed-chain multibody with DC motors, backlash, friction, the
F/T sensor and an environment (hexa_sim.plant); ``motor_model``, six independent motors of eq. (24)
(hexa_sim.motor_model), which has no F/T sensor and so publishes no wrench (rather than a zero that would look
measured). A motor whose last command is older than ``command_timeout`` gets 0 V, and the diagnostics say so.
Paced at ``real_time_factor``; publishes /clock (simulated time) when ``publish_clock`` is true.

The pybullet backend also publishes ground truth for evaluation (names.TRUE_PLATE_POSE, TRUE_CONTACT_FORCE) and
offers the services names.ZERO_FT_SERVICE (tare) and RESET_SERVICE (home, at rest). If the simulated mechanism
breaks (loop-closure error over the limit) the plant stops, reports ERROR and waits for a reset.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Header
from std_srvs.srv import Trigger

from hexa_description import load_motors
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names, qos
from hexa_msgs_py.convert import joints_to_msg, pose_to_msg, seconds_to_stamp, vector_to_msg, wrench_to_msg
from hexa_msgs_py.node import ERROR, OK, WARN, diagnostic_array, now_seconds, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from .environment import KINDS, Environment
from .motor_model import MotorBank
from .plant import HexaPlant, MechanismBrokenError, PlantConfig

__all__ = ["PlantParams", "PlantNode", "main"]


@dataclass(frozen=True)
class PlantParams:
    backend: str = spec("pybullet", "plant model", choices=("pybullet", "motor_model"), read_only=True)
    physics_rate_hz: float = spec(1000.0, "integration rate [Hz]", low=100.0, high=20000.0, read_only=True)
    publish_rate_hz: float = spec(500.0, "rate of /joint_states [Hz]; a divisor of physics_rate_hz",
                                  low=1.0, high=2000.0, read_only=True)
    wrench_rate_hz: float = spec(100.0, "rate of /ft_sensor/wrench and /hexa_plant/applied_voltage [Hz]",
                                 low=1.0, high=2000.0, read_only=True)
    command_timeout: float = spec(0.1, "a motor without a fresh command for this long gets 0 V [s]",
                                  low=0.001, high=10.0)
    real_time_factor: float = spec(1.0, "simulated seconds per wall second", low=0.01, high=100.0,
                                   read_only=True)
    publish_clock: bool = spec(False, "publish /clock and stamp messages with simulated time", read_only=True)
    # pybullet backend only; -1 means "as in motors.yaml"
    environment: str = spec("free", "what the tool can touch", choices=KINDS, read_only=True)
    surface_height: float = spec(-0.340, "surface height at x = y = 0 in base_link [m]", low=-0.40, high=-0.20,
                                 read_only=True)
    surface_slope: float = spec(0.0, "tilt of a 'slope' surface [rad]", low=0.0, high=0.5, read_only=True)
    surface_direction: float = spec(0.0, "azimuth toward which the slope falls [rad]", low=-3.1416, high=3.1416,
                                    read_only=True)
    surface_stiffness: float = spec(5000.0, "contact stiffness [N/m]", low=10.0, high=1e7, read_only=True)
    surface_damping: float = spec(50.0, "contact damping [N s/m]", low=0.0, high=1e5, read_only=True)
    gravity: bool = spec(True, "gravity on", read_only=True)
    backlash: float = spec(-1.0, "gearbox play [rad], 0 off, -1 from motors.yaml", low=-1.0, high=0.2,
                           read_only=True)
    friction_torque: float = spec(-1.0, "gearbox friction [N m], 0 off, -1 from motors.yaml", low=-1.0, high=10.0,
                                  read_only=True)
    motor_spread: float = spec(0.0, "relative 1-sigma spread of the motors' a and c", low=0.0, high=0.3,
                               read_only=True)
    ft_noise_scale: float = spec(1.0, "F/T noise, times the data sheet's", low=0.0, high=100.0, read_only=True)
    seed: int = spec(0, "seed of the motor spread and the F/T noise", low=0, high=2**31 - 1, read_only=True)

    def __post_init__(self) -> None:
        if self.real_time_factor != 1.0 and not self.publish_clock:
            raise ValueError(f"real_time_factor {self.real_time_factor} needs publish_clock: true (and use_sim_time "
                             "in the other nodes); stamps in wall time would not match the simulated dynamics")
        ratio = self.physics_rate_hz / self.publish_rate_hz
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"physics_rate_hz ({self.physics_rate_hz}) must be a whole multiple of "
                             f"publish_rate_hz ({self.publish_rate_hz})")
        for name in ("backlash", "friction_torque"):
            if getattr(self, name) < 0.0 and getattr(self, name) != -1.0:
                raise ValueError(f"{name} must be -1 (as in motors.yaml) or >= 0, got {getattr(self, name)}")
        if self.backend == "pybullet":
            self.plant_config()  # the environment and plant checks, at declaration

    def _environment(self) -> Environment:
        return Environment(kind=self.environment, height=self.surface_height, slope=self.surface_slope,
                           direction=self.surface_direction, stiffness=self.surface_stiffness,
                           damping=self.surface_damping)

    def plant_config(self) -> PlantConfig:
        """The pybullet backend's settings."""
        return PlantConfig(dt=1.0 / self.physics_rate_hz, gravity=self.gravity,
                           backlash=None if self.backlash < 0 else self.backlash,
                           friction_torque=None if self.friction_torque < 0 else self.friction_torque,
                           motor_spread=self.motor_spread, seed=self.seed, ft_noise_scale=self.ft_noise_scale,
                           environment=self._environment())


class PlantNode(Node):
    @property
    def params(self) -> PlantParams:
        return self._binding.value

    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_plant", **kwargs)
        self._binding = declare(self, PlantParams)  # command_timeout changes live
        p = self.params
        motors = load_motors()
        self._steps_per_tick = int(round(p.physics_rate_hz / p.publish_rate_hz))
        self._multibody = p.backend == "pybullet"  # the F/T sensor, ground truth and services come with it
        if self._multibody:
            self.plant = HexaPlant(p.plant_config(), motors=motors)
        else:
            kin = HexaKinematics()
            self.plant = MotorBank(motors, 1.0 / p.physics_rate_hz, kin.inverse(kin.geometry.home_pose))
        self._broken: str | None = None
        self._voltage = np.zeros(6)
        self._applied = np.zeros(6)
        self._last_command = [None] * 6   # wall time [s] of each motor's last accepted command
        self._rejected = 0
        self._timed_out = [True] * 6
        self._pub_js = self.create_publisher(JointState, names.JOINT_STATES, qos.STATE_QOS)
        if self._multibody:
            self._pub_wrench = self.create_publisher(WrenchStamped, names.FT_WRENCH, qos.STATE_QOS)
            self._pub_true_pose = self.create_publisher(PoseStamped, names.TRUE_PLATE_POSE, qos.STATE_QOS)
            self._pub_true_force = self.create_publisher(Vector3Stamped, names.TRUE_CONTACT_FORCE, qos.STATE_QOS)
            self.create_service(Trigger, names.ZERO_FT_SERVICE, self._on_zero_ft)
            self.create_service(Trigger, names.RESET_SERVICE, self._on_reset)
        self._pub_clock = self.create_publisher(Clock, names.CLOCK, qos.CLOCK_QOS) if p.publish_clock else None
        self._pub_diag = self.create_publisher(DiagnosticArray, names.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self._pub_applied = self.create_publisher(JointState, names.APPLIED_VOLTAGE, qos.STATE_QOS)
        for i in range(6):
            self.create_subscription(Float64, names.motor_command(i + 1),
                                     lambda msg, i=i: self._on_command(i, msg), qos.COMMAND_QOS)
        self._wrench_every = max(1, int(round(p.publish_rate_hz / p.wrench_rate_hz)))
        self._tick = 0
        self.create_timer(1.0, self._publish_diagnostics)
        # Pacing to absolute deadlines: the EventsExecutor's timers re-arm from the end of the callback
        # (measured: 170 Hz from a 200 Hz timer) and a separate pacing thread waits for the GIL, so a timer
        # at a quarter of the period checks the deadline and ticks when it is due. After a short stall of the
        # process the missed ticks are run at once; a longer one (this VM freezes processes for 50-600 ms a few
        # times per 10 s) pauses the simulated world beyond MAX_CATCH_UP. (Catching up 0.5 s ran the robot open
        # loop on a stale voltage for that long and set the stiffer PIDs of the PyBullet graph oscillating: a
        # frozen simulator is not a frozen controller.)
        self._period = 1.0 / (p.publish_rate_hz * p.real_time_factor)
        self._deadline = time.monotonic() + self._period
        self.create_timer(self._period / 4, self._pace)

    MAX_CATCH_UP = 0.025  # [s] of wall time

    def _pace(self) -> None:
        now = time.monotonic()
        if now - self._deadline > self.MAX_CATCH_UP:
            self._deadline = now
        if now < self._deadline:
            return
        wall = now_seconds(self)
        while now >= self._deadline:
            self._on_tick(wall - (now - self._deadline))  # the tick's scheduled time, on the node's clock
            self._deadline += self._period

    def _on_command(self, i: int, msg: Float64) -> None:
        if not np.isfinite(msg.data):
            self._rejected += 1  # a NaN or infinite command is dropped, never applied as 0 V
            return
        self._voltage[i] = msg.data
        self._last_command[i] = now_seconds(self)

    def _on_tick(self, now: float) -> None:
        """One publish period of simulation ending at ``now`` [s, node clock]."""
        if self._broken is not None:
            return  # stopped until a reset; the diagnostics say why
        timeout = self.params.command_timeout
        self._timed_out = [t is None or now - t > timeout for t in self._last_command]
        applied = np.where(self._timed_out, 0.0, self._voltage)
        try:
            self.plant.step(applied, self._steps_per_tick)
        except MechanismBrokenError as exc:
            self._broken = str(exc)
            self.get_logger().error(f"{exc}; call {names.RESET_SERVICE}")
            return
        stamp = seconds_to_stamp(self.plant.time if self.params.publish_clock else now)
        if self._pub_clock is not None:
            self._pub_clock.publish(Clock(clock=stamp))
        self._pub_js.publish(joints_to_msg(self.plant.encoder(), stamp, velocity=self.plant.rotor_velocity))
        self._tick += 1
        if self._tick % self._wrench_every == 0:
            if self._multibody:
                self._publish_sensor_and_truth(stamp)
            self._pub_applied.publish(JointState(header=Header(stamp=stamp), name=list(names.JOINT_NAMES),
                                                 effort=applied.tolist()))
        self._applied = applied

    def _publish_sensor_and_truth(self, stamp) -> None:
        plant = self.plant
        self._pub_wrench.publish(wrench_to_msg(plant.ft_reading(), stamp, plant.ft.frame_id))
        self._pub_true_pose.publish(pose_to_msg(plant.plate_pose(), stamp))
        self._pub_true_force.publish(vector_to_msg(plant.contact_force(), stamp))

    def _on_zero_ft(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self._broken is not None:
            response.success, response.message = False, "the simulated mechanism is broken; reset first"
            return response
        offset = self.plant.tare()
        response.success = True
        response.message = f"F/T zeroed; removed offset [N, N m] {np.round(offset, 4).tolist()}"
        return response

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        self.plant.reset()
        self._broken = None
        self._voltage[:] = 0.0
        self._last_command = [None] * 6  # commands from before the reset are not applied to the reset robot
        response.success, response.message = True, "robot at home, at rest; F/T tare cleared"
        return response

    def _publish_diagnostics(self) -> None:
        off = [names.JOINT_NAMES[i] for i in range(6) if self._timed_out[i]]
        level, message = (WARN, f"command timeout, 0 V applied to {', '.join(off)}") if off else (OK, "running")
        values = {"backend": self.params.backend, "sim_time": f"{self.plant.time:.3f}",
                  "timed_out": ",".join(off), "rejected_commands": self._rejected,
                  "applied_voltage": np.round(self._applied, 3).tolist()}
        if self._broken is not None:
            level, message = ERROR, f"stopped: {self._broken}"
        if self._multibody:
            values["closure_error_mm"] = f"{self.plant.take_peak_closure_error() * 1e3:.4f}"  # this period's peak
            values["max_closure_error_mm"] = f"{self.plant.max_closure_error * 1e3:.4f}"  # since start or reset
            values["environment"] = self.params.environment
        else:
            values["ft_sensor"] = "none in this backend (no wrench published)"
        self._pub_diag.publish(diagnostic_array(self, level, message, values))


def main(args: list[str] | None = None) -> None:
    run(PlantNode, args)


COMPOSABLE = PlantNode
