# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A statistical run whose seeds vary nothing the outcome depends on: the
# sensor noise (1e-9 deg, 1e-9 deg/s) lies far below what the sensor frames
# resolve, so every seed sends the controller the same frames and every run
# comes out the same. Twenty copies of one run are one sample: the bench
# reports the runs as identical and withholds every claim (verdict
# undecided, exit 1) instead of "shown" from 20 of 20 passes.
name: statistical_noise_below_resolution
description: sensor noise below the frames' resolution as the only varied seed; every claim withheld
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml
mode: lockstep
duration_s: 3
control_period_s: 0.008
references:
  throttle: hover
  limit_deg: 15
  roll_deg: [[0, 0], [1, 10], [2, 0]]
sensors: {angle_noise_deg: 1.0e-9, rate_noise_dps: 1.0e-9, seed: 11}
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE, axis: attitude, max: 25}
statistics:
  seeds: {first: 100, max_runs: 20, batch: 10, keys: [sensors.seed]}
  require: {pass_probability: 0.8, confidence: 0.9}
