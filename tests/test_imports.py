"""The control core and the nodes import neither the simulator, matplotlib nor the hexa CLI: installing the PID
nodes and the bridge on a robot PC needs no PyBullet, and the core runs without ROS; the simulator and its
validation do not import the control stack (each module imported alone, in a fresh interpreter). What a robot PC
installs to drive the rig (the bridge) declares no run-time dependency on the simulator or the emulators, whose
plants need PyBullet.
"""
from __future__ import annotations

import ast
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

CORE = ("hexa_control.pid", "hexa_control.position_loop", "hexa_control.motor_controller", "hexa_control.sysid",
        "hexa_control.tuning", "hexa_control.hybrid", "hexa_control.impedance", "hexa_control.ilc",
        "hexa_control.safety", "hexa_control.supervisor_runtime", "hexa_control.trajectory",
        "hexa_kinematics.kinematics_step", "hexa_msgs_py.lockstep", "hexa_hw_bridge.supervision",
        "hexa_control.following_error", "hexa_ft_driver.netft", "hexa_ft_driver.optoforce", "hexa_ft_driver.status",
        "hexa_ft_driver.driver", "hexa_ft_driver.transport")
NODES = ("hexa_control.nodes.motor_pid_node", "hexa_control.nodes.hybrid_supervisor_node",
         "hexa_control.nodes.trajectory_node", "hexa_kinematics.kinematics_node", "hexa_hw_bridge.bridge_node",
         "hexa_ft_driver.ft_driver_node",
         "hexa_panel.panel_node", "hexa_panel.foxglove_node")
SIMULATOR = ("hexa_sim.plant", "hexa_sim.plant_experiments", "hexa_sim.plant_node")
SIM_CORE = ("hexa_sim.lockstep",)   # the plant's lockstep protocol: the simulator's, without ROS or PyBullet
FORBIDDEN = {"core": ("hexa_sim", "pybullet", "matplotlib", "rclpy", "hexa_cli", "hexa_hw_emulators"),
             "sim_core": ("hexa_sim.plant", "pybullet", "matplotlib", "rclpy", "hexa_cli", "hexa_control"),
             "node": ("hexa_sim", "pybullet", "matplotlib", "hexa_cli", "hexa_hw_emulators"),
             "sim": ("hexa_control",)}
ROBOT_PC = ("hexa_hw_bridge", "hexa_ft_driver")   # the packages that drive the real rig
NOT_ON_A_ROBOT_PC = {"hexa_sim", "hexa_hw_emulators", "python3-pybullet"}


CASES = ([(m, "core") for m in CORE] + [(m, "sim_core") for m in SIM_CORE] + [(m, "node") for m in NODES]
         + [(m, "sim") for m in SIMULATOR])


@pytest.fixture(scope="module")
def loaded() -> dict[str, subprocess.CompletedProcess]:
    """Each module imported alone in a fresh interpreter, all at once: {module: the run, printing sys.modules}."""
    procs = {m: subprocess.Popen([sys.executable, "-c", f"import sys, {m}; print('\\n'.join(sys.modules))"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for m, _ in CASES}
    out = {}
    for m, p in procs.items():
        stdout, stderr = p.communicate(timeout=120)
        out[m] = subprocess.CompletedProcess(p.args, p.returncode, stdout, stderr)
    return out


@pytest.mark.parametrize("module, kind", CASES)
def test_import_rules(loaded, module, kind):
    run = loaded[module]
    assert run.returncode == 0, run.stderr[-2000:]
    bad = sorted(m for m in run.stdout.split() for f in FORBIDDEN[kind] if m == f or m.startswith(f + "."))
    assert not bad, f"{module} ({kind}) imports {bad}"


@pytest.mark.parametrize("package", ROBOT_PC)
def test_the_robot_pcs_packages_need_no_simulator(package):
    """Their package.xml (what rosdep and colcon install) lists neither the simulator nor the emulators to run."""
    root = ET.parse(Path(__file__).resolve().parent.parent / package / "package.xml").getroot()
    run = {e.text for e in root if e.tag in ("exec_depend", "depend")}
    assert run and not run & NOT_ON_A_ROBOT_PC, sorted(run & NOT_ON_A_ROBOT_PC)


ROOT = Path(__file__).resolve().parent.parent
PACKAGES = sorted(p.parent.name for p in ROOT.glob("hexa_*/package.xml"))


@pytest.mark.parametrize("package", PACKAGES)
def test_every_package_a_package_imports_is_declared(package):
    """Each hexa_* package imported by a package's modules is in its package.xml (exec_depend, or test_depend for
    what only its experiments and tests load): colcon and rosdep install from it.
    """
    root = ET.parse(ROOT / package / "package.xml").getroot()
    declared = {e.text for e in root if e.tag in ("exec_depend", "depend", "test_depend")} | {package}
    imported = set()
    for path in (ROOT / package / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                imported.add(node.module.split(".")[0])
            elif isinstance(node, ast.Import):
                imported.update(alias.name.split(".")[0] for alias in node.names)
    missing = sorted(m for m in imported if m.startswith("hexa_") and m not in declared)
    assert not missing, f"{package} imports {missing} without declaring them in its package.xml"
