# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Paper Table 1's profile (scenarios/paper/table1_proposed.yaml: the same
# steps, the same seeded turbulence and sensor noise) on the iris, with the
# paper's controller carried to this airframe (docs/controller.md).
name: table1_iris
description: Table 1's programmed steps under turbulence on the iris
vehicle: ../../plant_model/vehicles/iris.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml
mode: lockstep
duration_s: 30
control_period_s: 0.008
metrics_window_s: [1, 30]         # summary.json's MSEs over t = 1-30 s, the window the docs state
references:
  throttle: hover
  limit_deg: 15                  # paper section 4.3: references limited to 15 deg
  roll_deg:  [[0, 0], [2, 10], [6, -10], [10, 0], [20, 5], [24, 0]]
  pitch_deg: [[0, 0], [12, 10], [16, -10], [20, 0], [26, -5], [28, 0]]
  yaw_rate_dps: [[0, 0], [4, 20], [8, 0], [22, -20], [25, 0]]
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1350}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1351}
  - {axis: yaw,   kind: dryden, sigma_Nm: 0.005, length_scale_m: 2.0, airspeed_mps: 6.0, seed: 1352}
sensors: {angle_noise_deg: 0.05, rate_noise_dps: 0.3, seed: 11}
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE (eq. 24), axis: attitude, max: 25, window_s: [1, 30]}
  - {kind: max_abs_error, name: roll error bound, axis: roll, max: 25}
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: consecutive_lost, name: no lost answers, max: 0}
