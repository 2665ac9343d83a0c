# Parameters of the hw graph (--params-file format). The trajectory is the default helix (HelixParams).
hexa_bridge:
  ros__parameters:
    baud: 115200
    command_timeout: 0.1
hexa_trajectory:
  ros__parameters:
    rate_hz: 50.0      # the PIDs extrapolate the reference with its rate (as in the sim graph)
    start_delay: 2.5   # the bridge connects and the PIDs take the start pose first
