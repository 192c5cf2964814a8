# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Every check type twice: once with a bound the run meets (expect: pass) and
# once with a bound it cannot meet (expect: fail). The scenario passes only
# when each check comes out as expected, so a check that cannot fail, or
# cannot pass, turns this scenario red.
name: every_check_type
description: each check kind with a passing and a failing bound
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 6
references:
  roll_deg: [[0, 0], [1, 10]]
  yaw_rate_dps: [[0, 0], [3, 20]]
can_faults:
  - {kind: corrupt, start_s: 5.5, end_s: 5.55, probability: 0.5, direction: to_controller, seed: 5}
checks:
  - {kind: motor_limit, name: motor_limit ok, max: 1.0}
  - {kind: motor_limit, name: motor_limit too tight, max: 0.3, expect: fail}
  - {kind: mse, name: mse ok, axis: roll, max: 30, window_s: [0.5, 5]}
  - {kind: mse, name: mse too tight, axis: roll, max: 0.01, window_s: [0.5, 5], expect: fail}
  - {kind: max_abs_error, name: max_abs_error ok, axis: roll, max: 20, window_s: [0.5, 5]}
  - {kind: max_abs_error, name: max_abs_error too tight, axis: roll, max: 0.5, window_s: [0.5, 5], expect: fail}
  - {kind: overshoot, name: overshoot ok, axis: roll, max: 200, window_s: [0.5, 5]}
  - {kind: overshoot, name: overshoot too tight, axis: roll, max: 1, window_s: [0.5, 5], expect: fail}
  - {kind: settling_time, name: settling_time ok, axis: roll, max: 4, window_s: [0.5, 5], band_percent: 20}
  - {kind: settling_time, name: settling_time too tight, axis: roll, max: 0.05, window_s: [0.5, 5], band_percent: 20, expect: fail}
  - {kind: steady_state_error, name: steady_state_error ok, axis: roll, max: 2, window_s: [0.5, 5]}
  - {kind: steady_state_error, name: steady_state_error too tight, axis: roll, max: 0.0001, window_s: [0.5, 5], expect: fail}
  - {kind: deadline_misses, name: deadline_misses ok, max: 10}
  - {kind: deadline_misses, name: deadline_misses impossible, max: 0, expect: fail}
  - {kind: consecutive_lost, name: consecutive_lost ok, max: 20}
  - {kind: consecutive_lost, name: consecutive_lost impossible, max: 0, expect: fail}
  - {kind: latency_p99, name: latency_p99 ok, max: 500000}
  - {kind: latency_p99, name: latency_p99 impossible, max: 0, expect: fail}
  - {kind: fault_detected, name: fault_detected ok, max: 3}
  - {kind: fault_detected, name: fault_detected impossible, max: 0, expect: fail}
  # The slowest rotor of the run is at 255 rad/s (hover is about 455).
  - {kind: rotor_speed_min, name: rotor_speed_min ok, min: 200}
  - {kind: rotor_speed_min, name: rotor_speed_min impossible, min: 1000, expect: fail}
