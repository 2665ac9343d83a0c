<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexa_panel</name>
  <version>0.1.0</version>
  <description>The Hexa operator panel (the paper's Fig. 13) in the browser, served by the hexa_panel node, and the hexa_foxglove node: the graph live in the Foxglove app.</description>
  <maintainer email="hexa@example.org">hexa maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexa_msgs_py</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>hexa_description</exec_depend>
  <exec_depend>hexa_kinematics</exec_depend>
  <exec_depend>python3-aiohttp</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- from PyPI (requirements.txt): foxglove-sdk, rosbags -->

  <test_depend>python3-pytest</test_depend>

  <test_depend>hexa_cli</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
