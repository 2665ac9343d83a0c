"""Parameters of the simulated plant (``hexa_plant``), and the plant they build (no ROS here)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexa_description import Motors
from hexa_kinematics import HexaKinematics
from hexa_msgs_py.spec import spec

from .environment import KINDS, Environment
from .motor_model import MotorBank
from .plant import HexaPlant, PlantConfig

__all__ = ["PlantParams"]


@dataclass(frozen=True)
class PlantParams:
    backend: str = spec("pybullet", "plant model", choices=("pybullet", "motor_model"), read_only=True)
    physics_rate_hz: float = spec(1000.0, "integration rate [Hz]", low=100.0, high=20000.0, read_only=True)
    publish_rate_hz: float = spec(500.0, "rate of /joint_states [Hz]; a divisor of physics_rate_hz",
                                  low=1.0, high=2000.0, read_only=True)
    wrench_rate_hz: float = spec(100.0, "clock wall: rate of /ft_sensor/wrench and /hexa_plant/applied_voltage [Hz] "
                                                  "(lockstep: every tick)",
                                 low=1.0, high=2000.0, read_only=True)
    input_timeout: float = spec(0.1, "clock wall: a motor without a fresh command for this long gets 0 V [s]",
                                  low=0.001, high=10.0)
    real_time_factor: float = spec(1.0, "simulated seconds per wall second (lockstep: at most; 0 = as fast as the "
                                        "graph answers)", low=0.0, high=100.0, read_only=True)
    paused: bool = spec(False, "clock lockstep: hold the simulated time (from the start, no tick published, until "
                               "set false: a recorder can subscribe first)")
    lockstep_timeout: float = spec(3.0, "clock lockstep: a tick unanswered this long [s, wall] is reported as a "
                                        "fault", low=0.1, high=600.0)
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
    tare_time: float = spec(-1.0, "clock lockstep: tare the F/T sensor before publishing the tick at this simulated "
                                  "time [s] (-1: only by the service)", low=-1.0, high=1e6, read_only=True)

    def __post_init__(self) -> None:
        if 0.0 < self.real_time_factor < 0.01:
            raise ValueError(f"real_time_factor must be 0 (lockstep: as fast as possible) or >= 0.01, got "
                             f"{self.real_time_factor}")
        ratio = self.physics_rate_hz / self.publish_rate_hz
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"physics_rate_hz ({self.physics_rate_hz}) must be a whole multiple of "
                             f"publish_rate_hz ({self.publish_rate_hz})")
        for name in ("backlash", "friction_torque"):
            if getattr(self, name) < 0.0 and getattr(self, name) != -1.0:
                raise ValueError(f"{name} must be -1 (as in motors.yaml) or >= 0, got {getattr(self, name)}")
        if self.backend == "pybullet":
            self.plant_config()  # the environment and plant checks, at declaration

    @staticmethod
    def environment_values(env: Environment) -> dict:
        """The parameters that make the plant's obstacle ``env`` (ValueError for a friction other than the
        default: the node has no parameter for it).
        """
        if env.friction != Environment.friction:
            raise ValueError(f"the plant node's obstacles have friction {Environment.friction}, got {env.friction}")
        return {"environment": env.kind, "surface_height": env.height, "surface_slope": env.slope,
                "surface_direction": env.direction, "surface_stiffness": env.stiffness,
                "surface_damping": env.damping}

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

    @property
    def steps_per_tick(self) -> int:
        """Physics steps per publish period."""
        return int(round(self.physics_rate_hz / self.publish_rate_hz))

    def make_plant(self, motors: Motors) -> HexaPlant | MotorBank:
        """The backend's plant: the PyBullet multibody, or six motor models started at the home pose's angles;
        after one publish period at 0 V, so that every sensor has a reading (the F/T samples at each physics step).
        """
        if self.backend == "pybullet":
            plant = HexaPlant(self.plant_config(), motors=motors)
        else:
            kin = HexaKinematics()
            plant = MotorBank(motors, 1.0 / self.physics_rate_hz, kin.inverse(kin.geometry.home_pose))
        plant.step(np.zeros(6), self.steps_per_tick)
        return plant

    def tare_due(self, stamp_ns: int) -> bool:
        """Whether the tick stamped ``stamp_ns`` is the one to tare at (the tick nearest ``tare_time``)."""
        period = round(1e9 / self.publish_rate_hz)
        return self.tare_time >= 0.0 and stamp_ns == round(self.tare_time * 1e9 / period) * period

    def check_clock(self, lockstep: bool) -> None:
        """The pacing parameters that need simulated time (checked by the node, which knows the clock mode)."""
        if lockstep:
            return
        if self.paused:
            raise ValueError("paused needs clock: lockstep (on the wall clock the world pauses only by a stall)")
        if self.real_time_factor == 0.0:
            raise ValueError("real_time_factor 0 (as fast as possible) needs clock: lockstep")
        if self.real_time_factor != 1.0 and not self.publish_clock:
            raise ValueError(f"real_time_factor {self.real_time_factor} needs publish_clock: true (and use_sim_time "
                             "in the other nodes); stamps in wall time would not match the simulated dynamics")
