# The simulated Hexa: plant + kinematics + six motor PIDs + hybrid supervisor + trajectory (hexa launch sim):
# trajectory -x_d-> supervisor -x_r-> kinematics -theta_r-> PIDs -V-> plant -joint states, F/T-> ...
# clock:=lockstep (the default): simulated time, the plant steps when every motor answered its tick (see
# hexa_msgs_py.lockstep); clock:=wall: every node acts on arrival and the plant is paced by the wall clock.
arguments:
  backend: pybullet      # motor_model: six independent motors of eq. (24), no contact (fast tests)
  clock: lockstep
  real_time_factor: 1.0  # lockstep: at most this fast; 0 = as fast as the graph answers
  panel: true           # the operator panel (hexa_panel) on http://127.0.0.1:8080/
  foxglove: false       # the Foxglove app's view (hexa_foxglove) on ws://127.0.0.1:8765
  pid_container: motor_pids  # the six PIDs share this process (one executor: the graph's CPU a quarter to a
                             # half less, docs/performance.md); empty (pid_container:=""): a process each
params_file: sim_params.yaml
nodes:
  - {package: hexa_sim, executable: plant_node, name: hexa_plant,
     parameters: {backend: $(arg backend), clock: $(arg clock), real_time_factor: $(arg real_time_factor)}}
  - {package: hexa_kinematics, executable: kinematics_node, name: hexa_kinematics, parameters: {clock: $(arg clock)}}
  - {package: hexa_control, executable: motor_pid_node, name: motor_1_pid, parameters: {motor_index: 1, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_2_pid, parameters: {motor_index: 2, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_3_pid, parameters: {motor_index: 3, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_4_pid, parameters: {motor_index: 4, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_5_pid, parameters: {motor_index: 5, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: motor_pid_node, name: motor_6_pid, parameters: {motor_index: 6, clock: $(arg clock)}, container: $(arg pid_container)}
  - {package: hexa_control, executable: hybrid_supervisor_node, name: hexa_supervisor, parameters: {clock: $(arg clock)}}
  - {package: hexa_control, executable: trajectory_node, name: hexa_trajectory, parameters: {clock: $(arg clock)}}
  - {package: hexa_panel, executable: panel_node, name: hexa_panel, if: $(arg panel)}
  - {package: hexa_panel, executable: foxglove_node, name: hexa_foxglove, if: $(arg foxglove)}
