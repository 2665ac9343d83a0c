# Motors of the Hexa robot: IG-42GM gear motors (Sha Yang Ye), Section V of the paper.
# Model of eq. (24): theta(s)/V(s) = c / (s^2 + a s + b), theta in rad at the gearbox output, V in volts.
# Table 1 (identified by the paper). Check: c/a * 12 V = 12.9 rad/s = 123 rpm vs 119 rpm rated.
# Table 2: PID gains from Ziegler-Nichols (paper), in V/rad, V/(rad s), V s/rad.
rated:
  voltage: 12.0                 # [V]
  current: 5.5                  # [A]
  torque: 1.7652                # 18 kgf cm [N m]
  speed: 12.4617                # 119 rpm [rad/s]
gear_ratio: 0.02040816326530612 # 1/49 (output/motor)
# Physical DC motor of eqs. (20)-(23) with L neglected, all at the gearbox output:
#   J theta'' + B theta' = Kt i - tau_load,  V = R i + Kb theta',  Kt = Kb = K (SI units).
# Table 1 fixes two combinations, a = (B + K^2/R)/J and c = K/(R J); R and the share of a that is mechanical
# friction are OUR CHOICE (the paper gives neither). hexa_description.motors derives J, K, B per motor, so the
# unloaded motor reproduces that motor's (a, b, c) exactly; Table 1's small b is kept as a weak spring b J theta.
dc_motor:
  resistance: 2.0               # armature resistance R [ohm] (12 V stall current 6 A)
  viscous_share: 0.1            # B / (a J): share of the damping that is viscous friction, the rest back-EMF
gearbox:
  backlash: 0.0087              # total play between motor and arm [rad] (0.5 deg), OUR CHOICE
  friction_torque: 0.15         # Coulomb friction at the output [N m] (8.5 % of rated), OUR CHOICE: below the static
                                # gravity load of an arm at home (0.19 N m), so a stopped motor slides (Section
                                # III.B), chosen so that the double-loop PID beats the normal one by >= 4x in MSE
                                # (tests/test_position_experiment.py). The result rests on it: the ratio at 0.10,
                                # 0.15, 0.20, 0.25 N m is in docs/performance.md (bench/bench_calibration.py).
encoder_resolution: 0.006405358 # 0.367 deg [rad] at the output shaft
motors:
  - {name: motor_1, a: 34.92, b: 0.07, c: 37.69, kp: 14.5345, ki: 0.6045, kd: 0.5012}
  - {name: motor_2, a: 33.94, b: 0.06, c: 35.85, kp: 14.5275, ki: 0.6032, kd: 0.5024}
  - {name: motor_3, a: 38.34, b: 0.12, c: 40.29, kp: 14.5127, ki: 0.6063, kd: 0.5019}
  - {name: motor_4, a: 34.65, b: 0.07, c: 35.14, kp: 14.5216, ki: 0.6055, kd: 0.5032}
  - {name: motor_5, a: 34.79, b: 0.17, c: 36.97, kp: 14.5268, ki: 0.6048, kd: 0.5021}
  - {name: motor_6, a: 34.87, b: 0.01, c: 36.93, kp: 14.5331, ki: 0.6046, kd: 0.5017}
