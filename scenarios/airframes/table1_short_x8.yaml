# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# scenarios/paper/table1_proposed_short.yaml (Table 1's steps in 7 s) on the
# coaxial X8: the run bench_airframes_vcan0 flies over vcan0 with the node as
# its own process (eight motors in CTRL_MOTORS_A to C through the kernel's
# filters); table1_x8.yaml, the 30 s profile, flies in process.
name: table1_short_x8
description: Table 1's steps in 7 s on the coaxial X8 (the vcan0 test's airframe run)
vehicle: ../../plant_model/vehicles/x8.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/x8_smc_dob_pid.yaml
mode: lockstep
duration_s: 7
control_period_s: 0.008
metrics_window_s: [1, 7]
references:
  throttle: hover
  limit_deg: 15
  roll_deg:  [[0, 0], [1, 10], [2.5, -10], [4, 0]]
  pitch_deg: [[0, 0], [3, 10], [4.5, -10], [6, 0]]
  yaw_rate_dps: [[0, 0], [1.5, 20], [3.5, 0], [5, -20], [6.5, 0]]
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1350}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1351}
  - {axis: yaw,   kind: dryden, sigma_Nm: 0.005, length_scale_m: 2.0, airspeed_mps: 6.0, seed: 1352}
sensors: {angle_noise_deg: 0.05, rate_noise_dps: 0.3, seed: 11}
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE (eq. 24), axis: attitude, max: 25, window_s: [1, 7]}
  - {kind: max_abs_error, name: roll error bound, axis: roll, max: 25}
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: consecutive_lost, name: no lost answers, max: 0}
