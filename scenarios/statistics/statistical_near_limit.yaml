# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A statistical verdict with each of its outcomes, for CI: Table 1's 7 s
# run (table1_proposed_short.yaml) over 100 seeds, with three checks.
#  - The motor range always holds: decided pass at the look of 80 runs, the
#    first at which 80 of 80 shows 0.95 at the look confidence 0.98.
#  - The roll error's limit lies below every run's value and the check
#    expects to fail: decided fail at the first look (20 runs).
#  - The attitude MSE's limit sits at its measured 95th percentile (mean
#    18.1, sd 1.5, 95th percentile 20.4 deg^2 over these seeds), so its pass
#    probability is about the 0.95 asked for: 100 runs cannot settle it and
#    it ends undecided, which makes the verdict undecided (exit 1).
name: statistical_near_limit
description: Table 1 in 7 s over seeds, one check decided each way and one undecided
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml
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
  - {kind: max_abs_error, name: roll error below its range, axis: roll, max: 10, expect: fail}
  - {kind: mse, name: attitude MSE near its 95th percentile, axis: attitude, max: 20.4, window_s: [1, 7]}
statistics:
  seeds: {first: 5000, max_runs: 100, batch: 20, keys: [disturbances.0.seed, disturbances.1.seed, disturbances.2.seed, sensors.seed]}
  require: {pass_probability: 0.95, confidence: 0.9}
  keep_failing_runs: 3
