# The simulated Hexa: plant + kinematics + six motor PIDs + trajectory (hexa launch sim).
# Until the hybrid supervisor exists, the trajectory's ~/reference is remapped to /plate/pose_reference.
arguments:
  backend: pybullet      # motor_model: six independent motors of eq. (24), no contact (fast tests)
params_file: sim_params.yaml
nodes:
  - {package: hexa_sim, executable: plant_node, name: hexa_plant, parameters: {backend: $(arg backend)}}
  - {package: hexa_kinematics, executable: kinematics_node, name: hexa_kinematics}
  - {package: hexa_control, executable: motor_pid_node, name: motor_1_pid, parameters: {motor_index: 1}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_2_pid, parameters: {motor_index: 2}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_3_pid, parameters: {motor_index: 3}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_4_pid, parameters: {motor_index: 4}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_5_pid, parameters: {motor_index: 5}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_6_pid, parameters: {motor_index: 6}}
  - package: hexa_control
    executable: trajectory_node
    name: hexa_trajectory
    remappings: {/hexa_trajectory/reference: /plate/pose_reference}
