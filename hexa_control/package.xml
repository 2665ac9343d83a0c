<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexa_control</name>
  <version>0.1.0</version>
  <description>Controllers of the Hexa robot: the control core (PID modes, impedance, ILC, hybrid supervisor), its nodes (motor PIDs, supervisor, trajectory) and the offline experiments.</description>
  <maintainer email="hexa@example.org">hexa maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexa_description</exec_depend>
  <exec_depend>hexa_kinematics</exec_depend>
  <exec_depend>hexa_msgs_py</exec_depend>
  <exec_depend>hexa_cli</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <!-- python-control (tuning) from pip, pinned in requirements.txt, as rosbags is for hexa_cli -->
  <exec_depend>python3-control-pip</exec_depend>

  <!-- The offline experiments (hexa_control.experiments: the studies, the report, the demo) run the simulator
       and draw figures; the control core and its nodes import neither (tests/test_imports.py), so installing the
       nodes on a robot PC pulls in no PyBullet. `hexa experiment` says so when hexa_sim is missing. -->
  <test_depend>hexa_sim</test_depend>
  <test_depend>hexa_hw_emulators</test_depend>
  <test_depend>hexa_panel</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <!-- hexa sweep (hexa_control.experiments.sweep): Ray runs the cells, Parquet holds them; Ray and pyarrow from
       pip, pinned in requirements.txt (no rosdep keys) -->
  <test_depend>python3-pandas</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
