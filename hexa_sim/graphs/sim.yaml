# The simulated Hexa: plant + kinematics + six motor PIDs + hybrid supervisor + trajectory (hexa launch sim):
# trajectory -x_d-> supervisor -x_r-> kinematics -theta_r-> PIDs -V-> plant -joint states, F/T-> ...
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
  - {package: hexa_control, executable: hybrid_supervisor_node, name: hexa_supervisor}
  - {package: hexa_control, executable: trajectory_node, name: hexa_trajectory}
