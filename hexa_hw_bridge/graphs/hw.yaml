# The real robot: the bridge to the Arminno board in place of the plant, with the same control stack as the sim
# graph, and the F/T sensor through its own interface (hexa launch hw port:=/dev/ttyUSB0 ft:=udp
# ft_address:=192.168.1.1). The PID gains (hw_params.yaml) are SIMC for Table 1's motors and the serial link's delay:
# identify and tune the real motors first (hexa sysid --source ros, hexa tune --ros-params) and pass theirs with a
# params file.
arguments:
  port: /dev/ttyUSB0      # the board's serial device (RS232)
  ft:                     # the F/T sensor: udp (OnRobot's Compute Box over Ethernet), serial (the OptoForce DAQ
    default: udp          # over USB or UART), board (a DAQ wired to the board's UART: FeedbackFt), none
    choices: [udp, serial, board, none]
  ft_address: 192.168.1.1 # ft:=udp: the Compute Box's IPv4 address (its factory default)
  ft_port: 49152          # ft:=udp: its UDP port
  ft_device: /dev/ttyACM0 # ft:=serial: the DAQ's serial device
  panel: true             # the operator panel (hexa_panel) on http://127.0.0.1:8080/
  foxglove: false         # the Foxglove app's view (hexa_foxglove) on ws://127.0.0.1:8765
  pid_container: motor_pids  # the six PIDs share this process (one executor: the graph's CPU a quarter to a
                             # half less, docs/performance.md); empty (pid_container:=""): a process each
params_file: hw_params.yaml
nodes:
  - package: hexa_hw_bridge
    executable: bridge_node
    name: hexa_bridge
    # the board reads no F/T sensor unless one is wired to it (its FeedbackFt frames at 100 Hz)
    parameters: {port: $(arg port), ft_rate_hz: "$(eval \"100.0 if '$(arg ft)' == 'board' else 0.0\")"}
  - package: hexa_ft_driver
    executable: ft_driver_node
    name: hexa_ft_sensor
    parameters: {transport: $(arg ft), address: $(arg ft_address), port: $(arg ft_port), device: $(arg ft_device)}
    if: "$(eval \"'$(arg ft)' in ('udp', 'serial')\")"
  - {package: hexa_kinematics, executable: kinematics_node, name: hexa_kinematics}
  - {package: hexa_control, executable: motor_pid_node, name: motor_1_pid, parameters: {motor_index: 1}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_2_pid, parameters: {motor_index: 2}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_3_pid, parameters: {motor_index: 3}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_4_pid, parameters: {motor_index: 4}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_5_pid, parameters: {motor_index: 5}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_6_pid, parameters: {motor_index: 6}, container: $(arg pid_container)}
  - package: hexa_control
    executable: hybrid_supervisor_node
    name: hexa_supervisor
    # SET ZERO POINT is forwarded to whoever reads the sensor
    parameters: {ft_service: "$(eval \"'/hexa_bridge/zero_ft_sensor' if '$(arg ft)' == 'board' else '/hexa_ft_sensor/zero_ft_sensor'\")"}
  - {package: hexa_control, executable: trajectory_node, name: hexa_trajectory}
  - {package: hexa_panel, executable: panel_node, name: hexa_panel, if: $(arg panel)}
  - {package: hexa_panel, executable: foxglove_node, name: hexa_foxglove, if: $(arg foxglove)}
