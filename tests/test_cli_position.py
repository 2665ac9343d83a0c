"""``hexa sysid`` and ``hexa tune``: on the simulator, on a rosbag2 bag of joint states and commands (what a real
robot's bridge would give), and the files they write (motors.yaml's format, a --params-file).
"""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from builtin_interfaces.msg import Time
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore

from hexa_cli.main import main as hexa_main
from hexa_control.experiments.motor_experiments import PlantIO
from hexa_control.experiments.position_study import StudyConfig
from hexa_control.pid import PidParams
from hexa_control.sysid import record_sweep
from hexa_control.tuning import tune
from hexa_description import load_motors
from hexa_msgs_py import names
from hexa_msgs_py.convert import command_to_msg, joints_to_msg
from hexa_sim.plant import HexaPlant, PlantConfig

MOTORS = load_motors()


class RecordingIO(PlantIO):
    """The plant, logging what a bag recorder would see: the joint states and each motor's commands."""

    def __init__(self, plant: HexaPlant, period: float) -> None:
        super().__init__(plant, period)
        self.log: list[tuple[float, np.ndarray, np.ndarray]] = []

    def apply(self, voltage: np.ndarray) -> None:
        self.log.append((*self.read(), np.array(voltage)))
        super().apply(voltage)


def write_bag(path, log, motors=range(6)) -> None:
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(path, version=9) as writer:
        js = writer.add_connection(names.JOINT_STATES, "sensor_msgs/msg/JointState", typestore=store)
        cmds = {i: writer.add_connection(names.motor_command(i + 1), "sensor_msgs/msg/JointState", typestore=store)
                for i in motors}
        for t, angles, volts in log:
            ns = int(round((100.0 + t) * 1e9))
            sec, nanosec = divmod(ns, 1_000_000_000)
            msg = joints_to_msg(angles, Time(sec=sec, nanosec=nanosec))
            writer.write(js, ns, serialize_message(msg))
            for i, conn in cmds.items():  # a command follows its measurement by 1 ms
                command = command_to_msg(names.JOINT_NAMES[i], float(volts[i]), msg.header.stamp)
                writer.write(conn, ns + 1_000_000, serialize_message(command))


@pytest.mark.slow
def test_sysid_from_a_bag_finds_the_motor_and_writes_a_motors_file(tmp_path):
    with HexaPlant(PlantConfig(mechanism="rotors_only", ft_noise_scale=0.0)) as plant:
        io = RecordingIO(plant, 0.005)
        record_sweep(io, 1, StudyConfig().unloaded, PidParams(kp=14.5, ki=0.6, kd=0.5))
        truth = plant.motors.models()[1]
    write_bag(tmp_path / "sweep", io.log)
    out = tmp_path / "identified.yaml"
    assert hexa_main(["sysid", "--bag", str(tmp_path / "sweep"), "--motors", "2", "--out", str(out)]) == 0
    found = load_motors(out)
    assert found.motors[1].model.a == pytest.approx(truth.a, rel=0.05)
    assert found.motors[1].model.c == pytest.approx(truth.c, rel=0.05)
    assert found.motors[0] == MOTORS.motors[0], "motors not swept keep the base file's values"
    assert out.read_text().startswith("# identified by `hexa sysid` from bag")


def test_sysid_refuses_a_bag_without_the_commands(tmp_path):
    with HexaPlant(PlantConfig(mechanism="rotors_only")) as plant:
        log = [(k * 0.005, plant.encoder(), np.zeros(6)) for k in range(30)]
    write_bag(tmp_path / "bag", log, motors=(0, 1))
    with pytest.raises(ValueError, match="no /motor_3/command"):
        hexa_main(["sysid", "--bag", str(tmp_path / "bag"), "--motors", "3", "--out", str(tmp_path / "x.yaml")])


def test_tune_writes_gains_as_a_motors_file_and_a_params_file(tmp_path, capsys):
    out, params = tmp_path / "tuned.yaml", tmp_path / "pid.yaml"
    assert hexa_main(["tune", "--rule", "zn", "--out", str(out), "--ros-params", str(params)]) == 0
    tuned = load_motors(out)
    expected = tune("zn", MOTORS.motors[2].model, 0.005).gains
    assert tuned.motors[2].pid.kp == pytest.approx(expected.kp, abs=1e-4)
    assert tuned.motors[2].model == MOTORS.motors[2].model
    doc = yaml.safe_load(params.read_text())
    m = MOTORS.motors[4].model
    assert doc["motor_5_pid"]["ros__parameters"]["kff"] == pytest.approx(m.a / m.c, abs=1e-4)
    assert "Ku" in capsys.readouterr().out
