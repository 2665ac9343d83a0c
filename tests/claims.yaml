- doc: README.md
  quote: The control core and the nodes import neither `hexa_sim`, matplotlib nor `hexa_cli`
  test: tests/test_imports.py::test_import_rules
  bound: each core and node module, imported alone, loads no hexa_sim, matplotlib or hexa_cli module
- doc: README.md
  quote: an F/T sensor, surfaces to touch) tracks the paper's helix
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: 'the PyBullet sim graph (lockstep): true plate RMS error <= 1.3 mm over 8 s of the helix; closure <= 0.05 mm'
- doc: README.md
  quote: learns to touch an unknown obstacle lightly, in closed loop over Fast DDS
  test: tests/test_touch_task.py::test_the_touch_through_the_graph_is_the_in_process_touch
  bound: 2 iterations of hexa experiment touch --graph through the launched lockstep graph give records equal to the in-process
    ones (lightness itself is bounded in process only)
- doc: README.md
  quote: a documented protocol, a fuzzed codec, a board emulator on a pseudo-terminal
  test: tests/test_protocol.py::test_fuzz_corpus_of_100000_frames
  bound: '100 000 frames, > 19 000 corrupted, garbage between, fed in random chunks: 0 corrupted frames accepted, every
    intact frame recovered'
- doc: README.md
  quote: The hw graph tracks the helix through it within 2x of the same graph on the motor-model plant
  test: tests/test_graph_hw.py::test_helix_on_the_emulator_within_twice_the_motor_model
  bound: median 3 s-quarter helix RMS through the bridge and emulator at 115200 baud <= 2.0x the motor-model graph's (both
    composed); with 1e-4 bit errors 12 s RMS <= 3 mm
- doc: README.md
  quote: survives bit errors, freezes, unplugging, reboots and a killed bridge
  test: tests/test_graph_hw.py::test_faults_on_the_emulator
  bound: 'freeze reported <= 20 ms (better of two); unplug: port lost, reconnects >= 1, joint states resume; reboot seen,
    reboots == 1, board enabled; killed bridge: board watchdog trips <= 55 ms (bit errors: the helix test)'
- doc: README.md
  quote: 'the plant''s experiments; position and force control; the panel: report/index.md (~12 min)'
  command: make demo
- doc: README.md
  quote: then runs the tests (16-37 min on the 2-core CI VM, by machine kind)
  command: make test
- doc: README.md
  quote: the tests not marked `slow` (35-65 s on the 2-core CI VM, by machine kind)
  command: make test-fast
- doc: README.md
  quote: every table beside the paper's values and every figure, including two screenshots of the operator panel
  command: make demo
- doc: README.md
  quote: Both create the venv on first use (`make setup`, idempotent)
  command: make setup && make setup
- doc: README.md
  quote: rclpy 7.1.6 from the ROS wheels with Fast DDS, numpy, scipy, numba, torch 2.13.0 CPU
  command: grep -E '^(ros-jazzy-rclpy|torch)' requirements.txt
- doc: README.md
  quote: and qemu-system-arm (the firmware's images and their boot in QEMU) are installed with apt when missing
  command: make system (on a machine without them)
- doc: README.md
  quote: cross-builds the board's firmware images (HT32F175x and QEMU's lm3s6965evb) and prints their flash and RAM
  command: make firmware
- doc: README.md
  quote: from the nodes (`tests/test_interface_reference.py` fails when it is stale)
  test: tests/test_interface_reference.py::test_the_interface_reference_is_up_to_date
  bound: python -m hexa_cli.reference --check docs/interfaces.md exits 0
- doc: README.md
  quote: On a full ROS 2 Jazzy install the packages also build with colcon
  command: colcon build (in a ROS 2 Jazzy workspace holding this repository)
- doc: README.md
  quote: they are ament_python packages with package.xml format 3
  command: grep -H -e 'format=' -e build_type hexa_*/package.xml
- doc: README.md
  quote: a live gain [V/rad]; kp -1 is refused with the allowed range
  test: tests/test_cli_tools.py::test_param_set_out_of_range_fails_with_the_reason
  bound: 'hexa param set of an out-of-range value exits 1 with ''Set parameter failed: '' naming the parameter and its limit
    10.0; the value unchanged'
- doc: README.md
  quote: 'refused, with the reason, while the # start-up helix still runs (~20 s)'
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: a run asked while the touch moves is answered 'refused ... moves' (the ~20 s is not asserted)
- doc: README.md
  quote: F_z, B_d and K_d, the z of x_d, x_r and x_c, from the bag alone
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: hexa report BAG exits 0, writes bag_contact.png (> 10 kB) and bag_iterations.csv equal to the iteration logs the
    supervisor published
- doc: README.md
  quote: Ctrl-C in the launch's shell stops every node cleanly
  test: tests/test_launch.py::test_hexa_launch_runs_and_stops_cleanly
  bound: 'hexa launch sim --duration 6 and 1: exit 0, every node exits 0 by itself on the SIGINT, no died, no traceback'
- doc: README.md
  quote: each row depends only on rows above it (the `hexa_*` exec_depend edges of the package.xml files
  command: grep -H '<exec_depend>hexa_' hexa_*/package.xml
- doc: README.md
  quote: the bridge and the F/T driver declare neither the simulator nor the emulators
  test: tests/test_imports.py::test_the_robot_pcs_packages_need_no_simulator
  bound: hexa_hw_bridge's and hexa_ft_driver's package.xml exec_depend/depend list none of hexa_sim, hexa_hw_emulators,
    python3-pybullet
- doc: README.md
  quote: '`hexa launch sim` starts ten control nodes in five processes on Fast DDS (the six PIDs share one, `motor_pids`:'
  test: tests/test_launch.py::test_the_six_pids_share_a_container_unless_pid_container_is_empty
  bound: the launcher's processes are the graph's nodes with motor_1..6_pid replaced by one hexa_cli.container process
    motor_pids running exactly those six nodes; pid_container:="" gives a process per node
- doc: README.md
  quote: graph took 83 % of a core at 200 Hz against 160 % with a process each
  command: python bench/bench_nodes.py
- doc: README.md
  quote: in the hw graph the bridge stands where the plant is, and the F/T driver `hexa_ft_sensor` publishes `/ft_sensor/wrench`
  test: tests/test_launch.py::test_the_hw_graphs_ft_argument_chooses_who_reads_the_sensor_and_who_tares_it
  bound: hexa_ft_sensor is in the hw graph for ft udp and serial (not board, none), the supervisor's tare pointed at it
- doc: README.md
  quote: the supervisor's wrench on the force axis reaches each motor's voltage through J^T on `/joint_effort`
  test: tests/test_force_loop.py::test_the_motor_path_presses_through_the_arms_and_stops_on_a_stale_reading_or_a_collision
  bound: a too-light touch gives joint efforts whose virtual work moves the plate down; none on a stale reading or after
    a collision
- doc: docs/cli.md
  quote: Options may come anywhere among the `name:=value` arguments, as ros2 takes them
  test: tests/test_cli_verbs.py::test_launch_takes_options_anywhere_and_ros2s_launch_file_form
  bound: 'hexa launch hw --composed port:=/dev/ttyX panel:=false: composed, the bridge''s port set, no panel; a stray name:=value
    is refused'
- doc: docs/cli.md
  quote: Ctrl-C, SIGTERM or the duration ends every process (SIGINT, SIGTERM after 5 s, SIGKILL, by PID
  test: tests/test_launch.py::test_hexa_launch_runs_and_stops_cleanly
  bound: '--duration 6 and 1: exit 0 and every node''s exit code 0 (none needed SIGTERM or SIGKILL)'
- doc: docs/cli.md
  quote: a node still importing exits at once with code 0, a node being built or running tears down and exits 0
  test: tests/test_launch.py::test_sigint_during_start_up_is_a_clean_exit
  bound: 'SIGINT 0.2, 1.0 and 2.5 s after starting the plant node: exit code 0'
- doc: docs/cli.md
  quote: 'a node that dies is reported, and respawned if its entry says `respawn: true`'
  test: tests/test_launch.py::test_a_dead_node_is_reported_and_respawned
  bound: 'SIGKILLed nodes reported ''died (exit code -9)''; the respawn: true one started twice and runs, the other started
    once'
- doc: docs/cli.md
  quote: '`hexa run PKG EXE [--ros-args ...]` | one node, like `ros2 run`'
  test: tests/test_launch.py::test_hexa_run_starts_one_node_with_its_ros_args
  bound: the renamed plant publishes at 50 Hz within 5 %, its topics under the new name; SIGINT ends it with 0
- doc: docs/cli.md
  quote: the nodes; a node's subscribers, publishers, service servers and clients, like `ros2 node`
  test: tests/test_cli_verbs.py::test_node_list_and_info
  bound: node list holds the test nodes; node info lists the publisher and the service server under their sections; an unknown
    node exits 1
- doc: docs/cli.md
  quote: 'like `ros2 topic` (`info -v`: each endpoint''s node and QoS)'
  test: tests/test_cli_verbs.py::test_topic_type_info_and_echo_once
  bound: info -v prints the type, publisher count 1, the node name and RELIABLE; echo --once prints one message
- doc: docs/cli.md
  quote: 'like `ros2 service`: e.g. `hexa service call /hexa_trajectory/run_touch std_srvs/srv/Trigger`'
  test: tests/test_cli_verbs.py::test_service_list_type_and_call
  bound: list -t and type name the Trigger service; call sends once and prints its response; bad field, unknown service,
    wrong type exit 1 with the reason
- doc: docs/cli.md
  quote: '`dump` writes `--params-file` YAML; `describe` prints types, descriptions and constraints'
  test: tests/test_cli_verbs.py::test_param_describe_and_load
  bound: describe prints type double, the description, min 0.0, max 10.0; load sets both parameters, a refused one exits
    1 naming the limit
- doc: docs/cli.md
  quote: a refused value prints the node's reason
  test: tests/test_cli_tools.py::test_param_set_out_of_range_fails_with_the_reason
  bound: 'exit 1, stderr ''Set parameter failed: '' with the parameter and its limit 10.0; the value unchanged'
- doc: docs/cli.md
  quote: the transitions they offer, a transition by label or id, like `ros2 lifecycle`
  test: tests/test_cli_verbs.py::test_lifecycle_nodes_get_list_set
  bound: 'get/list/set on a lifecycle node: configure by label, activate by id 3, states read back; an unoffered or refused
    transition exits 1'
- doc: docs/cli.md
  quote: the fields of a message or service type, like `ros2 interface show`
  test: tests/test_cli_verbs.py::test_interface_show
  bound: JointState and SetBool printed field for field as ros2 does; an unknown type exits 1
- doc: docs/cli.md
  quote: a real rosbag2 bag (MCAP by default) from raw CDR subscriptions
  test: tests/test_bag.py::test_record_command_stops_on_sigint_and_closes_the_bag
  bound: 'hexa bag record -o DIR /bag/x without --storage: SIGINT exit 0, an mcap bag holding the 50 messages sent'
- doc: docs/cli.md
  quote: with the publishers' offered QoS in the metadata
  test: tests/test_bag.py::test_metadata_has_the_offered_qos_profiles
  bound: metadata version 9; each topic's offered_qos_profiles (reliable, volatile, infinite deadline) and a RIHS01_ type
    hash
- doc: docs/cli.md
  quote: republishes the recorded bytes with the recorded timing and QoS
  test: tests/test_bag.py::test_play_command_delivers_every_message_with_the_recorded_timing
  bound: every message's bytes in order; median lateness < 20 ms, max < 500 ms; time scale within 10 % of 1/rate (rates
    1 and 2)
- doc: docs/cli.md
  quote: '`hexa bag info DIR` | like `ros2 bag info`'
  test: tests/test_bag.py::test_info_command
  bound: storage id, message count and each topic's type and count printed as ros2 bag info does; a non-bag exits 1
- doc: docs/cli.md
  quote: identify eq. (24) per motor from sine sweeps
  test: tests/test_cli_position.py::test_sysid_from_a_bag_finds_the_motor_and_writes_a_motors_file
  bound: 'from a bag of a sweep: motor 2''s a and c within 5 % of the plant''s; motors not swept keep the base file''s values'
- doc: docs/cli.md
  quote: through the robot's topics (plant node with `publish_clock:=true`, or the bridge; PID nodes off)
  test: tests/test_graph_position.py::test_sysid_through_the_topics_of_a_running_plant
  bound: 'hexa sysid --source ros against the plant node: a and c of motors 1-3 within 5 % of motors.yaml''s'
- doc: docs/cli.md
  quote: PID gains from a motors file's models; writes them into a motors file and, with `--ros-params`, a `--params-file`
    for the six PID nodes
  test: tests/test_cli_position.py::test_tune_writes_gains_as_a_motors_file_and_a_params_file
  bound: '--rule zn: motor 3''s kp equals tune()''s to 1e-4, its model kept; the params file''s kff = a/c to 1e-4'
- doc: docs/cli.md
  quote: the impedance learning from both initial sets with the paper's law and the normalised one
  test: tests/test_contact_slope_obstacle.py::test_the_ilc_command_reports_the_libraries_learning
  bound: '--iterations 2 --improved-iterations 1: 4 runs (2 laws x 2 sets), the rows equal run_ilc''s to 1e-9; Table 4''s
    CSV 4 rows'
- doc: docs/cli.md
  quote: without B_d, K_d it learns them first (paper's law, 40 iterations)
  command: .venv/bin/hexa experiment slope
- doc: docs/cli.md
  quote: '`--force-path motor`: z held by the force loop at the motors after a guarded touch'
  test: tests/test_force_path_experiment.py::test_the_slope_of_fig_25_with_the_force_loop
  bound: max |F|, |T| within 10 % of 1.286 N, 0.0282 N m; contact within 2 % of 98.1 %
- doc: docs/cli.md
  quote: '`final_force` (mean F/T F_z over the last 0.5 s), `contact_share_final` (share of the last 1 s in true contact)'
  test: tests/test_touch_task.py::test_a_bouncing_touch_is_judged_by_its_first_contact_losses_and_the_last_second
  bound: 'synthetic trace: peak 1.8 N true / 2.5 N F/T of the first contact, 2 contact losses, share 0.9, final 0.24 N'
- doc: docs/cli.md
  quote: judges it from the bag and compares (exit 1 if the records differ)
  test: tests/test_touch_task.py::test_the_touch_through_the_graph_is_the_in_process_touch
  bound: --iterations 2 --graph exits 0 and prints that the graph's records are identical to the in-process ones (the exit-1
    path is not exercised)
- doc: docs/cli.md
  quote: '`hexa_control.experiments.touch_task.run_touch` gives them in Python'
  test: tests/test_touch_task.py::test_the_touch_command_writes_a_record_per_iteration
  bound: run_touch's records equal the command's JSON; peaks 2.767, 0.669 N and finals 0.285, 0.288 N within 10 %; in contact
    100 %
- doc: docs/cli.md
  quote: '`--graph hw` through the hardware path, where there is no ground truth'
  command: .venv/bin/hexa experiment touch --graph hw
- doc: docs/cli.md
  quote: one learning through the launched lockstep sim graph, or through the hardware path
  command: .venv/bin/hexa experiment ilc --graph sim; .venv/bin/hexa experiment ilc --graph hw
- doc: docs/cli.md
  quote: the contact figures of a recorded run from the bag alone
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: 'hexa report BAG: exit 0, bag_contact.png > 10 kB, bag_iterations.csv equal to the published iteration logs'
- doc: docs/cli.md
  quote: the Arminno board on a pty, driving the motor models or the PyBullet robot (hardware in the loop)
  test: tests/test_graph_hw.py::test_the_helix_on_the_pybullet_robot_in_processes
  bound: 'the hw graph on the emulated PyBullet robot, F/T over UDP: helix RMS <= 1.35 mm over 12 s, board enabled'
- doc: docs/cli.md
  quote: so the CLI core in `hexa_cli` does not depend on the controllers
  test: tests/test_imports.py::test_every_package_a_package_imports_is_declared
  bound: every hexa_* package a package's modules import is declared in its package.xml (hexa_cli declares only hexa_msgs_py)
- doc: docs/cli.md
  quote: 'an `if` (a node launched only when its argument is true: `panel`, `foxglove`)'
  test: tests/test_launch.py::test_sim_graph_loads
  bound: hexa_panel in the sim graph by default, absent with panel:=false (foxglove not checked)
- doc: docs/cli.md
  quote: another value is refused with the list, as ros2 launch's
  test: tests/test_launch.py::test_the_hw_graphs_ft_argument_chooses_who_reads_the_sensor_and_who_tares_it
  bound: 'ft:=usb refused: is not one of [''udp'', ''serial'', ''board'', ''none'']'
- doc: docs/cli.md
  quote: evaluated with no names but its literals
  test: tests/test_launch.py::test_bad_graphs_are_refused
  bound: $(eval open) refused with cannot evaluate 'open'; the hw graph's $(eval ...) picks the F/T nodes (its ft test)
- doc: docs/cli.md
  quote: On a full ROS 2 install, `ros2 launch hexa_sim sim.launch.py` reads the same file
  command: ros2 launch hexa_sim sim.launch.py (on a full ROS 2 Jazzy install)
- doc: docs/cli.md
  quote: A launch file with no graph file of its name is refused with the reason
  test: tests/test_cli_verbs.py::test_launch_takes_options_anywhere_and_ros2s_launch_file_form
  bound: 'launch hexa_sim sim.launch.py runs the sim graph with its arguments; hexa_kinematics sim.launch.py raises: hexa_kinematics
    has no graph ''sim'''
- doc: docs/cli.md
  quote: and then until the listing has not changed for 1.5 s, at most 5 s in all
  test: tests/test_cli_verbs.py::test_a_listing_waits_until_the_graph_has_settled
  bound: a listing growing in steps is returned complete, >= LISTING_QUIET (1.5 s) after its last change, within DISCOVERY_TIMEOUT
    (5 s) + 1 s
- doc: docs/cli.md
  quote: about 3-5 s on the running sim graph, whose eleven nodes a new participant saw complete after 2.0-3.1 s (five tries)
  command: '.venv/bin/hexa launch sim, then five times: time .venv/bin/hexa node list'
- doc: docs/cli.md
  quote: ends with exit code 1 and no traceback
  test: tests/test_cli_tools.py::test_echo_into_a_closed_pipe_stops_without_a_traceback
  bound: 'topic echo with its stdout closed after the first line: exit 1, no Traceback or BrokenPipe on stderr'
- doc: docs/cli.md
  quote: stamps messages with their receive time
  test: tests/test_bag.py::test_record_keeps_every_message_byte_identical
  bound: the bag's stamps in order, spanning (N-1)/rate within 0.2 s of the sending (std_msgs Float64 has no header); bytes
    identical
- doc: docs/cli.md
  quote: records messages of types unknown to rosbags without their definition text (with the type hash the graph reports)
  test: tests/test_bag.py::test_record_all_topics_adds_late_topics_and_unknown_types
  bound: 'with an empty typestore, -a records a late std_msgs/String topic: msgtype and RIHS01_ digest kept, the message
    readable'
- doc: docs/cli.md
  quote: '`bag play --clock` ticks only between messages'
  test: tests/test_bag.py::test_play_topics_and_clock
  bound: '--clock 100: ticks sorted, the first within 200 ms of the bag''s start, the last <= its end + 200 ms'
- doc: docs/control.md
  quote: 'the surface the guarded approach learnt where the encoders were at the touch (x_c'
  test: tests/test_approach.py::test_a_held_axis_learns_the_surface_where_x_c_was_at_the_touch
  bound: the learnt surface is x_c at the touch to 1e-12 m, and the same (0.1328 mm into the surface, 1e-6 m) with the
    reference leading the plate by 0.5 or 1.5 mm
- doc: docs/control.md
  quote: 'the normalised law gets below 0.5 N at iteration 5 (goal: within 15)'
  test: tests/test_contact_experiment.py::test_normalised_law_touches_lightly_within_15_iterations
  bound: first final <= 0.5 N at iteration 5 exactly; 0.027 N +-10 % at iteration 15
- doc: docs/control.md
  quote: '| simulation (1) | paper''s gains | 40 | 0.178 | 0.066 | 15.8 N | **0.369 N** (3.2 N)'
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: first peak 15.78 N +-5 %, final 0.369 N +-10 %, <= 1.43 N from iteration 34, B_d and K_d +-10 %
- doc: docs/control.md
  quote: '20000 N/m 4 mm below: 17.1 N'
  test: tests/test_contact_slope_obstacle.py::test_learning_on_an_obstacle_it_is_not_told_of
  bound: first peak 17.10 N +-10 %; finals of iterations 1-4 +-10 %; <= 0.5 N first at iteration 5
- doc: docs/control.md
  quote: 'bounds the run at 220 N s/m, 45 N/m: 2.52 N, 0.054 N m, 88 %, 0.49 / 0.21 mm'
  test: tests/test_contact_slope_obstacle.py::test_slope_is_followed_in_light_contact
  bound: max |F|, max |T|, RMS x, y within 10 %, contact within 3 %, z drop within 5 %
- doc: docs/control.md
  quote: '| flat 50 000 N/m | 3 mm | 0.57 | 0.287 | 1.00 | 0 | 10 (4) | 0.51 |'
  test: tests/test_force_path_experiment.py::test_the_force_loop_holds_a_light_touch_on_a_stiff_surface
  bound: iteration 15 meets all four goals, its peak and final within 10 % of 0.567 N, 0.287 N; final within 0.1 N of f_d
    on all 11 of iterations 5-15; all goals on >= 9 of them (10 measured); rest <= 0.6 mm
- doc: docs/control.md
  quote: while sliding max |F| 1.35 N, max |T| 0.027 N m, in contact 97.9 %
  test: tests/test_force_path_experiment.py::test_the_slope_of_fig_25_with_the_force_loop
  bound: max |F|, |T| within 10 % of 1.350 N, 0.0269 N m, contact within 2 % of 97.9 %; the paper's 1.785 N, 0.0512 N m
    and 97 % met
- doc: docs/control.md
  quote: bounds each motor's ratio within 25 % of what the tuning from Table 1's models measures, 9.2-45x
  test: tests/test_position_experiment.py::test_double_loop_beats_the_normal_pid_by_4x_in_mse_on_every_motor
  bound: MSE ratio and corrections per motor within 25 %, double-loop MSE within 10 %, >= 4x
- doc: docs/control.md
  quote: at 1.3-1.5x the RMS a perfect loop shows through the encoder
  test: tests/test_position_experiment.py::test_the_always_on_pid_is_best_and_near_the_encoder_floor
  bound: continuous RMS over the encoder floor per motor within 5 % of 1.31-1.53; below double_loop's MSE
- doc: docs/control.md
  quote: '| 1 | 34.92 / 37.69 | 36.11 / 38.94 / 0.072 | +3.4 % / +3.3 % |'
  test: tests/test_position_experiment.py::test_the_position_command_identifies_tunes_and_tracks
  bound: the unloaded fit of a and c per motor within 0.5 points of the measured +2.6 ... +3.7 %, and within 5 % (the goal)
- doc: docs/control.md
  quote: its records equal the in-process ones (`tests/test_touch_task.py`)
  test: tests/test_touch_task.py::test_the_touch_through_the_graph_is_the_in_process_touch
  bound: the records of 2 iterations through the lockstep graph equal run_touch's, every field
- doc: docs/control.md
  quote: '`hexa experiment position` runs it in-process (about 30 s;'
  command: time hexa experiment position
- doc: docs/control.md
  quote: '`--graph` also tracks the helix through the launched lockstep graph in each mode (`position_table3_graph.csv`,
    equal to the in-process table)'
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: 'continuous and double_loop: encoder angles and x_d equal at every stamp, MSE/MAE/NRMSE array-equal'
- doc: docs/control.md
  quote: fitted on the commands, two sweeps in three come out 20-48 % low, on the applied voltages within 1 %
  command: hexa sysid --source ros --motors 1 2 3 --out identified.yaml (against the plant node alone, motor-model backend,
    publish_clock true)
- doc: docs/control.md
  quote: Through the bridge the fit takes the frames the bridge sent
  test: tests/test_sysid.py::test_the_bridge_frames_held_over_a_period_are_time_averaged
  bound: each state's voltage is the time average of the bridge frames held from their arrival, to float precision
- doc: docs/control.md
  quote: Each sample's hold is the time to the next sample (a log with late samples is simulated as it was)
  test: tests/test_sysid.py::test_a_sweep_with_late_samples_is_fitted_with_the_holds_it_had
  bound: 'every 20th sample 2 ms late: a and c within 1 % of the truth'
- doc: docs/control.md
  quote: a known input delay (`--input-delay`) enters by the modified z-transform
  test: tests/test_sysid.py::test_a_known_input_delay_is_modelled
  bound: '2 ms delay given: a and c within 1 %; ignored: c error more than twice as large'
- doc: docs/control.md
  quote: the unloaded residual is the encoder's quantisation, a count of 6.4 mrad over sqrt(12) = 1.85 mrad
  command: hexa experiment position (report/position_table1_sysid.csv)
- doc: docs/control.md
  quote: The goal (a and c within 5 % of the unloaded truth) is met
  test: tests/test_position_experiment.py::test_the_position_command_identifies_tunes_and_tracks
  bound: every motor's unloaded a and c within 5 % of the plant's truth (and within 0.5 points of +2.6 ... +3.7 %)
- doc: docs/control.md
  quote: eq. (24) integrated that way in numpy fits +3.66 % on both a and c
  command: 'not scripted: eq. (24) integrated at 1 kHz by semi-implicit Euler in numpy, fitted with hexa_control.sysid.fit_motor_model'
- doc: docs/control.md
  quote: on scipy's exact lsim data with the encoder's quantisation the fit is within 1 %
  test: tests/test_sysid.py::test_fit_recovers_eq_24_from_an_independent_simulation_through_the_encoder
  bound: a and c within 1 % (rel=0.01), with and without 0.45 V friction; fit > 99 %, residual under a count
- doc: docs/control.md
  quote: with a seeded 10 % spread of the plant's motors it finds the plant's values, not Table 1's
  test: tests/test_sysid.py::test_unloaded_plant_motors_within_5_percent_of_the_plants_truth
  bound: a and c within 5 % of the spread plant's motors, fit > 99 %, some motor moved > 5 % from Table 1
- doc: docs/control.md
  quote: The identified friction plus load, 0.31-0.35 V, is the gearbox's 0.15 N m as a voltage
  command: hexa experiment position (report/position_table1_sysid.csv)
- doc: docs/control.md
  quote: a and c fall by 40 % together (their ratio, the steady speed per volt, stays within 10 %)
  command: hexa experiment position (report/position_table1_sysid.csv, assembled columns)
- doc: docs/control.md
  quote: 'b becomes about 50 /s^2: the five held loops push back through the plate like a spring; d carries gravity (about
    0.48 V). The fit drops to 94 %'
  command: hexa experiment position (report/position_table1_sysid.csv, assembled columns)
- doc: docs/control.md
  quote: has Ku = 129 V/rad and Tu = 96 ms for motor 1
  command: hexa tune --rule zn --delay-samples 1
- doc: docs/control.md
  quote: Ziegler-Nichols, sampled loop | 77.7 | 1643 | 0.92 | 60 % | 0.29 s
  command: hexa experiment position (report/position_table2_gains.csv, position_steps.png)
- doc: docs/control.md
  quote: 'Ziegler-Nichols is, as always, aggressive (quarter-decay design: 60 % overshoot); SIMC overshoots 22 %'
  test: tests/test_sysid.py::test_step_responses_rank_the_rules_as_their_designs_promise
  bound: '0.1 rad step on the assembled plant: ZN overshoot > 40 % > SIMC > Table 2; steady-state error under a count'
- doc: docs/control.md
  quote: All six motors alike, within 2-7 % on the gains; the overshoots are whole encoder counts
  command: hexa experiment position (report/position_table2_gains.csv)
- doc: docs/control.md
  quote: Ziegler-Nichols gives for Table 1's models at 5 ms with 0-2 periods of delay (kp 229, 78, 48)
  command: hexa tune --rule zn --delay-samples 0 (then 1, 2)
- doc: docs/control.md
  quote: SIMC 2.56 and 37 deg / 7.3 and 49 deg; Ziegler-Nichols 1.25 and 5.5 deg / 3.8 and 22 deg
  command: python3 -c 'from hexa_control.tuning import RULES, tune, loop_margins; from hexa_description import load_motors;
    m = load_motors().motors[0].model; [print(r, d, loop_margins(m, tune(r, m, 0.005).gains, 0.005, d)) for r in RULES for
    d in (1, 0)]'
- doc: docs/control.md
  quote: so ZN is near instability once the delay is there
  test: tests/test_sysid.py::test_loop_margins_are_those_of_the_implemented_pid
  bound: 'gain margin with one period of delay: ZN < 1.5, SIMC > 2.0; margins match numpy closed-loop poles within 3 %'
- doc: docs/control.md
  quote: output clamp, conditional-integration anti-windup with an integral clamp
  test: tests/test_control_core.py::test_pid_output_clamp_and_anti_windup
  bound: output stays at the 5 V clamp with the integral 0 while saturated; unsaturated it integrates to its 4.0 clamp
- doc: docs/control.md
  quote: at 40 Hz the helix error is twice as large
  command: hexa experiment position with derivative_cutoff_hz 40 against 10 (not scripted)
- doc: docs/control.md
  quote: velocity feedforward (`kff`, default a/c of Table 1), bumpless gain changes
  test: tests/test_control_core.py::test_pid_gain_change_is_bumpless
  bound: the first output after a gain change within 5 % of the last one before it
- doc: docs/control.md
  quote: with the reference's given rate (no kick, and no braking of every move as a pure derivative on the measurement
    does)
  test: tests/test_control_core.py::test_pid_no_derivative_kick_on_a_reference_step
  bound: a 0.1 rad reference step gives exactly kp * 0.1 (to 1e-12), inside the clamp
- doc: docs/control.md
  quote: all the mode's parameters change live, a new mode starts afresh
  test: tests/test_position_loop.py::test_a_new_mode_starts_afresh_and_bad_input_changes_nothing
  bound: 'after set_params with a new mode: phase tracking, integral 0; a bad update leaves state and integral unchanged'
- doc: docs/control.md
  quote: the target ramps from the held angle to the fresh reference at `engage_speed` (0.5 rad/s) rather than stepping
    to it
  test: tests/test_control_core.py::test_leaving_a_hold_the_target_ramps_to_the_reference_at_the_engage_speed
  bound: target = held angle - engage_speed * t each 5 ms step to 1e-12, at start and after a reference timeout
- doc: docs/control.md
  quote: differ by more than `following_error_limit` (0.3 rad) for `following_error_time` (50 ms of measurement stamps,
    10 periods at 200 Hz) without a break
  test: tests/test_following_error.py::test_the_monitor_trips_once_the_error_stayed_over_the_limit_for_the_time_and_latches
  bound: no trip at 45 ms over or after a break; trips at 50 ms over without a break; latched until release
- doc: docs/control.md
  quote: the motor gets 0 V, latched until `~/reset_fault` or until the motors' power comes back after having been off
  test: tests/test_following_error.py::test_a_trip_is_released_by_reset_fault_or_by_power_coming_back
  bound: '0 V and tripped without a release; reset_fault or power off and on: commanding again, one ramp step (2.5 mrad),
    fresh integral'
- doc: docs/control.md
  quote: with an ERROR in `/diagnostics`, and the PID calls its `estop_service` once
  test: tests/test_following_error.py::test_the_pid_node_calls_the_estop_once_per_trip_and_its_services_release_it
  bound: one e-stop call per trip however many measurements follow; reset_fault and /motors_enabled false-true release it
- doc: docs/control.md
  quote: 'the hw graph''s: the bridge''s `~/estop`, latched until `~/estop_reset`'
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: board estop and /motors_enabled false 1 s after the trip, PID level ERROR; ~/estop_reset enables it again; others
    never trip
- doc: docs/control.md
  quote: and a frozen encoder, a reversed motor or a stuck arm
  test: tests/test_following_error.py::test_a_frozen_encoder_or_a_stuck_arm_trips_once_the_target_left_its_reading_by_the_limit
  bound: motor 1 frozen/stuck at 1 s trips at 2.79 s exactly as predicted, 0 V after; the other five never trip
- doc: docs/control.md
  quote: It is judged only while the motors are powered (`/motors_enabled`)
  test: tests/test_following_error.py::test_unpowered_nothing_is_judged_and_the_target_engages_from_the_measured_angle
  bound: 'e-stopped 1.5-3.5 s: 0 V, no trip; after: first error 2.5 mrad, first command < 1 V, largest error < 20 mrad'
- doc: docs/control.md
  quote: after a watchdog trip the loop resumes from its frozen integral
  test: tests/test_following_error.py::test_a_power_loss_freezes_the_integral_and_the_loop_resumes_from_it
  bound: integral unchanged over 20 ms unpowered; after power returns within 0.01 V of the held integral (> 0.25 V)
- doc: docs/control.md
  quote: the position helix, settle_stop (a stopped motor slides under gravity until its next loop) | 65.7-148.4
  test: tests/test_following_error.py::test_the_in_process_experiments_do_not_trip
  bound: no trip; largest error < 15 mrad continuous, < 160 settle_stop, < 17 double_loop, < 15 slope, < 17 learning from
    5
- doc: docs/control.md
  quote: the unstable hw loop swings 1.05 rad either way
  test: tests/test_following_error.py::test_an_unstable_loop_trips_on_its_first_swing_over_the_limit
  bound: with 100 ms delay and the limit off, peak-to-peak swing > 1.9 rad on every motor; with it, trip TIME after the
    first exceedance
- doc: docs/control.md
  quote: 'Time to trip: a reversed motor 0.22-0.35 s after the fault'
  test: tests/test_following_error.py::test_a_reversed_motor_trips_within_its_runaway_time
  bound: 'motors 1 and 3 reversed at 1, 3, 5 s: trip 0.2-0.4 s after the fault, 0 V after, the others never trip'
- doc: docs/control.md
  quote: (1.79 s after the fault on motor 1 during the helix)
  test: tests/test_following_error.py::test_a_frozen_encoder_or_a_stuck_arm_trips_once_the_target_left_its_reading_by_the_limit
  bound: fault at 1.0 s, trip at 2.79 s (pytest.approx)
- doc: docs/control.md
  quote: or an arm whose part of the helix is under 0.3 rad (motor 3's 0.37 rad peak to peak) is not caught
  test: tests/test_following_error.py::test_a_frozen_encoder_or_a_stuck_arm_trips_once_the_target_left_its_reading_by_the_limit
  bound: 'motor 3 frozen at 1 s: no trip predicted and none on any motor'
- doc: docs/control.md
  quote: track the helix with 8-9 mm RMS plate error on the PyBullet plant
  command: the sim graph's helix on PyBullet with the motor PID nodes' default (Table 2) gains instead of sim_params.yaml's
    (not scripted)
- doc: docs/control.md
  quote: that `hexa sysid` + `hexa tune` derive from the plant (about kp 43, ki 310, kd 0.95
  command: hexa sysid --out identified.yaml && hexa tune --model identified.yaml --ros-params pid.yaml
- doc: docs/control.md
  quote: 'Helix over DDS on PyBullet: 1.0 mm RMS true plate error (1.008 mm measured;'
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: true plate RMS error over the helix <= 1.3 mm; closure <= 0.05 mm
- doc: docs/control.md
  quote: 'what the same gains give in process, `tests/test_plant.py`''s PD loop: 1.0-1.3 mm'
  command: not asserted by tests/test_plant.py (its helix test bounds closure and FK only); the in-process helix with the
    sim graph's gains
- doc: docs/control.md
  quote: then the motor gets 0 V and the target is latched; the next loop starts when a new target comes
  test: tests/test_position_loop.py::test_settle_stop_leaves_a_slide_uncorrected_until_the_next_target
  bound: a slide of 5 tolerances left at 0 V, no corrections; a reference beyond the tolerance starts driving
- doc: docs/control.md
  quote: the angle is measured and a second loop runs when it is more than `recheck_threshold` off
  test: tests/test_position_loop.py::test_double_loop_corrects_a_slide_after_the_delay_with_a_second_loop
  bound: 0 V within the recheck delay; after it a second loop drives back (loop 2, corrections 1)
- doc: docs/control.md
  quote: 'a new loop resuming the integral the last one ended with (`resume_integral`: it holds the static load'
  test: tests/test_position_loop.py::test_a_new_loop_resumes_the_integral_or_starts_from_zero
  bound: the new loop's integral equals the stopped one plus one step (or 0 without resume_integral)
- doc: docs/control.md
  quote: from 0 the double loop's MSE is 2-3x higher
  command: hexa experiment position with resume_integral false (not scripted)
- doc: docs/control.md
  quote: Phase, loop number and the counts of loops and corrections are in each node's diagnostics
  test: tests/test_graph_position.py::test_pid_nodes_run_the_double_loop_and_switch_mode_live
  bound: motor_3_pid diagnostics report mode, phase and a non-zero corrections count; mode switched live
- doc: docs/control.md
  quote: 1.268 | 0.060 | 0.027 | 0.554 | 0.195 | 0.126
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: '**met**, 12-29x with the identified gains of this study'
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: a 0.5 % change of the tolerance moves a motor's settle-stop MSE by up to 50 %
  command: hexa experiment position at a tolerance 0.5 % off half a count (not scripted)
- doc: docs/control.md
  quote: '**met on four motors, not on motors 3 and 4** (0.0115, 0.0111)'
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: the double loop's RMSE is 0.21-0.25 deg on all six motors
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: 32-39 deg on motors 1, 2, 5, 6 and 21.3 and 19.8 deg on motors 3 and 4
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: what even the always-on PID reaches there (0.163, 0.143 deg; the encoder's own floor is 0.106 deg)
  command: hexa experiment position (report/position_table3.csv)
- doc: docs/control.md
  quote: '**Which is best: `continuous`**, on every motor'
  test: tests/test_position_experiment.py::test_the_always_on_pid_is_best_and_near_the_encoder_floor
  bound: continuous MSE below double_loop's on every motor (Table 1 models' study gains)
- doc: docs/control.md
  quote: gives the in-process run's encoder angles and x_d at every stamp, so Table 3 is the same, value for value
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: array equality of encoders, x_d and MSE/MAE/NRMSE (continuous, double_loop)
- doc: docs/control.md
  quote: the F/T reading is rotated into {O} with x_c's orientation
  test: tests/test_impedance.py::test_supervisor_rotates_the_wrench_into_the_base_frame
  bound: a rolled plate reading the same world force gives the same z offset to rel 1e-6
- doc: docs/control.md
  quote: pressing down on a surface makes f_a,z > 0 and x_i,z grows, so a growing force moves the plate away
  test: tests/test_impedance.py::test_pressing_moves_the_plate_away_and_settles_at_f_over_k
  bound: '5 N up: x_i,z rises monotonically to f/K_d within 0.1 %, no overshoot, other axes 0'
- doc: docs/control.md
  quote: 5.0 kg in z, 2.0 kg in x and y, 0.006-0.010 kg m^2 in rotation
  command: python3 -c 'from hexa_control.impedance import impedance_defaults; from hexa_kinematics import HexaKinematics;
    print(impedance_defaults(HexaKinematics()).mass)'
- doc: docs/control.md
  quote: applied to Cartesian offsets in an orthonormal frame before the full IK
  test: tests/test_impedance.py::test_task_frame_selects_along_a_tilted_normal
  bound: 'task frame tilted 0.3 rad: the offset is f/K_d along the tilted normal (rtol 1e-3)'
- doc: docs/control.md
  quote: The damping ratio of eq. (26) is kept in [zeta_min, zeta_max] by projection of K_d
  test: tests/test_impedance.py::test_projection_lands_on_the_zeta_bounds_and_keeps_b
  bound: 'hypothesis, 200 examples: projected zeta within [zeta_min, zeta_max] (1e-9), B_d kept'
- doc: docs/control.md
  quote: 'or a violating request is refused with `zeta_policy: reject`'
  test: tests/test_impedance.py::test_zeta_reject_policy_refuses_an_underdamped_request
  bound: an under-damped request raises ValueError (eq. 26 outside) under reject; projected to zeta 1.1 otherwise
- doc: docs/control.md
  quote: eq. (33) checked in a dimensionally consistent form with beta halved until it passes
  test: tests/test_impedance.py::test_eq33_adapts_a_too_large_beta
  bound: 'beta_K 1e6: an eq. 33 failure noted and the product after halving < 2; forces finite'
- doc: docs/control.md
  quote: 'the Gauss-Newton step of the same cost (`law: normalised`)'
  test: tests/test_impedance.py::test_normalised_law_is_the_gauss_newton_step
  bound: 'on a force linear in B_d, K_d: both scale by exactly (1 - step) per iteration (rtol 1e-6)'
- doc: docs/control.md
  quote: the reference retracts `retract_distance` (0.01 m) along the measured force's direction and stays there, latched,
    until `~/reset_collision`
  test: tests/test_impedance.py::test_collision_retracts_along_the_normal_and_latches
  bound: retraction (0, 0.006, 0.008) m for a (0, 30, 40) N force; collision latched until reset
- doc: docs/control.md
  quote: Every reference passes a speed limit (`max_speed` 0.05 m/s
  test: tests/test_impedance.py::test_speed_limit_clips_the_step
  bound: a 10 mm request in 5 ms is clipped to 0.05 m/s x 5 ms, reported as speed
- doc: docs/control.md
  quote: a hypothesis test shows it never returns an unreachable pose
  test: tests/test_impedance.py::test_workspace_clipping_never_commands_an_unreachable_pose
  bound: 'hypothesis, 60 examples: the shaped pose is always reachable; unreachable requests reported as workspace'
- doc: docs/control.md
  quote: the same graph launched gives the same numbers, below
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: 'two learning trials: the supervisor''s iteration logs equal run_ilc''s value for value'
- doc: docs/control.md
  quote: deterministic, so every run gives these numbers
  command: hexa experiment ilc (twice; compare report/ilc_*.csv)
- doc: docs/control.md
  quote: 'the first trial presses 15.8 N (the paper: about 15 N)'
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: first peak 15.78 N +-5 % (and 10-20 N)
- doc: docs/control.md
  quote: The 40 iterations in-process take 320 s of robot time (8 s per trial
  command: hexa experiment ilc
- doc: docs/control.md
  quote: as built (mean over contact, e = f_e) 18.1 N, eq. 33's products beta <g^2> = 0.018 (B) and 0.010 (K) in iteration
    1
  command: python3 -c 'from hexa_control.experiments.contact_experiment import run_ilc; from hexa_control.ilc import IlcParams;
    r = run_ilc(5.0, IlcParams(), 40); print([round(l.final_force[2], 3) for l in r.logs], r.logs[0].check)'
- doc: docs/control.md
  quote: 'the per-sample update of Figs. 23-24 (`quantity: within`) 22.0 N; the last sample (`end`) 17.3 N'
  command: 'python3 -c ''from hexa_control.experiments.contact_experiment import run_ilc; from hexa_control.ilc import IlcParams;
    r = run_ilc(5.0, IlcParams(quantity="within"), 40); print([round(l.final_force[2], 3) for l in r.logs], r.logs[0].check)''
    # and quantity="end"'
- doc: docs/control.md
  quote: 25x larger (the x_e^2 lost by starting 5x stiffer) 0.02 N from iteration 10, the check at 0.45 and 0.26 after one
    halving
  command: python3 -c 'from hexa_control.experiments.contact_experiment import run_ilc; from hexa_control.ilc import IlcParams;
    r = run_ilc(5.0, IlcParams(beta_damping=25000.0, beta_stiffness=12500.0), 40); print([round(l.final_force[2], 3) for
    l in r.logs], r.logs[0].check)'
- doc: docs/control.md
  quote: 'The peak stays at 3-4 N with both laws: it is the touch itself, the approach speed (7 mm/s at contact)'
  command: hexa experiment ilc
- doc: docs/control.md
  quote: '2000 N/m 1 mm below the tool: first peak 12.4 N, final 0.34 N'
  command: 'hexa experiment ilc # report/ilc_environments.csv'
- doc: docs/control.md
  quote: '5000 N/m 3 mm below: 14.8 N, 0.027 N'
  command: 'hexa experiment ilc # report/ilc_environments.csv'
- doc: docs/control.md
  quote: x_r and the plate stay up to 15 mm above x_d at home and each touch is a short knock (3-4 N peaks)
  command: 'make demo && hexa report report/contact_bag # report/bag_contact.png'
- doc: docs/control.md
  quote: z force-controlled with the paper law's learnt B_d = 169 N s/m, K_d = 60 N/m
  command: hexa experiment slope
- doc: docs/control.md
  quote: max |F| 2.31 N (F_z) against the paper's 1.785 N (F_x), max |T| 0.058 N m against 0.0512 N m, in contact 99 % of
    the time
  command: hexa experiment slope
- doc: docs/control.md
  quote: RMS position error 0.49 mm in x and 0.16 mm in y (the encoders' FK)
  command: hexa experiment slope
- doc: docs/control.md
  quote: the touch before the slide peaks at 3.6 N
  command: hexa experiment slope
- doc: docs/control.md
  quote: publishes on `/hexa_supervisor/iteration` the iteration logs the in-process run computes, value for value
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: the 2 trials' logs published through DDS equal run_ilc's, every value as a string
- doc: docs/control.md
  quote: '`make demo` runs the normalised law from B_d^1 = K_d^1 = 1 through the graph (15 trials, about 2.5 min), checks
    its logs against the in-process study''s (equal)'
  command: make demo
- doc: docs/control.md
  quote: rebuilds `bag_contact.png` and `bag_iterations.csv` (the topics alone
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: 'hexa report BAG: bag_iterations.csv rows equal the published logs; bag_contact.png > 10 kB'
- doc: docs/control.md
  quote: the tare forwarded through the supervisor, a trial framed by `~/start_learning` and `~/stop_learning`
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: zero_ft_sensor reply success with 'forwarded'; start/stop_learning succeed, contact_samples > 0, K_d learnt below
    1000
- doc: docs/control.md
  quote: '`~/force_error` equal to f_d - f_a of the same tick''s x_c and F/T reading (within 1e-9)'
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: force_error == f_d - R(x_c) w of the same stamp, atol 1e-9, on > 90 % of > 100 ticks
- doc: docs/control.md
  quote: request below zeta_min refused under `reject`
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: an under-damped damping set refused under reject with 'eq. 26' in the reason; projected to zeta_min under project
- doc: docs/control.md
  quote: a collision threshold set below the pressing force retracting the reference 10 mm up and latching until `~/reset_collision`
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: 'collision_force 1 N: collision diagnostic, x_r z up 0.01 m +-3 mm; reset_collision answers ''collision released'''
- doc: docs/control.md
  quote: so every touch knocks at the speed it is met at (7-13 mm/s)
  command: hexa experiment touch --approach follow --force-path impedance
- doc: docs/control.md
  quote: iteration 15 knocks at 2.9 N (F/T), is in contact 55 % of the last second and loses contact 3 times
  command: hexa experiment touch --approach follow --force-path impedance
- doc: docs/control.md
  quote: the axis's reference stops where the encoders say the plate is (the motors hold their counts)
  test: tests/test_approach.py::test_the_touch_stops_the_reference_and_the_retreat_releases_it
  bound: reference stays within 1 mm of the surface, constant (ptp 0) through the dwell; back at x_d after the retreat
- doc: docs/control.md
  quote: a touch held into the next trial is released by the task's retreat
  test: tests/test_approach.py::test_a_touch_held_into_the_next_trial_is_released_by_its_retreat
  bound: 'a trial ending in contact: the next trial''s retreat clears touched and the reference ends at x_d (0.0)'
- doc: docs/control.md
  quote: s = a_t + v_t `approach_lag` (the reference leads the plate), margin = `approach_margin` + v_t `approach_lag`
  test: tests/test_approach.py::test_the_next_trial_slows_down_near_the_learnt_surface
  bound: surface -3.208 mm +-0.02 mm, touch speed 4.010 mm/s rel 1e-3, margin = approach_margin + v_t lag; next trial near
    s at <= learnt speed
- doc: docs/control.md
  quote: v = v_t clip(`touch_peak` / peak, 1/2, 2)
  test: tests/test_approach.py::test_the_learnt_speed_aims_the_next_touch_at_touch_peak
  bound: next speed 3.902 mm/s (4.010 x 0.6 / 0.6165) rel 1e-3; at the approach_speed ceiling in the other test
- doc: docs/control.md
  quote: If the held force fell below half `touch_force` (the plate lifted off)
  test: tests/test_approach.py::test_a_held_axis_whose_force_vanishes_has_lifted_off
  bound: 'a 1 N touch then 0 N: lifted flagged on z only'
- doc: docs/control.md
  quote: K_d is doubled and B_d multiplied by sqrt 2 for the next trial (the damping ratio of eq. 26 kept)
  test: tests/test_approach.py::test_stiffening_keeps_the_damping_ratio_within_the_bounds
  bound: 'stiffen(z, 2): K_d 1000 -> 2000 N/m on z only, damping ratio equal (approx), capped at the 3000 N/m bound'
- doc: docs/control.md
  quote: A live change of f_d re-guards the approach
  test: tests/test_approach.py::test_a_live_f_d_guards_the_axes_it_names
  bound: 'f_d 0 -> 0.3 N on z via retune_impedance: approach active, guarded == z, direction +1'
- doc: docs/control.md
  quote: The paper's runs (f_d = 0, `follow`) are unchanged
  test: tests/test_approach.py::test_follow_mode_is_the_paper_x_d_untouched
  bound: 'follow mode: the references equal x_d exactly (assert_array_equal)'
- doc: docs/control.md
  quote: Each guarded trial's learning is reported on `~/iteration` beside the impedance's (z)
  test: tests/test_approach.py::test_the_supervisor_reports_what_the_guarded_approach_learnt
  bound: 'stop_trial values: surface home - 3.140 mm +-0.02 mm, approach_speed 0.002 m/s, lifted false'
- doc: docs/control.md
  quote: '`hexa_control.experiments.touch_task.run_touch` gives the records in Python'
  test: tests/test_touch_task.py::test_the_touch_command_writes_a_record_per_iteration
  bound: run_touch(...).as_dicts() == the command's --json records (2 iterations)
- doc: docs/control.md
  quote: '`peak_force` is the true contact force''s largest |F_z| during the first contact'
  test: tests/test_touch_task.py::test_a_bouncing_touch_is_judged_by_its_first_contact_losses_and_the_last_second
  bound: 'synthetic trace: peak 1.8 N true / 2.5 N F/T (first contact only), 2 losses, share 0.9, final 0.24 N'
- doc: docs/control.md
  quote: whose 0.15 N RMS noise adds about 0.5 N over a dwell
  command: hexa experiment touch --force-path impedance
- doc: docs/control.md
  quote: the plate hangs 1.3 mm below its nominal home
  command: python3 -c 'from hexa_control.experiments.touch_task import tool_at_rest; print(tool_at_rest())'
- doc: docs/control.md
  quote: flat 5 000 N/m | 3 mm | 0.22 | 0.61 | 0.070
  command: hexa experiment touch --depth 0.003 --stiffness 5000 --force-path impedance
- doc: docs/control.md
  quote: the 1000 N/m obstacles stay within the goals. The learning does not converge on the stiffer obstacles
  command: hexa experiment touch --depth D --stiffness K --force-path impedance
- doc: docs/control.md
  quote: A count (0.367 deg at the output) is about 0.75 mm of plate z at home (0.5 deg per mm)
  command: python3 -c 'import numpy as np; from hexa_kinematics import HexaKinematics; k = HexaKinematics(); h = np.asarray(k.geometry.home_pose,
    float); print(np.degrees(k.inverse(h) - k.inverse(h + [0, 0, 1e-3, 0, 0, 0])))'
- doc: docs/control.md
  quote: 0.49 mm/s gave 0.68 N, 0.34 mm/s 2.46 N, 0.08 mm/s 2.41 N
  command: 'hexa experiment touch --depth 0.003 --stiffness 5000 --force-path impedance # with approach_speed set per row'
- doc: docs/control.md
  quote: Its Coulomb torque (0.15 N m per arm) is about +-8 N of z force at the plate over the six arms
  command: hexa experiment touch --depth D --stiffness K --force-path impedance
- doc: docs/control.md
  quote: the force stays at 1.8 N (50 000 N/m) until the loops' integrals cross the band
  command: hexa experiment touch --depth 0.003 --stiffness 50000 --force-path impedance
- doc: docs/control.md
  quote: within 0.1 N of f_d on the soft obstacles, 0.2-2 N above it on the stiffer ones
  command: hexa experiment touch --depth D --stiffness K --force-path impedance
- doc: docs/control.md
  quote: '5000 N/m obstacle 3 mm below the tool meets all four goals in iteration 15: peak 0.76 N, final 0.316 N, contact
    100 %, no loss'
  command: run_touch(TouchTask(environment=below_tool(0.003, stiffness=5000.0), force_path='impedance')) with the plant's
    friction_torque 0 (hexa_plant parameter)
- doc: docs/control.md
  quote: the paper's path is unchanged and stays the supervisor's default
  command: python3 -c 'from hexa_control.force_loop import ForceLoopParams; print(ForceLoopParams().force_path)'
- doc: docs/control.md
  quote: a trial that engaged but never touched keeps the furthest x_c it reached as the surface (it lies beyond
  test: tests/test_force_loop.py::test_a_trial_that_engaged_and_never_touched_keeps_the_surface_beyond_its_furthest_reach
  bound: the next surface is the furthest x_c of the creep to 1e-12 m, engage_speed x 1 s (+-5 %) below the learnt one
- doc: docs/control.md
  quote: 'after u F fell below a quarter of `touch_force`): the reference moves from where it was toward the surface'
  test: tests/test_force_loop.py::test_out_of_contact_the_wrench_is_zero_and_the_reference_approaches_the_surface_decelerating
  bound: contact kept above 0.25 touch_force, lost below (w = 0, integral 0); speed sqrt(2 a (h - creep)) within 2 %, then
    engage_speed
- doc: docs/control.md
  quote: w = -(k_p f_e + k_i int f_e dt), |w| <= `force_limit` 10 N (the integral stops there)
  test: tests/test_force_loop.py::test_the_integral_stops_at_the_limit_and_leaves_it_at_once_when_the_error_turns
  bound: w clamps at the -2 N limit over 10 s and crosses 0 after 0.2 s +-2 ticks when the error turns
- doc: docs/control.md
  quote: the integral stops there), |dw/dt| <= `force_rate` 200 N/s
  test: tests/test_force_loop.py::test_the_wrench_is_rate_limited_and_decays_to_zero_at_that_rate_when_disengaged
  bound: '|dw| per tick <= force_rate dt (+1e-12) engaged and disengaged; w and integral reach 0 disengaged'
- doc: docs/control.md
  quote: the reference follows x_c through a 2 Hz low-pass
  test: tests/test_force_loop.py::test_in_contact_the_reference_follows_the_encoders_through_the_low_pass
  bound: engaged axis = 1 mm (1 - exp(-2 pi 2 0.5)) rel 2 % after 0.5 s; other axes equal x_c
- doc: docs/control.md
  quote: tau = J^T w + tau_c c sign(J^T d) with J = J_x^-1 diag(J_theta) (plate twist per arm rate)
  test: tests/test_force_loop.py::test_the_twist_jacobian_maps_arm_rates_to_the_plate_twist
  bound: J times IK finite-difference arm rates = unit plate twist, atol 1e-6, at a tilted pose
- doc: docs/control.md
  quote: each PID (`effort_input`) adds R tau / K volts (motors.yaml's DC model at standstill, at most `effort_voltage_limit`
    3 V
  test: tests/test_force_loop.py::test_the_joint_effort_becomes_r_tau_over_k_volts_within_its_limit_and_never_stale
  bound: +0.1 R/K V for 0.1 N m (approx), 3.0 V for 50 N m, nothing after input_timeout, 0 V unpowered, NaN refused
- doc: docs/control.md
  quote: ignores an effort older than its `input_timeout`, and holds its integral while one acts
  test: tests/test_force_loop.py::test_the_integral_holds_while_an_effort_acts_and_no_effort_acts_while_holding
  bound: PID integral unchanged over 4 ticks while an effort acts; effort_voltage 0 once the reference timed out
- doc: docs/control.md
  quote: 'the force loop''s k_i, from 15 /s: halved after a lift-off, doubled when the force settled'
  test: tests/test_force_loop.py::test_the_integral_gain_is_learnt_from_lift_offs_and_the_settled_error
  bound: next k_i x0.5 after a lift-off, x2 at 0.2 N settled error, x1 at 0.02 N or no contact; capped at 240 /s
- doc: docs/control.md
  quote: a collision or a hold (stale F/T reading or x_c, a refused step) zeroes the joint effort at once
  test: tests/test_force_loop.py::test_the_motor_path_presses_through_the_arms_and_stops_on_a_stale_reading_or_a_collision
  bound: 'effort presses down (virtual work > 0); stale F/T reading or collision state: effort all zero'
- doc: docs/control.md
  quote: a parameter change that leaves no guarded axis (f_d or the selection) zeroes it too
  test: tests/test_force_loop.py::test_a_changed_force_axis_or_a_hold_leaves_no_push_behind
  bound: 'f_d of z set to 0: next effort all zero; after a 0.5 s stale hold the loop''s integral and w are 0'
- doc: docs/control.md
  quote: disengaged, w decays at the rate limit
  test: tests/test_force_loop.py::test_the_wrench_is_rate_limited_and_decays_to_zero_at_that_rate_when_disengaged
  bound: 'disengaged: |dw| per tick <= force_rate dt, w ends at 0'
- doc: docs/control.md
  quote: the reference never passes x_d toward the surface
  test: tests/test_force_loop.py::test_out_of_contact_the_compensation_points_to_the_surface_either_way_and_the_reference_stays_behind_x_d
  bound: 'surface above (f_d < 0): max reference == x_d (2 mm), compensation +approach_compensation'
- doc: docs/control.md
  quote: unpowered or tripped it gives 0 V, the effort included
  test: tests/test_force_loop.py::test_the_joint_effort_becomes_r_tau_over_k_volts_within_its_limit_and_never_stale
  bound: 'set_powered(False): step returns 0.0 V with an effort set (tripped not tested)'
- doc: docs/control.md
  quote: Under the motor path the supervisor refuses `approach` `follow` (a parameter set answered unsuccessful, with the
    reason)
  test: tests/test_supervisor_node.py::test_the_motor_force_path_refuses_an_approach_it_cannot_serve
  bound: 'set approach=follow under force_path motor: unsuccessful, reason has ''needs guarded'', parameter and core stay
    guarded'
- doc: docs/control.md
  quote: its diagnostics warn when no PID takes `/joint_effort`
  command: hexa launch sim with hexa_supervisor force_path motor (approach guarded, f_d set) and the PIDs' effort_input
    false, then hexa topic echo /diagnostics
- doc: docs/control.md
  quote: 'on the slope below, x tracks at 1.47 mm RMS (the paper''s path: 0.49 mm)'
  command: hexa experiment slope --force-path motor
- doc: docs/control.md
  quote: RMS error x 1.47 mm, y 0.18 mm; the touch before
  command: hexa experiment slope --force-path motor
- doc: docs/control.md
  quote: 'unfiltered 98.1 %, 100 Hz 97.9 %, 50 Hz 97.9 %, 30 Hz 97.5 %, 20 Hz 96.5 %, 10 Hz 89.7 %'
  command: run_slope(1000.0, 1000.0, force_desired=SLOPE_FORCE, force_path='motor') with ForceLoopParams' friction_cutoff_hz
    0, 100, 50, 30, 20, 10
- doc: docs/control.md
  quote: Iteration 15 alone meets all four goals on 8 of the nine flat obstacles (all but 50 000 N/m at 1 mm, one loss of
    contact)
  command: 'hexa experiment touch --depth D --stiffness K # D in 0.001 0.003 0.006, K in 1000 5000 50000'
- doc: docs/control.md
  quote: '82 of the 99 flat touches meet all four goals (before: 74'
  command: 'hexa experiment touch --depth D --stiffness K # every flat row of the table'
- doc: docs/control.md
  quote: The held force is within 0.1 N of f_d on every iteration 5-15 of 50 000 N/m at 3 mm
  test: tests/test_force_path_experiment.py::test_the_force_loop_holds_a_light_touch_on_a_stiff_surface
  bound: final within 0.1 N of f_d on all 11 of iterations 5-15
- doc: docs/control.md
  quote: 'f_d = 1, 2, 5 N on 50 000 N/m within 0.01 N (goal: 0.1 N or 5 %)'
  command: 'hexa experiment touch --depth 0.003 --stiffness 50000 --force-desired F # F in 1 2 5'
- doc: docs/control.md
  quote: 'The paper''s path on the same obstacles: up to 2.6 N off'
  command: hexa experiment touch --depth D --stiffness K --force-path impedance
- doc: docs/control.md
  quote: the reference lay 0.62-1.28 mm above the plate at the touch
  command: run_touch(TouchTask(environment=below_tool(0.003, stiffness=50000.0))), the trace at each first true contact
- doc: docs/control.md
  quote: the plate overshot the reference by 1.3 mm and stuck 0.46 mm above the surface
  command: run_touch(TouchTask(environment=below_tool(0.006, stiffness=50000.0), iterations=3)), the trace of iteration 3
- doc: docs/control.md
  quote: meeting the surface at 1.1-3.2 mm/s (true speed) against the reference's 0.3 mm/s
  command: run_touch(TouchTask(environment=below_tool(0.006, stiffness=50000.0))), the true plate speed at each first contact
- doc: docs/control.md
  quote: An engaged axis now stays so while x_d holds still, and leaves when x_d retreats
  test: tests/test_force_loop.py::test_an_engaged_axis_stays_engaged_while_a_50_hz_x_d_holds_still_between_its_steps
  bound: x_d at 50 Hz to 200 Hz steps, down at 5 mm/s - engaged on every step from the first (54 of them were not), the
    reference < 2 mm down after 2 s; 8 steps of retreat - disengaged
- doc: docs/control.md
  quote: the final within 0.1 N of f_d on 5 and 6 of 15 iterations (in process all 15)
  command: hexa experiment touch --depth 0.003 --stiffness 50000 --graph hw
- doc: docs/control.md
  quote: unfiltered 31 of 66, 20 Hz 41, 50 Hz 38
  command: 'hexa experiment touch --depth D --stiffness K # the six stiff rows, ForceLoopParams friction_cutoff_hz 0, 20, 50'
- doc: docs/control.md
  quote: (43 losses at iteration 15) and a touch is 0.8-2.4 N
  command: hexa experiment touch --depth 0.003 --stiffness 200000
- doc: docs/control.md
  quote: 'the plate rests 0.37-0.51 mm from x_d (x_c): off contact x_r = x_d on this path'
  test: tests/test_force_path_experiment.py::test_the_force_loop_holds_a_light_touch_on_a_stiff_surface
  bound: '50 000 N/m, 3 mm: rest_error <= 0.6 mm on iterations 2-15 (the doc''s goal is 0.5 mm)'
- doc: docs/control.md
  quote: its guarded touch rests 0.37-0.51 mm too
  command: hexa experiment touch --depth D --stiffness K --force-path impedance
- doc: docs/control.md
  quote: as built (F/T noise 0.15 N RMS) | 0.279 | 0.047 | 0.156 | 4 | 0.61-2.94
  command: run_touch(TouchTask(environment=below_tool(0.003, stiffness=50000.0))) with ft_noise_scale 0 / friction_compensation
    and approach_compensation 0 / the plant's friction_torque per row
- doc: docs/firmware.md
  quote: the message table, CRC-32C (a 16-word nibble table), COBS, the frame encoder
  test: tests/test_firmware_core.py::test_crc_and_cobs_match_the_libraries
  bound: crc32c == crcmod crc-32c and COBS == the cobs package on 300 random inputs up to 253 bytes
- doc: docs/firmware.md
  quote: 'x4 decoding of the A/B lines: a 16-entry table, illegal transitions counted'
  test: tests/test_firmware_core.py::test_edges_count_forward_backward_and_illegal_transitions_are_errors
  bound: '40 edges forward, 10 back: count 30; two illegal transitions counted, count unchanged; others 0'
- doc: docs/firmware.md
  quote: the e-stop button's cuts the outputs (`hexa_fw_estop_isr`)
  test: tests/test_firmware_core.py::test_the_estop_button_cuts_the_outputs_in_its_interrupt_and_latches
  bound: 'after the button: EN off and duty 0 before any poll; then Status ESTOP, Enable and Command refused'
- doc: docs/firmware.md
  quote: The state is one `hexa_fw` struct (1.9 KiB); the deepest call chain uses about 1.2 KiB of stack
  command: make firmware (the size report; the stack figure needs the QEMU port rebuilt with -fstack-usage added to CFLAGS,
    which no make target does)
- doc: docs/firmware.md
  quote: rounded to the nearest of 3600 steps, 3.33 mV
  test: tests/test_firmware_core.py::test_the_duty_is_the_voltage_within_half_a_pwm_step
  bound: for 500 int16 mV values the duty x supply / 3600 within half a step of min(|mV|, supply); direction = sign
- doc: docs/firmware.md
  quote: '`tests/test_firmware_core.py` checks that the two agree'
  test: tests/test_firmware_core.py::test_the_images_are_built_with_the_numbers_the_emulator_runs
  bound: every gen_config.py field equals firmware_config's; the F/T scales equal; DAQ speed 1 kHz and filter = the sensor's
    cutoff
- doc: docs/firmware.md
  quote: '**Disable no longer releases the e-stop.**'
  test: tests/test_firmware_core.py::test_the_estop_latches_until_reset_and_then_needs_enable
  bound: Enable, Command, Disable, Enable after EStop leave it ESTOP with duty 0; only EStopReset releases (to DISABLED)
- doc: docs/firmware.md
  quote: '**EStop is honoured before the handshake.**'
  test: tests/test_firmware_core.py::test_the_estop_latches_until_reset_and_then_needs_enable
  bound: an EStop before any Hello puts the board in ESTOP
- doc: docs/firmware.md
  quote: PROTOCOL.md ignores only Command and Enable until then
  test: tests/test_firmware_core.py::test_enable_and_commands_wait_for_the_handshake
  bound: Enable and Command before Hello leave it DISABLED; after Hello the same frames drive the duties
- doc: docs/firmware.md
  quote: An illegal A/B transition sets the ENCODER fault in the next Status (once, as RX_ERROR)
  test: tests/test_firmware_core.py::test_edges_count_forward_backward_and_illegal_transitions_are_errors
  bound: the next Status carries ENCODER; a later one does not
- doc: docs/firmware.md
  quote: a reading stamped after the main loop's pass read the clock counted as 2^32 us old
  test: tests/test_firmware_core.py::test_readings_stay_fresh_when_the_clock_moves_within_a_pass
  bound: 'the clock stepping 1 us a read: >= 19 FeedbackFt in 40 latches, the reading fresh'
- doc: docs/firmware.md
  quote: a tare after a dropout averaged the ring's old slots
  test: tests/test_firmware_core.py::test_a_tare_after_a_dropout_averages_only_the_readings_since
  bound: after a 30 ms dropout the tare's offset is -5.0 N (the readings since), not the old 10 N
- doc: docs/firmware.md
  quote: the e-stop button pressed during a pass was undone by an Enable later in it
  test: tests/test_firmware_core.py::test_the_button_during_a_pass_is_not_undone_by_an_enable_in_it
  bound: 'button at the pass''s first clock read, an Enable and a Command after it: ESTOP, EN off, duty 0'
- doc: docs/firmware.md
  quote: a Status that did not fit was taken as sent, and its RX_ERROR was lost
  test: tests/test_firmware_core.py::test_a_status_that_did_not_fit_is_sent_later_with_its_news
  bound: with the transmit buffer full, a CRC error's RX_ERROR is kept and sent in a later Status
- doc: docs/firmware.md
  quote: on the HT32, a partial write cut frames, and the clock's wrap interrupt ranked below the control timer's
  command: make firmware
- doc: docs/firmware.md
  quote: garbage flooded the line with a Status per dropped frame
  test: tests/test_firmware_core.py::test_garbage_does_not_flood_the_line_with_status
  bound: '1000 corrupt frames in 100 ms: 5-12 Status, all but the first with RX_ERROR; rx_dropped == 1000'
- doc: docs/firmware.md
  quote: the board's own frames, looped back, fed the watchdog
  test: tests/test_firmware_core.py::test_the_boards_own_frames_looped_back_do_not_feed_the_watchdog
  bound: 'its own Feedback and Status looped back for 55 ms: DISABLED with WATCHDOG'
- doc: docs/firmware.md
  quote: 'dropped when older than 20 ms or when the DAQ flags it (status not 0): FeedbackFt then becomes a plain Feedback
    and FtTare goes unanswered'
  test: tests/test_firmware_core.py::test_the_daq_is_configured_read_scaled_tared_and_dropped_when_stale
  bound: an overloaded reading and one silent > 20 ms give plain Feedback; FtTare then unanswered
- doc: docs/firmware.md
  quote: The firmware configures the DAQ (1 kHz, 50 Hz filter, its own zero off) at boot and every 100 ms while it is silent
  test: tests/test_firmware_core.py::test_the_daq_is_configured_read_scaled_tared_and_dropped_when_stale
  bound: Config(1, 3, 0) on the DAQ UART at the first poll and again at 100 ms while silent
- doc: docs/firmware.md
  quote: 'The tare is the firmware''s: the mean of the last 64 readings'
  command: grep -n HEXA_TARE_WINDOW hexa_firmware/include/hexa_fw.h
- doc: docs/firmware.md
  quote: It checks each struct's size against the library's own `sizeof` at load, and it refuses a library older than its
    sources
  command: touch hexa_firmware/src/codec.c && python -c 'import hexa_firmware.core' (expect the ImportError; make setup
    rebuilds)
- doc: docs/firmware.md
  quote: '`HEXA_FW_LIBRARY` names another build of the same sources, such as the sanitizer build'
  test: tests/test_firmware_sanitizers.py::test_the_core_under_address_and_undefined_behaviour_sanitizers
  bound: the core's and the codec's firmware tests pass (>= 20) against the ASan/UBSan library named by HEXA_FW_LIBRARY
- doc: docs/firmware.md
  quote: the encoders' lines are driven toward a shaft position one legal quadrature step per edge interrupt
  test: tests/test_firmware_core.py::test_the_encoder_generator_and_reboot_keep_the_counts
  bound: move_encoder to -1234 takes 1234 edges, then 34 more to -1200; the count survives a reboot with no encoder error
- doc: docs/firmware.md
  quote: 'the Hall encoders: each motor''s angle in counts of motors.yaml''s resolution drives its lines'
  test: tests/test_board.py::test_the_encoders_follow_eq_24_integrated_independently
  bound: Feedback counts within one count of eq. (24)'s angle / the encoder resolution
- doc: docs/firmware.md
  quote: runs the 100 000-frame corpus against both decoders, the host's and the firmware's, with 0 corrupted frames accepted
    and all intact ones recovered
  test: tests/test_protocol.py::test_fuzz_corpus_of_100000_frames
  bound: 'parametrized host / firmware: accepted_corrupt == 0, recovered == intact'
- doc: docs/firmware.md
  quote: one simulated second of the emulated board on the motor models takes 0.03 s of this machine
  command: python bench/bench_firmware.py
- doc: docs/firmware.md
  quote: the codec against the host's, byte for byte
  test: tests/test_firmware_core.py::test_every_frame_is_the_hosts_byte_for_byte
  bound: for every message type and random payloads the C frame equals p.encode and decodes back
- doc: docs/firmware.md
  quote: any stream of frames and garbage decoded as the host's decoder decodes it, with the same counts
  test: tests/test_firmware_core.py::test_any_stream_is_decoded_as_the_host_decodes_it
  bound: same messages and the same frames, dropped and sequence_gaps counts as the host decoder
- doc: docs/firmware.md
  quote: The C counts it as one length error
  command: python -c 'from hexa_firmware import core; d=core.FrameDecoder(); d.feed(bytes([0])+bytes([1])*300+bytes([0]));
    print(d.stats)'
- doc: docs/firmware.md
  quote: the first main-loop pass 50.1 ms after the last frame trips it, also across the clock's wrap, and only Enable clears
    it
  test: tests/test_firmware_core.py::test_the_watchdog_trips_on_the_first_pass_after_50_ms_and_only_enable_clears_it
  bound: enabled on every 0.1 ms pass up to 50.0 ms, DISABLED with WATCHDOG at 50.1 ms (also across 2^32 us); Command does
    not clear it, Enable does
- doc: docs/firmware.md
  quote: and a hypothesis random walk counted exactly
  test: tests/test_firmware_core.py::test_a_random_walk_of_edges_is_counted_exactly
  bound: count == sum of legal steps, errors == number of illegal ones (200 walks of up to 400 edges)
- doc: docs/firmware.md
  quote: 'the Feedback latch: time k periods after boot, the last Command''s seq'
  test: tests/test_firmware_core.py::test_feedback_goes_out_every_period_with_the_latch_time_and_the_last_command
  bound: Feedback times exactly 0, 5000, ... us; counts as moved; command_seq the last sent; no latch overrun
- doc: docs/firmware.md
  quote: the core built with `-fsanitize=address,undefined -fno-sanitize-recover=all`
  test: tests/test_firmware_sanitizers.py::test_the_core_under_address_and_undefined_behaviour_sanitizers
  bound: instrumented library; >= 20 tests pass with no runtime error or AddressSanitizer report
- doc: docs/firmware.md
  quote: '| `build/ht32/hexa_ht32.elf` (.bin, .hex): the Arminno | 7.7 KiB | 3.0 KiB'
  command: make firmware
- doc: docs/firmware.md
  quote: The QEMU bench image checks it with a SYSRESETREQ
  test: tests/test_firmware_qemu_boot.py::test_bench_budget_and_warm_reset
  bound: boots == [cold, warm]; the warm counts equal the counts before the reset (not all zero), ok
- doc: docs/firmware.md
  quote: Without `-icount`, QEMU's virtual clock is the host's, so the board's 200 Hz is 200 Hz of wall time
  test: tests/test_firmware_qemu_boot.py::test_feedback_at_200_hz_of_board_time
  bound: 150-250 Feedback a wall second; steps multiples of 5000 us, <= 2 % not exactly one period
- doc: docs/firmware.md
  quote: the handshake, and Feedback every 5000 us of board time, about 200 a wall second
  test: tests/test_firmware_qemu_boot.py::test_feedback_at_200_hz_of_board_time
  bound: HelloAck version and schema match (test_boots_cold_and_answers_the_handshake); 150-250 Feedback a wall second,
    5000 us steps
- doc: docs/firmware.md
  quote: +6000 mV on motor 3 reads back as duty 1800 of 3600 forward, and the motor turns at eq. (24)'s c/a x 6 V within
  test: tests/test_firmware_qemu_boot.py::test_a_command_drives_motor_3
  bound: duty (0, 0, 1800, 0, 0, 0) forward, EN 1; speed within 2 % of c/a x 6 V; the others stand still at the home counts
- doc: docs/firmware.md
  quote: the watchdog trips 50 ms after the last frame, with the pins off at the same instant
  test: tests/test_firmware_qemu_boot.py::test_the_watchdog_stops_the_motors
  bound: trip 50 ms +- 2 periods (+1 ms) after the last applied Command; pins off within 2 periods of the trip
- doc: docs/firmware.md
  quote: an EStop latches until EStopReset
  test: tests/test_firmware_qemu_boot.py::test_estop_latches_until_reset
  bound: 'ESTOP Status, EN low; Enable and Command refused (Status ESTOP, pins off); EStopReset: DISABLED, Enable works'
- doc: docs/firmware.md
  quote: the handshake and Enable pass, with no refusal
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: the bridge reports the board enabled within 40 s; no refus line in the log
- doc: docs/firmware.md
  quote: Feedback comes every 5 ms of board time, 200.0 a second
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: median joint-state step 5000 us to 1 us, every step within 100 us; 195-205 a second
- doc: docs/firmware.md
  quote: the helix drives every motor both ways at the PWM pins
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: '> 20 PWM samples enabled; every motor seen with a duty in both directions'
- doc: docs/firmware.md
  quote: it holds home within 0.58-0.72 mm RMS (the FK of encoder counts, a count apart) and tracks the helix within 0.40-0.50
    mm RMS over 12 s
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: home RMS <= 1.5 mm; the helix's median 3 s quarter <= 1 mm
- doc: docs/firmware.md
  quote: home 0.610 mm and helix 0.405 mm on QEMU, against 0.621 mm and 0.412 mm on the motor-model emulator
  command: python bench/bench_firmware.py
- doc: docs/firmware.md
  quote: an e-stop latches the board and turns its pins off
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: board_state estop, a PWM sample with EN 0 and no duty; enabled again after estop_reset
- doc: docs/firmware.md
  quote: the killed bridge trips the watchdog 50.5 ms after the last frame the board took
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: 50 ms < trip - last frame <= 55 ms (the watchdog plus one period)
- doc: docs/firmware.md
  quote: '`hexa_fw_poll`: a Command in (decoded, applied), a Feedback out (encoded, queued) | 4337'
  test: tests/test_firmware_qemu_boot.py::test_bench_budget_and_warm_reset
  bound: timer 63, rx byte 22, poll 4337, period 4935 / 5869 each within 0.5x-1.25x (CRC byte and idle poll not bounded)
- doc: docs/firmware.md
  quote: At 72 MHz and 1.5 cycles an instruction, that is 2.4 % of the 5 ms period
  test: tests/test_firmware_qemu_boot.py::test_bench_budget_and_warm_reset
  bound: the period's work with Status < 5 % of 72 MHz x 5 ms / 1.5
- doc: docs/firmware.md
  quote: built; the vector table checked by disassembly; never run
  command: make firmware && arm-none-eabi-objdump -s -j .isr_vector hexa_firmware/build/ht32/hexa_ht32.elf
- doc: docs/graph.md
  quote: judged against the quiet window's plus twice the hold's band
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_hw_graph
  bound: the encoders' FK drift under the fuzzing <= the quiet window's + two counts on every arm
- doc: docs/graph.md
  quote: every node drops on each fuzzed input between half of what came on it and all of it
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: 0.5 x sent <= dropped <= sent per node and input; the true plate within the hold band; settled
- doc: docs/graph.md
  quote: '**Teardown** of a node is bounded'
  test: tests/test_node_teardown.py::test_a_teardown_that_hangs_dumps_where_and_ends_the_process_at_the_limit
  bound: a teardown that hangs ends the process at the limit with status 1 and the stack dump
- doc: docs/graph.md
  quote: starts the control graph as five processes of real rclpy nodes on Fast DDS
  test: tests/test_launch.py::test_sim_graph_loads
  bound: the sim graph's nodes are exactly the plant, kinematics, motor_1..6_pid, supervisor, trajectory (and the panel)
- doc: docs/graph.md
  quote: the six motor PIDs (six nodes sharing the process `motor_pids`, a container
  test: tests/test_launch.py::test_the_six_pids_share_a_container_unless_pid_container_is_empty
  bound: one hexa_cli.container process motor_pids runs exactly motor_1..6_pid; pid_container:="" gives each its own
- doc: docs/graph.md
  quote: the operator panel joins them by default (`panel:=false` leaves it out)
  test: tests/test_launch.py::test_sim_graph_loads
  bound: hexa_panel is in the default sim graph and absent with panel:=false
- doc: docs/graph.md
  quote: '`hw.yaml` itself sets, from its argument `ft`, who reads the F/T sensor'
  test: tests/test_launch.py::test_the_hw_graphs_ft_argument_chooses_who_reads_the_sensor_and_who_tares_it
  bound: udp/serial start hexa_ft_sensor; board sets the bridge's ft_rate_hz 100 and the supervisor's ft_service to /hexa_bridge/zero_ft_sensor
- doc: docs/graph.md
  quote: the plant at `publish_rate_hz` 200 (the code's default is 500) and `wrench_rate_hz` 200
  command: sed -n 1,30p hexa_sim/graphs/sim_params.yaml
- doc: docs/graph.md
  quote: the six PIDs' SIMC gains from `hexa tune` (about kp 43, ki 310, kd 0.95
  command: hexa sysid --out identified.yaml && hexa tune --model identified.yaml --ros-params pid.yaml
- doc: docs/graph.md
  quote: the bridge at 115200 baud with `input_timeout` 0.1 s, the trajectory at 50 Hz
  command: cat hexa_hw_bridge/graphs/hw_params.yaml
- doc: docs/graph.md
  quote: '`/hexa_bridge/estop` (a following-error trip e-stops the board)'
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: 'a stuck arm trips its PID, which calls the bridge''s ~/estop: board_state estop, /motors_enabled false, latched
    until ~/estop_reset'
- doc: docs/graph.md
  quote: '`input_timeout` is the PID''s for its reference (0.5 s), the plant''s and the bridge''s for each motor''s command
    (0.1 s)'
  command: grep -n input_timeout docs/interfaces.md hexa_sim/graphs/sim_params.yaml hexa_hw_bridge/graphs/hw_params.yaml
- doc: docs/graph.md
  quote: '`lockstep` (the sim graph''s default, `hexa launch sim clock:=lockstep`)'
  command: grep -n clock hexa_sim/graphs/sim.yaml
- doc: docs/graph.md
  quote: position [rad] (encoder-quantised, 0.367 deg), velocity [rad/s]
  test: tests/test_description.py::test_motor_table_is_in_rad_per_volt
  bound: encoder_resolution == radians(0.367)
- doc: docs/graph.md
  quote: (the lockstep plant matches commands to its tick by this stamp)
  test: tests/test_graph_lockstep.py::test_an_unanswered_tick_is_reported_and_the_plant_waits
  bound: with motor_4_pid killed the plant reports the tick unanswered by motor_4 and publishes no newer state for 1.5 s
- doc: docs/graph.md
  quote: finite difference of successive IK solutions; empty for the first
  command: hexa launch sim & hexa topic echo /joint_reference --count 2
- doc: docs/graph.md
  quote: the PID adds R tau / K volts, holds its integral while it acts, and ignores one older than its `input_timeout`
  test: tests/test_force_loop.py::test_the_joint_effort_becomes_r_tau_over_k_volts_within_its_limit_and_never_stale
  bound: command difference == effort x R/K volts, clamped at 3 V, 0 once older than input_timeout
- doc: docs/graph.md
  quote: the PIDs then command 0 V, judge no following error and freeze their integral
  test: tests/test_following_error.py::test_unpowered_nothing_is_judged_and_the_target_engages_from_the_measured_angle
  bound: 0 V and no trip while unpowered (1.5-3.5 s); on power the first error is one ramp step (2.5 mrad), commands < 1
    V
- doc: docs/graph.md
  quote: plant (false while a command conflict holds)
  test: tests/test_graph_hostile.py::test_a_second_command_publisher_latches_zero_volts
  bound: /motors_enabled false from the intrusion to the release, true after it
- doc: docs/graph.md
  quote: 'frame `ft_sensor`, N and N m: the wrench the tool exerts on the sensor, moments about the sensor origin'
  test: tests/test_plant.py::test_ft_moments_are_about_the_sensor_frame
  bound: 'tilted plate: force = R^T (0, 0, -m g) within 2 %, moments = r x F within 3 %'
- doc: docs/graph.md
  quote: the six voltages actually applied [V] (0 after a command timeout), stamped with the tick time
  test: tests/test_graph_sim.py::test_killed_pid_gets_zero_volts_within_the_timeout
  bound: a killed PID's motor reads 0 V within (timeout + 20 ms) x 200 Hz ticks, kept 0.5 s
- doc: docs/graph.md
  quote: published once a Feedback names it, stamped at its arrival at the board
  test: tests/test_supervision.py::test_each_command_the_board_applied_is_reported_at_its_arrival
  bound: each applied Command frame reported with the stamp of its arrival at the board
- doc: docs/graph.md
  quote: each PID's mode, phase (tracking/driving/stopped), loop (1, or 2 for a double-loop correction)
  test: tests/test_graph_position.py::test_pid_nodes_run_the_double_loop_and_switch_mode_live
  bound: 'motor_3_pid diagnostics: mode double_loop, phase driving/stopped, corrections > 0; continuous then phase tracking'
- doc: docs/graph.md
  quote: f_e = f_d - f_a in the task frame (frame `task`)
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: ~/force_error == f_d - R(x_c) w of the same tick to 1e-9 on > 90 % of the ticks
- doc: docs/graph.md
  quote: the force [N] the environment exerts on the tool, in `base_link`, **for evaluation only**
  test: tests/test_graph_pybullet.py::test_contact_with_an_unknown_surface_and_reset
  bound: 'pressing 3 mm: true contact F_z > 2 N and the F/T F_z equals it minus the tool weight within 0.1 N'
- doc: docs/graph.md
  quote: hexa_foxglove, on its WebSocket (and MCAP file) only, not on DDS
  command: hexa launch sim foxglove:=true & hexa topic list
- doc: docs/graph.md
  quote: All state and command topics are reliable, volatile, keep-last 10 (`hexa_msgs_py.qos`)
  command: hexa launch sim & hexa topic info /joint_states -v
- doc: docs/graph.md
  quote: read the state topics best effort with depth 1 (`qos.SAMPLE_QOS`)
  command: hexa launch sim & hexa topic info /joint_states -v
- doc: docs/graph.md
  quote: tare the F/T sensor (the paper's
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: after ~/zero_ft_sensor the wrench's mean over 1 s is 0 within 0.03 N
- doc: docs/graph.md
  quote: the robot back to home at rest, F/T tare cleared
  test: tests/test_graph_pybullet.py::test_contact_with_an_unknown_surface_and_reset
  bound: after ~/reset the first joint state is IK(home) minus half the backlash within one count
- doc: docs/graph.md
  quote: refused, naming the topics, while a command topic still has more than one publisher
  test: tests/test_graph_hostile.py::test_a_second_command_publisher_latches_zero_volts
  bound: release refused with 'still more than one publisher' while the intruder publishes; taken after it is gone
- doc: docs/graph.md
  quote: the board tares its F/T sensor and answers the offset
  test: tests/test_graph_hw.py::test_the_ft_sensor_through_the_board
  bound: the supervisor's tare reaches the board through the bridge; F_z from the tool weight to 0 within 0.1 N
- doc: docs/graph.md
  quote: (at most 0.2 s, on a thread of its own)
  command: grep -n TARE_WAIT hexa_hw_bridge/hexa_hw_bridge/bridge_node.py
- doc: docs/graph.md
  quote: the mean of the last `tare_window` (0.5 s) of readings becomes the zero; answered at once with the offset removed
  test: tests/test_ft_protocols.py::test_the_driver_reads_the_box_in_newtons_and_tares
  bound: tare answers 'removed offset'; readings 0 within 1e-4 after, zero = the reading
- doc: docs/graph.md
  quote: release a latched following-error trip (the target then engages from the measured angle)
  test: tests/test_following_error.py::test_a_trip_is_released_by_reset_fault_or_by_power_coming_back
  bound: after reset_fault the error is one ramp step (2.5 mrad) from the arm's angle, integral < 0.01; without it 0 V
- doc: docs/graph.md
  quote: 'the lifecycle: configure, activate (enable the motors), deactivate (0 V), cleanup'
  test: tests/test_graph_hw.py::test_the_bridge_lifecycle_by_hand_at_one_megabaud
  bound: each transition's state read back; states flow after activate, stop after cleanup
- doc: docs/graph.md
  quote: 'frame one learning trial: stop learns from it (eq. 31) and answers with the iteration''s log'
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: stop_learning's reply has contact samples > 0 and next_stiffness < 1000; ~/iteration carries the same values to
    1e-5
- doc: docs/graph.md
  quote: back to the `damping`/`stiffness` parameters, iteration 1
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: after ~/reset_learning ~/impedance's K_d of z equals the initial one
- doc: docs/graph.md
  quote: forwards a tare to `ft_service` (the plant's, the F/T driver's or the bridge's) and answers with its reply
  test: tests/test_graph_ft.py::test_the_compute_box_composed_with_a_faulty_network
  bound: 'composed hw graph: the supervisor''s tare succeeds with ''forwarded to /hexa_ft_sensor/zero_ft_sensor'''
- doc: docs/graph.md
  quote: it waits up to 2 s for that service to be discovered (a graph just started)
  command: grep -n FT_DISCOVERY hexa_control/hexa_control/nodes/hybrid_supervisor_node.py
- doc: docs/graph.md
  quote: refused with the reason while the path moves or loops, before the graph is up, or when the run leaves the workspace
  test: tests/test_trajectory_node.py::test_a_path_that_leaves_the_workspace_is_refused_and_nothing_is_published
  bound: 'run_touch refused with ''refused: no trajectory (trajectory leaves the workspace'''
- doc: docs/graph.md
  quote: with `autostart` false it holds home until a run is asked
  test: tests/test_control_core.py::test_a_run_goes_home_first_then_plays_its_path_from_rest
  bound: TrajectoryParams(autostart=False) schedule holds home exactly, done at once for a run
- doc: docs/graph.md
  quote: output clamp, conditional-integration anti-windup with an integral clamp
  test: tests/test_control_core.py::test_pid_output_clamp_and_anti_windup
  bound: saturated output == limit with no integration; unsaturated the integral stops at its clamp
- doc: docs/graph.md
  quote: A PID holds its first measured angle until the first reference (`hold_at_start`)
  test: tests/test_control_core.py::test_hold_at_start_holds_the_first_measured_angle_until_a_reference
  bound: before a reference it drives back to the first angle from either side; without hold_at_start no command
- doc: docs/graph.md
  quote: 'holds the angle measured then (`hold_on_timeout`; false: it stops commanding)'
  test: tests/test_control_core.py::test_a_timed_out_reference_holds_the_angle_measured_then
  bound: timed out, it drives back to the angle at the timeout from either side; a fresh reference takes over
- doc: docs/graph.md
  quote: its target ramps from the held angle to the reference at `engage_speed` (0.5 rad/s) and then follows it
  test: tests/test_control_core.py::test_leaving_a_hold_the_target_ramps_to_the_reference_at_the_engage_speed
  bound: target = held angle - engage_speed x t down to the reference, to 1e-12 (also after a reference timeout)
- doc: docs/graph.md
  quote: the first approach overshoots by 9-15 mrad at 1.3-1.5 V
  command: python tools/hw_hold.py
- doc: docs/graph.md
  quote: A reference within one period's ramp of the hold (a start at it, as the sim graph's) is taken at once
  test: tests/test_control_core.py::test_a_reference_within_one_ramp_step_of_the_hold_is_taken_at_once
  bound: commands with engage_speed 0.5 equal those with 0 (no ramp) for a start 0.8 mrad from the hold
- doc: docs/graph.md
  quote: '`following_error_time` (50 ms of measurement stamps) gives the motor 0 V, latched until `~/reset_fault`'
  test: tests/test_following_error.py::test_the_monitor_trips_once_the_error_stayed_over_the_limit_for_the_time_and_latches
  bound: trips after 50 ms over 0.3 rad without a break, not at 45 ms; latched until release
- doc: docs/graph.md
  quote: with an ERROR in `/diagnostics`, and calls `estop_service` once
  test: tests/test_following_error.py::test_the_pid_node_calls_the_estop_once_per_trip_and_its_services_release_it
  bound: one e-stop call per trip however many measurements follow; 0 V while tripped
- doc: docs/graph.md
  quote: '(the hw graph: the bridge e-stops the board, latched until `~/estop_reset`)'
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: board e-stopped and /motors_enabled false still 1 s later; ~/estop_reset enables it again
- doc: docs/graph.md
  quote: while `/motors_enabled` is false the PID commands 0 V, judges nothing and freezes its integral
  test: tests/test_following_error.py::test_a_power_loss_freezes_the_integral_and_the_loop_resumes_from_it
  bound: 0 V for 20 ms unpowered, integral unchanged; powered again it resumes from it within 0.01 V
- doc: docs/graph.md
  quote: applies 0 V to a motor whose last command is older than its `input_timeout` (clock wall)
  test: tests/test_graph_sim.py::test_killed_pid_gets_zero_volts_within_the_timeout
  bound: ticks driven after the SIGKILL <= (timeout + 20 ms) x 200 Hz; diagnostics name motor_3 and timeout
- doc: docs/graph.md
  quote: a non-finite command is dropped and counted, never applied as 0 V
  test: tests/test_plant_node.py::test_a_non_finite_command_is_dropped_and_changes_nothing
  bound: applied voltage 1.5 V in every report; 0.9-1x of the bad commands counted, reason 'finite'
- doc: docs/graph.md
  quote: after a stall of its process it runs up to 25 ms of missed ticks at once
  command: grep -n MAX_CATCH_UP hexa_sim/hexa_sim/plant_node.py
- doc: docs/graph.md
  quote: refuses an unreachable reference (throttled warning, diagnostics) and republishes the last valid joint reference
  test: tests/test_graph_sim.py::test_unreachable_reference_holds_the_last_valid_one
  bound: theta_r stays IK(last valid pose) to 1e-9; diagnostics say 'outside the workspace'
- doc: docs/graph.md
  quote: FK starts from the last pose (Newton from the previous solution) and raises rather than publish a wrong pose
  test: tests/test_forward.py::test_forward_never_returns_a_wrong_pose
  bound: over 4000 random angle sets every returned pose closes to 1e-10, the others raise ForwardKinematicsError
- doc: docs/graph.md
  quote: It stamps x_r with the time it is for (x_d's or the F/T reading's stamp), not the processing time
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: x_r through DDS equals the in-process trace at every stamp (array equality)
- doc: docs/graph.md
  quote: it republishes the last x_r every 50 ms (so the PIDs keep tracking it
  test: tests/test_supervisor_node.py::test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference
  bound: '>= 6 x_r in 0.5 s with x_c stale, each equal to the last'
- doc: docs/graph.md
  quote: before its first x_r it republishes nothing, and the PIDs hold their start angle
  test: tests/test_supervisor_node.py::test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference
  bound: no x_r published while x_c is stale before the first x_r
- doc: docs/graph.md
  quote: The tare it offers is answered on a thread of its own
  test: tests/test_graph_ft.py::test_the_compute_box_composed_with_a_faulty_network
  bound: on the composed hw graph (one executor) the supervisor's tare is forwarded and answered
- doc: docs/graph.md
  quote: a path that leaves it is refused (error log and diagnostics) and nothing is published
  test: tests/test_trajectory_node.py::test_a_path_that_leaves_the_workspace_is_refused_and_nothing_is_published
  bound: no x_d published; /diagnostics ERROR 'trajectory leaves the workspace at t = '
- doc: docs/graph.md
  quote: Its /diagnostics say when it started (`started`, the stamp of its first x_d
  test: tests/test_trajectory_node.py::test_a_path_inside_the_workspace_is_published_and_its_start_is_told
  bound: diagnostics' started equals the first x_d's stamp within 0.1 ms
- doc: docs/graph.md
  quote: '`throttle_duration_sec` names the call site on every call, suppressed or not (about 0.4 ms)'
  command: python3 -c 'import rclpy, time; rclpy.init(); log = rclpy.create_node("t").get_logger(); t = time.perf_counter();
    [log.warning("x", throttle_duration_sec=10.0) for _ in range(1000)]; print(time.perf_counter() - t, "ms per call")'
- doc: docs/graph.md
  quote: 200 Hz is 50 times the closed-loop bandwidth of a motor (about 4 Hz with Table 2's gains)
  command: python3 -c 'import numpy as np; from scipy import signal; from hexa_description import load_motors; m = load_motors().motors[0];
    a, b, c = m.model.a, m.model.b, m.model.c; n = np.polymul([c], [m.pid.kd, m.pid.kp, m.pid.ki]); d = np.polyadd(np.polymul([1,
    0], [1, a, b]), n); w, h = signal.freqs(n, d, np.logspace(-1, 3, 4000)); print(w[np.argmax(abs(h) < 2 ** -0.5)] / (2
    * np.pi), "Hz")'
- doc: docs/graph.md
  quote: At 500 Hz the graph's processes need about 150 % of one core
  command: python bench/bench_graph.py
- doc: docs/graph.md
  quote: a frame id other than `base_link` (poses) or `ft_sensor` (wrench)
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: 'every fuzzed message (wrong frames, non-finite values, wrong lengths, stamps 5 s-1 h off) dropped: 0.5 x sent
    <= dropped <= sent'
- doc: docs/graph.md
  quote: a joint velocity over twice the motors' top speed (c/a x 12 V, 13 rad/s)
  command: python3 -c 'from hexa_description import load_motors; print([m.model.c / m.model.a * 12 for m in load_motors().motors])'
- doc: docs/graph.md
  quote: One bad joint makes the PIDs drop the whole `/joint_states` message, not only that joint
  test: tests/test_control_core.py::test_conversions_refuse_bad_messages
  bound: msg_to_joints raises MessageError for a message with one NaN joint
- doc: docs/graph.md
  quote: Parameters are refused by their declared types and ranges
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_hw_graph
  bound: no hostile value (other type, non-finite, out of range) taken on any parameter of any node; a valid kp is
- doc: docs/graph.md
  quote: 'A second one on any `/motor_<i>/command` latches the safe policy: every motor at 0 V'
  test: tests/test_graph_hostile.py::test_a_second_command_publisher_latches_zero_volts
  bound: the last 50 voltage messages all 0 V on every motor (plant and bridge) while latched
- doc: docs/graph.md
  quote: an ERROR on /diagnostics naming the publishers, until `~/release_commands` finds one publisher per topic again
  test: tests/test_ownership.py::test_a_second_publisher_latches_every_motor_until_released
  bound: conflict names '/motor_3/command has 2 publishers'; every topic refused until release sees one per topic
- doc: docs/graph.md
  quote: every node stays alive, the joint states and the plate pose flow at rate
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: no process exited; received rates after the fuzzing >= 0.9 x the same observer's before it
- doc: docs/graph.md
  quote: the genuine x_r and theta_r do not change at all while the fuzzing runs
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: ptp of the valid x_r and theta_r <= 1e-9 over >= 10 messages each
- doc: docs/graph.md
  quote: no hostile parameter is taken and a valid gain is
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: no hostile value accepted or changed; kp x 1.01 accepted and read back
- doc: docs/graph.md
  quote: On the sim graph the plate's true pose settles within 0.1 mm before
  test: tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
  bound: settled (ptp < 0.1 mm over a second) before the quiet window; drift under fuzzing <= the one-count hold band
- doc: docs/graph.md
  quote: 0.07-0.19 mm over the 5 s, against 0.02-0.12 mm in the quiet 5 s just before
  command: pytest -s tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_sim_graph
- doc: docs/graph.md
  quote: '(measured: all, but one of 70 pose references)'
  command: pytest -s tests/test_graph_hostile.py -k hostile_messages
- doc: docs/graph.md
  quote: limit-cycles by a few encoder counts, 1-14 mm and 12-99 mrad of FK with or without the fuzzing
  command: pytest -s tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_hw_graph
- doc: docs/graph.md
  quote: 'measured: 1.0 mm, 12.5 mrad under the fuzzing against 1.0 mm, 12.5 mrad without'
  command: pytest -s tests/test_graph_hostile.py::test_hostile_messages_and_parameters_on_the_hw_graph
- doc: docs/hardware.md
  quote: FeedbackFt at 100 Hz beside the 200 Hz Feedback at 115200 baud
  test: tests/test_graph_hw.py::test_the_ft_sensor_through_the_board
  bound: readings at a subscriber >= 90 % of the board's latches over their span; stamps on the 10 ms grid; the tare to
    within 0.1 N
- doc: docs/hardware.md
  quote: The driver reads the box's scale from `http://<address>/netftcalapi.xml`
  test: tests/test_ft_driver_node.py::test_the_driver_reads_the_box_in_its_calibrated_scale_and_tares
  bound: 'readings equal the box''s wrench in its HTTP scale to 1e-6; calibration reported as netftcalapi.xml: 1e+06 counts/N'
- doc: docs/hardware.md
  quote: a second UART of the board, which latches its readings with the encoders (FeedbackFt
  test: tests/test_supervision.py::test_the_robot_in_the_loop_publishes_its_ft_sensor_and_tares_it
  bound: 50 +- 1 wrenches in 0.5 s, stamps 10 ms apart to 1e-9 s, every stamp one of the joint states' stamps
- doc: docs/hardware.md
  quote: frames `0x00 COBS(body) 0x00` (the `cobs` package), with msg id, seq, length, payload and a CRC-32C
  test: tests/test_protocol.py::test_every_message_round_trips
  bound: every message type round-trips through both decoders; no 0x00 inside a frame; length == frame_size
- doc: docs/hardware.md
  quote: a mismatched board is refused, and the error gives both numbers
  test: tests/test_graph_hw.py::test_mismatched_firmware_is_refused_with_both_schemas
  bound: /diagnostics ERROR with 0xdeadbeef and the host's schema hash in its message; refusals logged; no joint state
- doc: docs/hardware.md
  quote: every second Feedback is a FeedbackFt carrying the reading latched with the encoders
  test: tests/test_board.py::test_the_robot_in_the_loop_reports_its_ft_sensor_and_tares_it
  bound: half of ~100 Feedback in 0.5 s are FeedbackFt, 10 ms apart; the reading within a count of the plant's
- doc: docs/hardware.md
  quote: int16 counts of 0.01 N and 0.0005 N m
  test: tests/test_protocol.py::test_an_ft_reading_crosses_within_half_a_count_or_clamped
  bound: a wrench crosses within half an LSB (0.01 N, 0.0005 N m) inside the int16 range, clamped beyond it
- doc: docs/hardware.md
  quote: Feedback 261 frames/s at 115200 baud and 2272 at 1 Mbaud
  test: tests/test_protocol.py::test_frame_rates_follow_the_frame_sizes
  bound: int(max_frame_rate(Feedback, baud)) == 261 at 115200 and 2272 at 1 Mbaud
- doc: docs/hardware.md
  quote: the 200 Hz loop with F/T at 100 Hz uses 88 % of 115200 baud
  command: python -c 'from hexa_hw_bridge import protocol as p; print((100*p.frame_size(p.Feedback)+100*p.frame_size(p.FeedbackFt))*10/115200)'
- doc: docs/hardware.md
  quote: It accepts **no corrupted frame** and **recovers all 80 037 intact frames**
  test: tests/test_protocol.py::test_fuzz_corpus_of_100000_frames
  bound: 'host and firmware decoders: 0 corrupted frames accepted, recovered == every intact frame, > 19 000 corrupted'
- doc: docs/hardware.md
  quote: Hypothesis properties add that any frame after any garbage is recovered
  test: tests/test_protocol.py::test_an_intact_frame_after_any_garbage_is_recovered
  bound: 'both decoders: a frame between up to 300 bytes of garbage each side is decoded (300 examples)'
- doc: docs/hardware.md
  quote: and that arbitrary bytes never raise
  test: tests/test_protocol.py::test_arbitrary_bytes_never_raise
  bound: both decoders take up to 2000 arbitrary bytes without raising; frames + dropped <= zeros + 1
- doc: docs/hardware.md
  quote: '`--plant motor_model` (the default) Table 1''s six motors from hexa_sim''s motor model'
  test: tests/test_board.py::test_the_encoders_follow_eq_24_integrated_independently
  bound: each Feedback's counts within one count of eq. (24) integrated by solve_ivp at 3 V
- doc: docs/hardware.md
  quote: Encoder counts (and the F/T reading) latched on the control period's grid
  test: tests/test_board.py::test_encoders_are_latched_on_the_control_grid_whatever_the_calls
  bound: ticked at irregular times the Feedback times step exactly 5000 us and counts equal a regularly ticked board's
- doc: docs/hardware.md
  quote: the 50 ms watchdog; the e-stop latch; reboot
  test: tests/test_board.py::test_watchdog_turns_the_motors_off_and_latches_until_enable
  bound: 40 ms silent still enabled, 60 ms off with WATCHDOG; Commands do not re-enable, Enable does
- doc: docs/hardware.md
  quote: 'it reports each e-stop with the ground truth: the largest voltage after it and the true contact force''s peak
    over 2 s'
  test: tests/test_graph_hw.py::test_in_contact_a_silent_or_overloaded_ft_sensor_holds_and_an_estop_leaves_the_plate_on_the_obstacle
  bound: 'the emulator''s estop line: largest voltage after it 0.0 V, peak below the collision threshold, motors off <=
    5 ms after the send'
- doc: docs/hardware.md
  quote: so a Feedback is whole 3.8 ms after it starts at 115200 baud
  test: tests/test_emulator.py::test_a_frame_is_whole_only_after_its_time_on_the_wire
  bound: a 44-byte Feedback's last byte arrives at exactly 44*10/115200 s, not 10 us before
- doc: docs/hardware.md
  quote: A full transmit buffer (the firmware's 1 KiB) drops bytes
  test: tests/test_emulator.py::test_a_full_transmit_buffer_drops_whole_frames
  bound: with a 100-byte buffer 3 of 5 frames are dropped, 2 arrive (the 1 KiB default itself not asserted)
- doc: docs/hardware.md
  quote: Each Feedback is queued for the wire at its latch (as a timer and DMA would, whatever the emulator's loop does)
  test: tests/test_emulator.py::test_frames_queued_by_the_board_while_the_loop_slept_left_on_time
  bound: after a 12.5 ms sleep of the loop the Feedback of 0 and 5 ms are both whole on the pty
- doc: docs/hardware.md
  quote: the motor models step at 0.1 ms, so a Command takes effect within 0.1 ms of its arrival
  command: grep -n physics_dt hexa_hw_emulators/hexa_hw_emulators/emulator.py
- doc: docs/hardware.md
  quote: The host's frames that one read after a stall of the emulator's loop finds are taken as written evenly over the
    time since the read before
  test: tests/test_emulator.py::test_a_stall_of_the_emulator_is_no_watchdog_trip_but_a_silent_host_is
  bound: a 100 ms stall with 20 Commands read at once trips no watchdog; a host silent 100 ms does
- doc: docs/hardware.md
  quote: 9 trips in 30 s before, 1 after
  command: python tools/duty.py 0.8 3 & python tools/hw_hold.py 30
- doc: docs/hardware.md
  quote: 'Faults: bit errors and dropped bytes at a rate'
  test: tests/test_emulator.py::test_bit_errors_at_the_rate_asked
  bound: bits flipped within 5 % of 1e-3 x 8 x 200 000; a rate of 0.5 refused
- doc: docs/hardware.md
  quote: SIGUSR1 freezes it, SIGUSR2 reboots it, SIGHUP unplugs it
  test: tests/test_graph_hw.py::test_faults_on_the_emulator
  bound: freeze reported within 20 ms; after SIGHUP port lost, reconnects >= 1, joint states resume; after SIGUSR2 reboots
    == 1, enabled
- doc: docs/hardware.md
  quote: '`supervision.LinkSupervisor`, without rclpy'
  test: tests/test_imports.py::test_import_rules
  bound: hexa_hw_bridge.supervision (a core module), imported alone, loads no rclpy, hexa_sim, pybullet, matplotlib, hexa_cli
- doc: docs/hardware.md
  quote: configure opens the port (`port`, read at configure) and checks the handshake, activate enables the board, deactivate
    disables it, cleanup closes the port
  test: tests/test_graph_hw.py::test_the_bridge_lifecycle_by_hand_at_one_megabaud
  bound: 'unconfigured: 0 states/s; configure, activate: >= 150 states/s and board enabled; after deactivate, cleanup: 0
    states/s'
- doc: docs/hardware.md
  quote: one Command frame as soon as the six PIDs have answered a joint state
  test: tests/test_supervision.py::test_one_command_frame_per_joint_state_when_all_six_answer
  bound: 100 +- 1 joint states in 0.5 s and as many Command frames (+- 1), carrying the PIDs' 1000 mV
- doc: docs/hardware.md
  quote: a host-side `input_timeout` (0.1 s) gives a stale motor 0 V
  test: tests/test_supervision.py::test_a_missing_pid_delays_the_frame_by_the_batch_window_and_its_motor_goes_to_zero
  bound: a silent PID's motor gets 0 mV once older than input_timeout (0.05 s in the test); each frame waits the batch window,
    not longer
- doc: docs/hardware.md
  quote: each frame's voltages are published on `/hexa_bridge/applied_voltage`
  test: tests/test_supervision.py::test_each_command_the_board_applied_is_reported_at_its_arrival
  bound: each applied Command reported once, in order, stamped at its arrival to 1e-9 s; none an e-stopped board ignored
- doc: docs/hardware.md
  quote: mapped onto the host clock by the least delay seen (`board_clock.py`, with a 100 ppm drift allowance)
  test: tests/test_board_clock.py::test_a_drifting_board_clock_is_followed
  bound: 'a 50 ppm slow board clock over an hour: stamps within 1 ms of the truth with the allowance, > 0.1 s off without'
- doc: docs/hardware.md
  quote: so the PIDs' dt is the board's period and not the link's jitter
  test: tests/test_board_clock.py::test_stamps_follow_the_board_not_the_delays
  bound: with 1 ms + exponential 4 ms delays >= 95 % of stamp steps are the 5 ms period to 1 us; none longer than the drift
    allowance
- doc: docs/hardware.md
  quote: 'The board time jumping back means a reboot: the bridge handshakes again and re-enables'
  test: tests/test_supervision.py::test_a_reboot_is_seen_by_the_clock_going_back_and_the_board_is_greeted_and_enabled
  bound: 'after Board.reboot: reboots == 1, the board handshaken and ENABLED'
- doc: docs/hardware.md
  quote: '`host_stall_limit` (3) stalls of the bridge within `host_stall_window` (10 s) e-stop the board, latched until
    `~/estop_reset`'
  test: tests/test_supervision.py::test_repeated_stalls_of_the_bridge_estop_the_board_until_reset
  bound: the third 100 ms stall within 10 s e-stops the board, diagnostics error naming 3 stalls; no Enable through reboot
    and re-activation until estop_reset
- doc: docs/hardware.md
  quote: A trip behind a frozen board or a cut link, while the bridge kept sending, is no stall
  test: tests/test_supervision.py::test_watchdog_trips_apart_without_a_limit_or_behind_a_frozen_board_are_enabled_again
  bound: '4 trips behind a frozen board (or 0.6 s apart, or limit 0): enabled again each time, no stall e-stop'
- doc: docs/hardware.md
  quote: while active it re-sends Enable (every 50 ms at most) to a board that reports itself off
  test: tests/test_supervision.py::test_the_keepalive_feeds_the_watchdog_without_commands_and_a_trip_is_reenabled
  bound: keepalive gaps <= 11 ms; after a 100 ms stall trips the watchdog the board is ENABLED again within 0.1 s
- doc: docs/hardware.md
  quote: it reconnects with a doubling backoff (up to `backoff_max`) when the port is lost
  test: tests/test_supervision.py::test_a_lost_port_is_reopened_with_backoff_and_the_board_enabled
  bound: '>= 3 attempts, each gap >= 1.9x the one before; reconnects == 1 and the board ENABLED'
- doc: docs/hardware.md
  quote: it reports a silent board after `missed_frames`
  test: tests/test_supervision.py::test_silence_is_reported_and_nothing_is_invented
  bound: '30 ms without Feedback: silent, diagnostics error board silent, no joint state published; each silence counted'
- doc: docs/hardware.md
  quote: 'and a silent F/T sensor after `missed_frames` periods of `ft_rate_hz` (0: the board has none); it never publishes
    a made-up reading'
  test: tests/test_supervision.py::test_a_board_without_ft_sensor_is_reported_and_no_wrench_is_invented
  bound: 'motor-model board with ft_rate_hz 100: ft_silent, error F/T sensor silent, no wrench; with 0: ok'
- doc: docs/hardware.md
  quote: from each FeedbackFt, stamped with the board's latch, like /joint_states
  test: tests/test_supervision.py::test_the_robot_in_the_loop_publishes_its_ft_sensor_and_tares_it
  bound: wrench stamps 10 ms apart to 1e-9 s, each a joint-state stamp; after the tare |mean F_z| < 0.1 N
- doc: docs/hardware.md
  quote: true while the board applies the PIDs' commands (a link, active, the board enabled by its Status, no watchdog trip
    or e-stop, no command conflict)
  test: tests/test_supervision.py::test_the_motors_are_reported_enabled_only_while_the_board_applies_the_commands
  bound: the change sequence false/true through connect, watchdog trip, e-stop (latched through a reboot), stall e-stop,
    deactivate, lost port, command conflict
- doc: docs/hardware.md
  quote: while false they command 0 V, judge no following error and freeze their integral
  test: tests/test_following_error.py::test_unpowered_nothing_is_judged_and_the_target_engages_from_the_measured_angle
  bound: commands exactly 0 V while e-stopped, no trip; powered again the first error is one ramp step 2.5 mrad, commands
    < 1 V, errors < 20 mrad
- doc: docs/hardware.md
  quote: when it is true again they resume from that integral and engage from the measured angle
  test: tests/test_following_error.py::test_a_power_loss_freezes_the_integral_and_the_loop_resumes_from_it
  bound: the integral unchanged over 20 ms unpowered; resumed within 0.01 V of it
- doc: docs/hardware.md
  quote: no Enable goes out until `~/estop_reset`, also to a board whose reboot forgot its own latch
  test: tests/test_supervision.py::test_the_motors_are_reported_enabled_only_while_the_board_applies_the_commands
  bound: 'after estop and a board reboot: no Enable sent, board DISABLED, diagnostics latched until ~/estop_reset'
- doc: docs/hardware.md
  quote: A PID's following-error trip calls it (`estop_service` in hw_params.yaml)
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: one following-error line from motor_1_pid calling /hexa_bridge/estop; board estop 1 s later; e-stop sent within
    the 50 ms watchdog of the trip
- doc: docs/hardware.md
  quote: supervisor forwards its own `~/zero_ft_sensor` to whoever reads the sensor (`ft_service`, set from `ft`)
  test: tests/test_graph_ft.py::test_the_compute_box_composed_with_a_faulty_network
  bound: the supervisor's tare answered forwarded to /hexa_ft_sensor/zero_ft_sensor; |F_z| after it < 0.1 N
- doc: docs/hardware.md
  quote: '`graphs/hw_params.yaml` holds SIMC gains for Table 1''s motors and the link''s delay'
  command: hexa tune --rule simc --tau-c 0.02 --delay-samples 5
- doc: docs/hardware.md
  quote: The loop through the board at 115200 baud has an 11-13 ms round trip
  command: python bench/bench_bridge.py
- doc: docs/hardware.md
  quote: The sim graph's gains (SIMC for one period) have a 24 deg phase margin at 10 ms of delay and none at 20 ms
  command: python -c 'from hexa_description import load_motors; from hexa_control.tuning import loop_margins, tune; m=load_motors().motors[0].model;
    g=tune("simc", m, 0.005).gains; print([loop_margins(m, g, 0.005, d) for d in (2, 4)])'
- doc: docs/hardware.md
  quote: The link gains have 44 deg at 15 ms and 23 deg at 30 ms
  command: python -c 'from hexa_description import load_motors; from hexa_control.tuning import loop_margins, tune; m=load_motors().motors[0].model;
    g=tune("simc", m, 0.005, 0.02, 5).gains; print([loop_margins(m, g, 0.005, d) for d in (3, 6)])'
- doc: docs/hardware.md
  quote: closed-loop helix, RMS plate error (FK of the encoders) over 12 s, the same gains at 200 Hz, both graphs composed
  test: tests/test_graph_hw.py::test_helix_on_the_emulator_within_twice_the_motor_model
  bound: median-quarter RMS on the emulator <= 2x the motor model's; with BER 1e-4 the 12 s RMS <= 3 mm
- doc: docs/hardware.md
  quote: 'judges the 2x on the median quarter: one process stall in the 12 s moves the whole window''s RMS'
  test: tests/test_graph_hw.py::test_helix_on_the_emulator_within_twice_the_motor_model
  bound: median-quarter RMS on the emulator <= 2x the motor model's
- doc: docs/hardware.md
  quote: 'It publishes `/ft_sensor/wrench` exactly as the sim graph''s plant does: frame `ft_sensor`'
  test: tests/test_ft_driver_node.py::test_the_driver_reads_the_box_in_its_calibrated_scale_and_tares
  bound: every reading's frame_id is ft_sensor; 450-510 readings a second from the 500 Hz box
- doc: docs/hardware.md
  quote: 8 bytes big-endian `u16 0x1234, u16 command, u32 data`
  test: tests/test_ft_protocols.py::test_commands_are_the_public_drivers_bytes
  bound: bias, filter, rate and start commands equal the public drivers' hex bytes; bad ones refused
- doc: docs/hardware.md
  quote: 0x0082 rate (data = 1000 / rate in Hz, 1000 Hz at most)
  test: tests/test_ft_protocols.py::test_rate_and_filter_settings
  bound: dividers 1, 2, 3, 10, 1000 for 1000-1 Hz; filter codes 0-6 for 0-1.5 Hz; other rates and corners refused
- doc: docs/hardware.md
  quote: rate, filter, bias off, start, 5 ms apart; stop on exit
  test: tests/test_ft_driver_node.py::test_the_driver_reads_the_box_in_its_calibrated_scale_and_tares
  bound: the box's first four commands are (0x0082, 2), (0x0081, 3), (0x0042, 0), (0x0002, 0)
- doc: docs/hardware.md
  quote: Fx Fy Fz Tx Ty Tz; any other length is no record
  test: tests/test_ft_protocols.py::test_a_record_is_36_big_endian_bytes
  bound: a 36-byte vector unpacks and packs back; 0, 35, 37, 64 bytes raise
- doc: docs/hardware.md
  quote: else the parameters, default 10000 counts/N and 100000 counts/N m
  test: tests/test_ft_protocols.py::test_the_calibration_file
  bound: netftCalibration calcpf/calcpt parsed; wrong root, not XML, missing calcpt, <= 0, other calfu refused
- doc: docs/hardware.md
  quote: the signed difference of successive rdt_sequence; a record not newer is refused
  test: tests/test_ft_protocols.py::test_sequence_numbers_count_lost_late_and_repeated_records
  bound: lost/out_of_order/duplicated/accepted counted exactly on a given sequence; wrap, jumps and a restarted numbering
    handled
- doc: docs/hardware.md
  quote: the package's test vector `170 0 50 3 10 4 0 0 237`
  test: tests/test_ft_protocols.py::test_the_daq_frames_are_the_optoforce_packages_bytes
  bound: config_frame equals [170, 0, 50, 3, 10, 4, 0, 0, 237]; the capture's ack and checksum; data frame layout
- doc: docs/hardware.md
  quote: found by its header in the stream, dropped on a bad sum
  test: tests/test_ft_protocols.py::test_the_daq_decoder_drops_what_is_no_frame
  bound: 'byte by byte: frames 0, 1, 4 found, the corrupt and the cut dropped, bad checksum counted'
- doc: docs/hardware.md
  quote: 15-13 DAQ error (1 DAQ, 2 communication), 12-10 sensor error (1 not detected, 2 failure, 4 temperature), 9-4 overload
    Fx Fy Fz Tx Ty Tz
  test: tests/test_ft_protocols.py::test_status_words
  bound: overload bits Fx = 1<<9, Tz = 1<<4; a word decodes as communication error, sensor not detected, overload Fz
- doc: docs/hardware.md
  quote: 'a record repeated or older than the newest (UDP reorders and duplicates: counted as duplicated or out of order'
  test: tests/test_ft_protocols.py::test_the_driver_counts_a_faulty_network_and_publishes_each_reading_once_in_order
  bound: published sequences strictly increasing; accepted + lost + late == sent (+-1); each fault > 2 % of sent; nothing
    invented
- doc: docs/hardware.md
  quote: A reading whose status reports an overload or an error is not published
  test: tests/test_ft_protocols.py::test_an_overloaded_or_silent_sensor_publishes_nothing_and_is_reported
  bound: 'overloaded: no reading, error overload Fz, 20 refused; silent: no reading, stale counted; readings again after'
- doc: docs/hardware.md
  quote: 'No reading for `missed_periods` (10) periods: the sensor is stale, ERROR'
  test: tests/test_ft_protocols.py::test_an_overloaded_or_silent_sensor_publishes_nothing_and_is_reported
  bound: '0.5 s silent at 100 Hz: diagnostics error with stale, stale_count 2, a stale log line'
- doc: docs/hardware.md
  quote: The DAQ's port lost (its cable pulled) is reopened with a doubling backoff, and the DAQ configured again
  test: tests/test_graph_ft.py::test_the_daq_in_processes_with_its_cable_pulled
  bound: nothing published while pulled, stale reported, F/T sensor lost logged, reopens == 1, readings back within 10 s
- doc: docs/hardware.md
  quote: The node stays alive on any input (`tests/test_ft_protocols.py` feeds it arbitrary bytes)
  test: tests/test_ft_protocols.py::test_the_driver_takes_any_bytes
  bound: arbitrary datagrams and serial bytes never raise; readings <= records (udp) or bytes / frame size (serial)
- doc: docs/hardware.md
  quote: the answer carries the offset removed at once
  test: tests/test_ft_protocols.py::test_the_driver_reads_the_box_in_newtons_and_tares
  bound: tare answers removed offset; readings then 0 to 1e-4, the zero equal to the wrench to 1e-4
- doc: docs/hardware.md
  quote: At start the driver switches the sensor's own bias off, so its readings are the sensor's raw ones
  test: tests/test_ft_protocols.py::test_the_driver_reads_the_box_in_newtons_and_tares
  bound: after the start-up commands the sensor is not biased and its filter is the driver's
- doc: docs/hardware.md
  quote: each validated with the reason (a rate the transport does not offer, a filter corner the sensor lacks, an address
    that is no IPv4 address)
  test: tests/test_ft_protocols.py::test_parameters_are_checked_with_the_reason
  bound: ValueError matching 1000 / n, samples at, corners, IPv4, six for the bad values
- doc: docs/hardware.md
  quote: the bridge's and the driver's package.xml list neither them nor the simulator
  test: tests/test_imports.py::test_the_robot_pcs_packages_need_no_simulator
  bound: hexa_hw_bridge's and hexa_ft_driver's exec_depend/depend include none of hexa_sim, hexa_hw_emulators, python3-pybullet
- doc: docs/hardware.md
  quote: samples the sensor every 1000 / rate ms of its own clock, numbers the datagrams
  test: tests/test_ft_protocols.py::test_the_driver_reads_the_box_in_newtons_and_tares
  bound: 501 readings in 1 s at 500 Hz, 2 ms apart to 0.6 ms
- doc: docs/hardware.md
  quote: injects, seeded, `--ft-loss`, `--ft-reorder`, `--ft-duplicate` and `--ft-garbage`
  test: tests/test_graph_ft.py::test_the_compute_box_composed_with_a_faulty_network
  bound: 'with 5 % of each: 160-200 readings in 2 s and lost, out_of_order, duplicated, malformed each > 0 in /diagnostics'
- doc: docs/hardware.md
  quote: the firmware configures it (1 kHz, the 50 Hz filter, its own zero off), latches its newest reading with the encoders
    into every second Feedback
  test: tests/test_firmware_core.py::test_the_daq_is_configured_read_scaled_tared_and_dropped_when_stale
  bound: config frame Config(1, 3, 0) at boot; FeedbackFt on every second latch, scaled; FtTareAck offset 50.0 N to 1e-6
- doc: docs/hardware.md
  quote: within 20 ms the firmware sends plain Feedback, and configures the DAQ again when it is back
  test: tests/test_firmware_core.py::test_the_daq_is_configured_read_scaled_tared_and_dropped_when_stale
  bound: 'silent > 20 ms: plain Feedback, FtTare unanswered; configured anew 100 ms after'
- doc: docs/hardware.md
  quote: SIGRTMIN+1 overloads F_z for as long, on every transport
  test: tests/test_graph_ft.py::test_the_compute_box_composed_with_a_faulty_network
  bound: 'overloaded 2 s over UDP: nothing published, ERROR overload Fz reported, readings after'
- doc: docs/hardware.md
  quote: SIGRTMIN+2 starts (and ends) a motor fault on `--fault-motor`
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: SIGRTMIN+2 sticks motor 1's arm (its PID trips) and a second one frees it (tracking again after the reset)
- doc: docs/hardware.md
  quote: lost 75, out of order 62, duplicated 68, malformed 68; every published reading newer than the one before, none
    invented
  test: tests/test_ft_driver_node.py::test_a_faulty_network_is_counted_and_nothing_is_invented
  bound: each of lost, out_of_order, duplicated, malformed between 2.5 % and 8 % of the records sent; every reading the
    sensor's
- doc: docs/hardware.md
  quote: The supervisor holds when a force axis's F/T reading goes stale between steps
  test: tests/test_graph_hw.py::test_in_contact_a_silent_or_overloaded_ft_sensor_holds_and_an_estop_leaves_the_plate_on_the_obstacle
  bound: 'sensor silent / overloaded 2 s in contact: >= 10 held x_r all identical, supervisor says holding, no reading received
    from 0.3 s to 1.5 s after the fault'
- doc: docs/hardware.md
  quote: It stops with an error rather than tare a plate not at rest
  command: hexa experiment ilc --graph hw
- doc: docs/hardware.md
  quote: '| `udp` (the Compute Box) | 15.85 N (ratio 1.00) | **0.032 N** | 0.002-0.032 N'
  command: hexa experiment ilc --graph hw --law normalised --iterations 15 --ft udp
- doc: docs/hardware.md
  quote: on its default obstacle (-0.337 m) peaks 0.61-1.38 N (in process 0.69-1.14 N), final 0.004-0.285 N
  command: hexa experiment touch --graph hw --iterations 15
- doc: docs/hardware.md
  quote: 1 mm lower (`--height -0.338`) peaks 0.60-1.11 N, final 0.044-0.669 N
  command: hexa experiment touch --graph hw --iterations 15 --height -0.338
- doc: docs/hardware.md
  quote: '15 iterations from B_d = K_d = 1 N/mm): final force of the last trial | **0.010 N** (<= 0.05 N from trial 4)'
  command: hexa experiment ilc --graph hw
- doc: docs/hardware.md
  quote: The slope is worse through the link than in process (x tracks 2.5x worse
  command: hexa experiment slope --graph hw --damping 167 --stiffness 57
- doc: docs/hardware.md
  quote: 4.4 % of the FeedbackFt frames (448 bits) and 1.9 % of the Commands are lost at that rate
  command: hexa experiment ilc --graph hw --bit-error-rate 1e-4
- doc: docs/hardware.md
  quote: The bridge publishes a Command once a Feedback names it (Feedback carries the seq of the last Command applied),
    stamped at its arrival
  test: tests/test_supervision.py::test_each_command_the_board_applied_is_reported_at_its_arrival
  bound: each reported Command stamped at max(send, previous arrival) + its wire time, to 1e-9 s; a burst of three one wire
    time apart
- doc: docs/hardware.md
  quote: Commands an off or e-stopped board ignored are not published
  test: tests/test_supervision.py::test_each_command_the_board_applied_is_reported_at_its_arrival
  bound: at most one Command reported during the e-stop; the first after it was sent after the reset
- doc: docs/hardware.md
  quote: From the commanded voltages instead, a and c come out 20-30 % low
  command: hexa sysid --source ros
- doc: docs/hardware.md
  quote: A sweep during which the board's watchdog tripped is done again
  command: hexa sysid --source ros
- doc: docs/hardware.md
  quote: the link benchmark reaches 100.0 % of the line's frame rate
  command: python bench/bench_bridge.py
- doc: docs/hardware.md
  quote: and the sysid's a and c come within 5 %
  test: tests/test_graph_hw.py::test_sysid_through_the_bridge_finds_the_emulated_motors
  bound: 'hexa sysid --source ros through the bridge: a and c of motors 1 and 4 within 5 % of the emulator''s'
- doc: docs/hardware.md
  quote: 'At SCHED_FIFO, with both cores 30 % busy: +1.1 % and +1.5 % (motors 1 and 4)'
  test: tests/test_graph_hw.py::test_sysid_through_the_bridge_finds_the_emulated_motors
  bound: a and c within 5 % (the emulator at SCHED_FIFO; the load not applied by the test)
- doc: docs/hardware.md
  quote: 'two hosts 0.409 mm (0.410), one host 0.397 mm (0.399): 1.03x'
  test: tests/test_two_hosts.py::test_the_hw_graph_on_two_hosts_tracks_as_on_one_and_rides_out_a_cut_link
  bound: 'two-host median quarter <= 1.2x one host''s; link cut 1 s: robot ran on, plate sank < 1 mm, tracking after <=
    3x'
- doc: docs/hardware.md
  quote: On the robot side the PIDs extrapolate the last reference for their `input_timeout` (0.5 s) and then hold the angle
    each arm had
  test: tests/test_control_core.py::test_a_timed_out_reference_holds_the_angle_measured_then
  bound: 'timed out (input_timeout 0.1 s in the test): holds the angle measured then and drives back to it from either side'
- doc: docs/kinematics.md
  quote: batch without raising; invalid rows NaN
  test: tests/test_inverse.py::test_batch_matches_single
  bound: 'a 10 000-row batch: reachable rows equal the single calls exactly; unreachable rows all NaN and failing check_workspace'
- doc: docs/kinematics.md
  quote: ANN guess + Newton-Raphson, <= 1e-10 m/rad; raises if not converged
  test: tests/test_forward.py::test_round_trip_to_1e_10
  bound: FK of IK over 3000 held-out poses (and 12 000 through the parallel kernel) within 1e-10
- doc: docs/kinematics.md
  quote: eq. (11), joint limits (arm range, cone of Fig. 2, U-joint), rod collision
  test: tests/test_workspace.py::test_boundary_is_where_the_condition_says
  bound: each condition's bisected boundary is where an independent formula reaches the limit (1e-5; eq11 2e-6, rods 1e-6),
    named with its condition
- doc: docs/kinematics.md
  quote: J_x [v; omega] = diag(Jtheta) theta_dot
  test: tests/test_singularity.py::test_jacobian_matches_finite_differences_of_ik
  bound: J_x twist equals Jtheta * IK finite differences, rtol 1e-6, atol 1e-9, on 5 poses
- doc: docs/kinematics.md
  quote: det, cond, per-chain transmission indices, singular flag
  test: tests/test_singularity.py::test_home_is_far_from_singular
  bound: 'home: not singular, min transmission index > 0.5, cond < 10, |det| > 0.1'
- doc: docs/kinematics.md
  quote: with R = Rz(alpha) Ry(beta) Rx(gamma) (eq. 1)
  test: tests/test_singularity.py::test_rotation_convention_is_eq_1
  bound: the reference rotation the closure tests use equals eq. (1)'s matrix to 1e-15
- doc: docs/kinematics.md
  quote: In messages a pose is a position and a unit quaternion of the same R
  test: tests/test_control_core.py::test_quaternion_round_trip_is_eq_1
  bound: pose_to_msg's quaternion is Rz Ry Rx (ZYX Euler) to 1e-12; msg_to_pose round trip to 1e-9
- doc: docs/kinematics.md
  quote: its message and `.violations` name the chain (or rod pair), the condition, the value and the limit
  test: tests/test_inverse.py::test_unreachable_pose_names_chain_and_condition
  bound: '20 cm below home: WorkspaceError, a violation of condition mathematical, the message names chain and eq11 (value
    and limit not asserted)'
- doc: docs/kinematics.md
  quote: in the knee-out assembly; it never returns a wrong pose
  test: tests/test_forward.py::test_forward_never_returns_a_wrong_pose
  bound: '4000 random arm-angle sets: returned poses close to 1e-10, the rest NaN; a single bad one raises ForwardKinematicsError'
- doc: docs/kinematics.md
  quote: record the geometry's hash and are refused for another geometry
  test: tests/test_forward.py::test_weights_for_another_geometry_are_refused
  bound: 'a geometry with one rod changed: IK works, forward raises ForwardModelError ''trained for geometry'''
- doc: docs/kinematics.md
  quote: (`python -m hexa_kinematics.train_fk`) regenerates them deterministically
  test: tests/test_train_fk.py::test_training_is_deterministic_and_matches_the_kernel
  bound: two small trainings (1500 samples, hidden 8) give identical arrays; the torch net equals the compiled kernel to
    1e-12
- doc: docs/kinematics.md
  quote: holds the policy of the `hexa_kinematics` node without rclpy
  test: tests/test_imports.py::test_import_rules
  bound: hexa_kinematics.kinematics_step imported alone loads no rclpy, hexa_sim, pybullet, matplotlib, hexa_cli or hexa_hw_emulators
- doc: docs/layout.md
  quote: '`urdf/hexa.urdf` generated from the geometry'
  test: tests/test_description.py::test_urdf_is_in_sync_with_the_geometry
  bound: the committed URDF equals generate_urdf(geometry, motors) byte for byte
- doc: docs/layout.md
  quote: '`tests/reference.py` re-implements the paper''s formulas independently for comparison'
  test: tests/test_inverse.py::test_the_closed_form_agrees_with_root_finding
  bound: the closed-form IK equals tests/reference.py's root of eq. (3) to 1e-12 on 100 poses
- doc: docs/layout.md
  quote: '`make setup` compiles the numba kernels once, so a fresh machine''s nodes start from the cache'
  command: python tools/warm_caches.py
- doc: docs/layout.md
  quote: (`make docs`; `tests/test_interface_reference.py` fails when it is out of date)
  test: tests/test_interface_reference.py::test_the_interface_reference_is_up_to_date
  bound: python -m hexa_cli.reference --check docs/interfaces.md exits 0
- doc: docs/layout.md
  quote: The control core and the nodes import neither `hexa_sim` nor matplotlib nor `hexa_cli` nor `hexa_hw_emulators`
  test: tests/test_imports.py::test_import_rules
  bound: each core and node module imported alone loads no hexa_sim, pybullet, matplotlib, hexa_cli or hexa_hw_emulators
    module
- doc: docs/layout.md
  quote: and the core does not import rclpy; the simulator imports nothing of `hexa_control`
  test: tests/test_imports.py::test_import_rules
  bound: core modules load no rclpy; hexa_sim.plant, plant_experiments, plant_node load no hexa_control module
- doc: docs/layout.md
  quote: lists neither the simulator nor the emulators in its package.xml (the same test)
  test: tests/test_imports.py::test_the_robot_pcs_packages_need_no_simulator
  bound: hexa_hw_bridge's and hexa_ft_driver's run dependencies include none of hexa_sim, hexa_hw_emulators, python3-pybullet
- doc: docs/layout.md
  quote: and `hexa_panel` for the demo's screenshots) as test dependencies only, so a robot PC installs the nodes without
    PyBullet
  command: grep -n depend hexa_control/package.xml
- doc: docs/layout.md
  quote: experiment` says what is missing without them
  command: 'in an install without hexa_sim: .venv/bin/hexa experiment position'
- doc: docs/panel.md
  quote: the node takes the newest serialised message of each topic at its update rate
  test: tests/test_foxglove.py::test_foxglove_sees_the_graph
  bound: /tf forwarded at >= 70 % of rate_hz (100 Hz) from the first received; /joint_states decode to what rclpy received
- doc: docs/panel.md
  quote: SET ZERO POINT, start learning, run the touch, stop learning (an iteration row appears)
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: the tare's removed offset is the reading before it; 0 within 0.05 N after; the row is the published iteration to
    3 decimals
- doc: docs/panel.md
  quote: in the sim and hw graphs by default (`panel:=false` leaves it out)
  test: tests/test_launch.py::test_sim_graph_loads
  bound: 'hexa_panel in the sim graph by default, absent with panel:=false (hw with panel:=false: the CLI launch test)'
- doc: docs/panel.md
  quote: 'At `update_rate_hz` (20 Hz): the six arm angles against theta_r, the plate position against x_d and the F/T wrench'
  command: .venv/bin/hexa launch sim, then open http://127.0.0.1:8080/
- doc: docs/panel.md
  quote: the helix of Fig. 14 from home (after a move home when x_d holds another pose)
  test: tests/test_control_core.py::test_a_run_goes_home_first_then_plays_its_path_from_rest
  bound: 'a run from a held pose: one segment_time move home (to 1e-12), at rest at the junction, then the path'
- doc: docs/panel.md
  quote: '`touch_depth` (14 mm) down from home, a dwell, back up, `segment_time` per move'
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: 'run the touch from the page: the plate''s mean z in the dwell is touch_depth (default) below home within 2 mm'
- doc: docs/panel.md
  quote: tare the F/T sensor (the supervisor forwards it to the plant or the bridge)
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: reply forwarded to /hexa_plant/ with the removed offset = the reading before (4 sigma); mean F/T force within 0.05
    N of 0 after
- doc: docs/panel.md
  quote: 'sim: the robot back to home, at rest'
  test: tests/test_graph_pybullet.py::test_contact_with_an_unknown_surface_and_reset
  bound: after /hexa_plant/reset the joint state is home's IK less half the backlash within 0.0065 rad
- doc: docs/panel.md
  quote: '`/hexa_supervisor/reset_collision` | release a latched collision'
  test: tests/test_graph_contact.py::test_the_supervisors_services_and_parameters_on_the_lockstep_graph
  bound: 'a collision threshold below the press: retract 10 mm within 3 mm, latched and reported; reset_collision answers
    collision released'
- doc: docs/panel.md
  quote: '`/hexa_bridge/change_state` (activate, deactivate) | hw: drive the motors, or 0 V'
  test: tests/test_graph_hw.py::test_the_bridge_lifecycle_by_hand_at_one_megabaud
  bound: 'activate: board enabled, states >= 150 Hz at 1 Mbaud; deactivate: inactive [2] (0 V itself not measured)'
- doc: docs/panel.md
  quote: 'hw: every motor at 0 V, latched, and its release'
  test: tests/test_panel.py::test_estop_on_the_hw_graph_stops_the_motors
  bound: 'the panel''s estop on the hw graph: reply ok, board_state estop, every arm still within one encoder count from
    0.3 s after'
- doc: docs/panel.md
  quote: A service the running graph lacks is answered
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: E-STOP on the sim graph (no bridge) answered not available
- doc: docs/panel.md
  quote: A run is refused, with the reason shown, while the trajectory moves or loops
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: 'run the helix during the touch answered refused ... moves (before the graph is up: not tested)'
- doc: docs/panel.md
  quote: or when the run leaves the workspace
  test: tests/test_control_core.py::test_a_run_goes_home_first_then_plays_its_path_from_rest
  bound: a touch run from 0.2 m below home raises leaves the workspace
- doc: docs/panel.md
  quote: With the trajectory's `autostart` false the robot holds home until a run is asked
  test: tests/test_control_core.py::test_a_run_goes_home_first_then_plays_its_path_from_rest
  bound: 'TrajectoryParams(autostart=False).schedule: done at once, its pose at 50 s exactly home'
- doc: docs/panel.md
  quote: a refused value shows the node's reason, and the page then shows the value the node still holds
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: 'kp -1 applied from the page: reply refused, out of range; the node''s kp unchanged (read by a probe, not from
    the page)'
- doc: docs/panel.md
  quote: A refresh of the parameter list keeps what the operator typed and has not applied yet
  command: .venv/bin/hexa launch sim; in http://127.0.0.1:8080/ type a value, refresh the parameter list
- doc: docs/panel.md
  quote: 'Its parameters: `host` (127.0.0.1, the address it listens on), `port` (8080, HTTP and WebSocket)'
  command: .venv/bin/hexa launch sim; .venv/bin/hexa param describe /hexa_panel host port token update_rate_hz
- doc: docs/panel.md
  quote: Bound to loopback no token is needed
  test: tests/test_panel_protocol.py::test_loopback_needs_no_token_and_refuses_other_hosts_and_origins
  bound: 'Access on 127.0.0.1: no token required, a command passes'
- doc: docs/panel.md
  quote: every command (a button, a parameter) needs the token, typed into the page's token field; the live view and the
    parameter list do not
  test: tests/test_panel.py::test_off_loopback_every_command_needs_the_token
  bound: 'bound 0.0.0.0: six actions and a set_parameter without or with a wrong token refused (needs the panel''s token);
    the listing answered; with the token ok'
- doc: docs/panel.md
  quote: A request whose Host header names another server is refused (DNS rebinding)
  test: tests/test_panel_protocol.py::test_loopback_needs_no_token_and_refuses_other_hosts_and_origins
  bound: 'check_host of attacker.example:8080 or no Host: not this panel'
- doc: docs/panel.md
  quote: and so is a WebSocket whose Origin is not the page's own
  test: tests/test_panel.py::test_off_loopback_every_command_needs_the_token
  bound: 'a WebSocket with Origin http://attacker.example: handshake refused with 403'
- doc: docs/panel.md
  quote: malformed messages are refused with the reason, and the socket stays open
  test: tests/test_panel.py::test_off_loopback_every_command_needs_the_token
  bound: 'three malformed messages each answered refused: ...; the parameter listing still answered after them'
- doc: docs/panel.md
  quote: 'The node only subscribes, calls services and sets parameters: it never publishes to the control loop'
  command: .venv/bin/hexa launch sim; .venv/bin/hexa node info /hexa_panel
- doc: docs/panel.md
  quote: 'The panel and the Foxglove node take no callback per message of the 200 Hz topics: they sample'
  command: python bench/bench_panel.py
- doc: docs/panel.md
  quote: The helper has no parameter or type-description services and takes no command-line remapping
  command: .venv/bin/hexa launch sim; .venv/bin/hexa service list | grep _sampler
- doc: docs/panel.md
  quote: '`report/panel_touch.png` 3 s into it (the dwell at the bottom)'
  command: make demo
- doc: docs/panel.md
  quote: a foxglove-sdk WebSocket server on `ws://127.0.0.1:8765` (subprotocol `foxglove.sdk.v1`
  test: tests/test_foxglove.py::test_foxglove_sees_the_graph
  bound: 'the server accepts subprotocol foxglove.sdk.v1 and sends serverInfo first (on a free port: 8765 not checked)'
- doc: docs/panel.md
  quote: (schema `ros2msg`, messages `cdr`, the bytes rclpy took; the node never deserialises them)
  test: tests/test_foxglove.py::test_foxglove_sees_the_graph
  bound: '/joint_states channel: cdr, ros2msg, sensor_msgs/msg/JointState; >= 90 % of > 100 messages decode to the rclpy
    subscriber''s, field for field'
- doc: docs/panel.md
  quote: the diagnostics topics are forwarded message for message
  command: .venv/bin/hexa launch sim foxglove:=true, a Foxglove client subscribed to /diagnostics
- doc: docs/panel.md
  quote: carries every link's transform from its URDF parent, computed from the sampled `/joint_states` through the kinematics
  test: tests/test_foxglove.py::test_foxglove_sees_the_graph
  bound: 'last 5 /tf messages: every rod''s end on its A_i within 1e-9 m, the plate at FK of the same joint state within
    1e-9 m; /tf at >= 70 % of rate_hz'
- doc: docs/panel.md
  quote: The node computes it only while a client (or the MCAP file) is subscribed to `/tf`
  command: .venv/bin/hexa launch sim foxglove:=true; the hexa_foxglove process's CPU with and without a client subscribed
    to /tf
- doc: docs/panel.md
  quote: The URDF is the asset `package://hexa_description/urdf/hexa.urdf`, for the 3D panel's URDF layer
  test: tests/test_foxglove.py::test_foxglove_sees_the_graph
  bound: 'fetchAsset of that URI: status 0 and the URDF file''s bytes; file:///etc/passwd: status 1'
- doc: docs/panel.md
  quote: with `mcap:=<file>` the node writes the channels it serves, `/tf` included
  command: .venv/bin/hexa launch sim; .venv/bin/hexa run hexa_panel foxglove_node --ros-args -p mcap:=/tmp/fg.mcap; list
    the MCAP's channels
- doc: docs/panel.md
  quote: '`hexa bag record` writes a rosbag2 bag in MCAP storage by default'
  test: tests/test_bag.py::test_record_command_stops_on_sigint_and_closes_the_bag
  bound: 'hexa bag record without --storage: storage mcap, 50 of 50 messages'
- doc: docs/panel.md
  quote: checked against what the node serves (`tests/test_foxglove_layout.py`)
  test: tests/test_foxglove_layout.py::test_the_layout_plots_bridged_topics_and_loads_the_served_urdf
  bound: the plotted topics are exactly joint_states, joint_reference, plate/pose, pose_desired, wrench, all bridged; the
    3D URDF layer is the served URI
- doc: docs/paper.md
  quote: c/a x 12 V = 12.9 rad/s = 123 rpm, against the motor's rated 119 rpm
  test: tests/test_description.py::test_motor_table_is_in_rad_per_volt
  bound: c/a x 12 V within 12 % of the rated 119 rpm on every motor (Table 1 in rad and volts)
- doc: docs/paper.md
  quote: at rest Fz = -m_tool g; pressing a surface makes Fz positive
  test: tests/test_plant.py::test_flat_obstacle_gives_the_documented_stiffness
  bound: 'F/T F_z == contact force - tool weight within 0.05 N (at rest -m_tool g: test_ft_reads_the_tool_weight_and_tares_to_zero)'
- doc: docs/paper.md
  quote: f_a, the wrench on the plate after a tare, is rotated into {O} with x_c's orientation
  test: tests/test_impedance.py::test_supervisor_rotates_the_wrench_into_the_base_frame
  bound: a plate rolled by 0.2 rad gives the same z offset as unrolled to rel 1e-6
- doc: docs/paper.md
  quote: smallest transmission index 0.74 at home, condition number 3.0
  command: python3 -c 'from hexa_kinematics import HexaKinematics; k = HexaKinematics(); r = k.singularity(k.geometry.home_pose);
    print(r.transmission_index.min(), r.condition_number)'
- doc: docs/paper.md
  quote: J = 0.011 kg m^2 at the output, K = Kt = Kb = 0.83 N m/A
  command: python3 -c 'from hexa_description import load_motors; print(load_motors().dc_constants())'
- doc: docs/paper.md
  quote: The friction torque was chosen so that the Table 3 ratio test (double-loop MSE >= 4x lower than settle-stop) passes
  test: tests/test_position_experiment.py::test_double_loop_beats_the_normal_pid_by_4x_in_mse_on_every_motor
  bound: MSE settle_stop / double_loop >= 4 on every motor (and within 25 % of 9.2-45x)
- doc: docs/paper.md
  quote: its sensitivity (the ratio at 0.10/0.15/0.20/0.25 N m) is printed by a benchmark
  command: python bench/bench_calibration.py
- doc: docs/paper.md
  quote: It is below an arm's static gravity load at home (0.19 N m)
  command: make demo
- doc: docs/paper.md
  quote: the settle-stop helix errors come out near the paper's (MAE 0.3-0.6 deg; the paper 0.8-1.0)
  command: hexa experiment position
- doc: docs/paper.md
  quote: the touch trial's flat obstacle 2 mm below the tool at home, 5000 N/m
  command: python3 -c 'from hexa_control.experiments.contact_experiment import ContactConfig; print(ContactConfig().environment)'
- doc: docs/paper.md
  quote: we use eq. (3), and every solution is checked by the closure |B_i - A_i| = h_i
  test: tests/test_inverse.py::test_closure_on_thousands_of_poses
  bound: closure |B_i - A_i| - h_i <= 1e-12 m over 20 000 random poses
- doc: docs/paper.md
  quote: It keeps B_i on the outer side of the line C_i A_i, arms pointing outward and down.
  test: tests/test_inverse.py::test_knee_out_branch
  bound: (B - C) x (A - C) . axis > 0 on 2000 poses; arms point outward at home
- doc: docs/paper.md
  quote: the collision check uses the segment-segment distance (Ericson's algorithm), against `rods.min_distance` (12 mm
    axis to axis)
  test: tests/test_workspace.py::test_boundary_is_where_the_condition_says
  bound: the rod_distance boundary found by bisection equals an independent segment distance at the limit within 1e-6
- doc: docs/paper.md
  quote: the universal joint bounds the arm-rod angle of eqs. (12)-(13) to [0.35, 2.80] rad; the arm angle to [-0.70, 1.40]
    rad
  command: 'grep -n -A8 limits: hexa_description/config/geometry.yaml'
- doc: docs/paper.md
  quote: A pose is flagged singular when the smallest index is below 0.25 or the condition number of the length-normalised
    J_x exceeds 40
  command: grep -n -A4 singularity hexa_description/config/geometry.yaml
- doc: docs/paper.md
  quote: the result must also be in the knee-out assembly, else `ForwardKinematicsError`
  test: tests/test_forward.py::test_forward_never_returns_a_wrong_pose
  bound: every returned pose closes to 1e-10; the others NaN, and raise ForwardKinematicsError singly
- doc: docs/paper.md
  quote: The weights record the geometry's hash and are refused for another geometry
  test: tests/test_forward.py::test_weights_for_another_geometry_are_refused
  bound: 'a rod 10 mm longer: forward raises ForwardModelError ''trained for geometry'''
- doc: docs/paper.md
  quote: '`python -m hexa_kinematics.train_fk` regenerates them deterministically'
  test: tests/test_train_fk.py::test_training_is_deterministic_and_matches_the_kernel
  bound: two trainings give array-equal weights; the torch net equals the compiled kernel to 1e-12
- doc: docs/paper.md
  quote: Ours is a 6-64-64-6 tanh MLP with a linear skip connection, trained with torch in float64
  command: python -m hexa_kinematics.train_fk
- doc: docs/paper.md
  quote: the motor torque of eqs. 20-23 with L = 0 and V clamped to 12 V
  test: tests/test_plant.py::test_unloaded_motor_step_reproduces_table_1
  bound: the six rotors' 6 V step follows c / (s^2 + a s + b) within 1 % of its peak
- doc: docs/paper.md
  quote: the arms' mechanical stops as compliant spring-dampers past `geometry.yaml`'s arm range (250 N m/rad, 3.3 N m s/rad)
  command: grep -n stop_ hexa_sim/hexa_sim/plant.py
- doc: docs/paper.md
  quote: the F/T sensor as the reaction of a fixed joint, with bias, a 50 Hz low-pass, the data sheet's output noise, and
    a tare over the last 0.5 s
  test: tests/test_plant.py::test_ft_reads_the_tool_weight_and_tares_to_zero
  bound: reads bias + tool weight within 0.05 N, the data sheet's noise within 20 %, ~0 after the tare
- doc: docs/paper.md
  quote: checked by measurement (within 1.5 % of the asked stiffness)
  test: tests/test_plant.py::test_flat_obstacle_gives_the_documented_stiffness
  bound: force / penetration within rtol 0.015 of 2000 and 5000 N/m
- doc: docs/paper.md
  quote: 'the solver: 15 constraint iterations and an ERP of 0.8 at 1 kHz'
  command: grep -n -e solver_iterations -e erp -e physics_rate hexa_sim/hexa_sim/plant.py
- doc: docs/paper.md
  quote: a Coulomb friction voltage f sgn(theta') (tanh-smoothed) and a constant load voltage d
  test: tests/test_sysid.py::test_fit_recovers_eq_24_from_an_independent_simulation_through_the_encoder
  bound: a, c within 1 % of the truth with 0 and 0.45 V of friction; friction + load within 0.03 V
- doc: docs/paper.md
  quote: (a 15-25 % high on scipy's lsim of eq. (24) with 0.45 V of friction)
  command: python3 -c 'import sys; sys.path.insert(0, "tests"); from test_sysid import lsim_sweep, MotorModel, ChirpParams,
    fit_motor_model; t = MotorModel(a=34.92, b=0.07, c=37.69); s = lsim_sweep(t, ChirpParams(amplitude=3.0, bias=4.0, hold_gain=0.0),
    friction=0.45); print(fit_motor_model(s, friction=False).model.a / t.a - 1)'
- doc: docs/paper.md
  quote: A known input delay is given, not fitted (a fitted delay trades off against a and c)
  test: tests/test_sysid.py::test_a_known_input_delay_is_modelled
  bound: with the 2 ms delay given a, c within 1 %; without it c's error more than twice as large
- doc: docs/paper.md
  quote: the 200 Hz loop with its zero-order hold and one period of delay has one
  test: tests/test_sysid.py::test_ziegler_nichols_ultimate_gain_is_the_stability_limit
  bound: closed-loop poles inside the unit circle at 0.97 Ku, outside at 1.03 Ku, for 0-2 periods of delay
- doc: docs/paper.md
  quote: Table 2's gains are not what Ziegler-Nichols gives for Table 1's models at 5 ms with 0-2 periods of delay (kp 229,
    78, 48)
  command: python3 -c 'from hexa_description import load_motors; from hexa_control.tuning import ziegler_nichols; m = load_motors().motors[0].model;
    print([ziegler_nichols(m, 0.005, d).gains.kp for d in (0, 1, 2)])'
- doc: docs/paper.md
  quote: The derivative acts on `theta_r_dot - theta_dot` with the reference's given rate (no kick
  test: tests/test_control_core.py::test_pid_no_derivative_kick_on_a_reference_step
  bound: a 0.1 rad reference step gives kp x 0.1 to 1e-12, inside the clamp
- doc: docs/paper.md
  quote: leaving a hold (at start, after a reference timeout) the target ramps to the fresh reference at `engage_speed`
    (0.5 rad/s)
  test: tests/test_control_core.py::test_leaving_a_hold_the_target_ramps_to_the_reference_at_the_engage_speed
  bound: target = held angle - engage_speed x t to 1e-12, at start and after a timeout
- doc: docs/paper.md
  quote: 20 ms for the settle time and the recheck delay, 0 V while stopped
  test: tests/test_position_loop.py::test_a_loop_stops_at_0_v_once_the_target_is_held_within_tolerance
  bound: stops 20 ms (+ one period) after entering the tolerance, 0 V from then on
- doc: docs/paper.md
  quote: a new loop resuming the integral the last one ended with (`resume_integral`
  test: tests/test_position_loop.py::test_a_new_loop_resumes_the_integral_or_starts_from_zero
  bound: a new loop starts from the last loop's integral (or 0 with resume_integral false)
- doc: docs/paper.md
  quote: from 0 the double loop's MSE is 2-3x higher
  command: python3 -c 'import dataclasses; from hexa_control.experiments.position_experiment import run_helix; from hexa_control.experiments.position_study
    import study_gains; from hexa_control.position_loop import LoopParams, encoder_defaults; from hexa_description import
    load_motors; M = load_motors(); g = study_gains([m.model for m in M.motors]); L = LoopParams(**encoder_defaults(M.encoder_resolution));
    print([run_helix("double_loop", g, dataclasses.replace(L, resume_integral=r)).table().mse for r in (True, False)])'
- doc: docs/paper.md
  quote: one turn of 40 mm radius, 30 mm descent, 8 s, using 20-39 deg of the arms' range
  command: hexa experiment position
- doc: docs/paper.md
  quote: 'the sim graph''s default helix: 25 mm radius, 15 mm per turn, 8 s per turn'
  command: sed -n 17,26p hexa_sim/graphs/sim_params.yaml
- doc: docs/paper.md
  quote: '**NRMSE** = RMSE / (max - min of the desired angle), our normalisation'
  test: tests/test_position_experiment.py::test_error_table_normalises_by_the_desired_range
  bound: a constant 0.5 deg error over a 1 rad desired range gives NRMSE 0.5 / degrees(1)
- doc: docs/paper.md
  quote: (5.0 kg in z, 2.0 kg in x and y, 0.006-0.010 kg m^2 in rotation)
  command: python3 -c 'from hexa_control.impedance import impedance_defaults; from hexa_kinematics import HexaKinematics;
    print(impedance_defaults(HexaKinematics()).mass)'
- doc: docs/paper.md
  quote: ours selects Cartesian offsets in an orthonormal frame before the full IK
  test: tests/test_impedance.py::test_task_frame_selects_along_a_tilted_normal
  bound: a tilted task frame's force axis moves the offset along that normal only
- doc: docs/paper.md
  quote: is kept in [zeta_min, zeta_max] (1.1, 1e4) by projecting K_d
  test: tests/test_impedance.py::test_projection_lands_on_the_zeta_bounds_and_keeps_b
  bound: projected zeta lands on the bounds with B_d unchanged (hypothesis)
- doc: docs/paper.md
  quote: 'or a violating request is refused (`zeta_policy: reject`)'
  test: tests/test_impedance.py::test_zeta_reject_policy_refuses_an_underdamped_request
  bound: an under-damped request raises under zeta_policy reject
- doc: docs/paper.md
  quote: eq. (31) as printed climbs the force. We descend
  test: tests/test_impedance.py::test_gradient_law_descends_the_force
  bound: peak force falls every one of 20 iterations, B_d and K_d below 1000, last < 0.9 x first
- doc: docs/paper.md
  quote: (a test shows it stalling far above the light touch)
  test: tests/test_impedance.py::test_printed_difference_error_stalls
  bound: 'eq. 28 as printed: last two forces within 1 %, > 1.2 x the descent law''s'
- doc: docs/paper.md
  quote: '`within` (the update at every contact sample, weighted dt / trial'
  test: tests/test_impedance.py::test_within_trial_learning_moves_during_the_trial_only
  bound: B_d, K_d change sample by sample; one trial's total step equals the mean law's
- doc: docs/paper.md
  quote: When it fails, beta is halved until it passes and the iteration's log says so
  test: tests/test_impedance.py::test_eq33_adapts_a_too_large_beta
  bound: 'beta_K 1e6: notes say ''eq. 33 failed'', the checked product < 2'
- doc: docs/paper.md
  quote: 'With the paper''s gains the products stay at 0.02-0.09: the check never fires on our touch'
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: eq. 33's largest products over 40 iterations 0.050 (B), 0.064 (K) +-10 %, < 2
- doc: docs/paper.md
  quote: B_d in [100, 1e5] N s/m, K_d in [0.1, 1e5] N/m
  command: grep -n _bounds hexa_control/hexa_control/ilc.py
- doc: docs/paper.md
  quote: the contact's own damping ratio is B_d / (2 sqrt(k_e M_d)), 0.32 at 100 N s/m
  command: python3 -c 'print(100 / (2 * (5000 * 5.0) ** 0.5))'
- doc: docs/paper.md
  quote: on a force exactly linear in B_d, K_d it scales both by 1 - step per iteration, which a test checks
  test: tests/test_impedance.py::test_normalised_law_is_the_gauss_newton_step
  bound: B_d and K_d ratios per iteration 0.5 (step 0.5) to rel 1e-6
- doc: docs/paper.md
  quote: the reference retracts 10 mm along the measured force and latches until `~/reset_collision`
  test: tests/test_impedance.py::test_collision_retracts_along_the_normal_and_latches
  bound: retraction (0, 0.006, 0.008) m for a (0, 30, 40) N force; latched until reset
- doc: docs/paper.md
  quote: contact at 0.5 N (three sigma of the F/T noise in z) and collision at 40 N
  command: grep -n -e contact_force -e collision_force hexa_control/hexa_control/safety.py
- doc: docs/paper.md
  quote: a speed limit and a workspace clip on every reference
  test: tests/test_impedance.py::test_workspace_clipping_never_commands_an_unreachable_pose
  bound: 'any request clipped to a reachable pose (hypothesis); test_speed_limit_clips_the_step: step = max_speed x dt'
- doc: docs/paper.md
  quote: 14 mm down in 2 s (minimum jerk), a 2 s dwell, back up in 2 s, 2 s at rest, a trial every 8 s
  command: python3 -c 'from hexa_control.experiments.contact_experiment import ContactConfig; print(ContactConfig().trial)'
- doc: docs/paper.md
  quote: a lift-off doubles K_d and multiplies B_d by sqrt 2 (the damping ratio of eq. 26 kept)
  test: tests/test_approach.py::test_stiffening_keeps_the_damping_ratio_within_the_bounds
  bound: 'stiffen x2: K_d of the force axis 1000 -> 2000, zeta unchanged, capped at the bound'
- doc: docs/paper.md
  quote: approach a learnt surface at a learnt speed, stop where the encoders are at the touch
  test: tests/test_approach.py::test_the_next_trial_slows_down_near_the_learnt_surface
  bound: the next trial's reference slows near the surface learnt in the first
- doc: docs/paper.md
  quote: The paper's runs (f_d = 0, `follow`) are unchanged.
  test: tests/test_approach.py::test_follow_mode_is_the_paper_x_d_untouched
  bound: approach follow leaves x_d untouched
- doc: docs/paper.md
  quote: the position loops follow x_c on that axis and hold their integrals while it acts
  test: tests/test_force_loop.py::test_the_integral_holds_while_an_effort_acts_and_no_effort_acts_while_holding
  bound: the PID's integral unchanged while an effort acts; no effort once the reference timed out
- doc: docs/paper.md
  quote: the force loop's integral gain (halved after a lift-off, doubled when the force settled off f_d)
  test: tests/test_force_loop.py::test_the_integral_gain_is_learnt_from_lift_offs_and_the_settled_error
  bound: next gain x0.5 after a lift-off, x2 settled 0.2 N off f_d, x1 within tolerance or without contact
- doc: docs/paper.md
  quote: The paper's path stays selectable (`force_path` `impedance`, the supervisor's default
  command: grep -n -A2 force_path docs/interfaces.md
- doc: docs/paper.md
  quote: COBS frames with a CRC-32C and sequence numbers, a version and schema-hash handshake
  test: tests/test_graph_hw.py::test_mismatched_firmware_is_refused_with_both_schemas
  bound: a board with another schema hash refused at configure, both schemas named, no joint state published
- doc: docs/paper.md
  quote: a 50 ms watchdog and a latching e-stop on the board
  test: tests/test_firmware_core.py::test_the_watchdog_trips_on_the_first_pass_after_50_ms_and_only_enable_clears_it
  bound: the firmware core's watchdog trips on the first pass after 50 ms without a host frame; only Enable clears it
- doc: docs/paper.md
  quote: and booted on an emulated Cortex-M3 in QEMU
  test: tests/test_firmware_qemu_boot.py::test_boots_cold_and_answers_the_handshake
  bound: the image boots in QEMU and answers the handshake
- doc: docs/paper.md
  quote: hw graph's PID gains are SIMC tuned for the link's delay (5 periods), not the paper's Table 2
  command: sed -n 1,15p hexa_hw_bridge/graphs/hw_params.yaml
- doc: docs/paper.md
  quote: the bridge e-stops the board after 3 stalls of its own (50 ms without a Command frame) within 10 s
  test: tests/test_supervision.py::test_repeated_stalls_of_the_bridge_estop_the_board_until_reset
  bound: two trips re-enabled, the third within 10 s e-stops the board, no Enable until ~/estop_reset
- doc: docs/paper.md
  quote: 'each PID has a following-error limit (0.3 rad for 50 ms: 0 V and the bridge''s e-stop)'
  test: tests/test_graph_following_error.py::test_a_stuck_arm_trips_its_pid_and_the_bridge_estops_the_board_until_reset
  bound: a stuck arm trips its PID TIME after its target left the reading by LIMIT, on the measurements it answered (a reference period before to a Feedback period after); the board e-stopped, latched until reset
- doc: docs/paper.md
  quote: follows whether the board applies its commands (`/motors_enabled`)
  test: tests/test_supervision.py::test_the_motors_are_reported_enabled_only_while_the_board_applies_the_commands
  bound: motors_enabled true only while the board is enabled with no watchdog trip, e-stop or conflict
- doc: docs/paper.md
  quote: the tare in software (the mean of the last 0.5 s; the sensor's own bias switched off)
  test: tests/test_ft_protocols.py::test_the_driver_reads_the_box_in_newtons_and_tares
  bound: the box's bias is off; after the driver's tare readings 0 within 1e-4 and the zero is the reading
- doc: docs/paper.md
  quote: a reading whose status word is non-zero not published
  test: tests/test_ft_protocols.py::test_an_overloaded_or_silent_sensor_publishes_nothing_and_is_reported
  bound: no reading published during an F_z overload (20 invalid counted) or a silence; reported at error
- doc: docs/paper.md
  quote: Ours is a web page served by a node of the graph, with the same SET ZERO POINT and the learning's buttons
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: 'in a browser: the tare''s removed offset is the reading before it, 0 within 0.05 N after; the iteration row is
    the published one'
- doc: docs/paper.md
  quote: Double-loop MSE 12-29x lower than settle-stop (the paper 3.8-6.7x)
  command: hexa experiment position
- doc: docs/paper.md
  quote: the double-loop NRMSE goal (<= 0.0073) is met on four motors, not on motors 3 and 4
  command: hexa experiment position
- doc: docs/paper.md
  quote: too small for the encoder; the always-on PID beats both
  test: tests/test_position_experiment.py::test_the_always_on_pid_is_best_and_near_the_encoder_floor
  bound: continuous MSE < double_loop's on every motor; RMS 1.31-1.53x the encoder floor +-5 %
- doc: docs/paper.md
  quote: a and c come out 3.5 % high, the plant's semi-implicit integration, not the fit's
  test: tests/test_position_experiment.py::test_the_position_command_identifies_tunes_and_tracks
  bound: unloaded fit of a, c per motor +2.6 ... +3.7 % within 0.5 points, within 5 %
- doc: docs/paper.md
  quote: The simulation set meets the paper's goal (first peak 15.8 N, final 0.369 N against its 1.4303 N)
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: first peak 15.78 N +-5 %, final 0.369 N +-10 %, <= 1.43 N
- doc: docs/paper.md
  quote: is not reproduced (18 N after 40 iterations against the paper's 1.63 N)
  command: hexa experiment ilc
- doc: docs/paper.md
  quote: Max |F| 2.31 N (F_z) against the paper's 1.785 N (F_x), max |T| 0.058 N m against 0.0512 N m
  command: hexa experiment slope
- doc: docs/performance.md
  quote: batch IK throughput, all workspace checks, 1 M poses | 2.7-5.0 M poses/s
  command: python bench/bench_kinematics.py
- doc: docs/performance.md
  quote: ANN-only accuracy, RMS over 20 k held-out poses | 0.039 mm, 0.015 deg
  test: tests/test_forward.py::test_ann_alone_meets_the_accuracy_goal
  bound: ANN-only RMS <= 0.1 mm and <= 0.05 deg over 3000 held-out poses (the goal, not the 0.039 mm figure)
- doc: docs/performance.md
  quote: FK after Newton, max error over 20 k poses | 2.5e-15 m / rad
  test: tests/test_forward.py::test_round_trip_to_1e_10
  bound: max |FK(IK(pose)) - pose| <= 1e-10 over 3000 held-out poses, serial and parallel kernels (the goal)
- doc: docs/performance.md
  quote: FK network training (`make train-fk`) | 8 min on 2 cores
  command: make train-fk
- doc: docs/performance.md
  quote: 'half of its cost is the 15 rod-pair segment distances (without them: ~4.3 M poses/s per run)'
  command: python bench/bench_kinematics.py
- doc: docs/performance.md
  quote: 'batch IK with all checks measured 3.9-4.3 M poses/s: 64-79x the same checks vectorised in numpy'
  command: python bench/bench_kinematics.py
- doc: docs/performance.md
  quote: default (backlash, friction, gravity, F/T noise; 15 solver iterations) | 9.2-10.5x (7.4x on 2026-12-16)
  command: python bench/bench_plant.py
- doc: docs/performance.md
  quote: takes 55 us of the 50 us budget, and the readout costs 6 getJointStates calls (16 us)
  command: python bench/bench_plant.py
- doc: docs/performance.md
  quote: 4.5x real time, 220 us a step (motor 39 us, physics 113 us, readout 68 us)
  command: python bench/bench_plant.py
- doc: docs/performance.md
  quote: an in-process ILC trial took 4.1 s there (two trials of `run_ilc`, 8.2 s)
  command: time python -c "from hexa_control.experiments.contact_experiment import run_ilc; from hexa_control.ilc import
    IlcParams; run_ilc(1.0, IlcParams(), 2, keep=())"
- doc: docs/performance.md
  quote: lockstep graph, composed | 1.00x (capped), 2.55x
  command: python bench/bench_lockstep.py
- doc: docs/performance.md
  quote: 'Until 2026-12-24 this bench measured the pacing, not the graph:'
  command: python bench/bench_lockstep.py
- doc: docs/performance.md
  quote: The runner computes the same numbers without DDS, so the experiments use it
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: joint states, applied voltages, x_c and x_r array-equal to the runner's at every stamp, processes and composed
- doc: docs/performance.md
  quote: continuous | 2.90 s | 18.2 s | 0.1188 / 0.1188 deg
  command: python bench/bench_position.py
- doc: docs/performance.md
  quote: The two columns of errors are equal (the same computation).
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: Table 3's mse, mae and nrmse array-equal through the lockstep graph and in-process (continuous, double_loop)
- doc: docs/performance.md
  quote: The whole `hexa experiment position` takes about 30 s in-process
  command: time hexa experiment position
- doc: docs/performance.md
  quote: one supervisor step (impedance, learning sample, safety, workspace check) | 163-170 us
  command: python bench/bench_contact.py
- doc: docs/performance.md
  quote: the runner reaches 3.5x real time, of which the plant alone allows 7-10x
  command: python bench/bench_contact.py
- doc: docs/performance.md
  quote: flat 50 000 N/m | 1 / 3 / 6 mm | 37 / 38 / 38
  command: time hexa experiment touch --force-path impedance --depth 0.003 --stiffness 50000
- doc: docs/performance.md
  quote: 19-25 s per obstacle (flat 1 000 to 200 000 N/m at 1, 3 and 6 mm, the damped 12 000 N/m), 31 s on the slope
  command: time hexa experiment touch --depth 0.003 --stiffness 50000
- doc: docs/performance.md
  quote: 'The paper''s path on the same machine: 21-22 s.'
  command: time hexa experiment touch --force-path impedance
- doc: docs/performance.md
  quote: '`hexa experiment ilc --graph hw --law gradient` (40 iterations) | 328 s'
  command: time hexa experiment ilc --graph hw --law gradient
- doc: docs/performance.md
  quote: 126 s over `udp`, `serial` and `board` alike
  command: time hexa experiment ilc --graph hw --law normalised --iterations 15 --ft udp
- doc: docs/performance.md
  quote: '`hexa experiment touch --graph hw --iterations 15`: about 4 min'
  command: time hexa experiment touch --graph hw --iterations 15
- doc: docs/performance.md
  quote: processes (`hexa launch hw`) | 0.90, 0.91 mm
  test: tests/test_graph_hw.py::test_the_helix_on_the_pybullet_robot_in_processes
  bound: helix RMS plate error over 12 s <= 1.35 mm (1.5x the measured 0.89-0.91 mm), board still enabled; composed not
    tested
- doc: docs/performance.md
  quote: 200 Hz | composed | 3.3-3.5 ms | 7.9-9.4 ms | 0 | 200 Hz | 71 % | 3.8 ms
  command: python bench/bench_graph.py && python bench/bench_graph.py --busy
- doc: docs/performance.md
  quote: is 305-314 % of one core in processes, where the machine has 200 %, and 156-188 % composed
  command: python bench/bench_graph.py
- doc: docs/performance.md
  quote: a PID node | 10.5-10.6 % of one core (527-532 us per 5 ms cycle) | 9.6-10.9 %
  command: python bench/bench_nodes.py
- doc: docs/performance.md
  quote: of the PID process's busy time, publishing the command is 40 %
  command: py-spy record --native --pid <a motor_<i>_pid process of the running sim graph>
- doc: docs/performance.md
  quote: the PID's own Python (validation, the loop, building the command) is about 5 %
  command: py-spy record --native --pid <a motor_<i>_pid process of the running sim graph>
- doc: docs/performance.md
  quote: '`msg_to_joints` 6 us; numpy on six values takes 22 us'
  command: python -m timeit -s "from sensor_msgs.msg import JointState; from hexa_msgs_py.convert import msg_to_joints;
    from hexa_msgs_py.names import JOINT_NAMES; m=JointState(name=list(JOINT_NAMES), position=[0.1]*6)" "msg_to_joints(m)"
- doc: docs/performance.md
  quote: a PID node (mean of six) | 7.0, 7.5, 7.9 % | 7.6, 8.5, 9.1 %
  command: python bench/bench_panel.py
- doc: docs/performance.md
  quote: the helix tracks 7-29 % worse (0.51-0.62 mm against 0.48 mm)
  command: python bench/bench_panel.py
- doc: docs/performance.md
  quote: Feedback/s achieved at the capacity (theoretical 258 / 2268) | 257-258 (100.0 %
  command: python bench/bench_bridge.py
- doc: docs/performance.md
  quote: the emulator queues each Feedback at its latch, as a board's timer and DMA do without waiting for its main loop
  test: tests/test_emulator.py::test_frames_queued_by_the_board_while_the_loop_slept_left_on_time
  bound: after a 12.5 ms stall of the emulator's loop the Feedback latched at 0 and 5 ms are already on the wire
- doc: docs/performance.md
  quote: such stalls within `host_stall_window` (10 s) now e-stop the board until `~/estop_reset`
  test: tests/test_supervision.py::test_repeated_stalls_of_the_bridge_estop_the_board_until_reset
  bound: on a simulated clock, the third stall within the window e-stops the board, latched until estop_reset
- doc: docs/performance.md
  quote: the board's motors then stop until the next frame re-enables them
  test: tests/test_supervision.py::test_the_keepalive_feeds_the_watchdog_without_commands_and_a_trip_is_reenabled
  bound: a 100 ms bridge stall trips the board (DISABLED); 0.1 s later it is ENABLED again by the bridge
- doc: docs/performance.md
  quote: 'The control loop''s round trip through the board at 115200 baud in the hw graph: 11-13 ms, p99 30-60 ms'
  command: python bench/bench_bridge.py
- doc: docs/performance.md
  quote: a Command in and a Feedback out (`hexa_fw_poll`) | 4337 instructions
  test: tests/test_firmware_qemu_boot.py::test_bench_budget_and_warm_reset
  bound: timer ISR, byte ISR, poll, 200 Hz period (with Status) each within 0.5x-1.25x of 63/22/4337/4935/5869; the period's
    work < 5 % of 5 ms at 72 MHz
- doc: docs/performance.md
  quote: flash 7.7 KiB of 127 KiB (6 %), RAM 3.0 KiB of 32 KiB (9 %)
  command: python bench/bench_firmware.py
- doc: docs/performance.md
  quote: 0.030-0.059 s per simulated second (2 runs)
  command: python bench/bench_firmware.py
- doc: docs/performance.md
  quote: 'helix 0.405 against 0.412 mm (`tests/test_graph_qemu.py`: 0.40-0.50 mm, 5 runs)'
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: median 3 s quarter of the helix error <= 1 mm; home RMS <= 1.5 mm; Feedback 195-205 Hz
- doc: docs/performance.md
  quote: 0.15 (the choice) | 9.1-46.8 | 0.32-0.64 | 0.15-0.20 | 7
  command: python bench/bench_calibration.py
- doc: docs/performance.md
  quote: At 0.20 N m and above the stopped arms hold, the normal PID's error falls to the double-loop's
  command: python bench/bench_calibration.py
- doc: docs/performance.md
  quote: our double-loop errors (0.15-0.20 deg) are half the paper's
  command: python bench/bench_calibration.py
- doc: docs/simulation.md
  quote: give bit-identical `/joint_states`, applied voltages, x_c and x_r over 12 s of the helix and of a touch
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: array equality, every stamp, processes and composed
- doc: docs/simulation.md
  quote: at home the smallest motion/force transmission index is 0.74 and the normalised J_x has condition number 3.0
  command: python -c "from hexa_kinematics import HexaKinematics; k=HexaKinematics(); r=k.singularity(k.geometry.home_pose);
    print(r.transmission_index.min(), r.condition_number)"
- doc: docs/simulation.md
  quote: Table 1 (a, b, c) in theta[rad]/V[V], Table 2 gains, gear 1/49, encoder 0.367 deg
  test: tests/test_description.py::test_motor_table_is_in_rad_per_volt
  bound: c/a x 12 V within 12 % of the rated 119 rpm per motor; encoder resolution == 0.367 deg; gear ratio == 1/49
- doc: docs/simulation.md
  quote: (0.011 kg m^2 at the output), K = Kt = Kb (0.83 N m/A)
  command: python -c "from hexa_description import load_motors; print(load_motors().dc_constants())"
- doc: docs/simulation.md
  quote: The friction torque was chosen so that the Table 3 ratio test (double-loop MSE at least 4x lower than settle-stop
  test: tests/test_position_experiment.py::test_double_loop_beats_the_normal_pid_by_4x_in_mse_on_every_motor
  bound: settle_stop MSE / double_loop MSE >= 4 on every motor, and within 25 % of 9.2-45x
- doc: docs/simulation.md
  quote: helix errors come out near the paper's (MAE 0.3-0.6 deg; the paper 0.8-1.0)
  command: python bench/bench_calibration.py
- doc: docs/simulation.md
  quote: the unpowered robot sinks, about 19 deg of arm angle in 5 s from home
  command: python -c "import numpy as np; from hexa_sim.plant import HexaPlant; p=HexaPlant(); a=p.arm_angle.copy(); p.step(np.zeros(6),
    5000); print(np.degrees(p.arm_angle - a))"
- doc: docs/simulation.md
  quote: The PID nodes therefore hold their first measured angle until the first reference arrives (`hold_at_start`)
  test: tests/test_control_core.py::test_hold_at_start_holds_the_first_measured_angle_until_a_reference
  bound: 'before any reference the controller drives back toward the first measured angle from either side (HOLDING); off:
    no command'
- doc: docs/simulation.md
  quote: a PID whose reference times out holds the angle measured then (`hold_on_timeout`)
  test: tests/test_control_core.py::test_a_timed_out_reference_holds_the_angle_measured_then
  bound: after input_timeout the loop holds the angle measured at the timeout and drives back to it both ways
- doc: docs/simulation.md
  quote: A malformed file raises `DescriptionError` naming the field
  test: tests/test_description.py::test_malformed_geometry_names_the_field
  bound: 8 malformed edits of geometry.yaml each raise DescriptionError matching the field's path
- doc: docs/simulation.md
  quote: regenerates the URDF; a test fails when it is stale
  test: tests/test_description.py::test_urdf_is_in_sync_with_the_geometry
  bound: the committed urdf/hexa.urdf equals generate_urdf(geometry, motors) exactly
- doc: docs/simulation.md
  quote: lists the six loop closures as `<hexa:loop_closure>` elements
  test: tests/test_description.py::test_urdf_joints_match_the_geometry
  bound: 6 loop_closure elements; their xyz equal the rod lengths and plate joints; joints match the geometry to 1e-9
- doc: docs/simulation.md
  quote: 'Initial state: IK of the home pose, each arm resting on the gravity side of its play (the rotor half the play
    behind)'
  test: tests/test_plant.py::test_reset_returns_to_home_exactly
  bound: plate at home within 1e-9, arm angles at IK of home within 1e-12, rotor = home - backlash/2 within 1e-12
- doc: docs/simulation.md
  quote: L = 0) with V clamped to 12 V; the gearbox friction is a velocity motor with target 0
  command: python -c "import numpy as np; from hexa_sim.plant import HexaPlant, PlantConfig; p=HexaPlant(PlantConfig(ft_noise_scale=0.0));
    q=HexaPlant(PlantConfig(ft_noise_scale=0.0)); p.step(np.full(6, 12.0), 100); q.step(np.full(6, 20.0), 100); print(np.array_equal(p.rotor_angle,
    q.rotor_angle))"
- doc: docs/simulation.md
  quote: the true plate rides about 1 mm below the encoders' FK in `report/helix_tracking.png`
  command: make demo
- doc: docs/simulation.md
  quote: '`motor_spread` draws each motor''s a and c with a relative spread (seeded)'
  test: tests/test_plant.py::test_motor_spread_changes_the_motors
  bound: at spread 0.1 the std of a / Table 1's a - 1 is in (0.02, 0.3)
- doc: docs/simulation.md
  quote: keeps the chains closed (largest error 0.49 mm, 500 ms on one motor
  test: tests/test_plant.py::test_bang_bang_voltages_keep_the_mechanism_closed
  bound: '+-12 V alternating every 1/5/50/500 ms for 10 s, one motor or all six: max closure error < closure_limit (0.5
    mm)'
- doc: docs/simulation.md
  quote: so moments are about the sensor frame
  test: tests/test_plant.py::test_ft_moments_are_about_the_sensor_frame
  bound: 'plate tilted 0.15 rad: forces = weight in the sensor frame within 2 %, moments = r x F within 3 %'
- doc: docs/simulation.md
  quote: at rest Fz = -m_tool g, pressing a surface makes Fz positive
  test: tests/test_plant.py::test_flat_obstacle_gives_the_documented_stiffness
  bound: 'pressing the flat obstacle 2 and 3 mm: F/T z == contact force - tool weight within 0.05 N'
- doc: docs/simulation.md
  quote: '`reset()` restarts the noise sequence; the motor spread has its own.'
  command: python -c "import numpy as np; from hexa_sim.plant import HexaPlant; p=HexaPlant(); p.step(np.zeros(6), 10);
    a=p.ft_reading(); p.reset(); p.step(np.zeros(6), 10); print(np.array_equal(a, p.ft_reading()))"
- doc: docs/simulation.md
  quote: A surface that cuts the tool at home is refused.
  test: tests/test_plant.py::test_surface_through_the_tool_is_refused
  bound: a flat surface at -0.320 m raises ValueError 'cuts the tool'
- doc: docs/simulation.md
  quote: force / penetration is the asked stiffness within 1.5 %
  test: tests/test_plant.py::test_flat_obstacle_gives_the_documented_stiffness
  bound: contact force / penetration within rtol 1.5 % of 2000 and 5000 N/m at 2 and 3 mm (20000 N/m not tested)
- doc: docs/simulation.md
  quote: over `closure_limit` (0.5 mm) the plant raises `MechanismBrokenError`
  test: tests/test_plant.py::test_broken_mechanism_raises
  bound: 'the plate moved 3 mm off its chains: the next step raises MechanismBrokenError; reset repairs it'
- doc: docs/simulation.md
  quote: gives the spherical joints' forces (about 1.3 N each at rest)
  command: python -c "import numpy as np; from hexa_sim.plant import HexaPlant; p=HexaPlant(); p.step(np.zeros(6)); print(np.linalg.norm(p.constraint_forces(),
    axis=1))"
- doc: docs/simulation.md
  quote: 'Same config and seed, same voltages: bit-identical encoders, speeds, F/T and poses (test).'
  test: tests/test_plant.py::test_same_seed_same_outputs_bit_for_bit
  bound: 'two runs of 400 random voltage steps, same config and seed: array_equal encoders, speeds, F/T, poses; another
    seed differs'
- doc: docs/simulation.md
  quote: Simulated `time` never goes back, not even on `reset()`.
  test: tests/test_plant.py::test_reset_returns_to_home_exactly
  bound: plant.time after reset() == plant.time before it
- doc: docs/simulation.md
  quote: ERP 0.2 gives 3.5x the closure error, 0.026 mm; 10 iterations 2.3x, 0.018 mm
  command: 'python -c "import numpy as np; from hexa_sim.plant import HexaPlant, PlantConfig; from hexa_sim.plant_experiments
    import track; from hexa_control.trajectory import Helix, HelixParams; from hexa_kinematics import HexaKinematics; k=HexaKinematics();
    p=HexaPlant(PlantConfig(ft_noise_scale=0.0, erp=0.2)); h=Helix(p.geometry.home_pose, HelixParams()); t=np.arange(0,
    h.duration, p.config.dt); r=k.inverse(h.sample(t)[0]); print(1e3*max(track(p, r, np.gradient(r, p.config.dt, axis=0),
    every=lambda i: p.closure_errors.max())), ''mm'')" ; python -c "import numpy as np; from hexa_sim.plant import HexaPlant,
    PlantConfig; from hexa_sim.plant_experiments import track; from hexa_control.trajectory import Helix, HelixParams; from
    hexa_kinematics import HexaKinematics; k=HexaKinematics(); p=HexaPlant(PlantConfig(ft_noise_scale=0.0, solver_iterations=10));
    h=Helix(p.geometry.home_pose, HelixParams()); t=np.arange(0, h.duration, p.config.dt); r=k.inverse(h.sample(t)[0]);
    print(1e3*max(track(p, r, np.gradient(r, p.config.dt, axis=0), every=lambda i: p.closure_errors.max())), ''mm'')"'
- doc: docs/simulation.md
  quote: collision and visual shapes are placed in the link frame, not at the centre of mass
  test: tests/test_plant.py::test_plate_centre_of_mass_offset_is_placed_once
  bound: with the plate's centre of mass off its origin the plate starts at home within 1e-9, closed (< 1e-9), < 0.05 mm
    after 50 steps
- doc: docs/simulation.md
  quote: 6 V step vs scipy's c/(s^2 + a s + b) of its Table 1 row | 0.34-0.35 % max deviation, each motor
  test: tests/test_plant.py::test_unloaded_motor_step_reproduces_table_1
  bound: max deviation of each rotor's 6 V step from scipy's eq. (24) response < 1 %
- doc: docs/simulation.md
  quote: closure error along the sim graph's helix (1 kHz, PD on the encoders) | max 0.0075 mm
  test: tests/test_plant.py::test_closure_and_fk_along_the_helix
  bound: closure error <= 0.05 mm throughout the helix
- doc: docs/simulation.md
  quote: plate pose vs the kinematics library's FK of the simulated arm angles, same run | 0.011 mm max
  test: tests/test_plant.py::test_closure_and_fk_along_the_helix
  bound: plate vs FK(arm angles) <= 0.1 mm and <= 1e-3 rad every 50 steps
- doc: docs/simulation.md
  quote: F/T at rest before tare | -0.4905 N = the tool's weight (0.050 kg)
  test: tests/test_plant.py::test_ft_reads_the_tool_weight_and_tares_to_zero
  bound: noise-free reading at rest == [0, 0, -weight, 0, 0, 0] within 0.2 % of the weight
- doc: docs/simulation.md
  quote: F/T after a tare (noise on, bias 0.8 N) | mean below 0.01 N
  test: tests/test_plant.py::test_ft_reads_the_tool_weight_and_tares_to_zero
  bound: after tare |mean| < 0.02, 0.02, 0.05 N and 1e-3 N m over 0.3 s
- doc: docs/simulation.md
  quote: F/T output noise after a tare | std 0.035, 0.036, 0.152 N
  test: tests/test_plant.py::test_ft_reads_the_tool_weight_and_tares_to_zero
  bound: std of each axis after the tare within 20 % of the data sheet's noise
- doc: docs/simulation.md
  quote: moves 16.7 encoder counts in 3 s after the stop (0.4 with gravity, backlash and friction off)
  test: tests/test_plant.py::test_stopped_motor_drifts_with_the_disturbances_on
  bound: stopped within 1.5 s; drift >= 3 counts with disturbances on; off < half of on
- doc: docs/simulation.md
  quote: with 0.2 N m of friction (just above the 0.19 N m static load) it is 4.4 counts, with 0.3 N m none; without backlash
    16.9
  command: 'python -c "from hexa_control.experiments.motor_experiments import settle_stop_drift; from hexa_sim.plant import
    PlantConfig; print([settle_stop_drift(PlantConfig(ft_noise_scale=0.0, **kw)).max_drift_counts for kw in ({''friction_torque'':
    0.2}, {''friction_torque'': 0.3}, {''backlash'': 0.0})])"'
- doc: docs/simulation.md
  quote: it applies 0 V to a motor whose last command is older than its `input_timeout`
  test: tests/test_graph_sim.py::test_killed_pid_gets_zero_volts_within_the_timeout
  bound: after SIGKILL of a PID, ticks driven <= (timeout + 20 ms) x 200 Hz, then 0 V kept 0.5 s
- doc: docs/simulation.md
  quote: paces itself to absolute deadlines and runs up to 25 ms of missed ticks at once after a stall
  test: tests/test_plant_node.py::test_real_time_factor_paces_simulated_time
  bound: /clock advances real_time_factor (0.5, 2.0) simulated s per wall s within 3 % over 3 s (the 25 ms catch-up is not
    asserted)
- doc: docs/simulation.md
  quote: Without a force axis the supervisor does not wait for the F/T reading (the motor_model backend has none)
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: 'the lockstep sim graph on motor_model (no F/T) tracks the helix: RMS <= 1 mm, stamps one period apart'
- doc: docs/simulation.md
  quote: is reported on `/diagnostics` (ERROR), naming the motors and nodes that did not answer; the plant keeps waiting
  test: tests/test_graph_lockstep.py::test_an_unanswered_tick_is_reported_and_the_plant_waits
  bound: 'a killed motor_4_pid: ERROR ''unanswered ... by motor_4'' within 10 s; no newer joint-state stamp over 1.5 s'
- doc: docs/simulation.md
  quote: started paused, the plant publishes no tick until it is set false
  test: tests/test_plant_node.py::test_a_paused_lockstep_plant_publishes_no_tick_until_resumed_and_a_wall_plant_refuses_paused
  bound: no joint state in 0.5 s while paused; after paused:=false tick 0 (stamp 0) arrives
- doc: docs/simulation.md
  quote: On the wall clock `paused` is refused.
  test: tests/test_plant_node.py::test_a_paused_lockstep_plant_publishes_no_tick_until_resumed_and_a_wall_plant_refuses_paused
  bound: 'paused=True refused at the start (ValueError) and live on clock:=wall, saying ''paused needs clock: lockstep'''
- doc: docs/simulation.md
  quote: resume once their bag recorder is subscribed to every topic it judges
  command: hexa experiment ilc --graph sim
- doc: docs/simulation.md
  quote: A trial missing a tick in the bag is an error naming each topic's count, not a figure from part of it.
  test: tests/test_touch_task.py::test_a_trial_missing_a_tick_in_the_bag_is_refused_naming_each_topics_count
  bound: 'a topic without its first tick: RuntimeError with 99 of the 100 ticks and its count; a complete trial judged on
    every tick'
- doc: docs/simulation.md
  quote: 'the touch in processes does so with both cores busy (two `while True: pass` processes), and the bag recorded meanwhile
    holds the same values'
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: 'contact case in processes beside two spinning processes: DDS values and the bag''s joint states and voltages array-equal
    to the runner''s'
- doc: docs/simulation.md
  quote: '`hexa experiment position --graph` and the demo''s learning run launch that same graph over DDS and get the same
    numbers'
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: encoders, x_d and Table 3 (mse, mae, nrmse) array-equal through the lockstep graph and in-process (continuous,
    double_loop)
- doc: docs/simulation.md
  quote: Table 3 and the iteration logs are equal value for value
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: 'two learning trials through the graph: the published iteration logs == run_ilc''s, value for value; hexa report
    rebuilds them'
- doc: docs/simulation.md
  quote: the PIDs extrapolate the reference, time it out, hold at start; the supervisor holds on stale inputs
  test: tests/test_supervisor_node.py::test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference
  bound: 'the supervisor node holds the last reference when its inputs go stale (PID parts: tests/test_control_core.py)'
- doc: docs/simulation.md
  quote: Scheduled learning trials and the tare run on the step stamps in lockstep
  test: tests/test_supervisor_runtime.py::test_trials_on_the_stamps_clock_start_at_their_stamps
  bound: trials at stamps 0.5, 2.5, 4.5 s within 5 ms on the stamps' clock (the tare_time is not asserted)
- doc: docs/testing.md
  quote: killing a PID process makes the plant apply 0 V to that motor within the command timeout plus 20 ms of its simulated
    time
  test: tests/test_graph_sim.py::test_killed_pid_gets_zero_volts_within_the_timeout
  bound: the ticks driven after the SIGKILL <= (timeout + 20 ms) x 200 Hz; 0 V kept 0.5 s
- doc: docs/testing.md
  quote: each graph test's report says how much CPU the hypervisor took while it ran
  command: make test && cat .ros_log/summary.txt
- doc: docs/testing.md
  quote: a failure on a host slower than `host_ms` (the reference loop) says so first
  test: tests/test_host_speed_report.py::test_a_host_slower_than_the_test_needs_is_named_as_the_reason
  bound: a wallclock test failing on a slower host reports 'HOST TOO SLOW to judge this wall-clock test' before its own
    failure
- doc: docs/testing.md
  quote: runs at 9.2-10.5x real time on the Intel Xeon kind of 2026-12-12, 4.5x on the AMD EPYC kind of 2026-12-21
  command: python bench/bench_plant.py
- doc: docs/testing.md
  quote: 813 s, 826 s and 825 s (a clean clone), 35 passed
  command: make test
- doc: docs/testing.md
  quote: the 40-trial fixture of `tests/test_contact_experiment.py` 231 s
  command: pytest -m 'not graph' -n 2 --dist loadscope --durations=10
- doc: docs/testing.md
  quote: IK closure <= 1e-12 m over 20 000 random poses and a hypothesis property
  test: tests/test_inverse.py::test_closure_on_thousands_of_poses
  bound: closure error <= 1e-12 m over 20 000 box poses (and test_closure_property)
- doc: docs/testing.md
  quote: and a hypothesis property; FK(IK(x)) = x to 1e-10
  test: tests/test_forward.py::test_round_trip_to_1e_10
  bound: '|FK(theta) - pose| <= 1e-10 over 3000 held-out poses, serial and parallel kernels'
- doc: docs/testing.md
  quote: each workspace condition's boundary found by bisection agrees with an independent formula
  test: tests/test_workspace.py::test_boundary_is_where_the_condition_says
  bound: independent value at the bisected boundary equals the limit within 1e-5 (2e-6 eq11, 1e-6 rods); inside passes,
    outside fails naming it
- doc: docs/testing.md
  quote: the Jacobian against finite differences of IK
  test: tests/test_singularity.py::test_jacobian_matches_finite_differences_of_ik
  bound: J_x twist == J_theta theta_dot from central differences, rtol 1e-6
- doc: docs/testing.md
  quote: the ANN's accuracy on held-out poses
  test: tests/test_forward.py::test_ann_alone_meets_the_accuracy_goal
  bound: 'ANN alone: RMS <= 0.1 mm and <= 0.05 deg on 3000 held-out poses'
- doc: docs/testing.md
  quote: a malformed YAML names its field
  test: tests/test_description.py::test_malformed_geometry_names_the_field
  bound: each malformed geometry.yaml raises DescriptionError naming the field
- doc: docs/testing.md
  quote: a malformed YAML names its field; the URDF is in sync
  test: tests/test_description.py::test_urdf_is_in_sync_with_the_geometry
  bound: the committed URDF equals generate_urdf(geometry, motors)
- doc: docs/testing.md
  quote: The motor model against scipy's step response of eq. (24)
  test: tests/test_control_core.py::test_motor_model_matches_eq_24_step_response
  bound: MotorBank trajectory equals scipy's step response, rtol 1e-6
- doc: docs/testing.md
  quote: a 0.1 rad step inside the clamp gives kp * 0.1 exactly
  test: tests/test_control_core.py::test_pid_no_derivative_kick_on_a_reference_step
  bound: u == 14.5 x 0.1 to 1e-12, inside the clamp
- doc: docs/testing.md
  quote: PID clamp, anti-windup, bumpless gain change
  test: tests/test_control_core.py::test_pid_output_clamp_and_anti_windup
  bound: 'saturated u == limit with no integration; unsaturated integral stops at its clamp (bumpless: test_pid_gain_change_is_bumpless)'
- doc: docs/testing.md
  quote: the measured velocity's low-pass against its exact discretisation at two cut-offs
  test: tests/test_control_core.py::test_the_measured_velocity_low_pass_has_the_derivative_cutoff
  bound: filtered rate equals v (1 - (1 - dt/(dt + tau))^n) at 5 and 50 Hz
- doc: docs/testing.md
  quote: hold at start and the reference timeout's hold
  test: tests/test_control_core.py::test_hold_at_start_holds_the_first_measured_angle_until_a_reference
  bound: 'before a reference the loop drives back to its first angle (timeout: test_a_timed_out_reference_holds_the_angle_measured_then)'
- doc: docs/testing.md
  quote: the trajectories, a run's move home and its continuity
  test: tests/test_control_core.py::test_a_run_goes_home_first_then_plays_its_path_from_rest
  bound: a run from another pose moves home in one segment, continuous and at rest at the junction
- doc: docs/testing.md
  quote: one outside is refused with an ERROR naming where, nothing published and its runs refused
  test: tests/test_trajectory_node.py::test_a_path_that_leaves_the_workspace_is_refused_and_nothing_is_published
  bound: no x_d; ERROR 'trajectory leaves the workspace at t = '; run_touch refused
- doc: docs/testing.md
  quote: the commands are the public drivers' bytes (`12 34 00 42 00 00 00 ff` for bias on)
  test: tests/test_ft_protocols.py::test_commands_are_the_public_drivers_bytes
  bound: command(BIAS, BIAS_ON) == 12340042000000ff, and the filter, rate, start bytes
- doc: docs/testing.md
  quote: a record is 36 big-endian bytes
  test: tests/test_ft_protocols.py::test_a_record_is_36_big_endian_bytes
  bound: unpack/pack round trip of a 36-byte record; 0, 35, 37, 64 bytes refused
- doc: docs/testing.md
  quote: the DAQ's config frame is the `optoforce` package's test vector and its capture's sums check
  test: tests/test_ft_protocols.py::test_the_daq_frames_are_the_optoforce_packages_bytes
  bound: config frame == [170, 0, 50, 3, 10, 4, 0, 0, 237]; the capture's checksum 0x0551
- doc: docs/testing.md
  quote: the decoders drop garbage, cut and corrupted frames byte by byte
  test: tests/test_ft_protocols.py::test_the_daq_decoder_drops_what_is_no_frame
  bound: fed byte by byte, only the intact frames 0, 1, 4 come out; dropped bytes counted exactly
- doc: docs/testing.md
  quote: find any frame after any garbage (hypothesis)
  test: tests/test_ft_protocols.py::test_a_daq_frame_after_any_garbage_is_found
  bound: after any garbage and any cut, the second frame is found (200 examples)
- doc: docs/testing.md
  quote: sequence numbers count lost, late, repeated and jumping records
  test: tests/test_ft_protocols.py::test_sequence_numbers_count_lost_late_and_repeated_records
  bound: (lost, out_of_order, duplicated, accepted) == (0, 3, 1, 5) on the sequence; jumps and wrap counted
- doc: docs/testing.md
  quote: a 5 % faulty network counted with nothing published twice or out of order
  test: tests/test_ft_protocols.py::test_the_driver_counts_a_faulty_network_and_publishes_each_reading_once_in_order
  bound: published sequences strictly increasing; lost 3-8 % of sent; counts add up to what the box sent
- doc: docs/testing.md
  quote: an overload or a silence published as nothing and reported
  test: tests/test_ft_protocols.py::test_an_overloaded_or_silent_sensor_publishes_nothing_and_is_reported
  bound: no reading during the overload or silence; diagnostics error 'overload Fz' / 'stale'
- doc: docs/testing.md
  quote: reported; arbitrary bytes never raise
  test: tests/test_ft_protocols.py::test_the_driver_takes_any_bytes
  bound: 300 hypothesis examples of datagrams and serial bytes raise nothing
- doc: docs/testing.md
  quote: the node against the emulated box on a real socket, with its calibration over real HTTP
  test: tests/test_ft_driver_node.py::test_the_driver_reads_the_box_in_its_calibrated_scale_and_tares
  bound: 450-510 readings a second over UDP; values in the scale read over HTTP to 1e-6; after the tare 0 to 1e-6
- doc: docs/testing.md
  quote: a frozen encoder, a reversed motor and a stuck arm each trip it, an unstable loop on its first swing
  test: tests/test_following_error.py::test_a_frozen_encoder_or_a_stuck_arm_trips_once_the_target_left_its_reading_by_the_limit
  bound: trip at exactly TIME after the target left the reading by LIMIT (2.79 s); reversed 0.2-0.4 s, unstable at first
    swing + TIME in sibling tests
- doc: docs/testing.md
  quote: the helix, the engagement and the in-process experiments (the position helix in each mode, the slope, the learning)
    do not
  test: tests/test_following_error.py::test_the_in_process_experiments_do_not_trip
  bound: zero trips on every motor over the helix in each mode, the slope and the first learning trials
- doc: docs/testing.md
  quote: unpowered nothing is judged and the integral is frozen
  test: tests/test_following_error.py::test_a_power_loss_freezes_the_integral_and_the_loop_resumes_from_it
  bound: 0 V and an unchanged integral while unpowered; resumed from it within 0.01
- doc: docs/testing.md
  quote: the PID node calls its e-stop once per trip
  test: tests/test_following_error.py::test_the_pid_node_calls_the_estop_once_per_trip_and_its_services_release_it
  bound: calls == [1] after a trip with 4 measurements; [1, 1] after reset_fault and a second trip
- doc: docs/testing.md
  quote: the supervisor holds nothing before its first x_r, the last x_r after
  test: tests/test_supervisor_node.py::test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference
  bound: no x_r while stale before the first; >= 6 held x_r equal to the last after
- doc: docs/testing.md
  quote: '`tests/test_interface_reference.py` regenerates `docs/interfaces.md` from the nodes and fails when it differs'
  test: tests/test_interface_reference.py::test_the_interface_reference_is_up_to_date
  bound: python -m hexa_cli.reference --check docs/interfaces.md exits 0
- doc: docs/testing.md
  quote: options among the arguments, the launch-file form
  test: tests/test_cli_verbs.py::test_launch_takes_options_anywhere_and_ros2s_launch_file_form
  bound: hexa launch takes options anywhere and ros2's launch-file form
- doc: docs/testing.md
  quote: '`hexa run` with `--ros-args` in `tests/test_launch.py`'
  test: tests/test_launch.py::test_hexa_run_starts_one_node_with_its_ros_args
  bound: the node runs under the given name and parameters; Ctrl-C ends it with 0
- doc: docs/testing.md
  quote: '`tests/test_bag.py` records, plays (and loops) bags'
  test: tests/test_bag.py::test_play_loop_starts_again_until_stopped
  bound: 'a looped play starts again until stopped (record: test_record_keeps_every_message_byte_identical)'
- doc: docs/testing.md
  quote: rebuilds a contact run's iteration logs with `hexa report BAG`, value for value
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: bag_iterations.csv rows equal the logs the supervisor published, field for field
- doc: docs/testing.md
  quote: 'drives the bridge at 1 Mbaud with `autostart: false` through configure, activate, deactivate and cleanup with
    `hexa lifecycle`'
  test: tests/test_graph_hw.py::test_the_bridge_lifecycle_by_hand_at_one_megabaud
  bound: each transition read back with hexa lifecycle get; states flow after activate and stop after cleanup
- doc: docs/testing.md
  quote: the closed-form IK agrees with it to 1e-12 rad on 100 poses
  test: tests/test_inverse.py::test_the_closed_form_agrees_with_root_finding
  bound: IK equals Brent's root of eq. (3) on 100 reachable poses, atol 1e-12
- doc: docs/testing.md
  quote: the workspace test's boundary values use its arm angles, not the project's IK
  test: tests/test_workspace.py::test_boundary_is_where_the_condition_says
  bound: boundary values computed from reference_inverse's angles, within 1e-5 of the limit
- doc: docs/testing.md
  quote: The emulated board's encoders follow eq. (24) integrated by scipy's `solve_ivp` within one count
  test: tests/test_board.py::test_the_encoders_follow_eq_24_integrated_independently
  bound: every Feedback's counts within 1 count of solve_ivp's eq. (24) over 0.5 s at 3 V
- doc: docs/testing.md
  quote: the F/T moments about the sensor frame (a tilted plate's tool weight gives r x F)
  test: tests/test_plant.py::test_ft_moments_are_about_the_sensor_frame
  bound: moments == r x F within 3 %, forces within 2 % of the weight
- doc: docs/testing.md
  quote: a slope's contact force inside the friction cone about its normal
  test: tests/test_plant.py::test_slope_pushes_along_its_normal
  bound: tangential force <= 0.1 x normal x 1.01 on a 0.3 rad slope, two directions
- doc: docs/testing.md
  quote: bit-for-bit determinism, motor spread, exact reset, refused bad voltages and configurations
  test: tests/test_plant.py::test_same_seed_same_outputs_bit_for_bit
  bound: the same seed gives array-equal outputs over 400 steps, another seed not
- doc: docs/testing.md
  quote: '`MechanismBrokenError` when a stiff obstacle tears the chains apart'
  test: tests/test_plant.py::test_broken_mechanism_raises
  bound: a plate torn 3 mm off its chains raises MechanismBrokenError 'loop closure error'; reset repairs it
- doc: docs/testing.md
  quote: /clock advances `real_time_factor` (0.5, 2.0) simulated seconds per wall second within 3 %
  test: tests/test_plant_node.py::test_real_time_factor_paces_simulated_time
  bound: simulated / wall seconds over >= 2.5 s == factor, rel 0.03
- doc: docs/testing.md
  quote: NaN and inf commands alternating with valid ones leave the applied voltage at the last valid one in every report
  test: tests/test_plant_node.py::test_a_non_finite_command_is_dropped_and_changes_nothing
  bound: applied voltage == 1.5 V in >= 200 reports; drops 0.9-1x of the bad commands, reason 'finite'
- doc: docs/testing.md
  quote: renamed, the PyBullet plant offers its applied voltage, ground truth, tare and reset under its own name and nothing
    under /hexa_plant
  test: tests/test_plant_node.py::test_a_renamed_plant_offers_its_own_topics_and_services_under_its_name
  bound: /plant_b/... topics and services of the right types; nothing under /hexa_plant/
- doc: docs/testing.md
  quote: a stopped settle_stop motor left sliding
  test: tests/test_position_loop.py::test_settle_stop_leaves_a_slide_uncorrected_until_the_next_target
  bound: a slide of 5 tolerances stays at 0 V with no correction until a new target
- doc: docs/testing.md
  quote: the double loop doing nothing within its delay and correcting after it
  test: tests/test_position_loop.py::test_double_loop_corrects_a_slide_after_the_delay_with_a_second_loop
  bound: 0 V within the recheck delay; after it loop 2 drives back, corrections == 1
- doc: docs/testing.md
  quote: the fit against scipy's lsim of eq. (24) through the encoder (within 1 %), with and without friction
  test: tests/test_sysid.py::test_fit_recovers_eq_24_from_an_independent_simulation_through_the_encoder
  bound: a, c within 1 % with 0 and 0.45 V of friction; fit > 99 %
- doc: docs/testing.md
  quote: the friction term's necessity, the plant's
  test: tests/test_sysid.py::test_without_its_friction_term_the_paper_model_is_biased
  bound: without the friction term a is > 5 % off, with it < 5 %
- doc: docs/testing.md
  quote: the plant's unloaded motors with a seeded 10 % spread (within 5 % of the plant's truth)
  test: tests/test_sysid.py::test_unloaded_plant_motors_within_5_percent_of_the_plants_truth
  bound: a and c within 5 % of the spread plant's motors; some motor > 5 % from Table 1
- doc: docs/testing.md
  quote: the assembled robot's inertia and spring
  test: tests/test_sysid.py::test_on_the_assembled_robot_the_arm_adds_inertia_and_the_held_arms_a_spring
  bound: assembled c < 0.8 x unloaded c, a/c within 15 %, b > 10
- doc: docs/testing.md
  quote: Ku as the sampled loop's stability limit (closed-loop poles by numpy, not python-control)
  test: tests/test_sysid.py::test_ziegler_nichols_ultimate_gain_is_the_stability_limit
  bound: largest pole < 1 at 0.97 Ku, > 1 at 1.03 Ku for 0-2 periods of delay
- doc: docs/testing.md
  quote: and SIMC's margin; the step responses' ranking
  test: tests/test_sysid.py::test_step_responses_rank_the_rules_as_their_designs_promise
  bound: overshoot ZN > 40 % > SIMC > Table 2; steady-state error < one count each
- doc: docs/testing.md
  quote: continuous best and within 2x the encoder floor
  test: tests/test_position_experiment.py::test_the_always_on_pid_is_best_and_near_the_encoder_floor
  bound: continuous MSE < double_loop's; RMS / encoder floor within 5 % of 1.31-1.53
- doc: docs/testing.md
  quote: late samples and a known input delay
  test: tests/test_sysid.py::test_a_sweep_with_late_samples_is_fitted_with_the_holds_it_had
  bound: 'every 20th sample 2 ms late: a, c within 1 % (delay: test_a_known_input_delay_is_modelled)'
- doc: docs/testing.md
  quote: writing Table 1's fits within 5 % of the plant's truth and the Table 3 it prints
  test: tests/test_position_experiment.py::test_the_position_command_identifies_tunes_and_tracks
  bound: table1 CSV a, c within 5 % (and +2.6..+3.7 % within 0.5 points); printed MAE equals the table3 CSV
- doc: docs/testing.md
  quote: on a bag written from a simulated sweep
  test: tests/test_cli_position.py::test_sysid_from_a_bag_finds_the_motor_and_writes_a_motors_file
  bound: hexa sysid --bag finds the motor from the bag and writes a motors file
- doc: docs/testing.md
  quote: a request that one parameter binding refuses changes no other
  test: tests/test_params.py::test_a_refused_request_changes_no_binding
  bound: an atomic set refused by one binding leaves kp and mode unchanged, no callbacks
- doc: docs/testing.md
  quote: the admittance settles at f/K_d without overshoot and moves the plate away from a pressing force
  test: tests/test_impedance.py::test_pressing_moves_the_plate_away_and_settles_at_f_over_k
  bound: offset settles at 5 N / 1000 N/m to 1e-3, never above it, monotone
- doc: docs/testing.md
  quote: stops the offset at `max_offset` along the force's direction
  test: tests/test_impedance.py::test_the_translational_offset_stops_at_max_offset
  bound: '|offset| == 0.03 m along (0.6, 0, 0.8) to 1e-12'
- doc: docs/testing.md
  quote: tracks f_d with K_d = 0 against a spring
  test: tests/test_impedance.py::test_force_desired_is_tracked_with_zero_stiffness
  bound: with K_d = 0 the force against a spring settles at f_d
- doc: docs/testing.md
  quote: zeta projection lands on the bounds (hypothesis) and `reject` refuses
  test: tests/test_impedance.py::test_projection_lands_on_the_zeta_bounds_and_keeps_b
  bound: 'projected zeta on the bounds, B_d kept (reject: test_zeta_reject_policy_refuses_an_underdamped_request)'
- doc: docs/testing.md
  quote: the apparent inertia against a finite-difference recomputation
  test: tests/test_impedance.py::test_apparent_inertia_is_the_plate_and_the_reflected_arms
  bound: M_z equals the hand recomputation from hexa_description, rel 1e-4; M_x within 5 % of M_y
- doc: docs/testing.md
  quote: on a 1-D contact model the descent law lowers the force every iteration
  test: tests/test_impedance.py::test_gradient_law_descends_the_force
  bound: peak force strictly falling over 20 iterations
- doc: docs/testing.md
  quote: eq. 28 as printed stalls, eq. 33 halves a too-large beta
  test: tests/test_impedance.py::test_printed_difference_error_stalls
  bound: 'last two forces within 1 %, > 1.2 x the descent''s (eq. 33: test_eq33_adapts_a_too_large_beta)'
- doc: docs/testing.md
  quote: the normalised law is the Gauss-Newton step (on a force exactly linear in B_d, K_d
  test: tests/test_impedance.py::test_normalised_law_is_the_gauss_newton_step
  bound: B_d, K_d ratio 0.5 per iteration at step 0.5, rel 1e-6
- doc: docs/testing.md
  quote: collision latch and retraction direction, speed limit, workspace clipping never unreachable (hypothesis)
  test: tests/test_impedance.py::test_collision_retracts_along_the_normal_and_latches
  bound: 'retraction 10 mm along the force, latched until reset (speed and workspace: the next two tests)'
- doc: docs/testing.md
  quote: NaN refused with the state unchanged, the F/T rotated into {O}
  test: tests/test_impedance.py::test_shaper_refuses_nan_and_keeps_its_state
  bound: 'NaN raises, last reference unchanged (rotation: test_supervisor_rotates_the_wrench_into_the_base_frame)'
- doc: docs/testing.md
  quote: the paper's law from the simulation set (first peak 10-20 N, final <= 1.43 N after 40 iterations
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: first peak 15.78 N +-5 % and in 10-20 N; final 0.369 N +-10 %, <= 1.43 N; B_d, K_d falling every iteration; eq.
    33 < 2
- doc: docs/testing.md
  quote: the normalised law <= 0.5 N within 15 iterations where the paper's law is still above 2 N
  test: tests/test_contact_experiment.py::test_normalised_law_touches_lightly_within_15_iterations
  bound: first final <= 0.5 N at iteration 5; the paper's law then 9.11 N +-10 %
- doc: docs/testing.md
  quote: an obstacle four times stiffer and 2 mm lower
  test: tests/test_contact_slope_obstacle.py::test_learning_on_an_obstacle_it_is_not_told_of
  bound: '20000 N/m 2 mm lower: first peak 17.10 N +-10 %, first <= 0.5 N at iteration 5'
- doc: docs/testing.md
  quote: the slope in contact >= 80 % of the slide with forces <= 3.5 N and x, y within 1 mm
  test: tests/test_contact_slope_obstacle.py::test_slope_is_followed_in_light_contact
  bound: contact 0.880 +-3 %, max |F| 2.52 N and |T| 0.0542 N m +-10 %, RMS x 0.49, y 0.21 mm +-10 %
- doc: docs/testing.md
  quote: (and the same figures as `hexa experiment slope` prints them, with its plot)
  test: tests/test_contact_slope_obstacle.py::test_the_slope_command_prints_and_plots_the_run
  bound: printed |F|, |T|, contact, RMS equal the in-process figures' bounds; slope.png written
- doc: docs/testing.md
  quote: writes the library's iteration logs, to the last digit, for both laws and both initial sets
  test: tests/test_contact_slope_obstacle.py::test_the_ilc_command_reports_the_libraries_learning
  bound: rows for both laws and both sets; the gradient law from 1 equals run_ilc's to rel 1e-9
- doc: docs/testing.md
  quote: the records through the launched graph equal the in-process ones
  test: tests/test_touch_task.py::test_the_touch_through_the_graph_is_the_in_process_touch
  bound: the records of 2 iterations through the lockstep graph equal run_touch's, every field
- doc: docs/testing.md
  quote: the lockstep graph against the in-process runner, bit for bit, in processes and composed, on the helix and on a
    touch
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: array equality of joint states, voltages, x_c, x_r at every stamp, processes and composed
- doc: docs/testing.md
  quote: two learning trials of the contact experiment through the launched graph give the in-process iteration logs, value
    for value
  test: tests/test_graph_lockstep.py::test_learning_trials_through_the_lockstep_graph_equal_in_process
  bound: published iteration logs == run_ilc's, every value as a string
- doc: docs/testing.md
  quote: the touch in processes runs with both cores busy and is recorded to a bag, which holds the in-process values too
  test: tests/test_graph_lockstep.py::test_lockstep_graph_equals_the_in_process_runner
  bound: with two busy loops, the bag's joint states and voltages equal the in-process trace
- doc: docs/testing.md
  quote: a killed PID's motor named on /diagnostics while the plant waits
  test: tests/test_graph_lockstep.py::test_an_unanswered_tick_is_reported_and_the_plant_waits
  bound: plant ERROR 'unanswered' naming 'by motor_4'; no newer joint state for 1.5 s
- doc: docs/testing.md
  quote: gives the in-process encoder angles at every stamp and so the same Table 3
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: encoders and x_d array-equal at every stamp; MSE, MAE, NRMSE array-equal
- doc: docs/testing.md
  quote: the control core and the nodes, each imported alone, load neither the simulator nor matplotlib (nor rclpy, for
    the core)
  test: tests/test_imports.py::test_import_rules
  bound: 'each core/node module in a fresh interpreter loads no hexa_sim, pybullet, matplotlib, hexa_cli (core: no rclpy)'
- doc: docs/testing.md
  quote: the simulator loads nothing of hexa_control
  test: tests/test_imports.py::test_import_rules
  bound: hexa_sim.plant, plant_experiments, plant_node load no hexa_control module
- doc: docs/testing.md
  quote: FeedbackFt's counts within half an LSB or clamped
  test: tests/test_protocol.py::test_an_ft_reading_crosses_within_half_a_count_or_clamped
  bound: decoded reading within 0.5 LSB inside the range, the range's end beyond it
- doc: docs/testing.md
  quote: the board's handshake, commands, watchdog, e-stop latch, corrupt frames, reboot
  test: tests/test_board.py::test_watchdog_turns_the_motors_off_and_latches_until_enable
  bound: 'watchdog turns the motors off and latches until Enable (siblings: handshake, e-stop, corrupt frames, reboot)'
- doc: docs/testing.md
  quote: its encoder latches on the control grid whatever its call times
  test: tests/test_board.py::test_encoders_are_latched_on_the_control_grid_whatever_the_calls
  bound: Feedback latch times on the 5 ms grid whatever the call times
- doc: docs/testing.md
  quote: the board on the PyBullet robot sending its F/T reading every second Feedback and answering the tare
  test: tests/test_board.py::test_the_robot_in_the_loop_reports_its_ft_sensor_and_tares_it
  bound: FeedbackFt on half the Feedbacks, 10 ms apart; the FtTareAck offset within 0.1 N of the untared F_z, tared mean
    < 0.1 N
- doc: docs/testing.md
  quote: and with the sensor's cable off neither
  test: tests/test_board.py::test_the_ft_cable_off_stops_the_readings_and_the_tare_answers
  bound: 'cable off: no FeedbackFt and the tare not confirmed'
- doc: docs/testing.md
  quote: the board clock within [the least delay, the receive time] with 95 % of its steps the board's period to the microsecond
  test: tests/test_board_clock.py::test_stamps_follow_the_board_not_the_delays
  bound: every stamp in [board + least delay, receive]; >= 95 % of steps the period within 1 us (hypothesis)
- doc: docs/testing.md
  quote: following a 50 ppm drift that a zero allowance does not
  test: tests/test_board_clock.py::test_a_drifting_board_clock_is_followed
  bound: with the allowance stamps within 1 ms over an hour; without it > 0.1 s off
- doc: docs/testing.md
  quote: frames queued at their latch while the loop slept
  test: tests/test_emulator.py::test_frames_queued_by_the_board_while_the_loop_slept_left_on_time
  bound: frames queued while the emulator's loop slept leave at their latch times
- doc: docs/testing.md
  quote: and the injected bit-error rate
  test: tests/test_emulator.py::test_bit_errors_at_the_rate_asked
  bound: flipped bits == 1e-3 x bits within 5 %
- doc: docs/testing.md
  quote: one Command per joint state, the batch window for a missing PID and its motor's 0 V
  test: tests/test_supervision.py::test_a_missing_pid_delays_the_frame_by_the_batch_window_and_its_motor_goes_to_zero
  bound: a missing PID delays the frame by the batch window and its motor gets 0 V
- doc: docs/testing.md
  quote: the keepalive, a watchdog trip re-enabled
  test: tests/test_supervision.py::test_the_keepalive_feeds_the_watchdog_without_commands_and_a_trip_is_reenabled
  bound: no watchdog trip on keepalives alone; a trip is re-enabled
- doc: docs/testing.md
  quote: a silent board and a silent (or absent) F/T sensor reported with nothing invented
  test: tests/test_supervision.py::test_silence_is_reported_and_nothing_is_invented
  bound: silence reported at error, no state published in its place
- doc: docs/testing.md
  quote: a lost port reopened with a doubling backoff
  test: tests/test_supervision.py::test_a_lost_port_is_reopened_with_backoff_and_the_board_enabled
  bound: reopen gaps each >= 1.9x the previous; one reconnect, board enabled
- doc: docs/testing.md
  quote: the fuzz runs against both decoders, the host's and the firmware's
  test: tests/test_protocol.py::test_fuzz_corpus_of_100000_frames
  bound: 'host and firmware decoders: no corrupt frame accepted, every intact one recovered, > 19 000 corrupted'
- doc: docs/testing.md
  quote: the C core against the host's codec byte for byte, any stream decoded as the host decodes it
  test: tests/test_firmware_core.py::test_every_frame_is_the_hosts_byte_for_byte
  bound: 'every frame the C core encodes equals the host''s bytes (streams: test_any_stream_is_decoded_as_the_host_decodes_it)'
- doc: docs/testing.md
  quote: the watchdog on a simulated clock across the wrap
  test: tests/test_firmware_core.py::test_the_watchdog_trips_on_the_first_pass_after_50_ms_and_only_enable_clears_it
  bound: trips on the first pass after 50 ms, across the clock's wrap; only Enable clears it
- doc: docs/testing.md
  quote: encoder edge sequences with illegal transitions
  test: tests/test_firmware_core.py::test_edges_count_forward_backward_and_illegal_transitions_are_errors
  bound: edges count forward/backward; illegal transitions counted as errors
- doc: docs/testing.md
  quote: the ARM images' configuration equal to the emulator's
  test: tests/test_firmware_core.py::test_the_images_are_built_with_the_numbers_the_emulator_runs
  bound: the images' build numbers equal the emulator's configuration
- doc: docs/testing.md
  quote: the same tests and the fuzz corpus again under ASan and UBSan
  test: tests/test_firmware_sanitizers.py::test_the_core_under_address_and_undefined_behaviour_sanitizers
  bound: the core's tests and fuzz corpus pass under ASan and UBSan
- doc: docs/testing.md
  quote: (the handshake, the rate, a motor turning at eq. 24's speed
  test: tests/test_firmware_qemu_boot.py::test_a_command_drives_motor_3
  bound: in QEMU 6 V on motor 3 turns it at c/a x 6 V within 2 %, the others stand still
- doc: docs/testing.md
  quote: the instruction budget within 1.25x, a warm reset
  test: tests/test_firmware_qemu_boot.py::test_bench_budget_and_warm_reset
  bound: instruction counts within 0.5-1.25x of the measured; a warm reset keeps the encoders
- doc: docs/testing.md
  quote: a warm reset); the real hw graph on QEMU
  test: tests/test_graph_qemu.py::test_the_hw_graph_drives_the_firmware_on_an_emulated_cortex_m3
  bound: the hw graph drives the firmware image booted in QEMU
- doc: docs/testing.md
  quote: the Foxglove layout is checked against what the node serves
  test: tests/test_foxglove_layout.py::test_the_layout_plots_bridged_topics_and_loads_the_served_urdf
  bound: plotted topics are the bridged channels; the URDF layer's url is the node's asset
- doc: docs/testing.md
  quote: at rest the F/T topic reads the tool's weight (0.49 N, within 0.05 N) and ~0 after the zero service (within 0.03
    N)
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: mean wrench at rest (0, 0, -weight) within 0.05 N; after the tare 0 within 0.03 N
- doc: docs/testing.md
  quote: the true plate pose is within 1.5 mm of the encoders' FK at rest
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: '|truth - FK| < 1.5 mm at rest'
- doc: docs/testing.md
  quote: one helix turn in lockstep tracks with true RMS <= 1.3 mm (measured 1.008 mm) and a closure error <= 0.05 mm
  test: tests/test_graph_pybullet.py::test_helix_on_pybullet_with_ft_tare
  bound: true plate RMS <= 1.3 mm over 8 s; plant closure error <= 0.05 mm
- doc: docs/testing.md
  quote: pressing a flat obstacle 3 mm deep gives a true contact force > 2 N that the F/T topic reports minus the tool's
    weight (within 0.1 N)
  test: tests/test_graph_pybullet.py::test_contact_with_an_unknown_surface_and_reset
  bound: true F_z > 2 N; F/T F_z == it - tool weight within 0.1 N
- doc: docs/testing.md
  quote: the reset service brings the arms home
  test: tests/test_graph_pybullet.py::test_contact_with_an_unknown_surface_and_reset
  bound: 'first state after the reset: IK(home) - half the backlash within 0.0065 rad'
- doc: docs/testing.md
  quote: with RMS plate error <= 1 mm over 11 s after the first second of motion
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: RMS plate error <= 1 mm over 11 s, processes and composed
- doc: docs/testing.md
  quote: '(measured 0.411 mm; the floor is the encoders: one count, 0.367 deg, moves an arm tip 0.64 mm)'
  command: pytest tests/test_graph_sim.py::test_helix_tracking_and_live_gains
- doc: docs/testing.md
  quote: '>= 99 % of the ticks received, stamps one period apart'
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: samples >= 0.99 x (11 s x 200 Hz + 1); >= 99 % of stamp steps one period
- doc: docs/testing.md
  quote: kp = 0.5 instead of the graph's 40 more than doubles motor 1's error
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: motor 1 RMS error at kp 0.5 > 2 x at the graph's kp (kff, kd, ki set 0 live)
- doc: docs/testing.md
  quote: an invalid `kp` is refused with the range
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: kp = -3 refused with 'out of range'
- doc: docs/testing.md
  quote: a bag recorded during the run holds every message the probe saw from its first message on
  test: tests/test_graph_sim.py::test_helix_tracking_and_live_gains
  bound: bag stamps == probe stamps over the common window (> 10 s); offered QoS in the metadata; replay delivers every
    message
- doc: docs/testing.md
  quote: 'measured with both cores loaded: 90-102 ms for a 100 ms timeout'
  command: python tools/duty.py 0.3 2 & pytest tests/test_graph_sim.py::test_killed_pid_gets_zero_volts_within_the_timeout
- doc: docs/testing.md
  quote: an unreachable pose reference leaves the plate holding the last valid one (on average within 1 mm, single readings
    within 3 mm
  test: tests/test_graph_sim.py::test_unreachable_reference_holds_the_last_valid_one
  bound: mean plate within 1 mm of the target, single readings within 3 mm; theta_r = IK(target) to 1e-9
- doc: docs/testing.md
  quote: 'measured with both cores loaded: 0.98-2.43 mm'
  command: python tools/duty.py 0.3 2 & pytest -s tests/test_graph_sim.py::test_unreachable_reference_holds_the_last_valid_one
- doc: docs/testing.md
  quote: (and `--duration 1`, while the nodes start) starts and stops every node cleanly
  test: tests/test_launch.py::test_hexa_launch_runs_and_stops_cleanly
  bound: exit code 0, no 'died' or Traceback, every node's stop code 0, for --duration 6 and 1
- doc: docs/testing.md
  quote: a killed node is reported and respawned when asked
  test: tests/test_launch.py::test_a_dead_node_is_reported_and_respawned
  bound: '''died (exit code -9)'' logged for both; the respawn node started twice, the other once'
- doc: docs/testing.md
  quote: past 4.5 s it dumps every thread's stack and ends the process with status 1
  test: tests/test_node_teardown.py::test_a_teardown_that_hangs_dumps_where_and_ends_the_process_at_the_limit
  bound: a hanging teardown (limit 0.3 s in the test) ends with TEARDOWN_EXIT and the dump naming the call, < 10 s
- doc: docs/testing.md
  quote: the position experiment through the lockstep graph equals the in-process run
  test: tests/test_graph_position.py::test_the_helix_through_the_lockstep_graph_equals_in_process
  bound: encoders and x_d at every stamp and Table 3 array-equal
- doc: docs/testing.md
  quote: PID nodes in double_loop report corrections in their diagnostics, refuse an unknown mode with the allowed ones,
    and switch to continuous live
  test: tests/test_graph_position.py::test_pid_nodes_run_the_double_loop_and_switch_mode_live
  bound: corrections > 0; mode normal refused with 'not one of'; continuous taken, phase tracking
- doc: docs/testing.md
  quote: '`hexa sysid --source ros` against the plant node finds three motors within 5 %'
  test: tests/test_graph_position.py::test_sysid_through_the_topics_of_a_running_plant
  bound: a and c of motors 1-3 within rel 0.05 of motors.yaml
- doc: docs/testing.md
  quote: that takes 150-183 % of one core (the hw graph with the PyBullet emulator 176-182 %
  command: python bench/bench_nodes.py && python bench/bench_bridge.py
- doc: docs/testing.md
  quote: 15 % of a core on four 200 Hz topics instead of 33 %
  command: python bench/bench_nodes.py
- doc: docs/testing.md
  quote: the bridge publishes what the board applied at its arrival
  test: tests/test_supervision.py::test_each_command_the_board_applied_is_reported_at_its_arrival
  bound: each applied Command reported stamped at its arrival at the board
- doc: docs/testing.md
  quote: at a bit error rate of 1e-4 about 3 % of the FtTare and FtTareAck frames are corrupted
  command: python3 -c 'from hexa_hw_bridge import protocol as p; print([1 - (1 - 1e-4) ** (8 * p.frame_size(t)) for t in
    (p.FtTare, p.FtTareAck)])'
- doc: docs/testing.md
  quote: the supervisor's hold republishes x_r on every tick of its 50 ms timer
  test: tests/test_supervisor_node.py::test_a_stale_start_holds_nothing_and_a_stale_run_holds_the_last_reference
  bound: '>= 6 held x_r in the last 0.5 s of a stale input, each equal to the last'
- doc: docs/testing.md
  quote: no silences and a 10.9 ms round-trip p99
  command: python tools/duty.py 0.3 2 & python bench/bench_bridge.py
- doc: docs/testing.md
  quote: (the helix within twice the motor model
  test: tests/test_graph_hw.py::test_helix_on_the_emulator_within_twice_the_motor_model
  bound: clean link's median-quarter RMS <= 2 x the motor model's; with bit errors <= 3 mm
- doc: docs/testing.md
  quote: '`tests/test_two_hosts.py` (tracking within 1.2x of one host'
  test: tests/test_two_hosts.py::test_the_hw_graph_on_two_hosts_tracks_as_on_one_and_rides_out_a_cut_link
  bound: two-host RMS <= 1.2 x one host's
- doc: docs/testing.md
  quote: '`tests/test_panel.py` (the page''s replies within 15 s)'
  test: tests/test_panel.py::test_the_panel_in_a_browser_on_the_sim_graph
  bound: each awaited reply times out after 15 s
- doc: docs/testing.md
  quote: the six PIDs in one process took the motor-model graph from 183 % to 151 % of a core in one measurement
  command: python bench/bench_nodes.py
- doc: docs/testing.md
  quote: '`tests/test_claims.py` fails when a doc no longer says what an entry quotes (so a doc and its test cannot drift
    apart), when an entry names a test that does not exist'
  test: tests/test_claims.py::test_every_claim_is_still_what_its_doc_says_and_names_a_test_that_exists
  bound: every quote, whitespace-normalised, is in its doc outside the generated tables; every named test is defined; every
    doc but interfaces.md and CHANGELOG.md is listed
- doc: docs/testing.md
  quote: when these tables are not the ones the list generates (`make docs`)
  test: tests/test_claims.py::test_the_claims_tables_are_generated_from_the_list
  bound: both generated blocks of docs/testing.md equal render(load()) and render_measured(load())
- doc: docs/cli.md
  quote: records and a per-cell summary in Parquet; run again, it resumes
  test: tests/test_sweep_ray.py::test_a_sweep_killed_mid_run_resumes_where_it_stopped_with_the_same_records
  bound: a sweep SIGKILLed after its first cell, run again with the same command, runs only the cells not held; every cell once,
    records equal to a serial loop over run_cell
- doc: docs/cli.md
  quote: the robot's options vary the simulated robot, not told to the controller
  test: tests/test_sweep.py::test_the_robot_variant_reaches_the_plant_and_only_the_plant
  bound: motor spread, friction, backlash, F/T noise scale and seed reach the plant's config; every other node's parameters equal
    the nominal robot's; a spread of 0.5 is refused with the plant's range [0.0, 0.3]
- doc: docs/sweep.md
  quote: An unknown axis, a value of the wrong type, a value given twice, `LO >= HI`
  test: tests/test_sweep.py::test_a_bad_axis_is_refused_saying_what_is_allowed
  bound: each of 8 bad axes is a ValueError whose message says what is wrong and, for an unknown name, what is allowed
- doc: docs/sweep.md
  quote: stop the command before any cell runs, with exit code 2 and what is allowed
  test: tests/test_sweep.py::test_the_command_refuses_a_cell_its_task_refuses_before_any_runs
  bound: --grid stiffness=5000,3 exits 2 naming the plant's [10, 1e7] N/m and writes no file; --workers 0 exits 2
- doc: docs/sweep.md
  quote: '`--repeats R` runs each cell R times, repeat r on seed `--seed + r`'
  test: tests/test_sweep.py::test_cells_are_the_grid_times_the_sample_times_the_repeats_each_repeat_on_its_own_seed
  bound: 2 x 3 grid x 2 samples x 2 repeats = 24 cells, repeat 0 on seed 7 and 1 on 8; the sample is the seed's (the same drawn
    again, another on seed 8), within its range
- doc: docs/sweep.md
  quote: A cell that raises is recorded as failed, with its error, and the sweep goes on
  test: tests/test_sweep_ray.py::test_a_local_sweep_equals_the_serial_loop_bit_for_bit_and_goes_on_past_a_cell_that_raises
  bound: a 5-cell sweep on a local Ray with one cell the plant refuses (3 N/m) runs all 5, 1 failed with the plant's message; the
    other 4 cells' records equal a serial loop over run_cell, bit for bit
- doc: docs/sweep.md
  quote: a cell converges at the first iteration from which all four hold to the last
  test: tests/test_sweep.py::test_a_cell_converges_at_the_first_iteration_from_which_all_four_goals_held_to_the_last
  bound: goals met on iterations 2, 4, 5 -> converged at 4; on all -> 1; not on the last -> not converged; a failed cell -> failed,
    its error kept
- doc: docs/sweep.md
  quote: Run again with the same command, a sweep runs only the cells its files do not hold
  test: tests/test_sweep_ray.py::test_a_sweep_killed_mid_run_resumes_where_it_stopped_with_the_same_records
  bound: SIGKILLed (with its local Ray) after its first cell, the sweep run again runs only the others; every cell once; records
    equal to a serial loop over run_cell
- doc: docs/sweep.md
  quote: (a cell both in a part and in `FILE`, as a kill between writing `FILE` and removing the parts leaves it, is kept once)
  test: tests/test_sweep.py::test_a_resumed_sweep_runs_only_what_its_files_do_not_hold_and_writes_each_cell_once
  bound: a cell held in a part and in the finished file gives one row per iteration; the out file in the sweep's order; a sweep
    with one more cell pointed at the finished file runs only the new one
- doc: docs/sweep.md
  quote: over repeats, the median iteration of those that converged
  test: tests/test_sweep.py::test_the_map_takes_the_median_iteration_over_the_repeats_that_converged
  bound: repeats converging at 2 and 4 and one not -> 3.0, share 2/3
- doc: docs/sweep.md
  quote: checks that every cell is there exactly once, with records equal to a serial loop over `run_touch`
  test: tests/test_sweep_ray.py::test_a_cluster_that_loses_its_second_node_mid_sweep_keeps_every_cell_once_and_unchanged
  bound: a head and a second node by ray start on loopback; the second SIGKILLed after the first cell is written, before the last;
    4 cells, each once, records equal to a serial loop over run_cell
- doc: docs/sweep.md
  quote: 'takes 0.22-0.25 s against 40-60 s for a 15-iteration cell, 0.5 %'
  command: "python -c 'from hexa_control.experiments.closed_loop import ClosedLoop; ...' (ClosedLoop.of of a touch task, timed 3 times)"
- doc: docs/sweep.md
  quote: (Ray 246 MB, pyarrow 190 MB, pandas 85 MB)
  command: du -sh .venv/lib/python3.11/site-packages/{ray,pandas,pyarrow}
- doc: docs/sweep.md
  quote: '`make demo` runs a 12-cell sweep'
  command: make demo
- doc: docs/sweep.md
  quote: 711.8 s, Ray's start included
  command: python bench/bench_sweep.py
- doc: docs/sweep.md
  quote: '**equal to the serial loop''s, bit for bit** (every column but the timing ones)'
  test: tests/test_sweep_ray.py::test_a_local_sweep_equals_the_serial_loop_bit_for_bit_and_goes_on_past_a_cell_that_raises
  bound: 4 cells on a local Ray with 2 workers equal a serial loop over run_cell, exactly (the 24-cell grid's equality is
    bench_sweep.py's)
- doc: docs/performance.md
  quote: '`hexa sweep touch --workers 2`, local Ray | 711.8 s (1.89x; goal >= 1.8x)'
  command: python bench/bench_sweep.py
- doc: docs/sweep.md
  quote: one that lacks some of the cells `FILE` holds is refused before it runs
  test: tests/test_sweep.py::test_a_sweep_pointed_at_another_sweeps_file_is_refused_and_the_file_kept
  bound: a 1-cell sweep pointed at a finished 2-cell file raises ValueError naming the foreign cell; the file's bytes unchanged
- doc: docs/testing.md
  quote: '`NUMBA_CPU_NAME=generic` moves these figures again (the obstacle''s finals 9.53, 5.48, 2.28, 1.76 N)'
  command: NUMBA_CPU_NAME=generic HEXA_MEASURE=1 pytest -s -m "" tests/test_contact_slope_obstacle.py::test_learning_on_an_obstacle_it_is_not_told_of
- doc: docs/testing.md
  quote: 'Table 4''s paper-law final at iteration 40 was 1.191 N, against 0.369'
  test: tests/test_contact_experiment.py::test_paper_law_from_the_simulation_set_reaches_the_papers_final_force
  bound: on znver3 the final at iteration 40 within 10 % of 1.191 N (elsewhere of 0.369 N), <= 1.43 N from iteration 39 (34)
- doc: docs/sweep.md
  quote: one that still cannot be run is not recorded
  test: tests/test_sweep_ray.py::test_a_cell_whose_worker_dies_past_its_retries_is_lost_not_recorded_and_run_by_the_next_run
  bound: a cell whose worker exits on every attempt is lost (not failed, no part); run again, only it runs, and the records equal a
    serial loop's
