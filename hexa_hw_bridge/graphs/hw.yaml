# The real robot: the bridge to the Arminno board in place of the plant, with the same control stack as the sim
# graph (hexa launch hw port:=/dev/ttyUSB0). The PID gains (hw_params.yaml) are SIMC for Table 1's motors and the
# serial link's delay: identify and tune the real motors first (hexa sysid --source ros, hexa tune --ros-params)
# and pass theirs with a params file.
arguments:
  port: /dev/ttyUSB0
  panel: true           # the operator panel (hexa_panel) on http://127.0.0.1:8080/
  foxglove: false       # the Foxglove app's view (hexa_foxglove) on ws://127.0.0.1:8765
params_file: hw_params.yaml
nodes:
  - {package: hexa_hw_bridge, executable: bridge_node, name: hexa_bridge, parameters: {port: $(arg port)}}
  - {package: hexa_kinematics, executable: kinematics_node, name: hexa_kinematics}
  - {package: hexa_control, executable: motor_pid_node, name: motor_1_pid, parameters: {motor_index: 1}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_2_pid, parameters: {motor_index: 2}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_3_pid, parameters: {motor_index: 3}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_4_pid, parameters: {motor_index: 4}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_5_pid, parameters: {motor_index: 5}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_6_pid, parameters: {motor_index: 6}}
  - {package: hexa_control, executable: hybrid_supervisor_node, name: hexa_supervisor}
  - {package: hexa_control, executable: trajectory_node, name: hexa_trajectory}
  - {package: hexa_panel, executable: panel_node, name: hexa_panel, if: $(arg panel)}
  - {package: hexa_panel, executable: foxglove_node, name: hexa_foxglove, if: $(arg foxglove)}
