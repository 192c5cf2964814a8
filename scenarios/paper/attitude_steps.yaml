# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Paper Figs. 7-8: roll and pitch step responses of the proposed cascade,
# programmed steps without turbulence.
name: attitude_steps
description: Figs. 7-8, roll and pitch steps, SMC-DOB/PID
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 12
references:
  roll_deg:  [[0, 0], [1, 10], [4, 0]]
  pitch_deg: [[0, 0], [6, 10], [9, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: settling_time, name: roll settles (20 % band), axis: roll, max: 2.5, window_s: [0.5, 4], band_percent: 20}
  - {kind: steady_state_error, name: roll steady state, axis: roll, max: 1.0, window_s: [0.5, 4]}
  - {kind: steady_state_error, name: pitch steady state, axis: pitch, max: 1.0, window_s: [5.5, 9]}
  - {kind: deadline_misses, name: every step answered, max: 0}
