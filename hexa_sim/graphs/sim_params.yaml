# Parameters of the sim graph (--params-file format).
# PID gains (at the end of this file): SIMC with tau_c = 20 ms from the models `hexa sysid` identified on the
# PyBullet plant's unloaded motors, written by
#   hexa sysid --out identified.yaml && hexa tune --model identified.yaml --ros-params pid.yaml
# (the same gains `hexa experiment position` uses). Table 2's (the PIDs' defaults, from motors.yaml) are slower:
# see docs/control.md "The PID gains of the sim graph".
hexa_plant:
  ros__parameters:
    physics_rate_hz: 1000.0
    publish_rate_hz: 200.0
    # a stale command is held this long, then 0 V (the arms then sink slowly: the gearbox friction is below their
    # load); holding longer let a frozen PID process's last voltage swing the stiffer loops into oscillation
    input_timeout: 0.1
    real_time_factor: 1.0
    wrench_rate_hz: 200.0   # the F/T sensor at the state rate
    environment: free
hexa_trajectory:
  ros__parameters:
    mode: helix
    rate_hz: 50.0   # references at 50 Hz: the PIDs extrapolate them with their rate; halves IK and callbacks
    start_delay: 2.5
    radius: 0.025
    rise: 0.015
    period: 8.0
    turns: 1.0
motor_1_pid:
  ros__parameters: {kp: 42.2086, ki: 306.5493, kd: 0.9337, kff: 0.9274}
motor_2_pid:
  ros__parameters: {kp: 43.3952, ki: 313.2258, kd: 0.9834, kff: 0.9476}
motor_3_pid:
  ros__parameters: {kp: 42.524, ki: 314.7895, kd: 0.8687, kff: 0.9523}
motor_4_pid:
  ros__parameters: {kp: 44.9738, ki: 326.165, kd: 1.0005, kff: 0.9867}
motor_5_pid:
  ros__parameters: {kp: 42.8519, ki: 311.3246, kd: 0.9467, kff: 0.9419}
motor_6_pid:
  ros__parameters: {kp: 42.9977, ki: 312.2789, kd: 0.9512, kff: 0.9447}
