"""Motor, gearbox, encoder and PID parameters, read from ``config/motors.yaml``.

Model of eq. (24): theta(s)/V(s) = c / (s^2 + a s + b), theta in rad at the gearbox output, V in volts
(Table 1). PID gains of Table 2 in V/rad, V/(rad s) and V s/rad.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from ._validate import DescriptionError, Reader
from .geometry import N_CHAINS
from .paths import config_dir

__all__ = ["DcConstants", "DcMotorChoice", "Gearbox", "MotorModel", "PidGains", "Motor", "MotorRatings", "Motors",
           "load_motors", "write_motors"]


@dataclass(frozen=True)
class DcConstants:
    """Physical constants of one geared DC motor at the gearbox output (eqs. 20-23 with L = 0), SI units.

    J theta'' + B theta' + k theta = K i - tau_load and V = R i + K theta'. ``inertia`` J [kg m^2] is the rotor's
    inertia reflected to the output, ``torque_constant`` K [N m/A] = back-EMF constant [V s/rad], ``damping``
    B [N m s/rad], ``spring`` k [N m/rad] (Table 1's b times J), ``resistance`` R [ohm].
    """

    inertia: float
    torque_constant: float
    damping: float
    spring: float
    resistance: float

    def model(self) -> "MotorModel":
        """The (a, b, c) of eq. (24) these constants give for the unloaded motor."""
        j, k, r = self.inertia, self.torque_constant, self.resistance
        return MotorModel(a=(self.damping + k * k / r) / j, b=self.spring / j, c=k / (r * j))


@dataclass(frozen=True)
class MotorModel:
    """theta(s)/V(s) = c / (s^2 + a s + b), eq. (24); a [1/s], b [1/s^2], c [rad/(V s^2)]."""

    a: float
    b: float
    c: float

    def dc_constants(self, resistance: float, viscous_share: float) -> DcConstants:
        """The physical motor that reproduces this model, given R [ohm] and the share of a due to friction.

        From a = (B + K^2/R)/J and c = K/(R J): K = (1 - share) a / c, J = K / (R c), B = share a J, k = b J.
        """
        if not resistance > 0 or not 0.0 <= viscous_share < 1.0:
            raise ValueError(f"need resistance > 0 and 0 <= viscous_share < 1, got {resistance}, {viscous_share}")
        k = (1.0 - viscous_share) * self.a / self.c
        j = k / (resistance * self.c)
        return DcConstants(inertia=j, torque_constant=k, damping=viscous_share * self.a * j, spring=self.b * j,
                           resistance=resistance)


@dataclass(frozen=True)
class DcMotorChoice:
    """The two constants Table 1 leaves open: armature resistance [ohm] and the viscous share of a."""

    resistance: float
    viscous_share: float


@dataclass(frozen=True)
class Gearbox:
    backlash: float         # total play between motor and arm [rad]
    friction_torque: float  # Coulomb friction at the output [N m]


@dataclass(frozen=True)
class PidGains:
    kp: float  # [V/rad]
    ki: float  # [V/(rad s)]
    kd: float  # [V s/rad]


@dataclass(frozen=True)
class Motor:
    name: str
    model: MotorModel
    pid: PidGains


@dataclass(frozen=True)
class MotorRatings:
    voltage: float  # [V]
    current: float  # [A]
    torque: float   # [N m]
    speed: float    # [rad/s] at the gearbox output


@dataclass(frozen=True)
class Motors:
    motors: tuple[Motor, ...]
    rated: MotorRatings
    gear_ratio: float          # output / motor speed
    encoder_resolution: float  # [rad] at the output shaft
    dc_motor: DcMotorChoice
    gearbox: Gearbox

    def dc_constants(self) -> tuple[DcConstants, ...]:
        """Per motor, the physical constants that reproduce its Table 1 model (see :meth:`MotorModel.dc_constants`)."""
        return tuple(m.model.dc_constants(self.dc_motor.resistance, self.dc_motor.viscous_share) for m in self.motors)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(m.name for m in self.motors)

    @property
    def top_speed(self) -> float:
        """The largest no-load output speed at the rated voltage [rad/s]: c/a x V, the steady state of eq. (24)."""
        return self.rated.voltage * max(m.model.c / m.model.a for m in self.motors)


def load_motors(path: str | Path | None = None) -> Motors:
    """Read and validate the motor parameters (default: the package's ``config/motors.yaml``)."""
    doc = Reader.from_file(Path(path) if path else config_dir() / "motors.yaml")
    motors = []
    for item in doc.items("motors", N_CHAINS):
        motors.append(Motor(
            name=item.string("name"),
            model=MotorModel(a=item.positive("a"), b=item.number("b", 0.0), c=item.positive("c")),
            pid=PidGains(kp=item.number("kp", 0.0), ki=item.number("ki", 0.0), kd=item.number("kd", 0.0))))
    expected = tuple(f"motor_{i}" for i in range(1, N_CHAINS + 1))
    if tuple(m.name for m in motors) != expected:
        raise DescriptionError(f"{doc.where}.motors: names must be {list(expected)} in order, "
                               f"got {[m.name for m in motors]}")
    rated = doc.sub("rated")
    dc, gear = doc.sub("dc_motor"), doc.sub("gearbox")
    return Motors(motors=tuple(motors),
                  rated=MotorRatings(voltage=rated.positive("voltage"), current=rated.positive("current"),
                                     torque=rated.positive("torque"), speed=rated.positive("speed")),
                  gear_ratio=doc.number("gear_ratio", 0.0, 1.0, low_open=True),
                  encoder_resolution=doc.number("encoder_resolution", 0.0, 0.1, low_open=True),
                  dc_motor=DcMotorChoice(resistance=dc.number("resistance", 0.0, 1000.0, low_open=True),
                                         viscous_share=dc.number("viscous_share", 0.0, 0.99)),
                  gearbox=Gearbox(backlash=gear.number("backlash", 0.0, 0.2),
                                  friction_torque=gear.number("friction_torque", 0.0, 10.0)))


def write_motors(path: str | Path, models: dict[int, MotorModel] | None = None,
                 gains: dict[int, PidGains] | None = None, base: str | Path | None = None,
                 comment: str = "") -> Motors:
    """Write a motors file in ``config/motors.yaml``'s format: ``base`` (default: the package's file) with the
    (a, b, c) of ``models`` and the PID gains of ``gains`` ({0-based motor index: value}) replaced, and
    ``comment`` lines on top. The written file is read back and validated; returns what it holds.
    """
    source = Path(base) if base else config_dir() / "motors.yaml"
    load_motors(source)  # refuse to build on an invalid base
    doc = yaml.safe_load(source.read_text())
    for i, m in (models or {}).items():
        doc["motors"][i].update(a=round(float(m.a), 4), b=round(float(m.b), 4), c=round(float(m.c), 4))
    for i, g in (gains or {}).items():
        doc["motors"][i].update(kp=round(float(g.kp), 4), ki=round(float(g.ki), 4), kd=round(float(g.kd), 4))
    header = "".join(f"# {line}\n" for line in comment.splitlines())
    Path(path).write_text(header + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None))
    return load_motors(path)
