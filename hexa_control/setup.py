from setuptools import find_packages, setup

package_name = "hexa_control"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="hexa maintainers",
    maintainer_email="hexa@example.org",
    description=open("package.xml").read().split("<description>")[1].split("</description>")[0],
    license="Apache-2.0",
    entry_points={"console_scripts": ["motor_pid_node = hexa_control.nodes.motor_pid_node:main",
                                    "trajectory_node = hexa_control.nodes.trajectory_node:main",
                                    "hybrid_supervisor_node = hexa_control.nodes.hybrid_supervisor_node:main"],
                  "hexa.commands": ["experiment = hexa_control.cli.experiment",
                                    "report = hexa_control.cli.report",
                                    "sweep = hexa_control.cli.sweep",
                                    "sysid = hexa_control.cli.sysid",
                                    "tune = hexa_control.cli.tune"]},
)
