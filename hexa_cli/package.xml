<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexa_cli</name>
  <version>0.1.0</version>
  <description>The hexa command (ros2's habits without the ros2 CLI): the graph files and their launcher, the container, topics, services, parameters, lifecycle, interfaces, rosbag2 bags, the probe, the interface reference.</description>
  <maintainer email="hexa@example.org">hexa maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexa_msgs_py</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
