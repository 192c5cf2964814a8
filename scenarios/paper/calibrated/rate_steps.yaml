# yaml-language-server: $schema=../../../bench/schema/scenario.schema.json
# Calibrated vehicle (plant_model/vehicles/paper_calibrated.yaml); a held-out
# prediction: scenarios/paper/predictions.py reads the limit cycle from
# signals.csv (docs/paper_reproduction.md). The rate MSE checks are guards.
# Paper section 4.1, Figs. 3-5: the inner loop alone (SMC with disturbance
# observer, K1 = 0.5, K2 = 0.2 on roll and pitch; 2.44 / 0.92 on yaw)
# tracking body-rate steps. The bench sends BENCH_RATE_SETPOINT in mode
# "rate"; the outer PID is bypassed. Doublets (+30 then -30 deg/s, 0.5 s
# each) bring the attitude back near level after each one.
#
# The paper reports that the inner loop tracks perfectly. On this plant
# (40 ms motor lag, sign() law at 8 ms) it does not: roll and pitch rate
# hold the step's mean (30.4 deg/s for 30) inside a +-18 deg/s limit cycle
# of about 0.12 s period, so a 5 % settling band is never reached. That
# check is kept, expecting the failure; docs/paper_reproduction.md has the
# figures. Yaw (K1 = 2.44 on a larger inertia) settles with +-2.6 deg/s ripple.
name: rate_steps_calibrated
description: inner-loop rate steps, Figs. 3-5
vehicle: ../../../plant_model/vehicles/paper_calibrated.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
control: rate
duration_s: 8
references:
  roll_rate_dps:  [[0, 0], [1, 30], [1.5, -30], [2, 0]]
  pitch_rate_dps: [[0, 0], [3, 30], [3.5, -30], [4, 0]]
  yaw_rate_dps:   [[0, 0], [5, 30], [6.5, 0]]
# The Table 1 runs' sensor noise; the seed also sets the rotors' vibration phases.
sensors: {angle_noise_deg: 0.05, rate_noise_dps: 0.3, seed: 11}
checks:
  - {kind: settling_time, name: "roll rate in a 5 % band within 0.15 s (paper: perfect tracking)", axis: roll_rate, max: 0.15, window_s: [0.9, 1.5], expect: fail}
  - {kind: mse, name: roll rate MSE over the doublet below 10000 (deg/s)^2 (guard), axis: roll_rate, max: 10000, window_s: [0.9, 2.5]}
  - {kind: mse, name: pitch rate MSE over the doublet below 10000 (deg/s)^2 (guard), axis: pitch_rate, max: 10000, window_s: [2.9, 4.5]}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: deadline_misses, name: every step answered, max: 0}
