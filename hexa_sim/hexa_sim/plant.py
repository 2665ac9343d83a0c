"""The Hexa robot as a PyBullet multibody: six RUS chains closed on the plate, voltage-driven DC motors with
gearbox backlash and friction, an F/T sensor under the plate with a tool, and an environment to touch.

Replaces the paper's SimMechanics model (Section VI). Built from hexa_description alone:

- Each chain is a fixed-base multibody: the motor's rotor (revolute about the motor axis, inertia J of the
  motor, eq. 20), the arm on a second revolute about the same axis whose range is the gearbox backlash (a fixed
  joint when the backlash is 0), the universal joint's cross and the rod (two revolutes, the first parallel to the
  motor axis, the second about the cross's x, perpendicular to it and to the rod). The encoder counts the rotor
  (the IG-42GM's encoder sits on the motor shaft, so the controllers do not see the play).
- The plate is a free multibody: plate, F/T sensor body (fixed), tool (fixed joint at the sensor's measuring
  face, enabled as a force/torque sensor, with a sphere as its only collision shape).
- The spherical joints A_i are point-to-point constraints between each rod's end and the plate (OUR CHOICE of
  closure; the closure error it leaves is measured in docs/simulation.md). No other body collides.
- Gearbox Coulomb friction is a velocity motor with target 0 and a force limit on the rotor joint (the solver
  keeps it stuck below the limit), the motor torque of eqs. (20)-(22) an external torque on the rotor.

Everything is in {O} (z up, m, rad, N, N m), the plate pose as [x, y, z, alpha, beta, gamma] with
R = Rz(alpha) Ry(beta) Rx(gamma) (eq. 1). Deterministic: same config and seed, same inputs -> same outputs.
"""
from __future__ import annotations

import contextlib
import functools
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import pybullet as p
from pybullet_utils import bullet_client
from scipy.spatial.transform import Rotation

from hexa_description import Geometry, Motors, load_ft_sensor, load_geometry, load_motors
from hexa_kinematics import HexaKinematics

from . import _kernels
from .dc_motor import DcMotorBank
from .environment import Environment
from .ft_model import FtSignalChain
from .motor_model import quantise

__all__ = ["MECHANISMS", "MechanismBrokenError", "PlantConfig", "HexaPlant"]

MECHANISMS = ("hexa", "rotors_only")
GRAVITY = 9.81  # [m/s^2]
_IDENTITY = (0.0, 0.0, 0.0, 1.0)
_SMALL_INERTIA = 1e-7  # [kg m^2] transverse inertia of the rotor link (its axis is fixed, so it plays no role)
# The rod's frame (x along the rod) sits at Ry(pi/2) of the cross: at zero universal angles the rod points along
# the arm frame's -z, about as it hangs at home, far from the universal joint's lock (rod parallel to its first axis)
_ROD_ORN = (0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4))
_ROD_X_TO_Y = (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4))  # a cylinder's z onto the motor axis y


class MechanismBrokenError(RuntimeError):
    """The closed chains came apart (loop-closure error over the limit): the state is no longer the robot's."""


@dataclass(frozen=True)
class PlantConfig:
    """Settings of the simulated robot. Every disturbance can be switched off.

    None means "as in hexa_description" (motors.yaml, ft_sensor.yaml).
    """

    dt: float = 0.001                    # physics step [s]
    mechanism: str = "hexa"              # "rotors_only": the six motors with nothing attached (unloaded)
    gravity: bool = True
    backlash: float | None = None        # total gearbox play [rad]; 0 switches it off
    friction_torque: float | None = None  # gearbox Coulomb friction at the output [N m]; 0 switches it off
    motor_spread: float = 0.0            # relative 1-sigma spread of Table 1's a and c from motor to motor
    seed: int = 0                        # of the motor spread and the F/T noise
    ft_noise_scale: float = 1.0          # times the data sheet's noise; 0 switches it off
    ft_bias: tuple[float, ...] = (0.0,) * 6  # [N, N m] added to the F/T reading
    ft_cutoff_hz: float | None = None    # F/T low-pass corner [Hz]
    environment: Environment = field(default_factory=Environment)
    closure_limit: float = 0.0005        # [m]; a larger loop-closure error raises MechanismBrokenError
    solver_iterations: int = 15          # PyBullet constraint solver iterations per step (10: 2x the closure error)
    # the arms' mechanical stops (geometry.yaml arm_angle), compliant (rubber): a spring-damper on the rotor past a
    # stop, exactly 0 inside the range. OUR CHOICE, the real stops' compliance being unknown: the stall torque
    # (about 5 N m) presses 0.02 rad in; critically damped with the rotor's inertia (0.011 kg m^2). Stiffer stops
    # (500-2000 N m/rad) left the chains 0.505-0.567 mm open with the arms held against them (limit 0.5 mm), and
    # PyBullet's own joint limits changed the motion inside the range too.
    stop_stiffness: float = 250.0        # [N m/rad]
    stop_damping: float = 3.3            # [N m s/rad]
    erp: float = 0.8                     # error reduction of the joint constraints (closure drift per step)
    gui: bool = False                    # open PyBullet's GUI (needs a display); DIRECT otherwise
    visual: bool = False                 # build visual shapes (for render(); implied by gui)

    def __post_init__(self) -> None:
        if not 1e-5 <= self.dt <= 0.01:
            raise ValueError(f"physics step dt must be in [1e-5, 0.01] s, got {self.dt}")
        if self.mechanism not in MECHANISMS:
            raise ValueError(f"mechanism must be one of {MECHANISMS}, got {self.mechanism!r}")
        if self.backlash is not None and not 0.0 <= self.backlash <= 0.2:
            raise ValueError(f"backlash must be in [0, 0.2] rad, got {self.backlash}")
        if self.friction_torque is not None and not 0.0 <= self.friction_torque <= 10.0:
            raise ValueError(f"friction_torque must be in [0, 10] N m, got {self.friction_torque}")
        if not 1e-6 <= self.closure_limit <= 0.01:
            raise ValueError(f"closure_limit must be in [1e-6, 0.01] m, got {self.closure_limit}")
        if not 1 <= self.solver_iterations <= 500 or not 0.0 < self.erp <= 1.0:
            raise ValueError(f"need 1 <= solver_iterations <= 500 and 0 < erp <= 1, got "
                             f"{self.solver_iterations}, {self.erp}")
        if not (0.0 <= self.stop_stiffness <= 1e5 and 0.0 <= self.stop_damping <= 1e3):
            raise ValueError(f"need 0 <= stop_stiffness <= 1e5 N m/rad and 0 <= stop_damping <= 1e3 N m s/rad, got "
                             f"{self.stop_stiffness}, {self.stop_damping}")
        if len(self.ft_bias) != 6:
            raise ValueError(f"ft_bias must have 6 entries [N, N m], got {self.ft_bias}")
        if not isinstance(self.environment, Environment):
            raise ValueError(f"environment must be an Environment, got {type(self.environment).__name__}")


@dataclass(frozen=True)
class _Chain:
    body: int
    n_links: int           # 4 (rotor, arm, cross, rod) or 1 for rotors_only
    constraint: int | None


@contextlib.contextmanager
def _stdout_silenced():
    """Point file descriptor 1 at /dev/null for the block (C-level prints included)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _quat(matrix: np.ndarray) -> list[float]:
    return Rotation.from_matrix(matrix).as_quat().tolist()


class HexaPlant:
    """The simulated Hexa robot; drive it with armature voltages, read it like the real one.

    Parameters
    ----------
    config : PlantConfig
    geometry, motors : optional
        Default: hexa_description's files.
    """

    def __init__(self, config: PlantConfig | None = None, geometry: Geometry | None = None,
                 motors: Motors | None = None) -> None:
        self.config = cfg = config or PlantConfig()
        self.geometry = geo = geometry or load_geometry()
        self.motors_spec = motors = motors or load_motors()
        # one stream per random quantity, so that the spread does not change the noise and vice versa
        self.motors = DcMotorBank.from_motors(motors, cfg.motor_spread, np.random.default_rng([cfg.seed, 0]))
        self.backlash = motors.gearbox.backlash if cfg.backlash is None else cfg.backlash
        self.friction_torque = motors.gearbox.friction_torque if cfg.friction_torque is None else cfg.friction_torque
        self.encoder_resolution = motors.encoder_resolution
        sensor = load_ft_sensor()
        self.ft = FtSignalChain(sensor, cfg.dt, [cfg.seed, 1], cfg.ft_noise_scale, cfg.ft_bias, cfg.ft_cutoff_hz)
        self._ft_mass = sensor.mass
        self.kinematics = HexaKinematics(geo)
        self.home_angles = self.kinematics.inverse(geo.home_pose)
        self.time = 0.0  # simulated seconds since construction
        if cfg.mechanism == "hexa" and cfg.environment.kind != "free":
            home = np.asarray(geo.home_pose)
            centre = home[:3] + Rotation.from_euler("ZYX", home[3:]).as_matrix() @ geo.inertia.tool_offset
            if cfg.environment.distance(centre) < geo.inertia.tool_radius:
                raise ValueError(f"the {cfg.environment.kind} surface at height {cfg.environment.height} m cuts the "
                                 f"tool at the home pose (its centre at z = {centre[2]:.4f} m, radius "
                                 f"{geo.inertia.tool_radius} m); put the surface below the tool")
        self._visual = cfg.visual or cfg.gui
        with _stdout_silenced():  # PyBullet's C code prints "argv[0]=" on connect
            self._client = bullet_client.BulletClient(p.GUI if cfg.gui else p.DIRECT)
        c = self._client
        c.setGravity(0.0, 0.0, -GRAVITY if cfg.gravity else 0.0)
        c.setTimeStep(cfg.dt)
        c.setPhysicsEngineParameter(numSolverIterations=cfg.solver_iterations, erp=cfg.erp,
                                    jointFeedbackMode=p.JOINT_FEEDBACK_IN_JOINT_FRAME, deterministicOverlappingPairs=1)
        self.plate: int | None = None
        self.tool_link = 1
        if cfg.mechanism == "hexa":
            self.plate = self._build_plate()
        self.chains = tuple(self._build_chain(i) for i in range(6))
        self.obstacle = cfg.environment.build(c)
        # per-step geometry of the closure kernel
        self._plate_com_offset = bool(geo.inertia.plate_com.any())  # else the base pose is {P}'s (hot path)
        self._geo = _kernels.pack_geometry(geo.base_joints, geo.arm_angles, geo.arm_lengths, geo.rod_lengths,
                                           geo.plate_joints)
        _kernels.warm_up()
        # the per-step calls, bound to this client once (BulletClient looks each attribute up again on every call)
        cid = c._client
        self._step = functools.partial(p.stepSimulation, physicsClientId=cid)
        self._get_joint_states = functools.partial(p.getJointStates, physicsClientId=cid)
        self._get_joint_state = functools.partial(p.getJointState, physicsClientId=cid)
        self._get_base_pose = functools.partial(p.getBasePositionAndOrientation, physicsClientId=cid)
        self._set_torque = functools.partial(p.setJointMotorControl2, physicsClientId=cid)
        self._bodies = [ch.body for ch in self.chains]
        self._chain_joints = [(ch.body, list(range(ch.n_links))) for ch in self.chains]
        self._saved = c.saveState()
        self._reset_state()

    # --- building ------------------------------------------------------------------------------------------
    def _shape(self, kind: str, **kwargs) -> int:
        if not self._visual:
            return -1
        geom = {"box": p.GEOM_BOX, "cylinder": p.GEOM_CYLINDER, "sphere": p.GEOM_SPHERE}[kind]
        return self._client.createVisualShape(geom, rgbaColor=kwargs.pop("rgba", (0.7, 0.7, 0.75, 1.0)), **kwargs)

    def _build_plate(self) -> int:
        c, ine = self._client, self.geometry.inertia
        home = np.asarray(self.geometry.home_pose)
        rot = Rotation.from_euler("ZYX", home[3:]).as_matrix()   # eq. (1)
        sensor_off = np.asarray(ine.ft_sensor_offset)
        tool_com = np.asarray(ine.tool_offset) - sensor_off
        # shapes are placed in the link frame (not at the centre of mass): the tool's sphere is centred on its tip
        sphere = c.createCollisionShape(p.GEOM_SPHERE, radius=ine.tool_radius, collisionFramePosition=tool_com.tolist())
        plate = c.createMultiBody(
            baseMass=ine.plate.mass, baseInertialFramePosition=list(ine.plate_com),
            baseVisualShapeIndex=self._shape("cylinder", radius=0.07, length=0.006),
            basePosition=home[:3].tolist(), baseOrientation=_quat(rot),  # the link frame; Bullet adds the com
            linkMasses=[self._ft_mass, ine.tool.mass], linkCollisionShapeIndices=[-1, sphere],
            linkVisualShapeIndices=[self._shape("cylinder", radius=0.035, length=0.05, rgba=(0.2, 0.2, 0.2, 1)),
                                    self._shape("sphere", radius=ine.tool_radius, rgba=(0.8, 0.2, 0.2, 1),
                                                visualFramePosition=tool_com.tolist())],
            # sensor: frame at its measuring face, mass centred between the face and the plate; tool: frame at the
            # measuring face too, so the joint between them is the sensor's frame (moments about it)
            linkPositions=[sensor_off.tolist(), [0.0, 0.0, 0.0]], linkOrientations=[_IDENTITY] * 2,
            linkInertialFramePositions=[(-sensor_off / 2).tolist(), tool_com.tolist()],
            linkInertialFrameOrientations=[_IDENTITY] * 2, linkParentIndices=[0, 1],
            linkJointTypes=[p.JOINT_FIXED] * 2, linkJointAxis=[[0.0, 0.0, 1.0]] * 2)
        for link, diag in ((-1, ine.plate.inertia_diag), (0, ine.ft_sensor_inertia), (1, ine.tool.inertia_diag)):
            c.changeDynamics(plate, link, localInertiaDiagonal=list(diag))
        # damping is a property of the whole multibody; set together with a link's inertia it lands on the base's
        # inertia (PyBullet 3.2.7, found here), so it gets its own call
        c.changeDynamics(plate, -1, linearDamping=0.0, angularDamping=0.0)
        c.enableJointForceTorqueSensor(plate, self.tool_link, True)
        # Bullet multiplies the two bodies' friction coefficients: 1 on the tool leaves the environment's
        c.changeDynamics(plate, self.tool_link, lateralFriction=1.0)
        return plate

    def _build_chain(self, i: int) -> _Chain:
        c, geo, ine = self._client, self.geometry, self.geometry.inertia
        ch = geo.chains[i]
        base_rot = Rotation.from_euler("z", -ch.arm_angle).as_matrix()   # x along the arm at theta = 0, y the axis
        j_rotor = float(self.motors.inertia[i])
        links = [dict(mass=0.05, pos=[0, 0, 0], com=[0, 0, 0], axis=[0, 1, 0], type=p.JOINT_REVOLUTE,
                      inertia=[_SMALL_INERTIA, j_rotor, _SMALL_INERTIA],
                      visual=self._shape("cylinder", radius=0.02, length=0.03, rgba=(0.3, 0.3, 0.8, 1),
                                         visualFrameOrientation=_ROD_X_TO_Y))]
        if self.plate is not None:
            links += [dict(mass=ine.arm.mass, pos=[0, 0, 0], com=[ine.arm_com, 0, 0], axis=[0, 1, 0],
                           type=p.JOINT_REVOLUTE if self.backlash > 0 else p.JOINT_FIXED,
                           inertia=list(ine.arm.inertia_diag),
                           visual=self._shape("box", halfExtents=[ch.arm_length / 2, 0.01, 0.004],
                                              visualFramePosition=[ch.arm_length / 2, 0, 0])),
                      dict(mass=ine.universal_cross.mass, pos=[ch.arm_length, 0, 0], com=[0, 0, 0], axis=[0, 1, 0],
                           type=p.JOINT_REVOLUTE, inertia=list(ine.universal_cross.inertia_diag), visual=-1),
                      dict(mass=ine.rod.mass, pos=[0, 0, 0], orn=_ROD_ORN, com=[ch.rod_length / 2, 0, 0],
                           axis=[0, 0, 1], type=p.JOINT_REVOLUTE, inertia=list(ine.rod.inertia_diag),
                           visual=self._shape("box", halfExtents=[ch.rod_length / 2, geo.rods.radius, geo.rods.radius],
                                              visualFramePosition=[ch.rod_length / 2, 0, 0]))]
        n = len(links)
        body = c.createMultiBody(
            baseMass=0.0, basePosition=list(ch.base_joint), baseOrientation=_quat(base_rot),
            linkMasses=[x["mass"] for x in links], linkCollisionShapeIndices=[-1] * n,
            linkVisualShapeIndices=[x["visual"] for x in links], linkPositions=[x["pos"] for x in links],
            linkOrientations=[x.get("orn", _IDENTITY) for x in links],
            linkInertialFramePositions=[x["com"] for x in links],
            linkInertialFrameOrientations=[_IDENTITY] * n, linkParentIndices=list(range(n)),
            linkJointTypes=[x["type"] for x in links], linkJointAxis=[x["axis"] for x in links])
        for j, x in enumerate(links):
            c.changeDynamics(body, j, localInertiaDiagonal=x["inertia"], jointDamping=0.0)
            # passive joints: switch PyBullet's default velocity motor off; the rotor's is the gearbox friction
            c.setJointMotorControl2(body, j, p.VELOCITY_CONTROL, targetVelocity=0.0,
                                    force=self.friction_torque if j == 0 else 0.0)
        c.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0)
        if n > 1 and self.backlash > 0:
            c.changeDynamics(body, 1, jointLowerLimit=-self.backlash / 2, jointUpperLimit=self.backlash / 2)
        constraint = None
        if self.plate is not None:
            constraint = c.createConstraint(body, n - 1, self.plate, -1, p.JOINT_POINT2POINT, [0, 0, 0],
                                            [ch.rod_length / 2, 0.0, 0.0],
                                            (np.asarray(ch.plate_joint) - self.geometry.inertia.plate_com).tolist())
            c.changeConstraint(constraint, maxForce=1e4)
        return _Chain(body=body, n_links=n, constraint=constraint)

    def _home_joint_angles(self) -> np.ndarray:
        """(6, 4): rotor, backlash, universal a and b angles that put every arm and the plate on the home pose."""
        geo = self.geometry
        home = np.asarray(geo.home_pose)
        rot = Rotation.from_euler("ZYX", home[3:]).as_matrix()
        q = np.zeros((6, 4))
        for i, ch in enumerate(geo.chains):
            th = self.home_angles[i]
            lam = ch.arm_angle
            tip = ch.base_joint + ch.arm_length * np.array([math.cos(lam) * math.cos(th),
                                                            -math.sin(lam) * math.cos(th), -math.sin(th)])  # eq. (3)
            a = home[:3] + rot @ ch.plate_joint                                                              # eq. (2)
            d = (a - tip) / np.linalg.norm(a - tip)
            arm_rot = Rotation.from_euler("ZY", [-lam, th]).as_matrix()
            da = arm_rot.T @ d  # rod direction in the arm frame = Ry(u_a) Rx(u_b) (0, 0, -1)
            # the arm rests on the gravity side of the play (theta grows downward): rotor half the play behind
            half = self.backlash / 2 if self.plate is not None else 0.0
            q[i] = (th - half, half, math.atan2(-da[0], -da[2]), math.asin(float(np.clip(da[1], -1, 1))))
        return q

    # --- state ---------------------------------------------------------------------------------------------
    def _reset_state(self) -> None:
        c = self._client
        q0 = self._home_joint_angles()
        for i, ch in enumerate(self.chains):
            for j in range(ch.n_links):
                c.resetJointState(ch.body, j, q0[i, j], 0.0)
        self._q = np.zeros((6, 4))
        self._dq = np.zeros((6, 4))
        self._closure = np.zeros(6)
        self.max_closure_error = 0.0   # [m], largest since the last reset
        self._peak_closure = 0.0
        self.voltage = np.zeros(6)
        self.ft.reset()
        self._read(sample_ft=False)  # PyBullet's joint reactions exist only after a step

    def reset(self) -> None:
        """Back to the home pose at rest (the IK solution of the home pose), F/T filter and tare cleared, the
        noise sequence restarted. ``time`` goes on (simulated seconds since construction, never backwards).
        """
        self._client.restoreState(self._saved)
        self._reset_state()

    def _read(self, sample_ft: bool = True) -> None:
        """Read the joints, the plate and the F/T joint after a step; check the loop closure."""
        get_states, q, dq = self._get_joint_states, self._q, self._dq
        if self.plate is None:  # the rotors alone
            for i, (body, joints) in enumerate(self._chain_joints):
                q[i, 0], dq[i, 0] = get_states(body, joints)[0][:2]
            return
        for i, (body, joints) in enumerate(self._chain_joints):  # row assignments: the fastest way found
            st = get_states(body, joints)
            q[i] = (st[0][0], st[1][0], st[2][0], st[3][0])
            dq[i] = (st[0][1], st[1][1], st[2][1], st[3][1])
        pos, quat = self._get_base_pose(self.plate)  # the base's centre of mass
        self._plate = (pos, quat)
        # moments about the joint frame = the sensor frame; the reaction is what the sensor exerts on the tool
        if sample_ft:
            self.ft.sample(-np.asarray(self._get_joint_state(self.plate, self.tool_link)[2]))
        origin = self._plate_origin(pos, quat) if self._plate_com_offset else np.asarray(pos, dtype=float)
        worst = _kernels.closure_errors(self._q, self._geo, origin, np.asarray(quat, dtype=float), self._closure)
        if worst > self.max_closure_error:
            self.max_closure_error = worst
        if worst > self._peak_closure:
            self._peak_closure = worst
        if worst > self.config.closure_limit:
            raise MechanismBrokenError(
                f"loop closure error {worst * 1e3:.3f} mm on chain {int(np.argmax(self._closure)) + 1} exceeds "
                f"{self.config.closure_limit * 1e3:.3f} mm at t = {self.time:.3f} s: the simulated mechanism broke "
                "(too large a step, torque or contact force); reset() it")

    def step(self, voltage, steps: int = 1) -> None:
        """Hold armature voltages [V] (clamped to +- the supply) for ``steps`` physics steps.

        NaN, infinity or a wrong shape is refused before anything moves.
        """
        v = self._checked(voltage, steps)
        self.voltage = v
        for _ in range(steps):
            self._apply_motor_torques(v)
            self._step()
            self.time += self.config.dt
            self._read()

    def _checked(self, voltage, steps: int) -> np.ndarray:
        """Six finite voltages [V], clamped to the supply, and at least one step; else ValueError."""
        v = np.asarray(voltage, dtype=float)
        if v.shape != (6,) or not np.all(np.isfinite(v)):
            raise ValueError(f"voltage must be 6 finite values [V], got {voltage!r}")
        if not (isinstance(steps, int) and steps >= 1):
            raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
        return self.motors.clamp(v)

    def _apply_motor_torques(self, voltage: np.ndarray) -> None:
        """The torques of eqs. (20)-(22) at the rotors' present speeds, handed to PyBullet for the next step."""
        q, dq = self._q[:, 0], self._dq[:, 0]
        tau = self.motors.torque(voltage, q, dq)
        if self.plate is not None:
            tau = tau + self._stop_torque(q, dq)
        tau = tau.tolist()
        set_torque = self._set_torque
        for i, body in enumerate(self._bodies):
            set_torque(body, 0, p.TORQUE_CONTROL, force=tau[i])

    def _stop_torque(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """The mechanical stops' torque [N m] on each rotor at angle ``q`` [rad], speed ``dq`` [rad/s]: exactly 0
        inside the arm's range, so the motion there is untouched.
        """
        low, high = self.geometry.limits.arm_angle
        past = np.minimum(q - low, 0.0) + np.maximum(q - high, 0.0)
        cfg = self.config
        return np.where(past != 0.0, -cfg.stop_stiffness * past - cfg.stop_damping * dq, 0.0)

    def cost_breakdown(self, steps: int, voltage) -> dict[str, float]:
        """Time ``steps`` physics steps at fixed voltages [V] (the simulation advances), by phase: ``motor``
        (eqs. 20-22 and handing the torques over), ``physics`` (PyBullet's step), ``readout`` (joints, plate, F/T
        and the closure check). Returns the mean seconds per step of each phase and ``total``.
        """
        v = self._checked(voltage, steps)
        clock = time.perf_counter
        cost = dict(motor=0.0, physics=0.0, readout=0.0)
        for _ in range(steps):
            t0 = clock()
            self._apply_motor_torques(v)
            t1 = clock()
            self._step()
            t2 = clock()
            self.time += self.config.dt
            self._read()
            t3 = clock()
            cost["motor"] += t1 - t0
            cost["physics"] += t2 - t1
            cost["readout"] += t3 - t2
        out = {k: c / steps for k, c in cost.items()}
        out["total"] = sum(out.values())
        return out

    # --- readings ------------------------------------------------------------------------------------------
    @property
    def rotor_angle(self) -> np.ndarray:
        """True motor angles [rad] at the gearbox output (what the encoder counts, before quantisation)."""
        return self._q[:, 0].copy()

    @property
    def rotor_velocity(self) -> np.ndarray:
        """[rad/s] at the gearbox output."""
        return self._dq[:, 0].copy()

    @property
    def arm_angle(self) -> np.ndarray:
        """True arm angles theta_i [rad] of eq. (3): rotor plus the backlash joint."""
        return self._q[:, 0] + self._q[:, 1]

    def encoder(self) -> np.ndarray:
        """Encoder readings [rad]: the rotor angle in whole counts."""
        return quantise(self._q[:, 0], self.encoder_resolution)

    def _need_plate(self) -> None:
        if self.plate is None:
            raise RuntimeError("this plant has no plate (mechanism 'rotors_only')")

    def ft_reading(self) -> np.ndarray:
        """The F/T sensor's output [Fx, Fy, Fz, Tx, Ty, Tz] (N, N m) in frame ``ft_sensor``: the wrench the tool
        exerts on the sensor, moments about the sensor origin. At rest, before a tare, Fz = -m_tool g.
        """
        self._need_plate()
        return self.ft.reading()

    def tare(self) -> np.ndarray:
        """Zero the F/T sensor ("SET ZERO POINT"); returns the removed offset [N, N m]."""
        self._need_plate()
        return self.ft.tare()

    def plate_pose(self) -> np.ndarray:
        """Ground truth: the plate pose [x, y, z, alpha, beta, gamma] in {O} (m, rad)."""
        self._need_plate()
        pos, quat = self._plate
        return np.concatenate([self._plate_origin(pos, quat), Rotation.from_quat(quat).as_euler("ZYX")])

    def _plate_origin(self, com_position, quat) -> np.ndarray:
        """{P}'s origin in {O} [m] from the plate's centre of mass and orientation (x, y, z, w)."""
        return np.asarray(com_position) - Rotation.from_quat(quat).as_matrix() @ self.geometry.inertia.plate_com

    def contact_force(self) -> np.ndarray:
        """Ground truth: the force [N] in {O} the environment exerts on the tool (normal + friction)."""
        self._need_plate()
        force = np.zeros(3)
        if self.obstacle is None:
            return force
        for cp in self._client.getContactPoints(self.plate, self.obstacle, self.tool_link, -1):
            force += cp[9] * np.asarray(cp[7]) + cp[10] * np.asarray(cp[11]) + cp[12] * np.asarray(cp[13])
        return force

    def take_peak_closure_error(self) -> float:
        """Largest loop-closure error [m] since the previous call (or the reset), for periodic monitoring."""
        peak, self._peak_closure = self._peak_closure, 0.0
        return peak

    @property
    def closure_errors(self) -> np.ndarray:
        """Loop-closure error [m] of each chain after the last step."""
        return self._closure.copy()

    def constraint_forces(self) -> np.ndarray:
        """(6, 3) forces [N] the closure constraints (the spherical joints) applied in the last step."""
        self._need_plate()
        return np.array([self._client.getConstraintState(ch.constraint) for ch in self.chains])

    def render(self, width: int = 320, height: int = 240) -> np.ndarray:
        """An RGB image (height, width, 3) of the robot (CPU renderer; needs ``visual=True``)."""
        if not self._visual:
            raise RuntimeError("render() needs PlantConfig(visual=True)")
        c = self._client
        view = c.computeViewMatrix([0.45, -0.45, 0.05], [0.0, 0.0, -0.2], [0.0, 0.0, 1.0])
        proj = c.computeProjectionMatrixFOV(50.0, width / height, 0.01, 5.0)
        img = c.getCameraImage(width, height, view, proj)[2]
        return np.asarray(img, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]

    def close(self) -> None:
        """Disconnect the physics client."""
        if self._client is not None:
            self._client.disconnect()
            self._client = None

    def __enter__(self) -> "HexaPlant":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
