# Geometry, limits and inertia of the laboratory Hexa robot (paper: Huynh, Wu, Kuo, IEEE Access 2019).
#
# The paper publishes no dimensions, masses or inertias. Every number below is OUR CHOICE of a plausible
# desk-size Hexa driven by IG-42GM gear motors (Section V); change them here, and only here, for a real robot.
#
# Frames (Section II, REP-103 units: m, rad, kg):
#   {O}: base frame, origin at the base centre, z up, x toward the centre of edge C1C2.
#   {P}: plate frame, origin at the plate centre, z along the plate normal (up), x toward the centre of A1A2.
# The plate hangs below the base (z < 0 in {O}).
# Eq. (3): B_i = C_i + l_i [cos(lambda_i) cos(theta_i), -sin(lambda_i) cos(theta_i), -sin(theta_i)].
# Eq. (4): lambda = [0, 0, 2pi/3, 2pi/3, 4pi/3, 4pi/3].
#
# Layout used to choose the numbers: the pair of chains (2k-1, 2k) sits on the base edge whose outward normal
# is n_k = (cos lambda, -sin lambda, 0), with C = 0.120 n +- 0.030 t, t = (sin lambda, cos lambda, 0) the motor
# axis; the plate joints are A^P = 0.050 n +- 0.040 t. Arms 0.100 m, rods 0.250 m. The plate pair is wider
# than the motor pair, so the rods lean tangentially and the plate's yaw is well controlled (at home the
# smallest transmission index is 0.74 and the normalised J_x has condition number 3.0).
chains:
  - name: chain_1
    base_joint: [0.1200000, 0.0300000, 0.0]          # C_1 in {O} [m]
    arm_angle: 0.0                                   # lambda_1 [rad]
    arm_length: 0.100                                # l_1 [m]
    rod_length: 0.250                                # h_1 [m]
    plate_joint: [0.0500000, 0.0400000, 0.0]         # A_1^P in {P} [m]
  - name: chain_2
    base_joint: [0.1200000, -0.0300000, 0.0]
    arm_angle: 0.0
    arm_length: 0.100
    rod_length: 0.250
    plate_joint: [0.0500000, -0.0400000, 0.0]
  - name: chain_3
    base_joint: [-0.0340192, -0.1189230, 0.0]
    arm_angle: 2.0943951023931953
    arm_length: 0.100
    rod_length: 0.250
    plate_joint: [0.0096410, -0.0633013, 0.0]
  - name: chain_4
    base_joint: [-0.0859808, -0.0889230, 0.0]
    arm_angle: 2.0943951023931953
    arm_length: 0.100
    rod_length: 0.250
    plate_joint: [-0.0596410, -0.0233013, 0.0]
  - name: chain_5
    base_joint: [-0.0859808, 0.0889230, 0.0]
    arm_angle: 4.1887902047863905
    arm_length: 0.100
    rod_length: 0.250
    plate_joint: [-0.0596410, 0.0233013, 0.0]
  - name: chain_6
    base_joint: [-0.0340192, 0.1189230, 0.0]
    arm_angle: 4.1887902047863905
    arm_length: 0.100
    rod_length: 0.250
    plate_joint: [0.0096410, 0.0633013, 0.0]

# Home pose [x, y, z, alpha, beta, gamma] in {O}, m and rad, R = Rz(alpha) Ry(beta) Rx(gamma) (eq. 1).
# At home every arm is about 32 deg below the horizontal.
home_pose: [0.0, 0.0, -0.250, 0.0, 0.0, 0.0]

limits:
  arm_angle: [-0.70, 1.40]            # theta_i range of the motor arm [rad] (mechanical stops)
  spherical_cone: 0.70                # Psi of Fig. 2: half-angle [rad] of the cone about the joint axis
  # The spherical joint's axis is the direction of the rod (A_i -> B_i) at the home pose, fixed in {P}.
  universal_angle: [0.35, 2.80]       # angle between arm and rod, eqs. (12)-(13) [rad]; 0 = stretched straight

rods:
  radius: 0.004                       # [m]
  min_distance: 0.012                 # minimum safe axis-to-axis distance between two rods [m]

# Box of poses over which the forward-kinematics ANN is trained and the workspace properties are tested
# [x, y, z, alpha, beta, gamma], m and rad; only its valid, non-singular part is used.
workspace_box:
  min: [-0.050, -0.050, -0.290, -0.25, -0.20, -0.20]
  max: [0.050, 0.050, -0.210, 0.25, 0.20, 0.20]

singularity:
  min_transmission_index: 0.25        # below this the pose counts as near-singular (see hexa_kinematics)
  max_condition_number: 40.0          # of the length-normalised J_x
  characteristic_length: 0.050        # [m] scales the angular columns of J_x (the plate joint radius)

# Masses [kg], centres of mass and inertias about the centre of mass [kg m^2], for hexa_sim.
inertia:
  arm:                                # aluminium bar 100 x 20 x 8 mm with the U-joint fork
    mass: 0.080
    com_along_arm: 0.050              # from C_i along the arm [m]
    inertia_diag: [1.0e-5, 7.0e-5, 7.0e-5]   # about (arm axis, two transverse) [kg m^2]
  universal_cross:                    # the cross of each universal joint (between its two axes)
    mass: 0.005
    inertia_diag: [2.0e-7, 2.0e-7, 2.0e-7]
  rod:                                # carbon tube d = 8 mm, with both joint ends
    mass: 0.030
    inertia_diag: [2.4e-7, 1.6e-4, 1.6e-4]   # about (rod axis, two transverse)
  plate:                              # aluminium triangle, 6 mm
    mass: 0.200
    com: [0.0, 0.0, 0.0]              # in {P}
    inertia_diag: [1.6e-4, 1.6e-4, 3.2e-4]
  ft_sensor:                          # OnRobot HEX-E under the plate; its mass is in ft_sensor.yaml
    offset: [0.0, 0.0, -0.025]        # sensor frame origin (its measuring face) in {P} [m]
    inertia_diag: [1.8e-4, 1.8e-4, 2.2e-4]   # cylinder d 71 mm, h 50 mm of the sensor's mass [kg m^2]
  tool:                               # contact probe below the sensor
    mass: 0.050
    inertia_diag: [2.0e-6, 2.0e-6, 2.0e-6]
    offset: [0.0, 0.0, -0.075]        # centre of the tool's spherical tip in {P} [m]
    radius: 0.010                     # of the spherical tip [m]; the lowest point is offset - radius
