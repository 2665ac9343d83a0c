"""The lockstep sim graph in one process: the nodes' own core classes on the graph's schedule (no DDS).

:class:`ClosedLoop` is built from a graph (``hexa_cli.graph``: the same params file and overrides a launch
uses) and runs, tick by tick, what the lockstep graph runs (see hexa_msgs_py.lockstep):

1. the plant's tick k: /joint_states (encoders, rotor velocities) and the F/T reading, stamped t_k = k / rate;
2. the trajectory's x_d(t_k) (its Schedule starts at the first tick);
3. the kinematics' FK of the encoders: x_c;
4. the supervisor's step on x_d, x_c (and the F/T reading with a force axis), or its held reference;
5. the kinematics' IK of x_r: theta_r and its rate;
6. each motor's controller on its encoder, theta_r and (``effort_input``) the supervisor's joint effort;
7. the plant holds the six voltages for one tick.

Every value passes through the arithmetic it gets on the wire: poses through a PoseStamped's unit quaternion
(hexa_msgs_py.convert.wire_pose, the code of pose_to_msg and msg_to_pose), stamps through whole nanoseconds; the
float64 arrays of JointState and WrenchStamped cross unchanged. So a graph run and this loop compute on identical
numbers.
The trace also keeps what does not cross DDS (the rotor and arm angles, each loop's phase, the impedance).
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hexa_cli.graph import Graph, load_graph, node_parameters, override
from hexa_description import load_motors
from hexa_kinematics import HexaKinematics
from hexa_kinematics.kinematics_step import KinematicsStep
from hexa_msgs_py import names
from hexa_msgs_py.convert import ns_to_stamp, stamp_to_seconds, wire_pose
from hexa_msgs_py.spec import from_values
from hexa_sim.plant import HexaPlant
from hexa_sim.plant_params import PlantParams

from ..motor_controller import MotorController
from ..position_loop import PHASES
from ..supervisor_runtime import SupervisorRuntime, TrialResult
from ..trajectory import HelixParams, TrajectoryParams

__all__ = ["Trace", "ClosedLoop", "experiment_graph"]

PLANT, KINEMATICS, SUPERVISOR, TRAJECTORY = "hexa_plant", "hexa_kinematics", "hexa_supervisor", "hexa_trajectory"


def experiment_graph(directory: Path, parameters: dict[str, dict], backend: str = "pybullet") -> Graph:
    """The shipped sim graph in lockstep on ``backend``, as fast as it answers (real_time_factor 0), with
    ``parameters`` ({node: {name: value}}) on top of its params file (written into ``directory``): what an
    experiment runs, in process (:class:`ClosedLoop`) or launched.
    """
    graph = load_graph("sim", {"backend": backend, "clock": "lockstep", "real_time_factor": "0.0",
                                "panel": "false"})
    return override(graph, directory, parameters)


@dataclass
class Trace:
    """Per tick (N,): stamps [ns]; the joint states (encoder angles, rotor velocities), the voltages held over the
    tick that ends at each stamp and the commands that answer it (N, 6) [V]; x_d, x_c, x_r (N, 6); theta_r and the
    supervisor's joint effort [N m] (N, 6);
    the F/T reading (N, 6, NaN without a sensor) and the true contact force (N, 3, NaN without contact model). Not
    on DDS: the true plate pose, rotor and arm angles (N, 6; NaN on the motor model), each loop's phase (N, 6,
    index into PHASES) and the impedance's B_d and K_d (N, 6).
    """

    stamp: list = field(default_factory=list)
    position: list = field(default_factory=list)
    velocity: list = field(default_factory=list)
    applied: list = field(default_factory=list)
    command: list = field(default_factory=list)
    desired: list = field(default_factory=list)
    current: list = field(default_factory=list)
    reference: list = field(default_factory=list)
    joint_reference: list = field(default_factory=list)
    effort: list = field(default_factory=list)
    wrench: list = field(default_factory=list)
    true_force: list = field(default_factory=list)
    true_pose: list = field(default_factory=list)
    rotor: list = field(default_factory=list)
    arm: list = field(default_factory=list)
    phase: list = field(default_factory=list)
    damping: list = field(default_factory=list)
    stiffness: list = field(default_factory=list)

    def arrays(self, start: float = -np.inf, end: float = np.inf) -> dict[str, np.ndarray]:
        """The trace as arrays, of the ticks stamped in [start, end) [s] ("time" [s] added)."""
        stamp = np.asarray(self.stamp, dtype=np.int64)
        keep = (stamp * 1e-9 >= start - 1e-12) & (stamp * 1e-9 < end - 1e-12)
        out = {k: np.asarray(v)[keep] for k, v in vars(self).items()}
        out["time"] = out["stamp"] * 1e-9
        return out


class ClosedLoop:
    """The sim graph ``graph`` (every node of sim.yaml, clock lockstep) in one loop; :meth:`run` advances it."""

    def __init__(self, graph: Graph) -> None:
        motors = load_motors()
        kin = HexaKinematics()
        self.plant_params = plant = from_values(PlantParams, node_parameters(graph, PLANT))
        self.plant = plant.make_plant(motors)
        self.steps = plant.steps_per_tick
        self.period_ns = int(round(1e9 / plant.publish_rate_hz))
        self.kinematics = KinematicsStep(kin)
        traj = node_parameters(graph, TRAJECTORY)
        self.schedule = from_values(TrajectoryParams, traj).schedule(from_values(HelixParams, traj), kin)
        self.supervisor = SupervisorRuntime.from_values(node_parameters(graph, SUPERVISOR), kin)
        self.motors = [MotorController.from_values(node_parameters(graph, f"motor_{i}_pid"), motors)
                       for i in range(1, 7)]
        self.tick = 0
        self.applied = np.zeros(6)
        self.trace = Trace()
        self.trials: list[TrialResult] = []   # the scheduled learning trials ended so far

    @classmethod
    def of(cls, parameters: dict[str, dict], backend: str = "pybullet") -> "ClosedLoop":
        """The loop of :func:`experiment_graph` with ``parameters``."""
        with tempfile.TemporaryDirectory() as tmp:
            return cls(experiment_graph(Path(tmp), parameters, backend))

    @property
    def multibody(self) -> bool:
        return isinstance(self.plant, HexaPlant)

    def run(self, seconds: float) -> Trace:
        """Advance ``seconds`` of simulated time (whole ticks); returns the trace since construction."""
        for _ in range(int(round(seconds * 1e9 / self.period_ns))):
            self.step()
        return self.trace

    def step(self) -> None:
        """One tick: publish the plant's state, answer it through the chain, hold the commands."""
        stamp = ns_to_stamp(self.tick * self.period_ns)
        t = stamp_to_seconds(stamp)
        plant, tr = self.plant, self.trace
        if self.multibody and self.plant_params.tare_due(self.tick * self.period_ns):
            plant.tare()
        theta, velocity = np.array(plant.encoder(), dtype=float), np.array(plant.rotor_velocity, dtype=float)
        wrench = np.array(plant.ft_reading(), dtype=float) if self.multibody else np.full(6, np.nan)
        if self.schedule.t0 is None:
            self.schedule.start(t)
        x_d = wire_pose(self.schedule.pose(t))
        x_c = wire_pose(self.kinematics.current(theta))
        sup = self.supervisor
        sup.set_desired(x_d, t)
        sup.set_current(x_c, t)
        if sup.force_axes:
            sup.set_wrench(wrench, t)
        x_r = sup.step(t, t)
        self.trials += sup.ended
        sup.ended.clear()
        effort = sup.effort if x_r is not None else np.zeros(6)   # as the supervisor publishes it with x_r
        if x_r is None:
            x_r = sup.held_reference()
        x_r = wire_pose(x_r)
        ref = self.kinematics.reference(x_r, t)
        if ref is None:
            raise RuntimeError(f"tick {self.tick}: the first reference is refused ({self.kinematics.last_refusal}); "
                               "the lockstep graph would wait for it for ever")
        ref_pos = np.array(ref.position, dtype=float)
        ref_vel = None if ref.velocity is None else np.array(ref.velocity, dtype=float)
        voltage = np.empty(6)
        for i, ctrl in enumerate(self.motors):
            ctrl.set_reference(float(ref_pos[i]), 0.0 if ref_vel is None else float(ref_vel[i]), t, t)
            if ctrl.volts_per_torque:
                ctrl.set_effort(float(effort[i]), t)
            v = ctrl.step(t, float(theta[i]), t)
            if v is None:
                raise RuntimeError(f"tick {self.tick}: {names.JOINT_NAMES[i]} does not command ({ctrl.status})")
            voltage[i] = v
        tr.stamp.append(self.tick * self.period_ns)
        tr.position.append(theta)
        tr.velocity.append(velocity)
        tr.applied.append(self.applied)
        tr.command.append(voltage)
        tr.desired.append(x_d)
        tr.current.append(x_c)
        tr.reference.append(x_r)
        tr.joint_reference.append(ref_pos)
        tr.effort.append(effort)
        tr.wrench.append(wrench)
        tr.true_force.append(plant.contact_force() if self.multibody else np.full(3, np.nan))
        tr.true_pose.append(plant.plate_pose() if self.multibody else np.full(6, np.nan))
        tr.rotor.append(plant.rotor_angle if self.multibody else np.full(6, np.nan))
        tr.arm.append(plant.arm_angle if self.multibody else np.full(6, np.nan))
        tr.phase.append([PHASES.index(c.loop.phase) for c in self.motors])
        tr.damping.append(sup.core.admittance.damping.copy())
        tr.stiffness.append(sup.core.admittance.stiffness.copy())
        plant.step(voltage, self.steps)
        self.applied = voltage
        self.tick += 1
