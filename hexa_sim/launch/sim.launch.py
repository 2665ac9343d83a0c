"""``ros2 launch hexa_sim sim.launch.py [backend:=motor_model] [clock:=wall] [real_time_factor:=0] ...`` on a full
ROS 2 install.

Reads the same graph file as ``hexa launch sim`` (hexa_sim/graphs/sim.yaml), its arguments and their defaults
included, so both start the same nodes with the same names, parameters and remappings, and the nodes of one
``container`` (the six PIDs: rclpy has no component container) in one process of hexa_cli.container, as
``hexa launch`` does.
"""
import dataclasses
import sys
import tempfile
from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from hexa_cli.graph import dump_graph, graph_arguments, load_graph

GRAPH = "sim"
ARGUMENTS = graph_arguments(GRAPH)


def _nodes(context):
    graph = load_graph(GRAPH, {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS})
    actions, containers = [], {}
    for entry in graph.nodes:
        if entry.container:
            containers.setdefault(entry.container, []).append(entry)
            continue
        parameters = ([str(graph.params_file)] if graph.params_file else []) + [entry.parameters]
        actions.append(Node(package=entry.package, executable=entry.executable, name=entry.name,
                            namespace=entry.namespace or None, parameters=parameters,
                            remappings=list(entry.remappings.items()), respawn=entry.respawn,
                            respawn_delay=entry.respawn_delay, output="screen"))
    for name, entries in containers.items():
        part = dump_graph(dataclasses.replace(graph, nodes=tuple(entries)), Path(tempfile.mkdtemp()) / f"{name}.yaml")
        actions.append(ExecuteProcess(cmd=[sys.executable, "-m", "hexa_cli.container", str(part)], name=name,
                                      output="screen"))
    return actions


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([DeclareLaunchArgument(name, default_value=value) for name, value in ARGUMENTS.items()]
                             + [OpaqueFunction(function=_nodes)])
