# Parameters of the sim graph (--params-file format).
# PID gains: Table 2's (the PIDs' defaults, from motors.yaml) leave 3-4 deg of error on the PyBullet plant, whose
# gearbox friction (0.2 N m) needs 0.5 V that kp = 14.5 V/rad only gives at 2 deg and ki = 0.6 builds in minutes.
# Until the tuning issue identifies and tunes the loops, the sim graph uses hand-picked gains (at the end of this
# file): helix RMS 1.3 mm in the library on the PyBullet plant, 1.3-1.7 mm over DDS, about 1 mm of which is the
# 0.5 deg backlash the encoders cannot see; 0.5 mm on the motor model. (60/300/1.0 did 1.0 mm in the library but
# oscillated over DDS when a PID process stalled.)
hexa_plant:
  ros__parameters:
    physics_rate_hz: 1000.0
    publish_rate_hz: 200.0
    # a stale command is held this long, then 0 V (the gearbox friction holds the arms); holding longer let a
    # frozen PID process's last voltage swing the stiffer loops of this graph into oscillation
    command_timeout: 0.1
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
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
motor_2_pid:
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
motor_3_pid:
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
motor_4_pid:
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
motor_5_pid:
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
motor_6_pid:
  ros__parameters: {kp: 40.0, ki: 100.0, kd: 0.8}
