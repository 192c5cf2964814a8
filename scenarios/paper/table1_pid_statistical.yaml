# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Paper Table 1, "Traditional PID", as a statistical verdict: the run of
# table1_pid.yaml flown once per seed of its turbulence and sensor noise
# (the seeds of table1_proposed_statistical.yaml, so both controllers meet
# the same winds), each check judged by its pass probability
# (scenarios/README.md, "Statistical verdicts"). The checks are Table 1's.
name: table1_pid_statistical
description: Table 1, traditional cascade PID (Table 2 gains), judged over seeds
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: cascade_pid
  gains: ../../controller_under_test/gains/baseline_cascade_pid.yaml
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
  # The baseline tracks worse than the proposed cascade (the paper's Table 1
  # claim); this bound only guards against a broken run. The measured MSE of
  # both is in docs/paper_reproduction.md.
  - {kind: mse, name: attitude MSE (eq. 24), axis: attitude, max: 100, window_s: [1, 30]}
  # Over seeds the baseline's roll error exceeds 25 deg in about a third of
  # the runs (docs/paper_reproduction.md): the single seed of table1_pid.yaml
  # passes this check, the distribution does not. Expected to fail, so the
  # verdict states that finding rather than hiding the check.
  - {kind: max_abs_error, name: roll error bound, axis: roll, max: 25, expect: fail}
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: consecutive_lost, name: no lost answers, max: 0}
statistics:
  seeds: {first: 1000, max_runs: 200, batch: 20, keys: [disturbances.0.seed, disturbances.1.seed, disturbances.2.seed, sensors.seed]}
  require: {pass_probability: 0.95, confidence: 0.9}
